"""The battery charger's front and the battery bank's meter, drawn as the rig's panels are.

Both are views: the charger front says what the student pressed (signals) and shows what the
bench reports (``show_*`` methods); it keeps no state of its own beyond what it was last told.
Holding Duty up or Duty down repeats the press, ten a second after half a second, as the rig's
keys do (spec G14).
"""
from __future__ import annotations

from PySide6.QtCore import Qt, Signal
from PySide6.QtWidgets import (QGridLayout, QGroupBox, QHBoxLayout, QLabel, QProgressBar, QPushButton, QVBoxLayout,
                               QWidget)

from labpanel.widgets.panel import LED, NumericIndicator, ToggleButton
from labpanel.widgets.style import apply_panel_style, refresh_style

REPEAT_DELAY_MS = 500
REPEAT_INTERVAL_MS = 100
PROTECTION_ON = "#ff3020"
PROTECTION_OFF = "#4a0b0b"

MCB_STYLE = """
QPushButton[role="mcb"] { min-width: 64px; min-height: 44px; border: 2px outset #f0f0f0; border-radius: 3px;
                          background: #e8e8e8; font-weight: bold; }
QPushButton[role="mcb"][state="on"] { background: #40a040; color: white; border-style: inset; }
QPushButton[role="mcb"][state="tripped"] { background: #f0c020; color: black; }
"""


def show_value(indicator: NumericIndicator, value: float) -> None:
    """Set an indicator only when its reading changes: an unchanged display is not repainted."""
    if indicator.value() != value:
        indicator.setValue(value)


