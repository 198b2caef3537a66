"""Changes made outside the Block Diagram (Simulation Loop settings, chart gestures, tuned gains) are
undoable edits too: a later undo never reverts them silently, and the dirty marker tells the truth."""
import pytest
from PySide6.QtWidgets import QMenu

from labpanel.engines.examples import FOLDER

PID = FOLDER / "dc_motor_pid.lpvi"


def ctrl_z(qtbot, controller) -> None:
    """Edit > Undo in the Block Diagram window."""
    edit_menu = controller.diagram_window.findChild(QMenu, "Edit menu")
    next(a for a in edit_menu.actions() if a.text().startswith("Undo")).trigger()


def place_constant(controller) -> str:
    editor = controller.diagram_window.editor
    editor.arm("Constant")
    return editor.place_armed((600.0, 380.0))


def test_simulation_settings_are_one_undo_step_and_keep_the_vi_dirty(qtbot, open_vi, vi_copy):
    controller = open_vi(vi_copy("dc_motor"))
    original = controller.vi.simulation.final_time
    from dataclasses import replace

    controller._set_simulation(replace(controller.vi.simulation, final_time=3.0))  # the dialog's OK
    assert controller.modified
    place_constant(controller)
    ctrl_z(qtbot, controller)  # takes back the constant only
    assert controller.vi.simulation.final_time == 3.0
    assert controller.modified and controller.panel_window.windowTitle().endswith("*")
    assert controller.diagram_window.editor.undo_stack.undo_text() == "Configure Simulation Parameters"
    ctrl_z(qtbot, controller)
    assert controller.vi.simulation.final_time == original and not controller.modified


def test_a_chart_gesture_survives_undo_and_redo_of_other_edits_and_is_undoable(qtbot, open_vi, vi_copy):
    controller = open_vi(vi_copy("dc_motor"))
    editor = controller.diagram_window.editor
    chart_id = next(b.id for b in controller.vi.diagram.blocks if b.type == "Chart")
    block_id = place_constant(controller)
    panel_chart = controller.panel_window.panel.charts[chart_id]
    controller.chart_changed(chart_id, {"history_length": 777})  # what the chart's gesture reports
    controller.chart_changed(chart_id, {"history_length": 778})  # a second step of the same gesture
    assert controller.panel_window.panel.charts[chart_id] is panel_chart  # the panel (and its data) kept
    assert editor.undo_stack.undo_text().startswith("Chart") and editor.undo_stack.count() == 2  # merged
    ctrl_z(qtbot, controller)
    assert controller.vi.diagram.block(chart_id).params.get("history_length") != 778
    assert controller.vi.diagram.block(block_id) is not None  # the constant stays
    editor.redo()
    assert controller.vi.diagram.block(chart_id).params["history_length"] == 778


@pytest.mark.slow
def test_a_tuned_gain_is_undoable_and_the_slide_follows(qtbot, open_vi, vi_copy):
    controller = open_vi(vi_copy("dc_motor_pid"))
    tuning = controller.tuning
    kp = tuning.widget.sliders["pid.Kp"]
    before = kp.value()
    kp.setValue(0.3)
    qtbot.waitUntil(lambda: controller.diagram_window.editor.undo_stack.count() == 1, timeout=3000)
    assert controller.vi.diagram.block("pid").params["Kp"] == 0.3 and controller.modified
    ctrl_z(qtbot, controller)
    assert controller.vi.diagram.block("pid").params["Kp"] == before
    assert kp.value() == before and not controller.modified


def test_the_front_panel_has_the_same_undo(qtbot, open_vi, vi_copy):
    controller = open_vi(vi_copy("dc_motor_pid"))
    kp = controller.tuning.widget.sliders["pid.Kp"]
    before = kp.value()
    kp.setValue(0.3)
    controller.tuning.record_tuning()  # the slide came to rest
    edit_menu = controller.panel_window.findChild(QMenu, "Edit menu")
    undo = next(a for a in edit_menu.actions() if a.text().startswith("Undo"))
    assert undo.text() == "Undo Tune PID Kp" and undo.shortcut().toString() == "Ctrl+Z"
    undo.trigger()
    assert kp.value() == before


def test_opening_a_subsystem_twice_brings_its_window_forward_not_a_second_one(qtbot, open_vi, vi_copy):
    controller = open_vi(vi_copy("dc_motor"))
    block = next(b for b in controller.vi.diagram.blocks if b.type == "Subsystem")
    path = controller.vi.folder / block.params["path"]
    first = controller.open_subsystem(str(path))
    second = controller.open_subsystem(str(path))
    try:
        assert first is not None and second is first
    finally:
        first.close()


