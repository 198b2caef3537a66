"""Hardware in the loop: the myDAQ supply drives the motor VI; outputs reach the devices; FieldPoint points."""
from __future__ import annotations

import math

import pytest

from labpanel.engines.diagram import VI, Block, Diagram, load
from labpanel.engines.examples.build_mydaq import FOLDER, dc_motor_mydaq, text
from labpanel.engines.plants.dc_motor import MANUAL
from labpanel.engines.sim.params import SimulationParams
from labpanel.engines.sim import simulate
from labpanel.engines.sim.run import DeviceUnavailable, Simulation
from labpanel.hardware.hil import needs_hardware

LSB_10V = 20.0 / 65536
FAST = dict(final_time=0.05, synchronize_to_timing_source=False)


def motor_steady(volts: float) -> float:
    """Kt·V/(R·B + Kt·Kemf), from the manual's parameter table (engines/plants/dc_motor.py)."""
    m = MANUAL
    return m.Kt * volts / (m.R * m.B + m.Kt * m.Kemf)


def test_example_file_matches_its_builder_and_runs_in_real_time():
    path = FOLDER / "dc_motor_mydaq.lpvi"
    assert path.read_text(encoding="utf-8") == text()
    vi = load(path)
    assert vi.simulation.synchronize_to_timing_source
    assert needs_hardware(vi)
    assert [b.params["channel"] for b in vi.diagram.blocks if b.type == "DAQ Assistant"] == ["myDAQ1/ai0"]


def test_motor_speed_follows_the_virtual_supply_changed_mid_run(mydaq):
    mydaq.bench.power_supply.voltage = 4.0
    sim = Simulation(load(FOLDER / "dc_motor_mydaq.lpvi"), speed_factor=2.0)  # still paced, twice real time
    assert sim.params.synchronize_to_timing_source
    seen = []  # (t, AI0 reading, omega) at each chunk's end
    changed_at = None
    for chunk in sim.chunks():
        s = chunk.signals
        seen.append((chunk.t[-1], s["AI0 voltage"][-1], s["omega"][-1]))
        if changed_at is None and chunk.t[-1] >= 0.2:
            steady_4 = seen[-1]
            mydaq.bench.power_supply.voltage = 7.0  # the student turns the knob
            changed_at = chunk.t[-1]
        if changed_at is not None and chunk.t[-1] >= changed_at + 0.2:
            sim.abort()
    t_end, v_end, w_end = seen[-1]
    # before the change: 4 V read (within half an LSB) and the motor at its steady speed for it
    assert steady_4[1] == pytest.approx(4.0, abs=LSB_10V / 2)
    assert steady_4[2] == pytest.approx(motor_steady(steady_4[1]), rel=1e-4)
    assert steady_4[2] == pytest.approx(MANUAL.steady_speed(4.0), rel=1e-3)
    # after: 7 V, and the speed settled at the new steady value (7.5 ms mechanical time constant)
    assert v_end == pytest.approx(7.0, abs=LSB_10V / 2)
    assert w_end == pytest.approx(motor_steady(v_end), rel=1e-4)
    # the reading changed within a chunk or two of the knob turning, not at the start nor never
    first_7 = next(t for t, v, _ in seen if v > 6.9)
    assert changed_at < first_7 <= changed_at + 0.05
    assert sim.warnings == []


def test_thirty_volts_into_the_ten_volt_range_clips_with_a_warning(mydaq):
    mydaq.bench.power_supply.voltage = 30.0
    heard = []
    sim = Simulation(dc_motor_mydaq(), on_warning=heard.append, **FAST)
    chunks = list(sim.chunks())
    v = chunks[-1].signals["AI0 voltage"]
    assert v[-1] == pytest.approx(10.0, abs=LSB_10V)  # clipped at the range edge, not 30
    assert heard == sim.warnings and len(heard) == 1
    assert "30.000 V" in heard[0] and "±10 V" in heard[0] and heard[0].startswith("DAQ Assistant:")
    omega = chunks[-1].signals["omega"][-1]
    assert omega < motor_steady(10.0) + 1e-6  # driven by the clipped 10 V, nowhere near 30 V's speed


