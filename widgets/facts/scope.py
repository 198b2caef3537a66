"""The bench oscilloscope: three-phase voltages and currents at both ends, drawn from the phasors.

Every quantity is a 50 Hz phasor (spec 3), so a cycle is exact: v_a(t) = sqrt(2)|V| cos(wt + angle),
phases b and c 120 degrees behind. The current's shift against its voltage is the power-factor
angle the student is correcting.
"""
from __future__ import annotations

import cmath
import math

import numpy as np
import pyqtgraph as pg
from PySide6.QtWidgets import QWidget

FREQUENCY = 50.0
PHASE_COLOURS = ("#ff3030", "#f0d000", "#3070ff")  # R, Y, B as the bench leads are coloured
T = np.linspace(0.0, 2.0 / FREQUENCY, 161)  # two cycles, 80 points a cycle
T_MS = T * 1000.0


def three_phase(phasor: complex, t: np.ndarray = T) -> np.ndarray:
    """(3, len(t)) instantaneous values of the balanced set whose phase-a rms phasor is `phasor`."""
    w = 2 * math.pi * FREQUENCY
    magnitude, angle = abs(phasor) * math.sqrt(2.0), cmath.phase(phasor)
    return np.stack([magnitude * np.cos(w * t + angle - k * 2 * math.pi / 3) for k in range(3)])


class BenchScope(pg.GraphicsLayoutWidget):
    """Two columns (sending end, receiving end), voltage above current, two cycles."""

    def __init__(self, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setObjectName("oscilloscope")
        self.setBackground("#000000")
        self.curves: dict[str, list[pg.PlotDataItem]] = {}
        self.plots: dict[str, pg.PlotItem] = {}
        for col, end in enumerate(("Sending end", "Receiving end")):
            for row, (quantity, unit, limit) in enumerate((("V", "V", 200.0), ("I", "A", 4.0))):
                plot = self.addPlot(row=row, col=col)
                plot.setMenuEnabled(False)
                plot.setMouseEnabled(False, False)
                plot.hideButtons()
                plot.showGrid(x=True, y=True, alpha=0.25)
                plot.setYRange(-limit, limit, padding=0)
                plot.setXRange(0, T[-1] * 1000, padding=0)
                plot.setLabel("left", f"{quantity}", units=unit)
                if row == 0:
                    plot.setTitle(end, color="#d0d0d0", size="9pt")
                else:
                    plot.setLabel("bottom", "t (ms)")
                key = f"{end.split()[0].lower()} {quantity}"
                curves = [pg.PlotCurveItem(T_MS, np.zeros_like(T), pen=pg.mkPen(c, width=1.6), skipFiniteCheck=True)
                          for c in PHASE_COLOURS]
                for curve in curves:
                    plot.addItem(curve)
                self.curves[key] = curves
                self.plots[key] = plot
        self._shown: dict[str, complex] = {}

    def show_phasors(self, phasors: dict[str, complex]) -> None:
        """`phasors` keyed "sending V", "sending I", "receiving V", "receiving I" (rms, phase a)."""
        for key, curves in self.curves.items():
            phasor = phasors.get(key, 0j)
            old = self._shown.get(key)
            if old is not None and abs(phasor - old) <= 1e-4 * max(abs(old), 1e-3):
                continue  # unchanged to the pixel: no redraw (a steady bench costs nothing)
            self._shown[key] = phasor
            values = three_phase(phasor)
            for curve, y in zip(curves, values):
                curve.setData(T_MS, y)
            peak = float(np.abs(values).max()) if values.size else 0.0
            limit = 200.0 if key.endswith("V") else 4.0
            while peak > limit * 0.98:  # a fault current or an open-winding overvoltage still fits
                limit *= 2
            if self.plots[key].viewRange()[1][1] != limit:
                self.plots[key].setYRange(-limit, limit, padding=0)
