"""Every step's check holds on a state where the step is done and fails, saying why, where it is not.

States are built as the app would snapshot them: the built-in VIs (which are what a student builds by
following the manual), changed the way a student gets a step wrong.
"""
from __future__ import annotations

import copy
from dataclasses import replace
from pathlib import Path

import pytest

from labpanel.engines.diagram import VI, Block, Diagram, load, save
from labpanel.engines.examples import example_path
from labpanel.engines.fuzzy.builtin import load_builtin as builtin_fis
from labpanel.engines.procedures import procedure, procedures
from labpanel.engines.procedures.workbench import (DAQState, FieldPointState, FuzzyDesignerState, OpenVI, RunRecord,
                                                   Workbench)

BOTH = frozenset({"panel", "diagram"})


def ex(name: str) -> VI:
    return load(example_path(name))


def bench(*vis: VI, runs=(), **kw) -> Workbench:
    return Workbench(vis=tuple(OpenVI(vi, BOTH) for vi in vis), runs=tuple(runs), **kw)


def ran(vi: VI, **params) -> RunRecord:
    return RunRecord(vi.name, {k: dict(v) for k, v in params.items()})


def changed(vi: VI, block_id: str, **params) -> VI:
    out = copy.deepcopy(vi)
    out.path = vi.path
    out.diagram.block(block_id).params.update(params)
    return out


def without_wire(vi: VI, source_block: str, target_block: str) -> VI:
    out = copy.deepcopy(vi)
    out.path = vi.path
    out.diagram.wires = [w for w in out.diagram.wires
                         if not (w.source.block == source_block and w.target.block == target_block)]
    return out


def daq_vi(channel="myDAQ1/ai0", mode="1 Sample (On Demand)", signal="Analog Input", indicator=True) -> VI:
    d = Diagram()
    d.add(Block("daq", "DAQ Assistant", {"channel": channel, "mode": mode, "signal": signal}))
    if indicator:
        d.add(Block("reading", "Indicator", {}, label="reading"))
        d.connect("daq.data", "reading.in")
    return VI("acquire", diagram=d)


def fp_vi(wired=True) -> VI:
    d = Diagram()
    d.add(Block("fp", "FieldPoint Input", {"point": "cFP-AI-110@1/ch0"}))
    if wired:
        d.add(Block("shown", "Indicator", {}, label="shown"))
        d.connect("fp.value", "shown.in")
    return VI("fieldpoint", diagram=d)


def _two_gain_runs(vi: VI, block: str) -> list[RunRecord]:
    return [ran(vi, **{block: {"Kp": 0.1, "Ki": 5.0, "Kd": 0.0}}), ran(vi, **{block: {"Kp": 0.2, "Ki": 5.0, "Kd": 0.0}})]


def _saved_copy(vi: VI, tmp: Path, **changes) -> VI:
    out = copy.deepcopy(vi)
    for block_id, params in changes.items():
        out.diagram.block(block_id).params.update(params)
    path = tmp / "electrical.lpvi"
    save(out, path)
    return load(path)


RPS = {"AI0+": "RPS+", "AI0-": "RPS-"}
FP_UP = ({"address": "127.0.0.1", "port": 5020, "modules": ["cFP-AI-110"], "reachable": True},)


