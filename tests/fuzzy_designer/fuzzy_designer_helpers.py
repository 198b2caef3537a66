"""Helpers shared by the fuzzy designer's tests: open a designer, drag with the mouse."""
from __future__ import annotations

import time

from PySide6.QtCore import QEvent, QPoint, QPointF, Qt
from PySide6.QtGui import QMouseEvent
from PySide6.QtWidgets import QApplication, QMessageBox

from labpanel.widgets.fuzzy import FuzzyDesigner

MOVE_GAP = 0.012


def open_designer(qtbot, monkeypatch, source=None) -> FuzzyDesigner:
    # closing with unsaved edits asks; the tests that care answer themselves, the rest discard
    monkeypatch.setattr(QMessageBox, "question", lambda *a, **k: QMessageBox.StandardButton.Discard)
    designer = FuzzyDesigner(source)
    qtbot.addWidget(designer)
    designer.resize(1100, 760)
    designer.show()
    qtbot.waitExposed(designer)
    return designer


def _send(widget, kind, pos: QPoint, button, buttons) -> None:
    if kind == QEvent.Type.MouseMove:
        time.sleep(MOVE_GAP)   # pyqtgraph drops moves closer than 10 ms (mouseRateLimit), as a real mouse never sends
    global_pos = QPointF(widget.mapToGlobal(pos))
    event = QMouseEvent(kind, QPointF(pos), global_pos, button, buttons, Qt.KeyboardModifier.NoModifier)
    QApplication.sendEvent(widget, event)


def data_to_viewport(plot_widget, x: float, y: float) -> QPoint:
    vb = plot_widget.getPlotItem().vb
    scene = vb.mapViewToScene(QPointF(x, y))
    return plot_widget.mapFromScene(scene)


def mouse_drag(plot_widget, start: tuple[float, float], end: tuple[float, float], steps: int = 8) -> None:
    """Press at data point ``start``, move in steps to ``end`` with the button held, release."""
    viewport = plot_widget.viewport()
    p0 = data_to_viewport(plot_widget, *start)
    p1 = data_to_viewport(plot_widget, *end)
    left, none = Qt.MouseButton.LeftButton, Qt.MouseButton.NoButton
    _send(viewport, QEvent.Type.MouseMove, p0, none, none)
    _send(viewport, QEvent.Type.MouseButtonPress, p0, left, left)
    for k in range(1, steps + 1):
        p = p0 + (p1 - p0) * (k / steps)
        _send(viewport, QEvent.Type.MouseMove, p, none, left)
        QApplication.processEvents()
    _send(viewport, QEvent.Type.MouseButtonRelease, p1, left, none)
    QApplication.processEvents()
