"""The VI document without any window: its history's rules, its dirty state, and what each change announces."""
import pytest

from labpanel.engines.diagram import edit, load
from labpanel.engines.diagram.document import (CONTROLS, LAYOUT, PANEL, SIMULATION, STRUCTURE, VALUES, VIDocument,
                                               document_of)
from labpanel.engines.events import EventEmitter
from labpanel.engines.examples import example_path


@pytest.fixture
def document():
    doc = VIDocument(load(example_path("dc_motor_pid")))
    doc.seen = []
    doc.changed.connect(doc.seen.append)
    return doc


def test_each_kind_of_change_is_announced_with_what_it_touched(document):
    vi = document.vi
    assert document.edit("Move", lambda v: edit.move_blocks(v, {"pid": (10.0, 20.0)}))
    assert document.seen[-1].aspects == {LAYOUT}
    assert document.edit("Configure", lambda v: v.diagram.block("pid").params.update(Kp=0.3, output_high=5.0))
    change = document.seen[-1]
    assert change.aspects == {VALUES} and change.values == {("pid", "Kp"): 0.3, ("pid", "output_high"): 5.0}
    assert change.settable() == {"pid.Kp": 0.3, "pid.output_high": 5.0} and change.source is None
    assert document.edit("Zoom", lambda v: v.diagram.block("omega_chart").params.update(y_range=[0.0, 120.0]))
    assert document.seen[-1].aspects == {PANEL}  # how the panel shows a signal: no model follows it
    assert document.edit("Mode", lambda v: v.diagram.block("pid").params.update(input_mode="error"))
    assert document.seen[-1].aspects == {STRUCTURE}  # a structural parameter: the model must be rebuilt
    assert document.edit("Place", lambda v: edit.add_block(v, "Control", (50.0, 50.0), label="gain"))
    assert document.seen[-1].aspects == {STRUCTURE, PANEL}  # a control is a block and a panel object
    assert document.edit("Final time", lambda v: setattr(v, "simulation", type(v.simulation)(final_time=0.2)))
    assert SIMULATION in document.seen[-1].aspects
    document.set_control("setpoint", 42.0, source="panel")
    assert document.seen[-1].aspects == {CONTROLS} and document.seen[-1].settable() == {"setpoint": 42.0}
    assert vi.diagram.block("setpoint").params["value"] == 100.0  # a control's value on the panel is no edit


def test_a_parameter_left_at_its_default_is_no_change(document):
    params = dict(document.vi.diagram.block("pid").params)
    assert not document.edit("Configure", lambda v: v.diagram.block("pid").params.update(Kd=0.0))
    document.vi.diagram.block("pid").params = dict(params, N=1e4)  # written out, at its default
    assert document.record("Configure") and document.seen[-1].aspects == frozenset()


def test_a_refused_edit_changes_nothing_and_says_so(document):
    before = edit.snapshot(document.vi)

    def half_done(vi):
        edit.move_blocks(vi, {"pid": (1.0, 1.0)})
        raise edit.EditError("no room there")

    with pytest.raises(edit.EditError):
        document.edit("Move", half_done)
    assert edit.snapshot(document.vi) == before and document.history.count() == 0 and not document.modified
    assert document.seen[-1].cause == "restore" and not document.seen[-1].aspects


def test_undo_and_redo_announce_the_way_back_and_the_dirty_state_follows(document):
    dirty = []
    document.modified_changed.connect(dirty.append)
    document.edit("Configure", lambda v: v.diagram.block("pid").params.update(Kp=0.3))
    assert document.modified and dirty == [True]
    assert document.undo()
    assert document.vi.diagram.block("pid").params["Kp"] == 0.14
    assert document.seen[-1].cause == "undo" and document.seen[-1].values == {("pid", "Kp"): 0.14}
    assert not document.modified and dirty == [True, False]
    assert document.redo() and document.vi.diagram.block("pid").params["Kp"] == 0.3
    document.mark_saved()
    assert not document.modified
    assert document.undo() and document.modified  # back past the saved state


def test_a_slide_dragged_is_announced_live_and_recorded_as_one_step(document):
    for k in range(1, 6):
        document.set_value("pid", "Kp", 0.1 * k, "Tune PID Kp", record=False, source="tuning")
    assert [c.cause for c in document.seen] == ["live"] * 5 and document.seen[-1].source == "tuning"
    assert document.modified and document.history.count() == 0
    assert document.record("Tune PID Kp")
    assert document.history.count() == 1 and document.history.undo_text() == "Tune PID Kp"
    assert document.undo() and document.vi.diagram.block("pid").params["Kp"] == 0.14 and not document.modified


def test_a_change_made_in_place_is_its_own_step_before_the_next_edit(document):
    document.vi.diagram.block("pid").params["Ki"] = 5.0  # changed outside any edit
    document.edit("Move", lambda v: edit.move_blocks(v, {"pid": (10.0, 20.0)}))
    assert [s.text for s in document.history.steps()] == ["Change on the Front Panel", "Move"]


def test_merged_steps_follow_the_qt_undo_stack_rules(document):
    start = tuple(document.vi.diagram.block("pid").position)

    def nudge(x):
        return document.edit("Nudge", lambda v: edit.move_blocks(v, {"pid": (x, start[1])}), merge="nudge pid")

    nudge(1.0), nudge(2.0), nudge(3.0)
    assert document.history.count() == 1  # one undo step for the three nudges
    document.mark_saved()
    nudge(4.0)
    assert document.history.count() == 2  # never merged across the saved state
    document.undo(), document.undo()
    assert document.vi.diagram.block("pid").position == start
    nudge(7.0)
    assert document.history.count() == 1 and not document.history.can_redo()  # a new step ends the redo history
    assert document.modified  # the saved state was in the redo history just ended: never clean again by undo
    assert document.undo() and document.modified
    nudge(5.0), nudge(start[0])
    assert document.history.index() == 0  # nudged there and back: no step left


def test_the_document_of_a_vi_and_weak_callbacks():
    vi = load(example_path("dc_motor"))
    doc = VIDocument(vi)
    assert document_of(vi) is doc and document_of(load(example_path("dc_motor"))) is None

    class View:
        def __init__(self):
            self.seen = 0

        def follow(self, _change):
            self.seen += 1

    view = View()
    emitter = EventEmitter()
    emitter.connect(view.follow)
    emitter.emit(None)
    assert view.seen == 1 and len(emitter) == 1
    del view  # a view that is gone drops out by itself
    emitter.emit(None)
    assert len(emitter) == 0
