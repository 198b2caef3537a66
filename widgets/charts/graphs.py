"""LabVIEW's Waveform Graph (the whole waveform replaced each update) and XY Graph."""
from __future__ import annotations

from typing import Any

import numpy as np
from PySide6.QtWidgets import QWidget

from labpanel.widgets.charts.base import ChartBase
from labpanel.widgets.charts.config import GRAPH_DEFAULTS


class _ReplacedData(ChartBase):
    """A plot whose data is replaced whole by ``set_data``: no history, no update mode."""

    DEFAULTS = GRAPH_DEFAULTS

    def __init__(self, parent: QWidget | None = None, **config: Any) -> None:
        super().__init__(parent, **config)
        self._x = np.empty(0)
        self._values = np.empty((len(self._config["traces"]), 0))
        self.refresh()

    def set_data(self, x: np.ndarray, ys: np.ndarray) -> None:
        """Replace the plot with ``x`` (n,) and ``ys`` (n, n_traces) (a 1-D ``ys`` for one trace)."""
        x = np.asarray(x, dtype=np.float64).reshape(-1)
        ys = np.asarray(ys, dtype=np.float64)
        n_traces = len(self._config["traces"])
        if ys.ndim == 1 and n_traces == 1:
            ys = ys[:, None]
        if ys.shape != (x.shape[0], n_traces):
            raise ValueError(f"{self.label}: expected ys of shape ({x.shape[0]}, {n_traces}), got {ys.shape}.")
        self._x, self._values = x.copy(), ys.T.copy()
        self.schedule_refresh()

    def clear(self) -> None:
        self._x = np.empty(0)
        self._values = np.empty((len(self._config["traces"]), 0))
        self.refresh()

    def data(self) -> tuple[np.ndarray, np.ndarray]:
        return self._x.copy(), self._values.T.copy()

    def _traces_changed(self) -> None:
        self._x = np.empty(0)
        self._values = np.empty((len(self._config["traces"]), 0))

    def _display(self) -> tuple[np.ndarray, np.ndarray, tuple[float, float] | None]:
        if not hasattr(self, "_x"):
            return np.empty(0), np.empty((len(self._config["traces"]), 0)), None
        x_view = None if self._config["autoscale_x"] else self._config["x_range"]
        return self._x, self._values, x_view


class WaveformGraph(_ReplacedData):
    """A waveform graph: ``set_data(t, ys)`` draws whole waveforms against time."""

    KIND = "Waveform Graph"


class XYGraph(_ReplacedData):
    """An XY graph: ``set_data(x, ys)`` draws each trace against ``x`` (which need not be sorted).

    Exported files hold the sample number as ``t``, then ``x`` (named by ``x_label``) and the traces.
    """

    KIND = "XY Graph"
    DEFAULT_X_UNIT = ""
    SORTED_X = False

    def __init__(self, parent: QWidget | None = None, **config: Any) -> None:
        config.setdefault("label", "XY Graph")
        config.setdefault("x_label", "X")
        super().__init__(parent, **config)

    def export_columns(self) -> tuple[np.ndarray, dict[str, np.ndarray], dict[str, str]]:
        x, ys = self.data()
        x_name = self._config["x_label"] or "x"
        if x_name in self._config["traces"] or x_name == "t":
            x_name = f"{x_name} (x)"
        signals = {x_name: x, **{name: ys[:, k] for k, name in enumerate(self._config["traces"])}}
        units = {"t": "", x_name: self._config["units"].get("t", "")}
        units.update({name: self._config["units"].get(name, "") for name in self._config["traces"]})
        return np.arange(x.shape[0], dtype=np.float64), signals, units
