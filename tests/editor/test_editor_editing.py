"""Editing by mouse and keyboard: place, wire, broken wires and Ctrl+B, undo/redo, clipboard, dialog."""
from __future__ import annotations

from PySide6.QtCore import QMimeData, QPointF, Qt
from PySide6.QtGui import QGuiApplication
from PySide6.QtTest import QTest

from labpanel.engines.diagram import dumps, validate
from labpanel.engines.diagram.edit import broken_wires
from labpanel.widgets.dialogs.block_params import BlockParamsDialog
from labpanel.engines.blocks import get_block_type


def test_place_wire_and_configure_by_the_dialog(editor, student):
    c = student.place(editor, "Constant", (150, 120))
    g = student.place(editor, "Gain", (400, 120))
    ind = student.place(editor, "Indicator", (650, 120))
    student.wire(editor, f"{c}.out", f"{g}.in")
    student.wire(editor, f"{ind}.in", f"{g}.out")  # dragged backwards: still output -> input
    w = editor.vi.diagram.wires[1]
    assert (w.source.block, w.target.block) == (g, ind)
    student.configure(editor, c, label="Vapp", value="6")
    assert editor.vi.diagram.block(c).params["value"] == 6.0 and editor.vi.diagram.block(c).label == "Vapp"
    assert editor.scene.blocks[c].icon_text == "6"  # the icon shows the key parameter
    assert validate(editor.vi) == []
    assert not broken_wires(editor.vi)


def test_summation_signs_and_multiplication_ops_change_the_ports(editor, student):
    s = student.place(editor, "Summation", (200, 150))
    m = student.place(editor, "Multiplication", (450, 150))
    student.configure(editor, s, signs="+--")
    student.configure(editor, m, operations="*/")
    assert editor.scene.blocks[s].inputs == ["in1", "in2", "in3"]
    assert editor.scene.blocks[m].icon_text == "× ÷"


def test_the_dialog_refuses_a_value_out_of_range_and_says_why(qtbot):
    kind = get_block_type("Chart")
    dialog = BlockParamsDialog(kind, {}, "Chart")
    qtbot.addWidget(dialog)
    field = dialog.fields["history_length"]
    field.setText("0")
    ok = dialog.buttons.button(dialog.buttons.StandardButton.Ok)
    assert not ok.isEnabled()
    assert "at least 1" in dialog.problems["history_length"].text()
    field.setText("50000")
    assert ok.isEnabled()
    field.setText("lots")
    assert not ok.isEnabled() and "must be a number" in dialog.problems["history_length"].text()


def test_each_wiring_error_is_listed_and_ctrl_b_removes_exactly_the_broken_wires(editor, student, qtbot):
    a = student.place(editor, "Constant", (120, 100))
    b = student.place(editor, "Constant", (120, 250))
    g = student.place(editor, "Gain", (400, 100))
    h = student.place(editor, "Gain", (400, 300))
    student.wire(editor, f"{a}.out", f"{g}.in")  # good
    student.wire(editor, f"{b}.out", f"{g}.in")  # a second source on g.in
    student.wire(editor, f"{a}.out", f"{b}.out")  # output to output
    # dropped on empty diagram: a dangling wire
    student.drag(editor, student.terminal(editor, h, "out"), student.viewport_point(editor, QPointF(700, 420)))
    assert len(editor.vi.diagram.wires) == 4
    kinds = {e.kind for e in validate(editor.vi)}
    assert {"two sources on one input", "output wired to output", "broken wire"} <= kinds
    assert set(broken_wires(editor.vi)) == {0, 1, 2, 3}  # both wires into g.in are broken
    assert sum(item.broken for item in editor.scene.wires) == 4
    assert all(item.pen().style() == Qt.PenStyle.DashLine for item in editor.scene.wires)
    # keep the good one: delete the second source by selecting it and pressing Delete
    second = next(w for w in editor.scene.wires if w.wire.source.block == b and w.wire.target.block == g)
    second.setSelected(True)
    QTest.keyClick(editor.view, Qt.Key.Key_Delete)
    assert len(editor.vi.diagram.wires) == 3
    good = editor.vi.diagram.wires[0]
    editor.window().activateWindow()
    QTest.keyClick(editor.view, Qt.Key.Key_B, Qt.KeyboardModifier.ControlModifier)
    assert editor.vi.diagram.wires == [good]
    assert "broken wire" not in {e.kind for e in validate(editor.vi)}


