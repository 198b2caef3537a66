"""LabVIEW-style waveform charts and graphs on pyqtgraph, their export, and offscreen PNG rendering."""
from widgets.charts.base import ChartBase
from widgets.charts.config import CHART_DEFAULTS, GRAPH_DEFAULTS, UPDATE_MODES, ChartConfigError
from widgets.charts.graphs import WaveformGraph, XYGraph
from widgets.charts.render import render_charts_png
from widgets.charts.waveform_chart import WaveformChart

__all__ = [
    "CHART_DEFAULTS",
    "GRAPH_DEFAULTS",
    "UPDATE_MODES",
    "ChartBase",
    "ChartConfigError",
    "WaveformChart",
    "WaveformGraph",
    "XYGraph",
    "render_charts_png",
]
