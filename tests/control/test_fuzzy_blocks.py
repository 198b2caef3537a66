"""The Fuzzy Logic Controller and Fuzzy PID blocks: the kernel's FIS equals FIS.evaluate, files
resolve beside the VI, an embedded FIS runs the same, a FIS of the same shape does not recompile."""
import re
import shutil

import numpy as np
import pytest

from labpanel.engines.diagram import load, validate
from labpanel.engines.examples import FOLDER
from labpanel.engines.examples.build import FUZZY_GDE, FUZZY_GE, FUZZY_GU
from labpanel.engines.fuzzy import read_fis
from labpanel.engines.sim.run import InvalidModel, Simulation

from tests.control.vis import example_with_probes, vi_of

SPEED_FIS = FOLDER / "speed_controller.fis"
PID_FIS = FOLDER / "fuzzy_pid.fis"


def test_fuzzy_logic_controller_in_the_motor_loop_equals_fis_evaluate():
    vi = example_with_probes("dc_motor_fuzzy", {"e": "error.out", "de": "de.out", "u": "flc.out"})
    r = Simulation(vi).run()
    x = np.column_stack([FUZZY_GE * r.signals["e"], FUZZY_GDE * r.signals["de"]])
    assert x[:, 0].max() >= 1.0 and x[:, 1].min() < -0.5  # the run covers the universes, clipped edges too
    expected = read_fis(SPEED_FIS).evaluate(x)[:, 0]
    assert np.max(np.abs(r.signals["u"] / FUZZY_GU - expected)) < 1e-12


def _fuzzy_pid_probe_vi(mode, fis_params):
    """A sine as the error into a Fuzzy PID under test, and into a second one that outputs its filtered
    derivative D (Kd = 1, nothing else): the FIS's de input, computed by the same arithmetic."""
    common = {"input_mode": "error", "Tf": 2e-3, **fis_params}
    blocks = [("e", "Sine Wave", {"amplitude": 1.2, "frequency": 5.0}),
              ("d_probe", "Fuzzy PID", {**common, "Kp": 0.0, "Ki": 0.0, "Kd": 1.0, "dKp": 0.0, "dKi": 0.0, "dKd": 0.0}),
              ("fpid", "Fuzzy PID", {**common, "gain_mode": mode, "input_gains": [0.8, 0.02],
                                     "Kp": 1.0, "Ki": 2.0, "Kd": 3.0, "dKp": 1.0, "dKi": 2.0, "dKd": 0.5}),
              ("chart", "Chart", {"traces": ["e", "D", "K", "u"]})]
    wires = [("e.out", "d_probe.error"), ("e.out", "fpid.error"), ("e.out", "chart.e"),
             ("d_probe.output", "chart.D"), ("fpid.gains", "chart.K"), ("fpid.output", "chart.u")]
    return vi_of(blocks, wires, final_time=0.4, step_size=1e-4)


@pytest.mark.parametrize("mode,base", [("add to base gains", (1.0, 2.0, 3.0)), ("gains from FIS", (0.0, 0.0, 0.0))])
def test_fuzzy_pid_gains_equal_fis_evaluate(mode, base):
    r = Simulation(_fuzzy_pid_probe_vi(mode, {"fis_file": str(PID_FIS)})).run()
    x = np.column_stack([0.8 * r.signals["e"], 0.02 * r.signals["D"]])
    assert np.abs(x[:, 1]).max() > 0.3  # de really drives the FIS
    out = read_fis(PID_FIS).evaluate(x)
    for k, scale in enumerate((1.0, 2.0, 0.5)):
        assert np.max(np.abs(r.signals[f"K {k}"] - (base[k] + scale * out[:, k]))) < 1e-12


def test_an_embedded_fis_runs_exactly_as_the_file():
    text = PID_FIS.read_text(encoding="utf-8")
    by_file = Simulation(_fuzzy_pid_probe_vi("add to base gains", {"fis_file": str(PID_FIS)})).run()
    embedded = Simulation(_fuzzy_pid_probe_vi("add to base gains", {"fis_source": "embedded", "fis_text": text})).run()
    for name in ("K 0", "K 1", "K 2", "u"):
        np.testing.assert_array_equal(by_file.signals[name], embedded.signals[name])


