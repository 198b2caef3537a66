"""A FieldPoint outage during a VI's run is marked in the recorded data ('NAME stale' per input
channel) and its end is announced, against a real simulated controller stopped and restarted."""
from __future__ import annotations

import numpy as np
import pytest

from labpanel.engines.diagram import VI, Block, Diagram
from labpanel.engines.sim import Simulation
from labpanel.engines.sim.params import SimulationParams
from labpanel.hardware.fieldpoint.client import FieldPointClient
from labpanel.hardware.fieldpoint.server import FieldPointServer
from labpanel.hardware.hil import HardwareLoop

POINT = "cFP-AI-110@1/ch0"
SPEC = "AI-110,AO-210,DI-300,DO-400,TC-120"


def _vi(port: int) -> VI:
    d = Diagram(blocks=[Block("fp", "FieldPoint Input", {"host": "127.0.0.1", "port": port, "point": POINT},
                              label="AI"),
                        Block("y", "Indicator", {}, label="y")])
    d.connect("fp.value", "y.in")
    # Paced: one chunk per 10 ms of simulated (and real) time, so the outage spans many chunks.
    return VI(diagram=d, simulation=SimulationParams(final_time=30.0, step_size=1e-3, solver="Runge-Kutta 1 (Euler)",
                                                     synchronize_to_timing_source=True))


def test_an_outage_is_flagged_per_sample_and_its_end_announced():
    server = FieldPointServer(SPEC, port=0).start()
    port = server.port
    server.backplane.set_input(POINT, 1.5)
    told: list[str] = []

    def fieldpoint(sim, nodes, on_warning):  # the installed provider, with a client that retries quickly
        return HardwareLoop(sim, nodes, on_warning=on_warning, fieldpoint_client=lambda host, p: FieldPointClient(
            host, p, timeout=0.3, backoff_initial=0.05, backoff_max=0.1))

    sim = Simulation(_vi(port), devices={"FieldPoint": fieldpoint}, on_warning=told.append)
    ts, rows, restarted = [], [], None
    phase = "before"
    try:
        for chunk in sim.chunks():
            assert chunk.names == ["y", "AI stale"]
            ts.append(chunk.t)
            rows.append(chunk.values)
            t = chunk.t[-1]
            if phase == "before" and t > 0.5:
                server.stop()
                phase = "down"
            elif phase == "down" and t > 1.5:
                restarted = FieldPointServer(SPEC, port=port).start()
                restarted.backplane.set_input(POINT, 2.5)
                phase = "restarted"
            elif phase == "restarted" and chunk.values[-1, 1] == 0.0 and chunk.values[-1, 0] == 2.5:
                phase = "recovered"
            elif phase == "recovered" and t > 4.0 or t > 20.0:
                sim.abort()
    finally:
        server.stop()
        if restarted is not None:
            restarted.stop()
    assert phase == "recovered", phase
    t, values = np.concatenate(ts), np.vstack(rows)
    y, stale = values[:, 0], values[:, 1]
    assert set(np.unique(stale)) == {0.0, 1.0}
    first_stale = np.argmax(stale == 1.0)
    assert t[first_stale] > 0.5 and np.all(stale[:first_stale] == 0.0) and np.all(y[:first_stale] == 1.5)
    assert np.all(y[stale == 1.0] == 1.5)  # the last value, repeated, and marked
    recovered = first_stale + np.argmax(stale[first_stale:] == 0.0)
    assert np.all(stale[recovered:] == 0.0) and y[-1] == 2.5
    assert any("does not answer" in m and "'AI stale' column" in m for m in told)
    assert any("answers again after" in m and "is live again" in m for m in told)


def test_labpanel_run_writes_the_stale_column(tmp_path, capsys):
    from labpanel.app.cli import main
    from labpanel.engines.datafiles import read_csv
    from labpanel.engines.diagram import save

    with FieldPointServer(SPEC, port=0) as server:
        server.backplane.set_input(POINT, 0.75)
        vi = _vi(server.port)
        vi.simulation = vi.simulation.with_changes(final_time=0.05)
        save(vi, tmp_path / "fp.lpvi")
        assert main(["run", str(tmp_path / "fp.lpvi"), "--out", str(tmp_path / "fp.csv")]) == 0
    t, signals, _ = read_csv(tmp_path / "fp.csv")
    assert list(signals) == ["y", "AI stale"]
    assert np.all(signals["AI stale"] == 0.0) and np.all(signals["y"] == pytest.approx(0.75))
