"""LabVIEW-style chart scales: the range ends are always labelled, and editable in place.

In LabVIEW a scale prints its minimum and maximum; double-clicking one of those numbers
lets you type a new limit (the lab manual's Step 8 sets the x maximum to 0.10 that way).
:class:`ScaleAxis` always labels the ends; :class:`AxisLimitEditor` is the small line edit
the chart opens over the number that was double-clicked.
"""
from __future__ import annotations

from collections.abc import Callable

import pyqtgraph as pg
from PySide6.QtCore import QRect, Qt, Signal
from PySide6.QtGui import QFocusEvent, QKeyEvent
from PySide6.QtWidgets import QLineEdit, QWidget

from widgets.panel.numeric import format_number, parse_number

END_LABEL_ROOM_PX = {"bottom": 56, "left": 22}  # keep inner tick labels this far from the ends


class ScaleAxis(pg.AxisItem):
    """An axis whose tick labels always include both ends of the visible range.

    Labels use LabVIEW's plain number format (6 significant digits, no SI prefixes).
    """

    def __init__(self, orientation: str, **kwargs) -> None:
        super().__init__(orientation, **kwargs)
        self.enableAutoSIPrefix(False)
        # End labels stick out past the axis ends by half their width; they must still be drawn.
        self.setStyle(hideOverlappingLabels=False, autoExpandTextSpace=True)
        if orientation in ("left", "right"):
            self.setWidth(62)  # the same width on every chart, so stacked plots line up

    def boundingRect(self):  # noqa: N802 (Qt override)
        # pyqtgraph drops labels that leave this rect; let the end labels overhang the ends.
        rect = super().boundingRect()
        if self.orientation in ("bottom", "top"):
            return rect.adjusted(-40, 0, 40, 0)
        return rect.adjusted(0, -12, 0, 12)

    def tickValues(self, minVal: float, maxVal: float, size: float):  # noqa: N802, N803 (pyqtgraph API)
        levels = super().tickValues(minVal, maxVal, size)
        if not size or maxVal <= minVal:
            return levels
        room = (maxVal - minVal) * END_LABEL_ROOM_PX["bottom" if self.orientation in ("bottom", "top") else "left"] / size
        inner = []
        for spacing, values in levels:
            kept = [v for v in values if minVal + room < v < maxVal - room]
            inner.append((spacing, kept))
        # Nudged inside by a hair so pyqtgraph's out-of-bounds check keeps them; the printed
        # value (6 significant digits) is the end itself.
        nudge = (maxVal - minVal) * 1e-9
        ends = (maxVal - minVal, [minVal + nudge, maxVal - nudge])
        return [ends, *inner]

    def tickStrings(self, values, scale, spacing):  # noqa: N802 (pyqtgraph API)
        # Snap the nudged end of a range that starts at zero back to a printed "0".
        return [format_number(0.0 if abs(v) < spacing * 1e-6 else v * scale) for v in values]


class AxisLimitEditor(QLineEdit):
    """A line edit over an axis end number: Enter applies, Escape or a bad number cancels.

    ``apply`` is called with the typed number and returns an error message (or None). A
    bad entry keeps the editor open and says what to type.
    """

    closed = Signal()

    def __init__(self, parent: QWidget, axis: str, end: str, current: float,
                 apply: Callable[[float], str | None]) -> None:
        super().__init__(parent)
        self.axis, self.end = axis, end
        self._apply = apply
        self.setObjectName(f"axis-limit-editor-{axis}-{end}")
        self.setText(format_number(current))
        self.selectAll()
        self.setStyleSheet("QLineEdit { background: white; color: black; border: 1px solid #2050c0; }")
        self.setToolTip(f"Type the new {axis} {end} and press Enter (Escape cancels).")

    def place_over(self, rect: QRect) -> None:
        width = max(70, rect.width())
        self.setGeometry(rect.center().x() - width // 2, rect.center().y() - 11, width, 22)
        self.show()
        self.raise_()
        self.setFocus(Qt.FocusReason.MouseFocusReason)

    def keyPressEvent(self, event: QKeyEvent) -> None:
        if event.key() in (Qt.Key.Key_Return, Qt.Key.Key_Enter):
            self._commit(close_on_error=False)
        elif event.key() == Qt.Key.Key_Escape:
            self._close()
        else:
            super().keyPressEvent(event)

    def focusOutEvent(self, event: QFocusEvent) -> None:
        super().focusOutEvent(event)
        if self.isVisible():
            self._commit(close_on_error=True)  # clicking away applies a valid entry, like LabVIEW

    def _commit(self, close_on_error: bool) -> None:
        value = parse_number(self.text())
        problem = "Type a number, e.g. 0.1." if value is None else self._apply(value)
        if problem and not close_on_error:
            self.setStyleSheet("QLineEdit { background: #fff0f0; color: black; border: 1px solid #c00000; }")
            self.setToolTip(problem)
            self.setProperty("problem", problem)
            pg.QtWidgets.QToolTip.showText(self.mapToGlobal(self.rect().bottomLeft()), problem, self)
            return
        self._close()

    def _close(self) -> None:
        self.hide()
        self.closed.emit()
        self.deleteLater()
