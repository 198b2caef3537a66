"""The patched array's I-V and P-V curves with the maximum power point and the operating point.

The curves are redrawn only when the array changes (patching, irradiance, temperature); a duty
step moves two markers, which is all a key repeat costs. The operating point is a filled circle,
the maximum power point a star with its reading, so the student sees the point climb to the top
of the P-V curve as the duty rises.
"""
from __future__ import annotations

import numpy as np
import pyqtgraph as pg
from PySide6.QtWidgets import QHBoxLayout, QWidget

from labpanel.widgets.charts import XYGraph

OPERATING_COLOUR = "#00ff00"
MPP_COLOUR = "#ffff00"


def nice_ceiling(value: float) -> float:
    """The next 1, 2, 2.5 or 5 x 10^k at or above ``value`` (1 for nothing to show)."""
    if not value > 0:
        return 1.0
    scale = 10.0 ** np.floor(np.log10(value))
    for step in (1.0, 2.0, 2.5, 5.0, 10.0):
        if value <= step * scale * (1 + 1e-9):
            return float(step * scale)
    return float(10 * scale)


class _CurveGraph(XYGraph):
    """One XY graph with an MPP star and an operating-point circle over its curve."""

    def __init__(self, label: str, y_label: str, y_unit: str, parent: QWidget | None = None) -> None:
        super().__init__(parent, label=label, traces=[y_label], x_label="Array voltage", y_label=y_label,
                         units={"t": "V", y_label: y_unit}, autoscale_x=False, autoscale_y=False,
                         x_range=(0.0, 500.0), y_range=(0.0, 3.0))
        self.mpp_marker = pg.ScatterPlotItem(size=20, symbol="star", brush=pg.mkBrush(MPP_COLOUR),
                                             pen=pg.mkPen("#000000"))
        self.operating_marker = pg.ScatterPlotItem(size=11, symbol="o", brush=pg.mkBrush(OPERATING_COLOUR),
                                                   pen=pg.mkPen("#ffffff", width=1.5))
        shade = pg.mkBrush(0, 0, 0, 200)  # the reading stays legible where it crosses the curve
        self.mpp_text = pg.TextItem(color=MPP_COLOUR, anchor=(0.5, 1.3), fill=shade)
        self.operating_text = pg.TextItem(color=OPERATING_COLOUR, anchor=(1.05, -0.6), fill=shade)
        # The star over the circle: at the maximum the student still sees which point is the target.
        for z, item in enumerate((self.operating_marker, self.mpp_marker, self.mpp_text, self.operating_text)):
            item.setZValue(10 + z)
            self.plot_item.addItem(item, ignoreBounds=True)

        for marker in (self.mpp_marker, self.operating_marker):
            marker.setData([0.0], [0.0])  # one point at the item's origin; moving the item moves the point
            marker.setVisible(False)

    @staticmethod
    def mark(marker: pg.ScatterPlotItem, x: float | None, y: float | None) -> None:
        """Put the marker's point at (x, y) in data units, or hide it. Moving the item, not re-setting
        its data, is what keeps a held duty key cheap: no new point, no new bounding box."""
        if x is None or y is None:
            marker.setVisible(False)
            return
        marker.setPos(float(x), float(y))
        marker.setVisible(True)

    @staticmethod
    def marked(marker: pg.ScatterPlotItem) -> tuple[float, float] | None:
        return (marker.pos().x(), marker.pos().y()) if marker.isVisible() else None


class PVCurves(QWidget):
    """I-V beside P-V of the array on the charger's input, with both markers on each."""

    def __init__(self, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setObjectName("PV curves")
        self.iv = _CurveGraph("I-V curve of the patched array", "Array current", "A", self)
        self.pv = _CurveGraph("P-V curve of the patched array", "Array power", "W", self)
        layout = QHBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        layout.addWidget(self.iv)
        layout.addWidget(self.pv)
        self._mpp: tuple[float, float] | None = None
        self._operating: tuple[float, float] | None = None

    def set_curve(self, voltage: np.ndarray, current: np.ndarray, mpp: tuple[float, float] | None) -> None:
        """The array's I(V) (an empty array for no array) and its maximum power point (V, I)."""
        voltage = np.asarray(voltage, dtype=float)
        current = np.asarray(current, dtype=float)
        power = voltage * current
        if voltage.size:
            # Round ranges a little past Voc, Isc and Pmax, so the curve fills the plot.
            self.iv.apply_config({"x_range": (0.0, nice_ceiling(voltage.max() * 1.05)),
                                  "y_range": (0.0, nice_ceiling(current.max() * 1.1))})
            self.pv.apply_config({"x_range": (0.0, nice_ceiling(voltage.max() * 1.05)),
                                  "y_range": (0.0, nice_ceiling(power.max() * 1.15))})
        self.iv.set_data(voltage, current)
        self.pv.set_data(voltage, power)
        self._mpp = mpp
        if mpp is None:
            for graph in (self.iv, self.pv):
                graph.mark(graph.mpp_marker, None, None)
                graph.mpp_text.setText("")
            return
        v, i = mpp
        self.iv.mark(self.iv.mpp_marker, v, i)
        self.pv.mark(self.pv.mpp_marker, v, v * i)
        self.pv.mpp_text.setText(f"MPP {v:.0f} V, {v * i:.0f} W")
        self.pv.mpp_text.setPos(v, v * i)

    def set_operating_point(self, voltage: float | None, current: float | None) -> None:
        """Where the charger holds the array now; None hides the circle (nothing patched)."""
        if voltage is None or current is None:
            self._operating = None
            self.iv.mark(self.iv.operating_marker, None, None)
            self.pv.mark(self.pv.operating_marker, None, None)
            self.pv.operating_text.setText("")
            return
        if self._operating == (float(voltage), float(current)):
            return
        self._operating = (float(voltage), float(current))
        self.iv.mark(self.iv.operating_marker, voltage, current)
        self.pv.mark(self.pv.operating_marker, voltage, voltage * current)
        self.pv.operating_text.setText(f"now {voltage:.0f} V, {current:.2f} A, {voltage * current:.0f} W")
        self.pv.operating_text.setPos(voltage, voltage * current)

    def operating_point(self) -> tuple[float, float] | None:
        return self._operating

    def mpp(self) -> tuple[float, float] | None:
        return self._mpp