# (procedure, step, state where it is done, state where it is not, a word the problem must contain or None)
CASES = [
    ("labview_dc_motor", "1", lambda t: bench(VI()), lambda t: Workbench(), "New VI"),
    ("labview_dc_motor", "2", lambda t: bench(VI()), lambda t: Workbench(vis=(OpenVI(VI()),)), "Ctrl+T"),
    ("labview_dc_motor", "3", lambda t: bench(VI()), lambda t: bench(VI(diagram=Diagram(loop_bounds=None))),
     "Simulation Loop"),
    ("labview_dc_motor", "4", lambda t: bench(_saved_copy(ex("electrical_subsystem"), t)),
     lambda t: bench(_saved_copy(ex("electrical_subsystem"), t, R={"value": 2.0})), "1.85"),
    ("labview_dc_motor", "5", lambda t: bench(ex("electrical_subsystem")),
     lambda t: bench(changed(ex("electrical_subsystem"), "sum", signs="+-+")), "receives"),
    ("labview_dc_motor", "6", lambda t: bench(ex("dc_motor")), lambda t: bench(ex("electrical_subsystem")),
     "Create Simulation Subsystem"),
    ("labview_dc_motor", "7", lambda t: bench(ex("dc_motor")), lambda t: bench(ex("electrical_subsystem")), "Kt"),
    ("labview_dc_motor", "8", lambda t: bench(ex("dc_motor"), runs=[ran(ex("dc_motor"))]),
     lambda t: bench(replace_solver(ex("dc_motor"), "Runge-Kutta 4"), runs=[ran(ex("dc_motor"))]), "Runge-Kutta 4"),
    ("labview_dc_motor", "9", lambda t: bench(ex("dc_motor_pid"), runs=_two_gain_runs(ex("dc_motor_pid"), "pid")),
     lambda t: bench(ex("dc_motor_pid"), runs=_two_gain_runs(ex("dc_motor_pid"), "pid")[:1]), "Kd"),

    ("simulink_speed_control", "1", lambda t: bench(ex("dc_motor")), lambda t: bench(ex("electrical_subsystem")),
     "both motor equations"),
    ("simulink_speed_control", "2", lambda t: bench(ex("dc_motor_load_step")), lambda t: bench(ex("dc_motor")),
     "T_load"),
    ("simulink_speed_control", "3", lambda t: bench(ex("dc_motor_pid"), runs=_two_gain_runs(ex("dc_motor_pid"), "pid")),
     lambda t: bench(ex("dc_motor_pid")), "Kp"),
    ("simulink_speed_control", "4", lambda t: bench(fuzzy=FuzzyDesignerState(open=True)), lambda t: bench(),
     "Fuzzy Logic Designer"),
    ("simulink_speed_control", "5", lambda t: bench(fuzzy=FuzzyDesignerState(True, builtin_fis("speed_controller"))),
     lambda t: bench(fuzzy=FuzzyDesignerState(True, None)), "system"),
    ("simulink_speed_control", "6",
     lambda t: bench(fuzzy=FuzzyDesignerState(True, builtin_fis("speed_controller"), ("DC motor/flc",))),
     lambda t: bench(fuzzy=FuzzyDesignerState(True, builtin_fis("speed_controller"))), "Export"),
    ("simulink_speed_control", "7", lambda t: bench(ex("dc_motor_fuzzy")), lambda t: bench(ex("dc_motor_pid")),
     "Derivative"),
    ("simulink_speed_control", "8", lambda t: bench(ex("dc_motor_fuzzy")),
     lambda t: bench(without_wire(ex("dc_motor_fuzzy"), "mux", "flc")), "Fuzzy Logic Controller"),
    ("simulink_speed_control", "9", lambda t: bench(ex("dc_motor_fuzzy"), runs=[ran(ex("dc_motor_fuzzy"))]),
     lambda t: bench(ex("dc_motor_fuzzy")), "Run"),
    ("simulink_speed_control", "10", lambda t: bench(fuzzy=FuzzyDesignerState(True, builtin_fis("fuzzy_pid"))),
     lambda t: bench(ex("dc_motor_fuzzy"), fuzzy=FuzzyDesignerState(True, builtin_fis("speed_controller"))), "Kd"),
    ("simulink_speed_control", "11", lambda t: bench(ex("dc_motor_fuzzy_pid")), lambda t: bench(ex("dc_motor_fuzzy")),
     "Fuzzy PID"),
    ("simulink_speed_control", "12", lambda t: bench(ex("dc_motor_fuzzy_pid"), runs=[ran(ex("dc_motor_fuzzy_pid"))]),
     lambda t: bench(ex("dc_motor_fuzzy_pid")), "run"),

    ("mydaq", "1", lambda t: bench(daq=DAQState("myDAQ1", supply_on=True)), lambda t: bench(daq=DAQState("myDAQ1")),
     "supply"),
    ("mydaq", "2", lambda t: bench(daq=DAQState("myDAQ1", wiring=RPS)),
     lambda t: bench(daq=DAQState("myDAQ1", wiring={"AI0+": "FGEN"})), "RPS+"),
    ("mydaq", "3", lambda t: bench(daq=DAQState("myDAQ1", wiring=RPS)),
     lambda t: bench(daq=DAQState("myDAQ1", wiring={"AI0+": "RPS+", "AI0-": "AI1-"})), "RPS-"),
    ("mydaq", "4", lambda t: bench(VI()), lambda t: Workbench(), "New VI"),
    ("mydaq", "5", lambda t: bench(daq_vi()), lambda t: bench(VI()), "DAQ Assistant"),
    ("mydaq", "6", lambda t: bench(daq_vi()), lambda t: bench(daq_vi(channel="myDAQ1/ai1")), "ai0"),
    ("mydaq", "7", lambda t: bench(daq_vi()), lambda t: bench(daq_vi(mode="N Samples")), "N Samples"),
    ("mydaq", "8", lambda t: bench(daq_vi()), lambda t: bench(daq_vi(indicator=False)), "Indicator"),
    ("mydaq", "9", lambda t: bench(daq_vi(), runs=[RunRecord("acquire")]), lambda t: bench(daq_vi()), "run"),
    ("mydaq", "10", lambda t: bench(ex("dc_motor_mydaq"), runs=[ran(ex("dc_motor_mydaq"))]),
     lambda t: bench(ex("dc_motor_mydaq")), "supply"),
    ("mydaq", "11", lambda t: bench(daq_vi(signal="Digital Input", channel="myDAQ1/port0/line0"),
                                    runs=[RunRecord("acquire")]), lambda t: bench(daq_vi()), "Digital Input"),

    ("fieldpoint", "Connections 1", lambda t: bench(fieldpoint=FieldPointState(server_running=True)),
     lambda t: bench(), "start the simulated controller"),
    ("fieldpoint", "Connections 2", lambda t: bench(fieldpoint=FieldPointState(True, True, FP_UP)),
     lambda t: bench(fieldpoint=FieldPointState(True, False, ({**FP_UP[0], "reachable": False},))), "nothing answers"),
    ("fieldpoint", "Hardware 1", lambda t: bench(fieldpoint=FieldPointState(server_running=True)), lambda t: bench(),
     "Done"),
    ("fieldpoint", "Hardware 2", lambda t: bench(fieldpoint=FieldPointState(True, True, FP_UP)),
     lambda t: bench(fieldpoint=FieldPointState(explorer_open=False)), "Configuration Explorer"),
    ("fieldpoint", "Hardware 6", lambda t: bench(fieldpoint=FieldPointState(channels_tested=frozenset({"ch0"}))),
     lambda t: bench(), "test panel"),
    ("fieldpoint", "Software 3", lambda t: bench(VI()), lambda t: bench(VI(diagram=Diagram(loop_bounds=None))),
     "Simulation Loop"),
    ("fieldpoint", "Software 4", lambda t: bench(fieldpoint=FieldPointState(True, True, FP_UP)), lambda t: bench(),
     "Remote Systems"),
    ("fieldpoint", "Software 5", lambda t: bench(fieldpoint=FieldPointState(True, True, FP_UP)),
     lambda t: bench(fieldpoint=FieldPointState(True, True, ())), "Create New"),
    ("fieldpoint", "Software 6", lambda t: bench(fieldpoint=FieldPointState(selected_channel="cFP-AI-110@1/ch0")),
     lambda t: bench(), "select"),
    ("fieldpoint", "Software 7", lambda t: bench(fp_vi()), lambda t: bench(fp_vi(wired=False)), "wire"),
    ("fieldpoint", "Software 8", lambda t: bench(fp_vi(), runs=[RunRecord("fieldpoint")]), lambda t: bench(fp_vi()),
     "run"),
]