def test_a_fis_of_the_same_shape_reuses_the_kernel():
    text = PID_FIS.read_text(encoding="utf-8")
    first = Simulation(_fuzzy_pid_probe_vi("add to base gains", {"fis_source": "embedded", "fis_text": text}))
    # Move one membership function's peak: same structure, other numbers.
    changed_text = re.sub(r"'NS':'trimf',\[[^\]]*\]", "'NS':'trimf',[-0.7 -0.4 0]", text, count=1)
    assert changed_text != text
    second = Simulation(_fuzzy_pid_probe_vi("add to base gains", {"fis_source": "embedded", "fis_text": changed_text}))
    assert first.model.key == second.model.key
    assert not np.array_equal(first.model.p, second.model.p)
    assert not np.array_equal(first.run().signals["K 0"], second.run().signals["K 0"])


def test_a_relative_fis_path_resolves_beside_the_vi(tmp_path, monkeypatch):
    for name in ("dc_motor_fuzzy.lpvi", "speed_controller.fis", "electrical_subsystem_driven.lpvi",
                 "mechanical_subsystem.lpvi"):
        shutil.copyfile(FOLDER / name, tmp_path / name)
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)
    vi = load(tmp_path / "dc_motor_fuzzy.lpvi")
    assert vi.diagram.block("flc").params["fis_file"] == "speed_controller.fis"
    assert validate(vi) == []
    (tmp_path / "speed_controller.fis").unlink()
    errors = validate(load(tmp_path / "dc_motor_fuzzy.lpvi"))
    assert len(errors) == 1 and errors[0].block == "flc"
    assert "does not exist" in str(errors[0]) and str(tmp_path) in str(errors[0])


def test_width_and_shape_mismatches_say_how_to_fix():
    blocks = [("a", "Constant", {"value": 0.1}), ("mux", "Mux", {"inputs": 3}),
              ("flc", "Fuzzy Logic Controller", {"fis_file": str(SPEED_FIS)}), ("chart", "Chart", {"traces": ["u"]})]
    wires = [("a.out", "mux.in1"), ("a.out", "mux.in2"), ("a.out", "mux.in3"), ("mux.out", "flc.in"),
             ("flc.out", "chart.u")]
    with pytest.raises(InvalidModel) as info:
        Simulation(vi_of(blocks, wires))
    assert "has 2 inputs" in str(info.value) and "Mux" in str(info.value)
    blocks = [("a", "Constant", {"value": 0.1}), ("fpid", "Fuzzy PID", {"input_mode": "error", "fis_file": str(SPEED_FIS)}),
              ("chart", "Chart", {"traces": ["u"]})]
    with pytest.raises(InvalidModel) as info:
        Simulation(vi_of(blocks, [("a.out", "fpid.error"), ("fpid.output", "chart.u")]))
    assert "needs 2 inputs (e, de) and 3 outputs" in str(info.value)
    bad_gains = [("a", "Constant", {"value": 0.1}), ("mux", "Mux", {"inputs": 2}),
                 ("flc", "Fuzzy Logic Controller", {"fis_file": str(SPEED_FIS), "input_gains": [1.0, 2.0, 3.0]}),
                 ("chart", "Chart", {"traces": ["u"]})]
    with pytest.raises(InvalidModel) as info:
        Simulation(vi_of(bad_gains, wires[:2] + [("mux.out", "flc.in"), ("flc.out", "chart.u")]))
    assert "one gain per input" in str(info.value)


def test_a_broken_embedded_fis_is_reported_with_its_line():
    blocks = [("a", "Constant", {"value": 0.1}), ("mux", "Mux", {"inputs": 2}),
              ("flc", "Fuzzy Logic Controller", {"fis_source": "embedded", "fis_text": "[System]\nName='x'\n[Bogus]\n"}),
              ("chart", "Chart", {"traces": ["u"]})]
    wires = [("a.out", "mux.in1"), ("a.out", "mux.in2"), ("mux.out", "flc.in"), ("flc.out", "chart.u")]
    errors = validate(vi_of(blocks, wires))
    assert errors and errors[0].block == "flc" and "fis_text" in str(errors[0]) and "line 3" in str(errors[0])
