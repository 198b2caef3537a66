"""One run path: the Python API, the CLI and the app's worker run a VI with device blocks the same
way; a VI whose device is not there is refused, never run on zeros; the loop's settings are checked
by the engine with the diagram."""
from __future__ import annotations

import numpy as np
import pytest

from labpanel.app.cli import main
from labpanel.engines.datafiles import read_csv
from labpanel.engines.diagram import VI, Block, Diagram, load
from labpanel.engines.examples.build_mydaq import FOLDER
from labpanel.engines.sim import DeviceUnavailable, InvalidModel, Simulation, run_errors, simulate
from labpanel.engines.sim.params import SimulationParams

MYDAQ_VI = FOLDER / "dc_motor_mydaq.lpvi"
LSB_10V = 20.0 / 65536
FAST = dict(final_time=0.05, synchronize_to_timing_source=False)


def test_the_python_api_reads_the_bench_supply_as_the_cli_does(mydaq, tmp_path, capsys):
    mydaq.bench.power_supply.voltage = 6.0
    from_script = simulate(MYDAQ_VI, **FAST)
    assert from_script.signals["Vapp"][-1] == pytest.approx(6.0, abs=LSB_10V)  # not 0 V: the device was read
    out = tmp_path / "cli.csv"
    assert main(["run", str(MYDAQ_VI), "--final-time", "0.05", "--supply", "6", "--out", str(out)]) == 0
    capsys.readouterr()
    t, signals, _units = read_csv(out)
    paced = simulate(MYDAQ_VI, final_time=0.05)  # the CLI runs the VI's own (paced) settings
    assert np.allclose(t, paced.t) and list(signals) == list(paced.signals)
    for name in signals:
        assert np.allclose(signals[name], paced.signals[name], rtol=1e-12, atol=1e-12), name


def test_the_app_worker_runs_the_same_samples(mydaq, qtbot):
    from labpanel.app.run_worker import RunThread

    mydaq.bench.power_supply.voltage = 3.0
    vi = load(MYDAQ_VI)
    thread = RunThread(vi, **FAST)
    chunks = []
    thread.chunkReady.connect(chunks.append)
    with qtbot.waitSignal(thread.finishedRun, timeout=20_000) as done:
        thread.start()
    assert thread.wait(5_000)  # finishedRun comes just before the thread ends; a QThread dropped running aborts
    assert done.args[0].status == "done"
    qtbot.waitUntil(lambda: sum(len(c.t) for c in chunks) == done.args[0].samples)
    worker_vapp = np.concatenate([c.signals["Vapp"] for c in chunks])
    assert np.array_equal(worker_vapp, simulate(vi, **FAST).signals["Vapp"])
    assert worker_vapp[-1] == pytest.approx(3.0, abs=LSB_10V)


def test_a_vi_whose_device_provider_is_missing_is_refused_before_it_runs():
    with pytest.raises(DeviceUnavailable) as info:
        Simulation(MYDAQ_VI, devices={}, **FAST)
    message = str(info.value)
    assert "'DAQ Assistant'" in message and "DAQ device" in message and "not run" in message


class FakeBench:
    """A device provider of the engine's seam: inputs read from a list, outputs remembered."""

    def __init__(self, readings):
        self.readings = list(readings)
        self.written: list[float] = []
        self.events: list[str] = []

    def __call__(self, sim, nodes, on_warning):
        bench = self

        class Session:
            def open(self):
                bench.events.append("open")

            def read_inputs(self):
                for node in nodes:
                    if node.kind.device_input and bench.readings:
                        sim.set(node.id, bench.readings.pop(0))

            def write_outputs(self, chunk):
                for node in nodes:
                    if not node.kind.device_input:
                        bench.written.append(float(chunk.signals[node.block.name][-1]))
                on_warning("checked")

            def close(self):
                bench.events.append("close")

        return Session()


def _loopback_vi() -> VI:
    d = Diagram()
    d.add(Block("fp", "FieldPoint Input", {"point": "cFP-AI-110@1/ch0"}, label="In"))
    d.add(Block("gain", "Gain", {"gain": 3.0}))
    d.add(Block("out", "FieldPoint Output", {"point": "cFP-AO-210@2/ch0"}, label="Out"))
    d.connect("fp.value", "gain.in")
    d.connect("gain.out", "out.value")
    return VI("loop", diagram=d, simulation=SimulationParams(final_time=0.01, step_size=1e-3,
                                                              solver="Runge-Kutta 1 (Euler)"))


def test_a_given_provider_feeds_inputs_and_takes_outputs_through_the_seam():
    bench = FakeBench([1.5])
    heard = []
    result = simulate(_loopback_vi(), devices={"FieldPoint": bench}, on_warning=heard.append)
    assert result.signals["Out"][-1] == 4.5  # the reading 1.5 through the gain of 3
    assert bench.written and bench.written[-1] == 4.5
    assert bench.events == ["open", "close"]
    assert heard[0] == "checked" and result.warnings == ["checked"]  # one per distinct message


def test_bad_loop_settings_are_the_engines_error_list_with_the_diagrams():
    vi = _loopback_vi()
    vi.simulation = SimulationParams(final_time=0.01, step_size=-1e-3, solver="Runge-Kutta 1 (Euler)")
    vi.diagram.block("gain").params["gain"] = "three"
    errors = run_errors(vi)
    assert {e.block for e in errors} == {"gain", "Simulation Loop"}
    loop_error = next(e for e in errors if e.block == "Simulation Loop")
    assert "step size" in loop_error.message and "Configure Simulation Parameters" in loop_error.fix
    with pytest.raises(InvalidModel) as info:
        Simulation(vi, devices={})
    assert info.value.errors == errors  # the worker and the GUI show the same list
