"""Boolean controls with LabVIEW's mechanical actions, and the LED indicator."""
from __future__ import annotations

from enum import Enum

from PySide6.QtCore import QRectF, QSize, Qt, Signal
from PySide6.QtGui import QColor, QPainter, QPaintEvent, QPen, QRadialGradient
from PySide6.QtWidgets import QPushButton, QWidget

from labpanel.widgets.panel.labelled import LabelledWidget
from labpanel.widgets.style import LED_OFF, LED_ON, refresh_style


class MechanicalAction(str, Enum):
    """LabVIEW's six mechanical actions of a Boolean control.

    Switch actions change the value and keep it; latch actions set the value True until the
    block diagram reads it once (:meth:`BooleanControl.read`), then return it to False.
    """

    SWITCH_WHEN_PRESSED = "Switch When Pressed"
    SWITCH_WHEN_RELEASED = "Switch When Released"
    SWITCH_UNTIL_RELEASED = "Switch Until Released"
    LATCH_WHEN_PRESSED = "Latch When Pressed"
    LATCH_WHEN_RELEASED = "Latch When Released"
    LATCH_UNTIL_RELEASED = "Latch Until Released"

    @property
    def latches(self) -> bool:
        return self.name.startswith("LATCH")


class _StateButton(QPushButton):
    """A push button whose checked state the owner sets; Qt's own toggle-on-click is off."""

    def nextCheckState(self) -> None:  # noqa: N802 (Qt override)
        pass


class BooleanControl(LabelledWidget):
    """A Boolean button whose value follows one of LabVIEW's mechanical actions.

    Mouse and Space key both press the button. ``valueChanged(bool)`` fires on every change
    of the value, including a latch being reset by :meth:`read`.
    """

    valueChanged = Signal(bool)

    def __init__(
        self,
        label: str,
        value: bool = False,
        mechanical_action: MechanicalAction | str = MechanicalAction.SWITCH_WHEN_PRESSED,
        on_text: str = "ON",
        off_text: str = "OFF",
        tooltip: str = "",
        parent: QWidget | None = None,
    ) -> None:
        super().__init__(label, "", tooltip, parent)
        self._action = MechanicalAction(mechanical_action)
        self._on_text, self._off_text = on_text, off_text
        self._value = bool(value)
        self._held = False
        self._read_since_press = False
        self._button = _StateButton(self)
        self._button.setObjectName(f"{label}.button")
        self._button.setProperty("role", "boolean")
        self._button.setCheckable(True)
        self._button.setFocusPolicy(Qt.FocusPolicy.StrongFocus)
        self._button.pressed.connect(self._on_pressed)
        self._button.released.connect(self._on_released)
        self._set_body(self._button)
        self._show()

    @property
    def mechanical_action(self) -> MechanicalAction:
        return self._action

    def set_mechanical_action(self, action: MechanicalAction | str) -> None:
        self._action = MechanicalAction(action)

    def value(self) -> bool:
        """The current value, without the side effect of a diagram read (see :meth:`read`)."""
        return self._value

    def setValue(self, value: bool) -> None:
        value = bool(value)
        if value != self._value:
            self._value = value
            self._show()
            self.valueChanged.emit(value)

    def read(self) -> bool:
        """The value as the block diagram reads it: a latched True resets after this read."""
        value = self._value
        self._read_since_press = True
        if self._action.latches and value and not (self._action is MechanicalAction.LATCH_UNTIL_RELEASED and self._held):
            self.setValue(False)
        return value

    def button(self) -> QPushButton:
        return self._button

    def _on_pressed(self) -> None:
        self._held = True
        self._read_since_press = False
        action = self._action
        if action is MechanicalAction.SWITCH_WHEN_PRESSED:
            self.setValue(not self._value)
        elif action in (MechanicalAction.SWITCH_UNTIL_RELEASED, MechanicalAction.LATCH_WHEN_PRESSED,
                        MechanicalAction.LATCH_UNTIL_RELEASED):
            self.setValue(not self._value if action is MechanicalAction.SWITCH_UNTIL_RELEASED else True)

    def _on_released(self) -> None:
        self._held = False
        action = self._action
        if action is MechanicalAction.SWITCH_WHEN_RELEASED:
            self.setValue(not self._value)
        elif action is MechanicalAction.SWITCH_UNTIL_RELEASED:
            self.setValue(not self._value)
        elif action is MechanicalAction.LATCH_WHEN_RELEASED:
            self.setValue(True)
        elif action is MechanicalAction.LATCH_UNTIL_RELEASED and self._read_since_press:
            self.setValue(False)
        self._show()  # Qt may have repainted the button up; show the value, not the mouse

    def _show(self) -> None:
        self._button.setChecked(self._value)
        self._button.setText(self._on_text if self._value else self._off_text)
        self._button.setProperty("on", "true" if self._value else "false")
        refresh_style(self._button)


class ToggleButton(BooleanControl):
    """An ON/OFF switch: Switch When Pressed, as LabVIEW's push and toggle switches default."""

    def __init__(self, label: str, value: bool = False, on_text: str = "ON", off_text: str = "OFF",
                 mechanical_action: MechanicalAction | str = MechanicalAction.SWITCH_WHEN_PRESSED,
                 tooltip: str = "", parent: QWidget | None = None) -> None:
        super().__init__(label, value, mechanical_action, on_text, off_text, tooltip, parent)


class PushButton(BooleanControl):
    """A momentary button (OK, STOP): Latch When Released, as LabVIEW's OK and Stop buttons."""

    def __init__(self, label: str, text: str | None = None,
                 mechanical_action: MechanicalAction | str = MechanicalAction.LATCH_WHEN_RELEASED,
                 tooltip: str = "", parent: QWidget | None = None) -> None:
        caption = label.upper() if text is None else text
        super().__init__(label, False, mechanical_action, caption, caption, tooltip, parent)


class _Lamp(QWidget):
    def __init__(self, owner: "LED") -> None:
        super().__init__(owner)
        self._owner = owner
        self.setFixedSize(QSize(22, 22))

    def paintEvent(self, event: QPaintEvent) -> None:
        painter = QPainter(self)
        painter.setRenderHint(QPainter.RenderHint.Antialiasing)
        colour = QColor(self._owner.on_colour if self._owner.value() else self._owner.off_colour)
        rect = QRectF(2, 2, self.width() - 4, self.height() - 4)
        glow = QRadialGradient(rect.center().x() - 3, rect.center().y() - 3, rect.width() / 1.5)
        glow.setColorAt(0.0, colour.lighter(170))
        glow.setColorAt(1.0, colour)
        painter.setBrush(glow)
        painter.setPen(QPen(QColor("#404040"), 1.5))
        painter.drawEllipse(rect)
        painter.end()


class LED(LabelledWidget):
    """LabVIEW's round LED Boolean indicator: bright green when True, dark green when False."""

    def __init__(self, label: str, value: bool = False, on_colour: str = LED_ON, off_colour: str = LED_OFF,
                 tooltip: str = "", parent: QWidget | None = None) -> None:
        super().__init__(label, "", tooltip, parent)
        self.on_colour, self.off_colour = on_colour, off_colour
        self._value = bool(value)
        self._lamp = _Lamp(self)
        self._lamp.setObjectName(f"{label}.lamp")
        self._set_body(self._lamp)
        self.setFocusPolicy(Qt.FocusPolicy.NoFocus)

    def value(self) -> bool:
        return self._value

    def setValue(self, value: bool) -> None:
        self._value = bool(value)
        self._lamp.update()