def test_undo_to_the_empty_diagram_and_redo_reproduce_every_state(editor, student):
    states = [dumps(editor.vi)]
    c = student.place(editor, "Constant", (150, 120)); states.append(dumps(editor.vi))
    i = student.place(editor, "Integrator", (380, 120)); states.append(dumps(editor.vi))
    student.wire(editor, f"{c}.out", f"{i}.in"); states.append(dumps(editor.vi))
    student.configure(editor, c, value="2.5"); states.append(dumps(editor.vi))
    student.drag(editor, student.block_centre(editor, i), student.block_centre(editor, i) + QPointF(60, 80).toPoint())
    assert editor.vi.diagram.block(i).position != (325.0, 97.0)
    states.append(dumps(editor.vi))
    editor.select([c])
    QTest.keyClick(editor.view, Qt.Key.Key_Delete); states.append(dumps(editor.vi))
    assert len(set(states)) == len(states)
    for k in range(len(states) - 1, 0, -1):
        QTest.keyClick(editor.view, Qt.Key.Key_Z, Qt.KeyboardModifier.ControlModifier)
        assert dumps(editor.vi) == states[k - 1]
        assert set(editor.scene.blocks) == {b.id for b in editor.vi.diagram.blocks}
    assert editor.vi.diagram.blocks == [] and editor.undo_stack.is_clean()
    for k in range(1, len(states)):
        QTest.keyClick(editor.view, Qt.Key.Key_Z,
                       Qt.KeyboardModifier.ControlModifier | Qt.KeyboardModifier.ShiftModifier)
        assert dumps(editor.vi) == states[k]


def test_rubber_band_copy_paste_and_foreign_clipboard(editor, student):
    c = student.place(editor, "Constant", (150, 120))
    g = student.place(editor, "Gain", (380, 120))
    student.wire(editor, f"{c}.out", f"{g}.in")
    student.box_select(editor, (40, 50), (520, 200))
    assert sorted(editor.selected_blocks()) == sorted([c, g])
    QTest.keyClick(editor.view, Qt.Key.Key_C, Qt.KeyboardModifier.ControlModifier)
    QTest.keyClick(editor.view, Qt.Key.Key_V, Qt.KeyboardModifier.ControlModifier)
    assert len(editor.vi.diagram.blocks) == 4 and len(editor.vi.diagram.wires) == 2
    assert validate(editor.vi) == []
    before = dumps(editor.vi)
    for text in ("hello", '{"format": "labpanel-diagram-fragment", "blocks": [{"id": 3}]}'):
        mime = QMimeData()
        mime.setText(text)
        QGuiApplication.clipboard().setMimeData(mime)
        QTest.keyClick(editor.view, Qt.Key.Key_V, Qt.KeyboardModifier.ControlModifier)
        assert dumps(editor.vi) == before
    mime = QMimeData()
    mime.setData("application/x-labpanel-diagram", b'{"format": "labpanel-diagram-fragment", "blocks": [{"id": 3}]}')
    QGuiApplication.clipboard().setMimeData(mime)
    QTest.keyClick(editor.view, Qt.Key.Key_V, Qt.KeyboardModifier.ControlModifier)
    assert dumps(editor.vi) == before and "cannot be pasted" in editor.status.text()
    QGuiApplication.clipboard().clear()


def test_quick_drop_places_the_typed_block(editor, student):
    editor.window().activateWindow()
    QTest.keyClick(editor.view, Qt.Key.Key_Space, Qt.KeyboardModifier.ControlModifier)
    assert editor.palette.search.hasFocus()
    QTest.keyClicks(editor.palette.search, "integ")
    assert editor.palette.visible_entries() == ["Integrator"]
    QTest.keyClick(editor.palette.search, Qt.Key.Key_Return)
    QTest.mouseClick(editor.view.viewport(), Qt.MouseButton.LeftButton,
                     pos=student.viewport_point(editor, QPointF(300, 200)))
    assert [b.type for b in editor.vi.diagram.blocks] == ["Integrator"]


def test_terminal_menu_creates_a_wired_constant_control_or_indicator(editor, student):
    g = student.place(editor, "Gain", (400, 150))
    student.terminal_menu_choose(editor, g, "in", "Control")
    student.terminal_menu_choose(editor, g, "out", "Indicator")
    types = sorted(b.type for b in editor.vi.diagram.blocks)
    assert types == ["Control", "Gain", "Indicator"]
    assert validate(editor.vi) == []
    assert {i.id for i in editor.vi.panel.items} == {b.id for b in editor.vi.diagram.blocks if b.type != "Gain"}