def test_a_channel_the_device_lacks_is_refused_before_the_run_with_the_valid_ones(mydaq):
    vi = dc_motor_mydaq()
    vi.diagram.block("daq").params["channel"] = "myDAQ1/ai7"
    sim = Simulation(vi, **FAST)
    with pytest.raises(DeviceUnavailable) as info:
        next(sim.chunks())  # refused as the devices open, before the first step
    assert "myDAQ1/ai7" in str(info.value) and "ai0" in str(info.value)


def _output_vi(block_type: str, params: dict, value: float, step=1e-3) -> VI:
    d = Diagram()
    d.add(Block("c", "Control", {"value": value}, label="Setting"))
    d.add(Block("out", block_type, params, label="Sent"))
    d.connect("c.value", "out.data" if block_type.startswith("DAQ") else "out.value")
    return VI("out", diagram=d, simulation=SimulationParams(final_time=0.02, step_size=step, solver="Runge-Kutta 1 (Euler)"))


def test_daq_output_writes_ao0_and_clips_to_its_range(mydaq):
    simulate(_output_vi("DAQ Assistant Output", {"channel": "myDAQ1/ao0"}, 3.3))
    assert mydaq.analog_outputs[0].voltage_at([mydaq.now()])[0] == pytest.approx(3.3, abs=LSB_10V / 2)
    result = simulate(_output_vi("DAQ Assistant Output", {"channel": "myDAQ1/ao0"}, 12.0))
    assert mydaq.analog_outputs[0].voltage_at([mydaq.now()])[0] == pytest.approx(10.0, abs=LSB_10V)
    assert any("clipped" in w and "12" in w for w in result.warnings)


def test_fieldpoint_points_in_the_loop(fieldpoint_server):
    port = fieldpoint_server.port
    fieldpoint_server.backplane.set_input("cFP-AI-110@1/ch0", 2.5)
    d = Diagram()
    d.add(Block("fp", "FieldPoint Input", {"host": "127.0.0.1", "port": port, "point": "cFP-AI-110@1/ch0"},
                label="FP AI"))
    d.add(Block("gain", "Gain", {"gain": 2.0}))
    d.add(Block("ind", "Indicator", {}, label="Reading"))
    d.add(Block("fpo", "FieldPoint Output", {"host": "127.0.0.1", "port": port, "point": "cFP-AO-210@2/ch1"},
                label="FP AO"))
    d.connect("fp.value", "ind.in")
    d.connect("fp.value", "gain.in")
    d.connect("gain.out", "fpo.value")
    vi = VI("fp", diagram=d, simulation=SimulationParams(final_time=0.02, step_size=1e-3, solver="Runge-Kutta 1 (Euler)"))
    result = simulate(vi)
    assert result.signals["Reading"][-1] == pytest.approx(2.5, abs=1e-6)
    assert fieldpoint_server.backplane.output("cFP-AO-210@2/ch1") == pytest.approx(5.0, abs=1e-6)
    assert result.warnings == []


def test_a_controller_that_does_not_answer_is_a_warning_not_a_crash(fieldpoint_server):
    port = fieldpoint_server.port
    fieldpoint_server.stop()
    d = Diagram()
    d.add(Block("fp", "FieldPoint Input", {"host": "127.0.0.1", "port": port, "point": "cFP-AI-110@1/ch0"}))
    d.add(Block("ind", "Indicator", {}, label="Reading"))
    d.connect("fp.value", "ind.in")
    vi = VI("fp", diagram=d, simulation=SimulationParams(final_time=0.01, step_size=1e-3, solver="Runge-Kutta 1 (Euler)"))
    result = simulate(vi)
    assert not math.isnan(result.signals["Reading"][-1])
    assert result.warnings and all("FieldPoint" in w or "cannot reach" in w for w in result.warnings)
