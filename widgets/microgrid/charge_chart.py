"""The charge over time: bank voltage, charging current, PV power and state of charge, in hours.

Four stacked waveform charts (each with the charts' right-click menu: export CSV, PNG, ...)
sharing one time axis in hours, since a charge takes hours; the window's speed factor decides
how fast that time runs.
"""
from __future__ import annotations

import numpy as np
from PySide6.QtWidgets import QVBoxLayout, QWidget

from labpanel.widgets.charts import WaveformChart

# (trace, unit, fixed y range): the ranges are the rig's, so a reading is read off at a glance.
QUANTITIES = (
    ("Bank voltage", "V", (260.0, 370.0)),
    ("Charging current", "A", (0.0, 11.0)),
    ("PV power", "W", (0.0, 1100.0)),
    ("State of charge", "%", (0.0, 100.0)),
)
HISTORY = 200_000  # samples kept: a ten-hour charge at one sample per 0.2 simulated seconds


class ChargeChart(QWidget):
    def __init__(self, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setObjectName("charge chart")
        layout = QVBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        layout.setSpacing(0)
        self.charts: dict[str, WaveformChart] = {}
        for name, unit, limits in QUANTITIES:
            chart = WaveformChart(self, label=name, traces=[name], units={"t": "h", name: unit},
                                  history_length=HISTORY, autoscale_x=True, autoscale_y=False, y_range=limits,
                                  x_label="Time", y_label=unit)
            chart.plot_widget.setMinimumHeight(70)
            self.charts[name] = chart
            layout.addWidget(chart)

    def append(self, t_hours: np.ndarray, values: dict[str, np.ndarray]) -> None:
        """New samples: ``values`` maps each quantity's name to an array as long as ``t_hours``."""
        for name, chart in self.charts.items():
            chart.append(t_hours, np.asarray(values[name], dtype=float)[:, None])

    def clear(self) -> None:
        for chart in self.charts.values():
            chart.clear()

    def data(self, name: str) -> tuple[np.ndarray, np.ndarray]:
        t, ys = self.charts[name].data()
        return t, ys[:, 0]
