"""Broken wires and the edits around them: Create Simulation Subsystem, drawing, the Error List,
copy and paste between folders, duplicate wires."""
from __future__ import annotations

from PySide6.QtCore import QPointF

from labpanel.engines.diagram import VI, Endpoint, save
from labpanel.engines.diagram.edit import broken_wires


def dangle(student, editor, block_id: str, port: str, to: tuple[float, float]) -> None:
    """Drag from a terminal and let go on empty diagram: a wire that ends nowhere."""
    n = len(editor.vi.diagram.wires)
    start = student.terminal(editor, block_id, port)
    student.drag(editor, start, student.viewport_point(editor, QPointF(*to)))
    assert len(editor.vi.diagram.wires) == n + 1


def drawn_wires(editor) -> int:
    return len(editor.scene.wires)


def test_create_subsystem_with_broken_wires_attached_is_refused_and_says_ctrl_b(editor, student, tmp_path):
    editor.vi.path = tmp_path / "broken.lpvi"
    save(editor.vi, editor.vi.path)
    k = student.place(editor, "Constant", (120, 150))
    g1 = student.place(editor, "Gain", (340, 150))
    g2 = student.place(editor, "Gain", (340, 330))
    student.wire(editor, f"{k}.out", f"{g1}.in")
    dangle(student, editor, g1, "out", (560, 120))  # Gain1's output to empty space
    dangle(student, editor, g2, "in", (200, 380))  # a wire into Gain2 from empty space
    assert drawn_wires(editor) == 3 and len(broken_wires(editor.vi)) == 2
    editor.select([g1, g2])
    asked = []
    editor.choose_subsystem_path = lambda proposed: asked.append(proposed) or str(proposed)
    editor.subsystem_action.trigger()
    assert asked == []  # refused before any file dialog: no name to give for an edit that cannot be done
    assert not any(b.type == "Subsystem" for b in editor.vi.diagram.blocks)  # refused: nothing changed
    assert len(editor.vi.diagram.wires) == 3 and drawn_wires(editor) == 3
    assert "Ctrl+B" in editor.status.text() and "broken wire" in editor.status.text()
    assert not list(tmp_path.glob("* subsystem *.lpvi"))
    # Ctrl+B, then the same selection makes the subsystem, its one port the Constant's wire
    editor.remove_broken_wires()
    editor.select([g1, g2])
    editor.subsystem_action.trigger()
    sub = next(b for b in editor.vi.diagram.blocks if b.type == "Subsystem")
    assert editor.scene.blocks[sub.id].inputs == ["const1"] and editor.scene.blocks[sub.id].outputs == []
    assert len(editor.vi.diagram.wires) == 1 == drawn_wires(editor)


def ends_of(editor, index: int) -> tuple[tuple[float, float], tuple[float, float]]:
    item = next(w for w in editor.scene.wires if w.index == index)
    points = item.vertices()
    return points[0], points[-1]


def at(point) -> tuple[float, float]:
    return (point.x(), point.y())


def test_broken_wires_are_drawn_to_the_terminals_they_name(editor, student):
    g1 = student.place(editor, "Gain", (200, 150))
    g2 = student.place(editor, "Gain", (200, 330))
    g3 = student.place(editor, "Gain", (520, 150))
    g4 = student.place(editor, "Gain", (520, 330))
    student.wire(editor, f"{g1}.in", f"{g2}.in")  # input to input
    student.wire(editor, f"{g3}.out", f"{g4}.out")  # output to output
    assert broken_wires(editor.vi) == [0, 1]
    items = editor.scene.blocks
    assert ends_of(editor, 0) == (at(items[g1].input_point("in")), at(items[g2].input_point("in")))
    assert ends_of(editor, 1) == (at(items[g3].output_point("out")), at(items[g4].output_point("out")))
    for index in (0, 1):  # each leaves and enters its terminal from the side the terminal is on
        points = next(w for w in editor.scene.wires if w.index == index).vertices()
        outward = -1 if index == 0 else 1
        assert (points[1][0] - points[0][0]) * outward > 0 and (points[-2][0] - points[-1][0]) * outward > 0
    # while a block is dragged the wire follows it, still at its real terminals
    items[g2].setPos(items[g2].pos() + QPointF(60, 40))
    assert ends_of(editor, 0) == (at(items[g1].input_point("in")), at(items[g2].input_point("in")))


