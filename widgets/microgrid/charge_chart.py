"""The charge over time: bank voltage, charging current, PV power and state of charge, in hours.

Four waveform charts in a 2 x 2 grid (each with the charts' right-click menu: export CSV, PNG,
...), all on one time axis in hours, since a charge takes hours; the window's speed factor decides
how fast that time runs.
"""
from __future__ import annotations

import numpy as np
from PySide6.QtWidgets import QGridLayout, QWidget

from labpanel.widgets.charts import WaveformChart
from labpanel.widgets.microgrid.pv_curves import nice_ceiling

# (trace, unit, fixed y range, axis symbol): the ranges are the rig's, so a reading is read off at a glance.
QUANTITIES = (
    ("Bank voltage", "V", (260.0, 370.0), "V_bat"),
    ("Charging current", "A", (0.0, 11.0), "I"),
    ("PV power", "W", (0.0, 1100.0), "P"),
    ("State of charge", "%", (0.0, 100.0), "SOC"),
)
HISTORY = 200_000  # samples kept: a ten-hour charge at one sample per 0.2 simulated seconds


class ChargeChart(QWidget):
    def __init__(self, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setObjectName("charge chart")
        layout = QGridLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        layout.setSpacing(2)
        self.charts: dict[str, WaveformChart] = {}
        for k, (name, unit, limits, symbol) in enumerate(QUANTITIES):
            chart = WaveformChart(self, label=name, traces=[name], units={"t": "h", name: unit},
                                  history_length=HISTORY, autoscale_x=False, x_range=(0.0, 1.0),
                                  autoscale_y=False, y_range=limits, x_label="Time", y_label=symbol)
            self.charts[name] = chart
            layout.addWidget(chart, k // 2, k % 2)
        self._hours_shown = 1.0

    def append(self, t_hours: np.ndarray, values: dict[str, np.ndarray]) -> None:
        """New samples: ``values`` maps each quantity's name to an array as long as ``t_hours``."""
        t_hours = np.asarray(t_hours, dtype=float)
        if t_hours.size and t_hours[-1] > self._hours_shown:
            # The whole charge on the page, to a round number of hours (strip charts would scroll it away).
            self._hours_shown = nice_ceiling(t_hours[-1])
            for chart in self.charts.values():
                chart.apply_config({"x_range": (0.0, self._hours_shown)})
        for name, chart in self.charts.items():
            chart.append(t_hours, np.asarray(values[name], dtype=float)[:, None])

    def clear(self) -> None:
        self._hours_shown = 1.0
        for chart in self.charts.values():
            chart.clear()
            chart.apply_config({"x_range": (0.0, 1.0)})

    def data(self, name: str) -> tuple[np.ndarray, np.ndarray]:
        t, ys = self.charts[name].data()
        return t, ys[:, 0]