class BreakerHandle(QPushButton):
    """A DC MCB's handle: ON, OFF, or TRIPPED (sitting between the two, as a trip-free breaker does).

    A click asks to move it (``switchRequested(True)`` to close, ``False`` to open); a tripped
    handle asks to go to OFF first, as a student resets a real one."""

    switchRequested = Signal(bool)  # noqa: N815 (Qt signal naming)

    def __init__(self, name: str, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setObjectName(name)
        self.setProperty("role", "mcb")
        self.setStyleSheet(MCB_STYLE)
        self._state = "off"
        self.clicked.connect(lambda: self.switchRequested.emit(self._state == "off"))
        self.show_state("off")

    def state(self) -> str:
        return self._state

    def show_state(self, state: str) -> None:
        if state not in ("on", "off", "tripped"):
            raise ValueError(f"an MCB is on, off or tripped, not {state!r}")
        if state == self._state and self.text():
            return  # shown already: restyling each frame would cost a stylesheet pass
        self._state = state
        self.setText({"on": "I  ON", "off": "O  OFF", "tripped": "TRIPPED"}[state])
        self.setToolTip({"on": "Closed: click to switch it off",
                         "off": "Open: click to switch it on",
                         "tripped": "Tripped: click to push the handle to OFF, then click again for ON"}[state])
        self.setProperty("state", state)
        refresh_style(self)


class ChargerFront(QGroupBox):
    """The hybrid power controller (battery charger) with its dsPIC PWM generator."""

    powerToggled = Signal(bool)  # noqa: N815 (Qt signal naming)
    resetPressed = Signal()  # noqa: N815
    mcbRequested = Signal(bool)  # noqa: N815
    pwmToggled = Signal(bool)  # noqa: N815
    mpptToggled = Signal(bool)  # noqa: N815
    dutyStepped = Signal(int)  # noqa: N815: +1 per Duty up press, -1 per Duty down press

    def __init__(self, parent: QWidget | None = None) -> None:
        super().__init__("Battery charger (hybrid power controller)", parent)
        self.setObjectName("charger front")
        apply_panel_style(self)
        self.power = ToggleButton("Charger power", tooltip="The charger's mains switch (step 3: switch on)")
        self.protection = LED("Protection", on_colour=PROTECTION_ON, off_colour=PROTECTION_OFF,
                              tooltip="Lit when a protection circuit has tripped; press Reset")
        self.reset = QPushButton("Reset")
        self.reset.setObjectName("Reset protection")
        self.reset.setToolTip("Reset the protection circuit (it stays tripped while the fault is still there)")
        self.protection_reason = QLabel("")
        self.protection_reason.setObjectName("protection reason")
        self.protection_reason.setWordWrap(True)
        self.mcb = BreakerHandle("Charger MCB")
        self.pwm = ToggleButton("PWM generator", tooltip="The dsPIC PWM generator (step 4: switch on)")
        self.mppt = ToggleButton("MPPT", on_text="AUTO", off_text="MANUAL",
                                 tooltip="AUTO: perturb and observe moves the duty by itself; MANUAL: the Duty keys")
        self.duty = NumericIndicator("Duty ratio", 0.0, "%", digits=3)
        self.duty_up = self._key("Duty up", "▲ Duty", +1, "Ctrl+Up")
        self.duty_down = self._key("Duty down", "▼ Duty", -1, "Ctrl+Down")
        self.dc_rail = NumericIndicator("DC rail voltage", 0.0, "V", digits=4,
                                        tooltip="The charger's input bus: the array's voltage (spec G18)")
        self.ammeter = NumericIndicator("Charging current", 0.0, "A", digits=3,
                                        tooltip="The ammeter in the lead from the charger to the battery bank")
        self.power.valueChanged.connect(self.powerToggled)
        self.pwm.valueChanged.connect(self.pwmToggled)
        self.mppt.valueChanged.connect(self.mpptToggled)
        self.reset.clicked.connect(self.resetPressed)
        self.mcb.switchRequested.connect(self.mcbRequested)

        grid = QGridLayout(self)
        grid.addWidget(self.power, 0, 0)
        protection = QHBoxLayout()
        protection.addWidget(self.protection)
        protection.addWidget(self.reset, 0, Qt.AlignmentFlag.AlignBottom)
        grid.addLayout(protection, 0, 1)
        mcb_box = QVBoxLayout()
        mcb_box.addWidget(QLabel("Charger MCB"))
        mcb_box.addWidget(self.mcb)
        grid.addLayout(mcb_box, 0, 2)
        grid.addWidget(self.protection_reason, 1, 0, 1, 3)
        grid.addWidget(self.pwm, 2, 0)
        grid.addWidget(self.mppt, 2, 1)
        keys = QHBoxLayout()
        keys.addWidget(self.duty_down)
        keys.addWidget(self.duty_up)
        grid.addWidget(self.duty, 3, 0)
        grid.addLayout(keys, 3, 1, 1, 2)
        grid.addWidget(self.dc_rail, 4, 0)
        grid.addWidget(self.ammeter, 4, 1)

    def _key(self, name: str, text: str, step: int, shortcut: str) -> QPushButton:
        key = QPushButton(text)
        key.setObjectName(name)
        key.setAutoRepeat(True)
        key.setAutoRepeatDelay(REPEAT_DELAY_MS)
        key.setAutoRepeatInterval(REPEAT_INTERVAL_MS)
        key.setShortcut(shortcut)  # held down, the keyboard's own repeat presses it again
        key.setToolTip(f"{name} by 1 % (hold to repeat; {shortcut})")
        key.clicked.connect(lambda: self.dutyStepped.emit(step))
        return key

    # -- what the bench reports --------------------------------------------------------------------
    def show_switches(self, power: bool, pwm: bool, mppt: bool) -> None:
        for toggle, value in ((self.power, power), (self.pwm, pwm), (self.mppt, mppt)):
            toggle.blockSignals(True)  # showing the bench's state is not a student's press
            toggle.setValue(value)
            toggle.blockSignals(False)

    def show_protection(self, tripped: bool, reason: str = "") -> None:
        if self.protection.value() != tripped:
            self.protection.setValue(tripped)
        text = f"Protection: {reason}" if tripped and reason else ""
        if self.protection_reason.text() != text:
            self.protection_reason.setText(text)

    def show_readings(self, duty: float, dc_rail_V: float, current_A: float) -> None:  # noqa: N803 (units)
        show_value(self.duty, round(100 * duty, 1))
        show_value(self.dc_rail, round(dc_rail_V, 1))
        show_value(self.ammeter, round(current_A, 2))


class BatteryFront(QGroupBox):
    """The battery bank's meter: voltage, current (+ = charging), state of charge, charging stage,
    and its rating plate (procedure step 1: "Check the voltage rating")."""

    ratingShown = Signal()  # noqa: N815 (Qt signal naming)

    def __init__(self, parent: QWidget | None = None) -> None:
        super().__init__("Battery bank 300 V, 42 Ah (25 × 12 V)", parent)
        self.setObjectName("battery front")
        apply_panel_style(self)
        self.voltage = NumericIndicator("Bank voltage", 0.0, "V", digits=4)
        self.current = NumericIndicator("Bank current", 0.0, "A", digits=3,
                                        tooltip="Into the bank: positive while it takes charge")
        self.soc = NumericIndicator("State of charge", 0.0, "%", digits=3)
        self.soc_bar = QProgressBar()
        self.soc_bar.setObjectName("State of charge bar")
        self.soc_bar.setRange(0, 1000)
        self.soc_bar.setTextVisible(False)
        self.stage = QLabel("")
        self.stage.setObjectName("charging stage")
        self.disconnect = LED("Low-voltage disconnect", on_colour=PROTECTION_ON, off_colour=PROTECTION_OFF)
        self.rating_button = QPushButton("Rating plate")
        self.rating_button.setObjectName("Rating plate")
        self.rating_button.setToolTip("Read the bank's rating plate")
        self.rating = QLabel("")
        self.rating.setObjectName("rating plate")
        self.rating.setWordWrap(True)
        self.rating_button.clicked.connect(self._show_rating)
        layout = QGridLayout(self)
        layout.addWidget(self.voltage, 0, 0)
        layout.addWidget(self.current, 0, 1)
        layout.addWidget(self.soc, 0, 2)
        layout.addWidget(self.soc_bar, 1, 0, 1, 3)
        layout.addWidget(self.stage, 2, 0, 1, 2)
        layout.addWidget(self.disconnect, 2, 2)
        layout.addWidget(self.rating_button, 3, 0)
        layout.addWidget(self.rating, 3, 1, 1, 2)

    _rating_text = ""

    def set_rating(self, nameplate: str) -> None:
        """What the rating plate says (the bench's nameplate), shown when the student reads it."""
        self._rating_text = nameplate

    def _show_rating(self) -> None:
        self.rating.setText(f"Rating plate: <b>{self._rating_text}</b>")
        self.ratingShown.emit()

    def show_readings(self, voltage_V: float, current_A: float, soc: float, stage: str = "",  # noqa: N803
                      disconnected: bool = False) -> None:
        show_value(self.voltage, round(voltage_V, 1))
        show_value(self.current, round(current_A, 2))
        show_value(self.soc, round(100 * soc, 1))
        self.soc_bar.setValue(int(round(1000 * min(max(soc, 0.0), 1.0))))
        stage_text = f"Charging stage: {stage}" if stage else ""
        if self.stage.text() != stage_text:
            self.stage.setText(stage_text)
        if self.disconnect.value() != disconnected:
            self.disconnect.setValue(disconnected)


class DCBusPanel(QGroupBox):
    """The 300 V DC bus: five 100 W resistive loads (rated at 300 V) and what they take."""

    loadToggled = Signal(int, bool)  # noqa: N815 (Qt signal naming): switch index 0-4, on

    def __init__(self, switches: int = 5, parent: QWidget | None = None) -> None:
        super().__init__("300 V DC bus: DC loads", parent)
        self.setObjectName("DC bus")
        apply_panel_style(self)
        self.switches = []
        outer = QVBoxLayout(self)
        layout = QHBoxLayout()
        outer.addLayout(layout)
        outer.addStretch(1)
        for k in range(switches):
            toggle = ToggleButton(f"DC load {k + 1}", tooltip="A 100 W resistive load (at 300 V) on the DC bus")
            toggle.valueChanged.connect(lambda on, k=k: self.loadToggled.emit(k, on))
            self.switches.append(toggle)
            layout.addWidget(toggle)
        self.power = NumericIndicator("DC load power", 0.0, "W", digits=4)
        layout.addWidget(self.power)

    def show_readings(self, switches: list[bool], load_W: float, bus_V: float,  # noqa: N803
                      disconnected: bool) -> None:
        for toggle, on in zip(self.switches, switches):
            toggle.blockSignals(True)
            toggle.setValue(on)
            toggle.blockSignals(False)
        show_value(self.power, round(load_W))
        self.setTitle(f"300 V DC bus at {bus_V:.0f} V: DC loads" + (" (disconnected: bank low)" if disconnected else ""))
