"""Resizing the Simulation Loop by dragging its bottom-right corner, right edge or bottom edge: stored in
Diagram.loop_bounds (saved with the VI), undoable, and never cutting through a block inside it."""
from __future__ import annotations

import pytest
from PySide6.QtCore import QPointF, QRectF, Qt
from PySide6.QtTest import QTest

from labpanel.engines.diagram import VI, dumps, load, save
from labpanel.engines.diagram.edit import MIN_LOOP_SIZE, EditError, clamped_loop_bounds, resize_loop

DEFAULT = (20.0, 20.0, 760.0, 420.0)  # a new VI's loop: right edge at x 780, bottom at y 440


def frame(editor) -> tuple[float, float, float, float]:
    r = editor.scene.loop.rect
    return r.x(), r.y(), r.width(), r.height()


def drag_scene(student, editor, start: tuple[float, float], end: tuple[float, float]) -> None:
    student.drag(editor, student.viewport_point(editor, QPointF(*start)), student.viewport_point(editor, QPointF(*end)))


def test_the_clamp_keeps_the_corner_and_holds_the_blocks():
    assert clamped_loop_bounds((20, 20, 500, 300), None) == ((20, 20, 500, 300), False)
    assert clamped_loop_bounds((20, 20, 500, 300), (60, 60, 600, 100)) == ((20, 20, 640, 300), True)
    assert clamped_loop_bounds((20, 20, 10, 10), None) == ((20, 20, *MIN_LOOP_SIZE), True)
    with pytest.raises(EditError, match="positive width"):
        resize_loop(VI(), (20, 20, 0, 100))


def test_drag_the_corner_in_then_undo_redo_save_and_reload(editor, student, tmp_path):
    assert editor.vi.diagram.loop_bounds == DEFAULT and frame(editor) == DEFAULT
    student.place(editor, "Constant", (150, 120))
    before = dumps(editor.vi)
    drag_scene(student, editor, (774, 434), (574, 314))  # grab inside the corner of the thick frame
    bounds = editor.vi.diagram.loop_bounds
    assert bounds[:2] == (20.0, 20.0)
    assert bounds[2:] == pytest.approx((560.0, 300.0), abs=1.5)
    assert frame(editor) == bounds  # the picture agrees with the model
    save(editor.vi, tmp_path / "resized.lpvi")
    assert load(tmp_path / "resized.lpvi").diagram.loop_bounds == bounds
    resized = dumps(editor.vi)
    QTest.keyClick(editor.view, Qt.Key.Key_Z, Qt.KeyboardModifier.ControlModifier)
    assert dumps(editor.vi) == before and frame(editor) == DEFAULT
    QTest.keyClick(editor.view, Qt.Key.Key_Z, Qt.KeyboardModifier.ControlModifier | Qt.KeyboardModifier.ShiftModifier)
    assert dumps(editor.vi) == resized and frame(editor) == bounds


def test_the_right_edge_changes_only_the_width_and_the_bottom_only_the_height(editor, student):
    drag_scene(student, editor, (775, 250), (905, 290))  # the right edge, outwards
    x, y, w, h = editor.vi.diagram.loop_bounds
    assert (x, y, h) == (20.0, 20.0, 420.0) and w == pytest.approx(890.0, abs=1.5)
    drag_scene(student, editor, (400, 435), (460, 335))  # the bottom edge, inwards
    x, y, w2, h = editor.vi.diagram.loop_bounds
    assert (x, y, w2) == (20.0, 20.0, w) and h == pytest.approx(320.0, abs=1.5)
    assert frame(editor) == editor.vi.diagram.loop_bounds
    assert editor.undo_stack.count() == 2


def test_the_frame_never_shrinks_through_a_block(editor, student):
    g = student.place(editor, "Gain", (560, 330))
    drag_scene(student, editor, (774, 434), (300, 200))  # far past the Gain
    bounds = editor.vi.diagram.loop_bounds
    loop = QRectF(*bounds)
    x0, y0, x1, y1 = editor.scene.blocks[g].obstacle()
    inside = loop.adjusted(12, 12, -12, -12)  # inside the thick border
    assert inside.contains(QRectF(x0, y0, x1 - x0, y1 - y0)), (bounds, (x0, y0, x1, y1))
    assert bounds[2] < DEFAULT[2] and bounds[3] < DEFAULT[3]  # it did shrink, down to the block
    assert x1 + 12 <= loop.right() <= x1 + 40 and y1 + 12 <= loop.bottom() <= y1 + 40
    assert frame(editor) == bounds
    assert "cannot be smaller than the blocks inside it" in editor.status.text()
    assert "move or delete blocks" in editor.status.text()


def test_an_empty_loop_stops_at_its_smallest_and_the_cursor_shows_the_handles(editor, student):
    vp = editor.view.viewport()
    QTest.mouseMove(vp, student.viewport_point(editor, QPointF(775, 435)))
    assert vp.cursor().shape() == Qt.CursorShape.SizeFDiagCursor
    QTest.mouseMove(vp, student.viewport_point(editor, QPointF(775, 200)))
    assert vp.cursor().shape() == Qt.CursorShape.SizeHorCursor
    QTest.mouseMove(vp, student.viewport_point(editor, QPointF(300, 436)))
    assert vp.cursor().shape() == Qt.CursorShape.SizeVerCursor
    QTest.mouseMove(vp, student.viewport_point(editor, QPointF(300, 200)))
    assert vp.cursor().shape() == Qt.CursorShape.ArrowCursor
    drag_scene(student, editor, (774, 434), (40, 40))
    assert editor.vi.diagram.loop_bounds == (20.0, 20.0, *MIN_LOOP_SIZE)
    assert "at its smallest" in editor.status.text()
    # a click on the border without a drag changes nothing
    drag_scene(student, editor, (20 + MIN_LOOP_SIZE[0] - 5, 80), (20 + MIN_LOOP_SIZE[0] - 5, 80))
    assert editor.undo_stack.count() == 1
