"""The instructor's page: the sky and the bank the student's bench starts from.

Irradiance and ambient temperature set the PV array (the cell temperature follows by NOCT), the
starting state of charge sets the bank; presets give the spec's conditions (STC, rooftop noon).
Values change nothing until Apply, so a half-typed number never reaches the bench.
"""
from __future__ import annotations

from PySide6.QtCore import Signal
from PySide6.QtWidgets import (QCheckBox, QComboBox, QDoubleSpinBox, QFormLayout, QGroupBox, QPushButton,
                               QWidget)

from labpanel.widgets.style import apply_panel_style

# (shown, bench preset name or None, irradiance W/m², ambient °C). The bench's presets fix what the
# cell temperature is (STC: cells at 25 °C); the others set the sky and the NOCT rule gives the cells'.
PRESETS = (
    ("STC (1000 W/m², cells at 25 °C)", "STC", 1000.0, 25.0),
    ("Rooftop noon (800 W/m², 30 °C air)", "rooftop noon", 800.0, 30.0),
    ("Cloudy (400 W/m², 25 °C air)", None, 400.0, 25.0),
)


class InstructorSettings(QGroupBox):
    # {"preset": bench preset or None, "irradiance": W/m², "ambient_C": °C, "soc": 0..1, "furling": bool,
    #  "charger_limits": bool, "shaded_panel": 1..5 or None, "shade_irradiance": W/m²,
    #  "cell_C": °C or None (cells by NOCT)}
    applied = Signal(dict)

    def __init__(self, panel_count: int = 5, parent: QWidget | None = None) -> None:
        super().__init__("Instructor settings", parent)
        self.setObjectName("instructor settings")
        apply_panel_style(self)
        self.preset = QComboBox()
        self.preset.setObjectName("Preset")
        self.preset.addItem("(custom)")
        for name, _preset, _g, _t in PRESETS:
            self.preset.addItem(name)
        self.irradiance = self._spin("Irradiance", 0.0, 1200.0, 1000.0, 50.0, " W/m²", 0, sky=True)
        self.ambient = self._spin("Ambient temperature", -20.0, 50.0, 25.0, 1.0, " °C", 1, sky=True)
        self.fix_cells = QCheckBox("Fix the cells' temperature")
        self.fix_cells.setObjectName("Fix cell temperature")
        self.fix_cells.setToolTip("Instead of the NOCT rule (ambient + 31 K at 1000 W/m²): a cold, bright "
                                  "morning below -4.4 °C lifts five panels' open-circuit voltage over 600 V")
        self.cell_temp = self._spin("Cell temperature", -40.0, 80.0, 25.0, 1.0, " °C", 1, sky=True)
        self.soc = self._spin("Starting state of charge", 0.0, 100.0, 50.0, 5.0, " %", 1)
        self.shade_panel = QComboBox()
        self.shade_panel.setObjectName("Shaded panel")
        self.shade_panel.addItem("none")
        for k in range(1, panel_count + 1):
            self.shade_panel.addItem(f"Panel {k}")
        self.shade_panel.setToolTip("One panel under a cloud or a tree: its own irradiance (mismatch; "
                                    "its bypass diode makes a second hump on the P-V curve)")
        self.shade = self._spin("Shaded panel's irradiance", 0.0, 1200.0, 200.0, 50.0, " W/m²", 0)
        self.furling = QCheckBox("Furl the wind turbine above 13 m/s")
        self.furling.setObjectName("Furling")
        self.fix_cells.toggled.connect(lambda _on: self.preset.setCurrentIndex(0) if not self._presetting else None)
        # A value that does not apply is greyed out: the cells' temperature unless fixed, the shade unless a panel is.
        self.cell_temp.setEnabled(False)
        self.shade.setEnabled(False)
        self.fix_cells.toggled.connect(self.cell_temp.setEnabled)
        self.shade_panel.currentIndexChanged.connect(lambda k: self.shade.setEnabled(k > 0))
        self.limits = QCheckBox("Charger's current and voltage limits (on in the rig)")
        self.limits.setObjectName("Charger limits")
        self.limits.setChecked(True)
        self.apply_button = QPushButton("Apply")
        self.apply_button.setObjectName("Apply settings")
        self.apply_button.setToolTip("Set the sky and reset the bank to the starting state of charge")
        self.preset.currentIndexChanged.connect(self._preset_chosen)
        self.apply_button.clicked.connect(lambda: self.applied.emit(self.values()))
        form = QFormLayout(self)
        form.addRow("Preset", self.preset)
        form.addRow("Irradiance", self.irradiance)
        form.addRow("Ambient temperature", self.ambient)
        form.addRow(self.fix_cells, self.cell_temp)
        form.addRow("Starting state of charge", self.soc)
        form.addRow("Shaded panel", self.shade_panel)
        form.addRow("Shaded panel's irradiance", self.shade)
        form.addRow(self.furling)
        form.addRow(self.limits)
        form.addRow(self.apply_button)

    def _spin(self, name: str, lo: float, hi: float, value: float, step: float, suffix: str,
              decimals: int, sky: bool = False) -> QDoubleSpinBox:
        spin = QDoubleSpinBox()
        spin.setObjectName(name)
        spin.setRange(lo, hi)  # the bench refuses what is outside; the box cannot even hold it
        spin.setDecimals(decimals)
        spin.setSingleStep(step)
        spin.setSuffix(suffix)
        spin.setValue(value)
        spin.setToolTip(f"{name}: {lo:g} to {hi:g}{suffix}")
        if sky:  # typing another sky leaves the preset; the bank's charge or a shade does not
            spin.valueChanged.connect(lambda _v: self.preset.setCurrentIndex(0) if not self._presetting else None)
        return spin

    _presetting = False

    def _preset_chosen(self, index: int) -> None:
        if index <= 0:
            return
        _name, _preset, irradiance, ambient = PRESETS[index - 1]
        self._presetting = True
        try:
            self.irradiance.setValue(irradiance)
            self.ambient.setValue(ambient)
        finally:
            self._presetting = False

    def values(self) -> dict:
        index = self.preset.currentIndex()
        return {"preset": PRESETS[index - 1][1] if index > 0 else None,
                "irradiance": self.irradiance.value(), "ambient_C": self.ambient.value(),
                "cell_C": self.cell_temp.value() if self.fix_cells.isChecked() else None,
                "soc": self.soc.value() / 100.0, "furling": self.furling.isChecked(),
                "charger_limits": self.limits.isChecked(),
                "shaded_panel": self.shade_panel.currentIndex() or None, "shade_irradiance": self.shade.value()}

    def show_values(self, irradiance: float, ambient_C: float, soc: float, furling: bool,  # noqa: N803
                    charger_limits: bool = True) -> None:
        self._presetting = True
        try:
            self.irradiance.setValue(irradiance)
            self.ambient.setValue(ambient_C)
            self.soc.setValue(100.0 * soc)
            self.furling.setChecked(furling)
            self.limits.setChecked(charger_limits)
        finally:
            self._presetting = False
