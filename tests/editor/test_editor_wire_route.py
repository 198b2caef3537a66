"""Dragging a wire segment sideways re-routes the wire (its bends saved in the VI); Clean Up Wire routes it
automatically again. Driven by mouse, checked on the model, the file and the picture, through undo and redo."""
from __future__ import annotations

import pytest
from PySide6.QtCore import QPointF, Qt
from PySide6.QtGui import QContextMenuEvent
from PySide6.QtTest import QTest
from PySide6.QtWidgets import QApplication

from labpanel.engines.diagram import dumps, load, save
from labpanel.engines.diagram.edit import moved_segment


def drawn(editor, index=0):
    return next(w for w in editor.scene.wires if w.index == index).vertices()


def ports_of(editor, wire):
    source = editor.scene.blocks[wire.source.block].output_point(wire.source.port)
    target = editor.scene.blocks[wire.target.block].input_point(wire.target.port)
    return (source.x(), source.y()), (target.x(), target.y())


def assert_square_and_joined(editor, index=0):
    """The picture: right angles only, from the output port to the input port, through the model's bends."""
    points = drawn(editor, index)
    wire = editor.vi.diagram.wires[index]
    start, end = ports_of(editor, wire)
    assert points[0] == pytest.approx(start) and points[-1] == pytest.approx(end)
    for (x0, y0), (x1, y1) in zip(points, points[1:]):
        assert x0 == pytest.approx(x1) or y0 == pytest.approx(y1), points
    for bend in wire.points:
        assert any(p == pytest.approx(bend) for p in points), (bend, points)


def middle(a, b):
    return QPointF((a[0] + b[0]) / 2, (a[1] + b[1]) / 2)


def vertical_segment(points):
    return next(k for k, (a, b) in enumerate(zip(points, points[1:])) if a[0] == b[0] and a[1] != b[1])


def right_click_wire(student, editor, scene_point: QPointF, choice: str) -> None:
    menus = []
    editor.view.show_menu = lambda menu, _pos: menus.append(menu)
    pos = student.viewport_point(editor, scene_point)
    event = QContextMenuEvent(QContextMenuEvent.Reason.Mouse, pos, editor.view.viewport().mapToGlobal(pos))
    QApplication.sendEvent(editor.view.viewport(), event)
    assert menus and menus[0].objectName() == "wire menu", "no wire menu"
    next(a for a in menus[0].actions() if a.text() == choice).trigger()


@pytest.fixture
def wired(editor, student):
    """A Constant wired to a Gain lower right: the router draws a vertical segment between them."""
    c = student.place(editor, "Constant", (150, 120))
    g = student.place(editor, "Gain", (450, 280))
    student.wire(editor, f"{c}.out", f"{g}.in")
    return c, g


def test_the_segment_geometry_keeps_right_angles_and_the_port_ends():
    route = [(0.0, 0.0), (50.0, 0.0), (50.0, 80.0), (120.0, 80.0)]
    assert moved_segment(route, 1, (20.0, 999.0)) == [(70.0, 0.0), (70.0, 80.0)]  # vertical: only x moves
    # the first (horizontal) segment moves down; a stub keeps the wire leaving its port straight
    assert moved_segment(route, 0, (999.0, -10.0)) == [(12.0, 0.0), (12.0, -10.0), (50.0, -10.0), (50.0, 80.0)]
    assert moved_segment([(0.0, 0.0), (90.0, 0.0)], 0, (0.0, 30.0)) == \
        [(12.0, 0.0), (12.0, 30.0), (78.0, 30.0), (78.0, 0.0)]
    assert moved_segment(route, 1, (0.0, 0.0)) == [(50.0, 0.0), (50.0, 80.0)]


