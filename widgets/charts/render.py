"""Render charts to one PNG without a screen: the CLI's ``labpanel run ... --plot OUT.png``."""
from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
from PySide6.QtCore import Qt
from PySide6.QtWidgets import QApplication, QVBoxLayout, QWidget

from labpanel.engines.datafiles import DataFileError, atomic_target
from labpanel.widgets.charts.config import ChartConfigError
from labpanel.widgets.charts.waveform_chart import WaveformChart
from labpanel.widgets.style import PANEL_GREY

_application: QApplication | None = None  # kept alive for the process when we had to create it


def ensure_application() -> QApplication:
    """The running QApplication, or a new offscreen one when there is none (headless use)."""
    global _application
    existing = QApplication.instance()
    if existing is not None:
        return existing  # type: ignore[return-value]
    os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")
    _application = QApplication([])
    return _application


def render_charts_png(
    charts: Sequence[Mapping[str, Any]],
    t: np.ndarray,
    signals: Mapping[str, np.ndarray],
    path: str | os.PathLike,
    width: int = 900,
    height_per_chart: int = 300,
) -> None:
    """Draw each chart (a config dict; its ``traces`` name the signals) stacked into one PNG.

    Each chart keeps its configured ranges, autoscale flags, history length and update mode,
    exactly as the panel would show the run. The image is ``width`` x (``height_per_chart`` x
    number of charts) pixels. Raises ChartConfigError for a bad chart setting or a trace with
    no signal of that name, DataFileError if the PNG cannot be written.
    """
    if not charts:
        raise ChartConfigError("There are no charts to plot; add a chart to the panel or name traces to show.")
    if width < 100 or height_per_chart < 80:
        raise ChartConfigError(f"A plot of {width} x {height_per_chart} pixels per chart is too small to read; use at least 100 x 80.")
    ensure_application()
    t = np.asarray(t, dtype=np.float64)
    page = QWidget()
    page.setAttribute(Qt.WidgetAttribute.WA_DontShowOnScreen)
    page.setStyleSheet(f"background: {PANEL_GREY};")
    layout = QVBoxLayout(page)
    layout.setContentsMargins(0, 0, 0, 0)
    layout.setSpacing(0)
    for number, settings in enumerate(charts, start=1):
        settings = dict(settings)
        traces = settings.get("traces") or []
        missing = [name for name in traces if name not in signals]
        if missing:
            raise ChartConfigError(
                f"Chart {settings.get('label', number)!r} shows {missing}, but the run has no such signal; "
                f"its signals are {sorted(signals)}."
            )
        chart = WaveformChart(page, **settings)
        chart.readout.hide()  # no mouse on a rendered picture
        if traces:
            columns = [np.asarray(signals[name], dtype=np.float64) for name in traces]
            for name, column in zip(traces, columns):
                if column.shape != t.shape:
                    raise ChartConfigError(f"Signal {name!r} has {column.shape[0]} samples but t has {t.shape[0]}.")
            chart.set_data(t, np.column_stack(columns))
        chart.setFixedHeight(height_per_chart)
        layout.addWidget(chart)
    page.setFixedSize(width, height_per_chart * len(charts))
    page.show()
    QApplication.processEvents()
    for chart in page.findChildren(WaveformChart):
        chart.refresh()
    QApplication.processEvents()
    picture = page.grab()
    page.close()
    page.deleteLater()
    with atomic_target(path) as temp:
        if not picture.save(str(temp), "PNG"):
            raise DataFileError(f"Cannot write '{path}': the PNG encoder failed. Choose another file name.")
