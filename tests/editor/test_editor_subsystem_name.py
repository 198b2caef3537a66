"""Create Simulation Subsystem asks for the subsystem's file name: a free name beside the VI is proposed,
Cancel changes nothing, and a name already taken is refused (another VI is never overwritten)."""
from __future__ import annotations

from pathlib import Path

import pytest
from PySide6.QtWidgets import QFileDialog

from labpanel.engines.diagram import dumps, load, save
from labpanel.engines.diagram.edit import subsystem_path_for
from labpanel.engines.examples.build import electrical_subsystem
from labpanel.widgets.diagram.editor import DiagramEditor


def open_editor(qtbot, tmp_path) -> DiagramEditor:
    save(electrical_subsystem(), tmp_path / "electrical.lpvi")
    ed = DiagramEditor(load(tmp_path / "electrical.lpvi"))
    qtbot.addWidget(ed)
    ed.resize(1400, 900)
    ed.show()
    return ed


def select_the_arithmetic(student, ed) -> None:
    student.box_select(ed, (225, 76), (770, 380))
    assert sorted(ed.selected_blocks()) == ["Kemf_w", "R_i", "over_L", "sum"]


def files(folder: Path) -> dict[str, bytes]:
    return {p.name: p.read_bytes() for p in folder.iterdir()}


@pytest.mark.slow
def test_the_dialog_proposes_a_free_name_beside_the_vi_and_the_chosen_name_is_used(qtbot, student, tmp_path):
    ed = open_editor(qtbot, tmp_path)
    asked = []
    ed.choose_subsystem_path = lambda proposed: asked.append(proposed) or str(tmp_path / "arithmetic")
    select_the_arithmetic(student, ed)
    ed.subsystem_action.trigger()
    assert asked == [tmp_path / "electrical subsystem 1.lpvi"] == [subsystem_path_for(ed.vi)]
    sub = next(b for b in ed.vi.diagram.blocks if b.type == "Subsystem")
    assert sub.params["path"] == "arithmetic.lpvi" and sub.label == "arithmetic"  # '.lpvi' added
    assert load(tmp_path / "arithmetic.lpvi").name == "arithmetic"
    assert ed.scene.blocks[sub.id].inputs  # its ports come from the file just written
    assert "arithmetic.lpvi" in ed.status.text()
    ed.document.undo()
    assert not any(b.type == "Subsystem" for b in ed.vi.diagram.blocks)
    ed.document.redo()
    assert ed.vi.diagram.block(sub.id).params["path"] == "arithmetic.lpvi"


def test_cancel_changes_nothing(qtbot, student, tmp_path):
    ed = open_editor(qtbot, tmp_path)
    before, on_disk = dumps(ed.vi), files(tmp_path)
    ed.choose_subsystem_path = lambda proposed: None
    select_the_arithmetic(student, ed)
    ed.subsystem_action.trigger()
    assert dumps(ed.vi) == before and files(tmp_path) == on_disk and ed.undo_stack.count() == 0
    assert "cancelled" in ed.status.text() and "nothing changed" in ed.status.text()


def test_a_name_already_taken_is_refused_and_the_other_vi_is_kept(qtbot, student, tmp_path):
    ed = open_editor(qtbot, tmp_path)
    save(electrical_subsystem(), tmp_path / "other.lpvi")
    before, on_disk = dumps(ed.vi), files(tmp_path)
    select_the_arithmetic(student, ed)
    for taken in ("other.lpvi", "other", "electrical.lpvi"):  # another VI; without its suffix; this VI itself
        ed.choose_subsystem_path = lambda proposed, name=taken: str(tmp_path / name)
        ed.subsystem_action.trigger()
        assert dumps(ed.vi) == before and files(tmp_path) == on_disk and ed.undo_stack.count() == 0
        status = ed.status.text()
        assert "exists already" in status and "choose a new name" in status, status
        assert "electrical subsystem 1.lpvi" in status  # the free name it proposes instead


def test_the_real_dialog_starts_at_the_proposal_and_asks_no_overwrite_question(qtbot, student, tmp_path, monkeypatch):
    ed = open_editor(qtbot, tmp_path)
    calls = []

    def fake_dialog(parent, caption, folder, file_filter, *args, **kwargs):
        calls.append((caption, folder, file_filter, kwargs.get("options", args[1] if len(args) > 1 else None)))
        return str(tmp_path / "chosen.lpvi"), file_filter

    monkeypatch.setattr(QFileDialog, "getSaveFileName", fake_dialog)
    select_the_arithmetic(student, ed)
    ed.subsystem_action.trigger()
    [(caption, folder, file_filter, options)] = calls
    assert folder == str(tmp_path / "electrical subsystem 1.lpvi") and "*.lpvi" in file_filter
    assert options & QFileDialog.Option.DontConfirmOverwrite
    assert (tmp_path / "chosen.lpvi").is_file()