def test_drag_a_segment_sideways_save_reload_undo_and_redo(editor, student, wired, tmp_path):
    auto = drawn(editor)
    assert editor.vi.diagram.wires[0].points == []
    k = vertical_segment(auto)
    grab = middle(auto[k], auto[k + 1])
    student.drag(editor, student.viewport_point(editor, grab), student.viewport_point(editor, grab + QPointF(60, 40)))
    wire = editor.vi.diagram.wires[0]
    assert wire.points, "the dragged route is the wire's own"
    xs = {x for x, _y in wire.points}
    assert any(x == pytest.approx(auto[k][0] + 60, abs=1.5) for x in xs)  # moved sideways ...
    assert {y for _x, y in wire.points} <= {auto[k][1], auto[k + 1][1]}  # ... and not along itself
    assert_square_and_joined(editor)
    assert editor.undo_stack.count() == 4  # place, place, wire, move segment
    moved = dumps(editor.vi)
    save(editor.vi, tmp_path / "routed.lpvi")
    assert load(tmp_path / "routed.lpvi").diagram.wires[0].points == wire.points  # saved with the VI
    QTest.keyClick(editor.view, Qt.Key.Key_Z, Qt.KeyboardModifier.ControlModifier)
    assert editor.vi.diagram.wires[0].points == [] and drawn(editor) == auto
    QTest.keyClick(editor.view, Qt.Key.Key_Z, Qt.KeyboardModifier.ControlModifier | Qt.KeyboardModifier.ShiftModifier)
    assert dumps(editor.vi) == moved
    assert_square_and_joined(editor)


def test_dragging_the_segment_at_a_port_keeps_the_wire_on_the_port(editor, student, wired):
    first = drawn(editor)[:2]
    assert first[0][1] == first[1][1]  # it leaves the output horizontally
    grab = middle(*first)
    student.drag(editor, student.viewport_point(editor, grab), student.viewport_point(editor, grab + QPointF(0, -50)))
    assert_square_and_joined(editor)
    points = drawn(editor)
    assert points[1][1] == pytest.approx(points[0][1])  # a stub, still level with the port
    assert min(y for _x, y in points) == pytest.approx(first[0][1] - 50, abs=1.5)


def test_a_routed_wire_stays_square_when_a_block_moves(editor, student, wired):
    c, g = wired
    auto = drawn(editor)
    k = vertical_segment(auto)
    grab = middle(auto[k], auto[k + 1])
    student.drag(editor, student.viewport_point(editor, grab), student.viewport_point(editor, grab + QPointF(-40, 0)))
    bends = list(editor.vi.diagram.wires[0].points)
    student.drag(editor, student.block_centre(editor, g), student.block_centre(editor, g) + QPointF(30, 70).toPoint())
    assert editor.vi.diagram.wires[0].points == bends  # the student's route stays ...
    assert_square_and_joined(editor)  # ... and still meets both ports at right angles


def test_clean_up_wire_routes_it_automatically_again(editor, student, wired):
    auto = drawn(editor)
    k = vertical_segment(auto)
    grab = middle(auto[k], auto[k + 1])
    student.drag(editor, student.viewport_point(editor, grab), student.viewport_point(editor, grab + QPointF(70, 0)))
    routed = list(editor.vi.diagram.wires[0].points)
    assert routed
    new = drawn(editor)
    k = vertical_segment(new)
    right_click_wire(student, editor, middle(new[k], new[k + 1]), "Clean Up Wire")
    assert editor.vi.diagram.wires[0].points == [] and drawn(editor) == auto
    assert "routed automatically" in editor.status.text()
    right_click_wire(student, editor, middle(auto[k], auto[k + 1]), "Clean Up Wire")  # again: nothing to do
    assert "already" in editor.status.text() and editor.undo_stack.count() == 5
    editor.document.undo()
    assert editor.vi.diagram.wires[0].points == routed and drawn(editor) == new


def test_a_click_on_a_wire_only_selects_it_and_a_dangling_wire_says_why(editor, student, wired):
    c, g = wired
    auto = drawn(editor)
    k = vertical_segment(auto)
    QTest.mouseClick(editor.view.viewport(), Qt.MouseButton.LeftButton,
                     pos=student.viewport_point(editor, middle(auto[k], auto[k + 1])))
    assert editor.selected_wires() == [0] and editor.undo_stack.count() == 3
    # a wire dropped on empty diagram ends nowhere: no route to adjust
    student.drag(editor, student.terminal(editor, g, "out"), student.viewport_point(editor, QPointF(700, 420)))
    loose = drawn(editor, 1)
    before = dumps(editor.vi)
    lengths = [abs(b[0] - a[0]) + abs(b[1] - a[1]) for a, b in zip(loose, loose[1:])]
    k = lengths.index(max(lengths))  # take hold of its longest segment
    grab = middle(loose[k], loose[k + 1])
    student.drag(editor, student.viewport_point(editor, grab), student.viewport_point(editor, grab + QPointF(30, 30)))
    assert dumps(editor.vi) == before and drawn(editor, 1) == loose
    assert "ends nowhere" in editor.status.text() and "Ctrl+B" in editor.status.text()
