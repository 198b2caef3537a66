"""The wind chain: the wind simulator's knob, the turbine's rotor and the power at each stage.

Wind simulator → rotor (Cp(λ)) → PMSG → diode rectifier → boost converter → W+/W- on the wiring
panel, which the student patches across the charger input (in parallel with the array).
The Cp-λ curve carries the rotor's operating point, so the student sees the boost's MPPT hold
the tip-speed ratio at the top of the curve (and fall off it below 6.7 m/s, where the boost's
duty is at its limit; spec G20).
"""
from __future__ import annotations

import numpy as np
import pyqtgraph as pg
from PySide6.QtCore import Signal
from PySide6.QtWidgets import QGridLayout, QGroupBox, QWidget

from labpanel.widgets.charts import XYGraph
from labpanel.widgets.microgrid.fronts import show_value
from labpanel.widgets.panel import KnobControl, NumericIndicator
from labpanel.widgets.style import apply_panel_style

WIND_MAX = 14.0  # the wind simulator's knob, m/s (spec 5.3)


class WindPanel(QGroupBox):
    windSpeedChanged = Signal(float)  # noqa: N815 (Qt signal naming)

    def __init__(self, parent: QWidget | None = None) -> None:
        super().__init__("Wind simulator and turbine (1 kW, 24 V L-L PMSG)", parent)
        self.setObjectName("wind panel")
        apply_panel_style(self)
        self.knob = KnobControl("Wind speed", 0.0, "m/s", 0.0, WIND_MAX, 0.1,
                                tooltip="The wind simulator's fan speed")
        self.rotor = NumericIndicator("Rotor speed", 0.0, "rpm", digits=4)
        self.tsr = NumericIndicator("Tip-speed ratio", 0.0, "", digits=3)
        self.cp = NumericIndicator("Cp", 0.0, "", digits=3)
        self.p_aero = NumericIndicator("Rotor power", 0.0, "W", digits=4)
        self.v_dc = NumericIndicator("Rectifier DC voltage", 0.0, "V", digits=3)
        self.i_dc = NumericIndicator("Rectifier DC current", 0.0, "A", digits=3)
        self.p_dc = NumericIndicator("Wind DC power", 0.0, "W", digits=4)
        self.cp_graph = XYGraph(self, label="Cp(λ) of the rotor", traces=["Cp"], x_label="Tip-speed ratio λ",
                                y_label="Cp", autoscale_x=False, autoscale_y=False, x_range=(0.0, 14.0),
                                y_range=(0.0, 0.55))
        self.cp_graph.plot_widget.setMinimumSize(200, 140)
        self.cp_marker = pg.ScatterPlotItem(size=13, symbol="o", brush=pg.mkBrush("#00ff00"),
                                            pen=pg.mkPen("#ffffff", width=1.5))
        self.cp_marker.setZValue(10)
        self.cp_marker.setData([0.0], [0.0])  # moved with setPos, as the PV curves' markers
        self.cp_graph.plot_item.addItem(self.cp_marker, ignoreBounds=True)
        self.knob.valueChanged.connect(self.windSpeedChanged)
        grid = QGridLayout(self)
        grid.addWidget(self.knob, 0, 0, 4, 1)
        for k, indicator in enumerate((self.rotor, self.tsr, self.cp, self.p_aero)):
            grid.addWidget(indicator, k, 1)
        for k, indicator in enumerate((self.v_dc, self.i_dc, self.p_dc)):
            grid.addWidget(indicator, k, 2)
        grid.addWidget(self.cp_graph, 0, 3, 4, 1)
        grid.setColumnStretch(3, 1)

    def set_cp_curve(self, tsr: np.ndarray, cp: np.ndarray) -> None:
        self.cp_graph.set_data(np.asarray(tsr, float), np.asarray(cp, float))

    def show_readings(self, rotor_rpm: float, tip_speed_ratio: float, cp: float, p_aero_W: float,  # noqa: N803
                      v_dc: float, i_dc: float, p_dc_W: float) -> None:  # noqa: N803
        show_value(self.rotor, round(rotor_rpm))
        show_value(self.tsr, round(tip_speed_ratio, 2))
        show_value(self.cp, round(cp, 3))
        show_value(self.p_aero, round(p_aero_W))
        show_value(self.v_dc, round(v_dc, 1))
        show_value(self.i_dc, round(i_dc, 2))
        show_value(self.p_dc, round(p_dc_W))
        if (self.cp_marker.pos().x(), self.cp_marker.pos().y()) != (tip_speed_ratio, cp):
            self.cp_marker.setPos(tip_speed_ratio, cp)
