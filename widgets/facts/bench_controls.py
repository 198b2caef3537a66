"""The bench's hardware controls as a student sees them: MCB handles, power switches with their
protection lamps, push buttons that repeat while held, and a two-position select switch.

Each is a plain widget that shows a state the window sets and emits what the student did; the
window passes that to the simulated bench. Mouse and keyboard (Space/Enter on the focused control)
both work.
"""
from __future__ import annotations

from PySide6.QtCore import QPointF, QRectF, QSize, Qt, Signal
from PySide6.QtGui import QColor, QFont, QPainter, QPen
from PySide6.QtWidgets import QPushButton, QSizePolicy, QWidget

HANDLE_TEXT = {"on": "ON", "off": "OFF", "tripped": "TRIPPED"}


class MCBHandle(QWidget):
    """One 3-pole MCB: a handle up (ON), down (OFF) or in between (tripped, trip-free).

    A click (or Space) asks for the next position: OFF -> ON, ON -> OFF, tripped -> OFF (the
    first half of a reset). The bar under the handle is the bimetal's heat (1 = trips).
    """

    operated = Signal(str)  # "on" or "off": the position asked for

    def __init__(self, name: str, caption: str = "", parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.name = name
        self.setObjectName(name)
        self.caption = caption
        self.state = "off"
        self.heat = 0.0
        self.current = 0.0
        self.setFocusPolicy(Qt.FocusPolicy.StrongFocus)
        self.setCursor(Qt.CursorShape.PointingHandCursor)
        self.setSizePolicy(QSizePolicy.Policy.Fixed, QSizePolicy.Policy.Fixed)

    def sizeHint(self) -> QSize:  # noqa: N802 (Qt override)
        return QSize(74, 128)

    def minimumSizeHint(self) -> QSize:  # noqa: N802 (Qt override)
        return self.sizeHint()

    def show_state(self, state: str, heat: float, current: float, tip: str = "") -> None:
        if (state, round(heat, 3), round(current, 2)) != (self.state, round(self.heat, 3), round(self.current, 2)):
            self.state, self.heat, self.current = state, heat, current
            self.update()
        if tip and tip != self.toolTip():
            self.setToolTip(tip)

    def next_position(self) -> str:
        return "on" if self.state == "off" else "off"

    def mousePressEvent(self, event) -> None:  # noqa: N802 (Qt override)
        if event.button() == Qt.MouseButton.LeftButton:
            self.setFocus()
            self.operated.emit(self.next_position())

    def keyPressEvent(self, event) -> None:  # noqa: N802 (Qt override)
        if event.key() in (Qt.Key.Key_Space, Qt.Key.Key_Return, Qt.Key.Key_Enter) and not event.isAutoRepeat():
            self.operated.emit(self.next_position())
        else:
            super().keyPressEvent(event)

    def paintEvent(self, _event) -> None:  # noqa: N802 (Qt override)
        p = QPainter(self)
        p.setRenderHint(QPainter.RenderHint.Antialiasing)
        w, h = self.width(), self.height()
        body = QRectF(6, 4, w - 12, h - 30)
        p.setPen(QPen(QColor("#606060"), 2 if self.hasFocus() else 1))
        if self.hasFocus():
            p.setPen(QPen(QColor("#2050c0"), 2))
        p.setBrush(QColor("#f4f4f0"))
        p.drawRoundedRect(body, 5, 5)
        slot = QRectF(w / 2 - 9, body.top() + 18, 18, body.height() - 36)
        p.setPen(QPen(QColor("#404040"), 1))
        p.setBrush(QColor("#303030"))
        p.drawRoundedRect(slot, 3, 3)
        y = {"on": slot.top() + 2, "off": slot.bottom() - 22, "tripped": slot.center().y() - 10}[self.state]
        colour = {"on": "#d02020", "off": "#2a2a2a", "tripped": "#e8b000"}[self.state]
        p.setBrush(QColor(colour))
        p.drawRoundedRect(QRectF(slot.left() - 5, y, slot.width() + 10, 20), 3, 3)
        p.setPen(QColor("#000000"))
        small = QFont(self.font())
        small.setPointSizeF(7.5)
        p.setFont(small)
        p.drawText(QRectF(body.left(), body.top() + 1, body.width(), 16), Qt.AlignmentFlag.AlignCenter, "I  ON")
        p.drawText(QRectF(body.left(), body.bottom() - 17, body.width(), 16), Qt.AlignmentFlag.AlignCenter, "O  OFF")
        # the bimetal's heat: green, amber past half, red near the trip
        bar = QRectF(body.left() + 4, body.bottom() + 3, body.width() - 8, 5)
        p.setPen(Qt.PenStyle.NoPen)
        p.setBrush(QColor("#c8c8c8"))
        p.drawRect(bar)
        level = max(0.0, min(1.0, self.heat))
        p.setBrush(QColor("#30a030" if level < 0.5 else "#e0a000" if level < 0.9 else "#e02020"))
        p.drawRect(QRectF(bar.left(), bar.top(), bar.width() * level, bar.height()))
        bold = QFont(self.font())
        bold.setBold(True)
        p.setFont(bold)
        p.setPen(QColor("#c00000") if self.state == "tripped" else QColor("#000000"))
        p.drawText(QRectF(0, h - 20, w, 18), Qt.AlignmentFlag.AlignCenter,
                   f"{self.name} TRIP" if self.state == "tripped" else self.name)
        p.end()


class Lamp(QWidget):
    """A round panel lamp (red for a protection trip, green for running)."""

    def __init__(self, colour: str = "#ff3020", parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self._colour = QColor(colour)
        self.lit = False
        self.setFixedSize(18, 18)

    def set_lit(self, lit: bool) -> None:
        if lit != self.lit:
            self.lit = lit
            self.update()

    def paintEvent(self, _event) -> None:  # noqa: N802 (Qt override)
        p = QPainter(self)
        p.setRenderHint(QPainter.RenderHint.Antialiasing)
        p.setPen(QPen(QColor("#202020"), 1))
        p.setBrush(self._colour if self.lit else self._colour.darker(400))
        p.drawEllipse(QPointF(9, 9), 7.5, 7.5)
        p.end()


class HoldButton(QPushButton):
    """A bench push button: `held` on press and `let_go` on release, by mouse or by Space.

    The bench itself repeats a held key (0.5 s, then 10 presses/s), so keyboard auto-repeat is ignored.
    """

    held = Signal()
    let_go = Signal()

    def __init__(self, text: str, object_name: str, parent: QWidget | None = None) -> None:
        super().__init__(text, parent)
        self.setObjectName(object_name)
        self.setAutoRepeat(False)
        self.setMinimumSize(48, 34)
        self.pressed.connect(self.held)
        self.released.connect(self.let_go)

    def keyPressEvent(self, event) -> None:  # noqa: N802 (Qt override)
        if event.isAutoRepeat() and event.key() == Qt.Key.Key_Space:
            return
        super().keyPressEvent(event)

    def keyReleaseEvent(self, event) -> None:  # noqa: N802 (Qt override)
        if event.isAutoRepeat() and event.key() == Qt.Key.Key_Space:
            return
        super().keyReleaseEvent(event)


class ToggleSwitch(QPushButton):
    """A two-position switch shown as its position's text (power ON/OFF, select UP/DOWN, RL/RC)."""

    def __init__(self, object_name: str, texts: tuple[str, str], parent: QWidget | None = None) -> None:
        super().__init__(texts[0], parent)
        self.setObjectName(object_name)
        self._texts = texts
        self.setCheckable(True)
        self.setMinimumSize(64, 30)
        self.toggled.connect(self._show)
        self._show(False)

    def _show(self, checked: bool) -> None:
        self.setText(self._texts[1] if checked else self._texts[0])
        self.setStyleSheet("QPushButton { background: #a8e8a8; font-weight: bold; }" if checked else "")

    def show_position(self, checked: bool) -> None:
        if checked != self.isChecked():
            self.blockSignals(True)
            self.setChecked(checked)
            self._show(checked)
            self.blockSignals(False)