def test_the_error_list_entry_of_a_dangling_wire_names_and_selects_its_block(qtbot, student, monkeypatch):
    from PySide6.QtCore import Qt
    from PySide6.QtTest import QTest
    from PySide6.QtWidgets import QMessageBox

    from labpanel.app.vi_window import VIController

    monkeypatch.setattr(QMessageBox, "question", lambda *a, **k: QMessageBox.StandardButton.Discard)
    c = VIController(VI("dangling"))
    qtbot.addWidget(c.panel_window)
    qtbot.addWidget(c.diagram_window)
    c.diagram_window.resize(1400, 900)
    c.diagram_window.show()
    ed = c.diagram_window.editor
    k = student.place(ed, "Constant", (150, 150))
    shown = student.place(ed, "Indicator", (450, 150))
    student.wire(ed, f"{k}.out", f"{shown}.in")
    dangle(student, ed, k, "out", (300, 330))
    [error] = c.errors
    assert error.block == k and "ends nowhere" in error.message and f"{k}.out" in error.message
    assert not c.run()
    entry = c.error_list.entries()[0]
    assert "ends nowhere" in entry and k in entry
    ed.scene.clearSelection()
    QTest.mouseClick(c.error_list.show_button, Qt.MouseButton.LeftButton)
    assert ed.selected_blocks() == [k]
    c.modified = False
    c.close()


def test_a_subsystem_copied_into_a_vi_in_another_folder_still_finds_its_file(qtbot, editor, tmp_path):
    from PySide6.QtCore import Qt
    from PySide6.QtTest import QTest

    from labpanel.engines.diagram import edit, load, validate
    from labpanel.engines.examples.build import electrical_subsystem
    from labpanel.widgets.diagram.editor import DiagramEditor

    (tmp_path / "a").mkdir()
    (tmp_path / "b" / "deeper").mkdir(parents=True)
    save(electrical_subsystem(), tmp_path / "a" / "electrical.lpvi")
    parent = VI("parent")
    edit.add_block(parent, "Subsystem", (200.0, 150.0), {"path": "electrical.lpvi"}, "electrical", "sub")
    save(parent, tmp_path / "a" / "parent.lpvi")
    source = DiagramEditor(load(tmp_path / "a" / "parent.lpvi"))
    qtbot.addWidget(source)
    ports = (source.scene.blocks["sub"].inputs, source.scene.blocks["sub"].outputs)
    assert ports[0]
    source.select(["sub"])
    assert source.copy()
    editor.vi.path = tmp_path / "b" / "deeper" / "other.lpvi"
    save(editor.vi, editor.vi.path)
    QTest.keyClick(editor.view, Qt.Key.Key_V, Qt.KeyboardModifier.ControlModifier)
    [pasted] = editor.vi.diagram.blocks
    assert pasted.params["path"] == "../../a/electrical.lpvi"
    assert (editor.scene.blocks[pasted.id].inputs, editor.scene.blocks[pasted.id].outputs) == ports
    assert "missing subsystem file" not in {e.kind for e in validate(editor.vi)}


def test_wiring_the_same_two_terminals_twice_is_refused_with_a_message(editor, student):
    k = student.place(editor, "Constant", (150, 150))
    g = student.place(editor, "Gain", (400, 150))
    student.wire(editor, f"{k}.out", f"{g}.in")
    depth = editor.undo_stack.count()
    for start, end in (((k, "out"), (g, "in")), ((g, "in"), (k, "out"))):  # either direction, as a drag goes
        student.drag(editor, student.terminal(editor, *start), student.terminal(editor, *end))
        assert len(editor.vi.diagram.wires) == 1 == len(editor.scene.wires)
        assert "wired together already" in editor.status.text() and f"{k}.out" in editor.status.text().lower()
    assert editor.undo_stack.count() == depth  # nothing to undo
    assert broken_wires(editor.vi) == []


def test_status_sentences_keep_block_ids_as_drawn():
    from labpanel.widgets.diagram.editor import sentence

    assert sentence("const1.out is wired already") == "const1.out is wired already."
    assert sentence("select the blocks first") == "Select the blocks first."
    assert sentence("nothing to do.") == "Nothing to do."