@pytest.mark.slow
def test_a_subsystem_made_in_a_built_in_example_asks_for_a_copy_first(qtbot, open_vi, monkeypatch, tmp_path):
    from PySide6.QtWidgets import QFileDialog

    from labpanel.engines.examples import FOLDER as EXAMPLES

    shipped = sorted(p.name for p in EXAMPLES.iterdir())
    controller = open_vi(EXAMPLES / "electrical_subsystem.lpvi")
    editor = controller.diagram_window.editor
    editor.select([b.id for b in controller.vi.diagram.blocks if b.type == "Gain"][:1] or
                  [controller.vi.diagram.blocks[0].id])
    asked = []
    monkeypatch.setattr(QFileDialog, "getSaveFileName", lambda *a, **k: (asked.append(a), ("", ""))[1])
    assert editor.create_subsystem() is None  # the student cancels the Save As
    assert asked and "built-in" in controller.diagram_window.statusBar().currentMessage()
    assert sorted(p.name for p in EXAMPLES.iterdir()) == shipped  # nothing written beside the examples
    copy = tmp_path / "mine.lpvi"
    monkeypatch.setattr(QFileDialog, "getSaveFileName", lambda *a, **k: (str(copy), ""))
    editor.choose_subsystem_path = lambda proposed: str(tmp_path / "part.lpvi")
    assert editor.create_subsystem() is not None
    assert copy.exists() and (tmp_path / "part.lpvi").exists()
    assert sorted(p.name for p in EXAMPLES.iterdir()) == shipped


def test_saving_a_new_vi_keeps_its_subsystems_found(qtbot, vi_copy, tmp_path, monkeypatch):
    from labpanel.app.launcher import blank_vi
    from labpanel.app.vi_window import VIController
    from labpanel.engines.diagram import edit, load

    sub = vi_copy("electrical_subsystem")
    monkeypatch.chdir(sub.parent)  # an unsaved VI's relative paths start from the working folder
    controller = VIController(blank_vi(), remember_layout=False)
    try:
        controller.diagram_window.editor.apply("Place", lambda vi: edit.add_block(
            vi, "Subsystem", (200.0, 200.0), params={"path": sub.name}))
        elsewhere = tmp_path / "mine" / "motor.lpvi"
        elsewhere.parent.mkdir()
        assert controller.save_as(elsewhere)
        saved = load(elsewhere)
        block = next(b for b in saved.diagram.blocks if b.type == "Subsystem")
        assert (elsewhere.parent / block.params["path"]).resolve() == sub.resolve()
    finally:
        controller.modified = False
        controller.close()


@pytest.mark.slow
def test_saving_right_after_a_tuning_move_keeps_the_dirty_marker_true(qtbot, open_vi, vi_copy):
    controller = open_vi(vi_copy("dc_motor_pid"))
    controller.tuning.widget.sliders["pid.Kp"].setValue(0.3)
    assert controller.save()  # before the slide's pause is recorded
    qtbot.wait(700)  # the record timer's time has passed
    assert not controller.modified
    editor = controller.diagram_window.editor
    editor.undo()
    assert controller.modified and controller.vi.diagram.block("pid").params["Kp"] != 0.3


def test_undo_waits_while_the_vi_runs(qtbot, open_vi, vi_copy):
    from dataclasses import replace

    controller = open_vi(vi_copy("dc_motor"))
    controller._set_simulation(replace(controller.vi.simulation, final_time=float("inf"),
                                       synchronize_to_timing_source=True))
    editor = controller.diagram_window.editor
    assert controller.run()
    try:
        assert not editor.undo_action.isEnabled()
        editor.undo()
        assert controller.vi.simulation.final_time == float("inf")  # nothing undone mid-run
    finally:
        controller.abort_action.trigger()
        controller.wait_for_run(30)
    assert editor.undo_action.isEnabled()


def test_save_as_elsewhere_keeps_subsystems_and_fis_files_found_even_after_undo(qtbot, open_vi, vi_copy, tmp_path):
    from labpanel.engines.diagram import validate

    controller = open_vi(vi_copy("dc_motor_fuzzy_pid"))
    place_constant(controller)
    deeper = tmp_path / "deep" / "er"
    deeper.mkdir(parents=True)
    assert controller.save_as(deeper / "m.lpvi")
    assert validate(controller.vi) == [] and not controller.modified
    controller.diagram_window.editor.undo()  # the constant goes; the paths stay re-pointed
    assert [e for e in validate(controller.vi) if "missing" in e.message or "does not exist" in e.message] == []


def test_a_save_as_that_fails_changes_nothing(qtbot, open_vi, vi_copy, monkeypatch):
    from PySide6.QtWidgets import QMessageBox

    from labpanel.engines.diagram import validate

    monkeypatch.setattr(QMessageBox, "warning", lambda *a, **k: None)
    controller = open_vi(vi_copy("dc_motor_fuzzy_pid"))
    before = [dict(b.params) for b in controller.vi.diagram.blocks]
    assert not controller.save_as("/proc/no such folder/x.lpvi")
    assert [dict(b.params) for b in controller.vi.diagram.blocks] == before
    assert validate(controller.vi) == []
