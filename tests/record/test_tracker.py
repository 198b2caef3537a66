"""The tracker follows a procedure: ticks steps as the state shows them, in order, records them, hides hints in exam mode."""
from __future__ import annotations

import copy
from dataclasses import replace

import pytest

from labpanel.engines.diagram import VI, load
from labpanel.engines.examples import example_path
from labpanel.engines.procedures import Answer, Mistake, Procedure, Step, Tracker, procedure, verdict
from labpanel.engines.procedures.workbench import OpenVI, RunRecord, Workbench
from labpanel.engines.record import Notebook

BOTH = frozenset({"panel", "diagram"})


def toy() -> Procedure:
    return Procedure("toy", "Toy", "Toy", "dict", steps=(
        Step("1", "Switch on MCB 1.", lambda s: verdict(s.get("mcb1", False), "MCB 1 is off"), "click MCB 1"),
        Step("2", "Check the voltage rating of the battery bank.", None, "read the bank's label",
             answer=Answer("Voltage rating of the bank?", 300.0, 1.0, "V")),
        Step("4", "Switch off MCB 1.", lambda s: verdict(not s.get("mcb1", False), "MCB 1 is still on")),
    ), mistakes=(Mistake(lambda s: "MCB 4 closed with the modulation index at 0: the STATCOM draws no "
                         "current and compensates nothing" if s.get("mcb4") and s.get("m", 0) == 0 else "",
                         until_step="4"),))


def test_steps_tick_in_order_and_stay_ticked() -> None:
    clock = iter(range(100)).__next__
    tracker = Tracker(toy(), clock=lambda: float(clock()))
    progress = tracker.update({"mcb1": False})
    assert progress.current == "1" and progress.problem == "MCB 1 is off"
    progress = tracker.update({"mcb1": True})
    assert progress.current == "2" and progress.done == ("1",) and progress.needs_confirmation
    assert progress.question == "Voltage rating of the bank?"
    # step 4's state already holds? no: MCB 1 is on; and it cannot be ticked before step 2 anyway
    assert not tracker.confirm("4").done
    wrong = tracker.confirm("2", "220")
    assert not wrong.done and "not right" in wrong.problem
    assert tracker.confirm("2", "300 V").done
    progress = tracker.update({"mcb1": True})
    assert progress.current == "4" and progress.problem == "MCB 1 is still on"
    progress = tracker.update({"mcb1": False})
    assert progress.finished and progress.done == ("1", "2", "4")  # the manual's gap (no 3) kept
    assert [e.kind for e in tracker.events] == ["done", "answer", "answer", "done", "done"]


def test_a_checked_step_cannot_be_pressed_done() -> None:
    tracker = Tracker(toy())
    tracker.update({})
    verdict_ = tracker.confirm("1")
    assert not verdict_.done and "by itself" in verdict_.problem


def test_mistakes_are_said_once_and_recorded() -> None:
    tracker = Tracker(toy())
    for _ in range(3):
        progress = tracker.update({"mcb4": True, "m": 0})
    assert len(progress.mistakes) == 1 and "compensates nothing" in progress.mistakes[0]
    assert [e.kind for e in tracker.events].count("mistake") == 1
    assert tracker.update({"mcb4": True, "m": 0.95}).mistakes == ()


def test_exam_mode_records_but_shows_no_hints() -> None:
    tracker = Tracker(toy(), mode="exam")
    progress = tracker.update({"mcb4": True, "m": 0})
    assert progress.problem == "" and progress.mistakes == ()
    assert [e.kind for e in tracker.events] == ["mistake"]
    tracker.update({"mcb1": True})
    assert not tracker.confirm("2", "220").done  # a wrong answer is recorded, not explained
    assert tracker.events[-1].kind == "answer" and "not right" in tracker.events[-1].text


def test_unknown_mode_is_refused() -> None:
    with pytest.raises(ValueError, match="practice, exam"):
        Tracker(toy(), mode="cheat")


def test_the_labview_procedure_replayed_fills_the_notebook(tmp_path) -> None:
    """Steps 1-9 as a student does them, one state after the other, each tick in the notebook at once."""
    notebook = Notebook.open(tmp_path / "nb.sqlite")
    notebook.set_student("Asha Raman", "21EE042")
    record = notebook.start_record("labview_dc_motor", "DC motor in LabVIEW")
    tracker = Tracker(procedure("labview_dc_motor"))
    tracker.listeners.append(lambda e: notebook.add(record.id, "step" if e.kind == "done" else "event", step=e.step,
                                                    text=e.text))
    blank = VI("Untitled 1", diagram=replace(VI().diagram, loop_bounds=None))
    electrical = load(example_path("electrical_subsystem"))
    motor = load(example_path("dc_motor"))
    pid = load(example_path("dc_motor_pid"))
    states = [
        ("1", Workbench(vis=(OpenVI(blank),))),
        ("2", Workbench(vis=(OpenVI(blank, BOTH),))),
        ("3", Workbench(vis=(OpenVI(VI("Untitled 1"), BOTH),))),
        ("5", Workbench(vis=(OpenVI(electrical, BOTH),))),  # saved, constants, and the equation wired: 4 and 5
        ("7", Workbench(vis=(OpenVI(electrical, BOTH), OpenVI(motor, BOTH)))),  # both subsystems: 6 and 7
        ("8", Workbench(vis=(OpenVI(motor, BOTH),), runs=(RunRecord(motor.name),))),
        ("9", Workbench(vis=(OpenVI(pid, BOTH),), runs=(
            RunRecord(pid.name, {"pid": {"Kp": 0.1, "Ki": 5.0, "Kd": 0.0}}),
            RunRecord(pid.name, {"pid": {"Kp": 0.3, "Ki": 5.0, "Kd": 0.0}})))),
    ]
    for last_done, state in states:
        progress = tracker.update(state)
        assert progress.done[-1] == last_done, (last_done, progress)
    assert progress.finished
    steps = [e.step for e in notebook.entries(record.id, "step")]
    assert steps == ["1", "2", "3", "4", "5", "6", "7", "8", "9"]
    notebook.close()


def test_a_wrongly_set_loop_says_what_the_manual_sets() -> None:
    tracker = Tracker(procedure("labview_dc_motor"))
    motor = load(example_path("dc_motor"))
    wrong = copy.deepcopy(motor)
    wrong.path = motor.path
    wrong.simulation = replace(motor.simulation, solver="Runge-Kutta 4", step_size=1e-4)
    electrical = load(example_path("electrical_subsystem"))
    state = Workbench(vis=(OpenVI(electrical, BOTH), OpenVI(wrong, BOTH)))
    progress = tracker.update(state)
    assert progress.current == "8"
    assert "Runge-Kutta 4; Step 8 sets Runge-Kutta 1 (Euler)" in progress.problem
    assert "0.0001 s; Step 8 sets 1e-05 s" in progress.problem