def replace_solver(vi: VI, solver: str) -> VI:
    out = copy.deepcopy(vi)
    out.path = vi.path
    out.simulation = replace(vi.simulation, solver=solver)
    return out


@pytest.mark.parametrize("procedure_id, label, done_state, not_done_state, word", CASES,
                         ids=[f"{c[0]}-{c[1]}" for c in CASES])
def test_step_check(tmp_path, procedure_id, label, done_state, not_done_state, word) -> None:
    step = procedure(procedure_id).step(label)
    assert step.check is not None
    yes = step.check(done_state(tmp_path))
    assert yes.done, yes.problem
    no = step.check(not_done_state(tmp_path))
    assert not no.done
    if word:
        assert word.lower() in no.problem.lower(), no.problem


def test_every_checked_step_has_a_case_and_every_done_step_a_hint() -> None:
    covered = {(c[0], c[1]) for c in CASES}
    for p in procedures().values():
        if p.state_kind != "workbench":
            continue
        for step in p.steps:
            if step.check is None:
                assert step.hint or step.answer, f"{p.id} step {step.label}: a Done step needs a hint"
            else:
                assert (p.id, step.label) in covered, f"{p.id} step {step.label} has no test case"


def test_a_real_mydaq_lets_the_student_confirm_the_wiring() -> None:
    verdict = procedure("mydaq").step("2").check(bench(daq=DAQState("myDAQ1", simulated=False)))
    assert not verdict.done and verdict.can_confirm and "Done" in verdict.problem


def test_the_manual_counts() -> None:
    counts = {p.id: len(p.steps) for p in procedures().values()}
    assert {k: counts[k] for k in ("labview_dc_motor", "simulink_speed_control", "fieldpoint", "mydaq")} == \
        {"labview_dc_motor": 9, "simulink_speed_control": 12, "fieldpoint": 16, "mydaq": 11}
