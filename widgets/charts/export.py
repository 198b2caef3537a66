"""Chart export: data through engines.datafiles, pictures through pyqtgraph's own exporters.

Every file is written whole to a temporary beside the target and renamed into place, so an
export that fails never leaves a half-written file behind.
"""
from __future__ import annotations

import io
import os
from pathlib import Path

import numpy as np
import pyqtgraph as pg
import pyqtgraph.exporters as pg_exporters
from PySide6.QtCore import QMimeData, QRectF
from PySide6.QtGui import QGuiApplication, QImage, QPainter
from PySide6.QtSvg import QSvgGenerator

from labpanel.engines import datafiles
from labpanel.engines.datafiles import DataFileError

DATA_FORMATS = {"csv": datafiles.write_csv, "lvm": datafiles.write_lvm, "tdms": datafiles.write_tdms}
IMAGE_FORMATS = ("png", "svg")
FORMAT_NAMES = {
    "csv": "CSV (*.csv)",
    "lvm": "LabVIEW Measurement (*.lvm)",
    "tdms": "TDMS (*.tdms)",
    "png": "PNG image (*.png)",
    "svg": "SVG image (*.svg)",
}


def format_of(path: str | os.PathLike, fmt: str | None = None) -> str:
    """The export format named by ``fmt`` or by the file's suffix; a clear error otherwise."""
    chosen = (fmt or Path(path).suffix.lstrip(".")).lower()
    if chosen not in DATA_FORMATS and chosen not in IMAGE_FORMATS:
        known = ", ".join(f".{name}" for name in (*DATA_FORMATS, *IMAGE_FORMATS))
        raise DataFileError(f"Cannot export to '{path}': unknown format {chosen!r}. Use one of {known}.")
    return chosen


def write_data(path: str | os.PathLike, fmt: str, t: np.ndarray, signals: dict[str, np.ndarray],
               units: dict[str, str]) -> None:
    DATA_FORMATS[fmt](path, t, signals, units)


def write_image(path: str | os.PathLike, fmt: str, plot_item: pg.PlotItem, width: int | None = None) -> None:
    """Render ``plot_item`` to PNG or SVG at ``path`` (PNG ``width`` in pixels, default as shown)."""
    with datafiles.atomic_target(path) as temp:
        if fmt == "png":
            image = render_image(plot_item, width)
            if not image.save(str(temp), "PNG"):
                raise OSError(f"the PNG encoder could not write {temp.name}")
        else:
            write_svg(temp, plot_item)


def write_svg(path: Path, plot_item: pg.PlotItem) -> None:
    """Draw the plot with Qt's SVG generator.

    pyqtgraph's SVGExporter cannot parse the closed paths ("Z") that Qt 6.12 writes, so the
    scene is rendered straight into a QSvgGenerator: vector output with the same look.
    """
    source = plot_item.sceneBoundingRect()
    generator = QSvgGenerator()
    generator.setFileName(str(path))
    generator.setSize(source.size().toSize())
    generator.setViewBox(QRectF(0, 0, source.width(), source.height()))
    generator.setTitle(plot_item.titleLabel.text or "LabPanel chart")
    painter = QPainter(generator)
    try:
        plot_item.scene().render(painter, QRectF(0, 0, source.width(), source.height()), source)
    finally:
        painter.end()


def render_image(plot_item: pg.PlotItem, width: int | None = None) -> QImage:
    exporter = pg_exporters.ImageExporter(plot_item)
    if width:
        exporter.parameters()["width"] = int(width)
    return exporter.export(toBytes=True)


def copy_to_clipboard(plot_item: pg.PlotItem, t: np.ndarray, signals: dict[str, np.ndarray],
                      units: dict[str, str]) -> QMimeData:
    """Put the chart on the clipboard as a picture and as tab-separated data (for a spreadsheet)."""
    mime = QMimeData()
    mime.setImageData(render_image(plot_item))
    mime.setText(tab_separated(t, signals, units))
    QGuiApplication.clipboard().setMimeData(mime)
    return mime


def tab_separated(t: np.ndarray, signals: dict[str, np.ndarray], units: dict[str, str]) -> str:
    names = ["t", *signals]
    header = "\t".join(f"{name} [{units[name]}]" if units.get(name) else name for name in names)
    buffer = io.StringIO()
    table = np.column_stack([t, *signals.values()]) if signals else np.asarray(t)[:, None]
    np.savetxt(buffer, table, fmt=datafiles.NUMBER_FORMAT, delimiter="\t")
    return header + "\n" + buffer.getvalue()
