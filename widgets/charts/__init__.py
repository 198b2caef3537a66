"""LabVIEW-style waveform charts and graphs on pyqtgraph, their export, and offscreen PNG rendering."""
from labpanel.widgets.charts.base import ChartBase
from labpanel.widgets.charts.config import CHART_DEFAULTS, GRAPH_DEFAULTS, UPDATE_MODES, ChartConfigError
from labpanel.widgets.charts.graphs import WaveformGraph, XYGraph
from labpanel.widgets.charts.render import render_charts_png
from labpanel.widgets.charts.waveform_chart import WaveformChart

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
