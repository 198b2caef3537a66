"""A lab record as a PDF laid out as the manual's record pages, with Qt's own PDF writer.

Aim, the procedure as done (each step with its time), the observation tables under the manual's
headings, the charts as pictures and the result lines; in exam mode also what was done wrong, for
the teaching assistant. QTextDocument lays it out and paginates; QPdfWriter writes it. Needs a
QGuiApplication (the command line makes an offscreen one).
"""
from __future__ import annotations

import html
from datetime import datetime
from pathlib import Path

from PySide6.QtCore import QMarginsF, QSizeF, QUrl
from PySide6.QtGui import QImage, QPageLayout, QPageSize, QPdfWriter, QTextDocument

from labpanel.engines.datafiles import atomic_target
from labpanel.engines.record.report import Report

STYLE = """
body { font-family: 'DejaVu Sans', Arial, sans-serif; font-size: 10pt; }
h1 { font-size: 15pt; margin-bottom: 2pt; }
h2 { font-size: 12pt; margin-top: 12pt; margin-bottom: 4pt; }
h3 { font-size: 10.5pt; margin-top: 8pt; margin-bottom: 3pt; }
table.obs { border-collapse: collapse; }
table.obs td, table.obs th { border: 1px solid #444; padding: 3px 8px; }
th { background: #e8e8e8; }
.meta { color: #333; }
.hand { color: #7a3e00; }
.mistake { color: #9b1c1c; }
"""


def _when(iso: str) -> str:
    try:
        return datetime.fromisoformat(iso).astimezone().strftime("%d %b %Y, %H:%M")
    except ValueError:
        return iso


def report_html(report: Report) -> tuple[str, dict[str, bytes]]:
    """The record as HTML, and the images it refers to (name -> PNG bytes)."""
    e = html.escape
    r = report.record
    parts = [f"<h1>{e(r.title)}</h1>",
             f"<p class='meta'>Name: <b>{e(r.student_name or '—')}</b> &nbsp;&nbsp; Roll number: "
             f"<b>{e(r.roll_number or '—')}</b> &nbsp;&nbsp; Date: {e(_when(r.started_at))} &nbsp;&nbsp; "
             f"Mode: {e(r.mode)}</p>"]
    if report.aim:
        parts.append(f"<h2>Aim</h2><p>{e(report.aim)}</p>")
    if report.steps:
        parts.append("<h2>Procedure</h2><table>")
        for step in report.steps:
            parts.append(f"<tr><td valign='top'><b>{e(step.step or '')}</b>&nbsp;</td><td>{e(step.text or '')}</td>"
                         f"<td valign='top' class='meta'>&nbsp;{e(_when(step.at)[-5:])}</td></tr>")
        parts.append("</table>")
    if report.tables:
        parts.append("<h2>Observations</h2>")
        for table in report.tables:
            parts.append(f"<h3>{e(table.name)}</h3><table class='obs' cellspacing='0'><tr><th>Quantity</th>"
                         + "".join(f"<th>{e(c)}</th>" for c in table.columns) + "</tr>")
            for row in table.rows:
                cells = []
                for column in table.columns:
                    entry = table.cells.get((row, column))
                    text = e(table.text(row, column))
                    cells.append(f"<td class='hand'>{text}*</td>" if entry is not None and entry.by_hand
                                 else f"<td>{text}</td>")
                parts.append(f"<tr><td>{e(row)}</td>{''.join(cells)}</tr>")
            parts.append("</table>")
        if any(entry.by_hand for t in report.tables for entry in t.cells.values()):
            parts.append("<p class='hand'>* typed by hand</p>")
    if report.notes:
        parts.append("<h2>Readings noted</h2><ul>")
        for note in report.notes:
            readings = ", ".join(f"{k} = {v}" for k, v in note.readings.items())
            parts.append(f"<li>{e(note.text or '')} {e(readings)}</li>")
        parts.append("</ul>")
    images: dict[str, bytes] = {}
    if report.figures:
        parts.append("<h2>Figures</h2>")
        for i, figure in enumerate(report.figures):
            if figure.image:
                name = f"figure{i}.png"
                images[name] = figure.image
                parts.append(f"<p><img src='{name}' width='480'><br>{e(figure.text or '')}</p>")
    if report.results:
        parts.append("<h2>Result</h2>" + "".join(f"<p>{e(line)}</p>" for line in report.results))
    mistakes = [ev for ev in report.events if ev.kind == "event"]
    if r.mode == "exam" and mistakes:
        parts.append("<h2>Noted during the exam</h2><ul>" + "".join(
            f"<li class='mistake'>{e(_when(m.at)[-5:])} step {e(m.step or '')}: {e(m.text or '')}</li>"
            for m in mistakes) + "</ul>")
    return f"<html><head><style>{STYLE}</style></head><body>{''.join(parts)}</body></html>", images


def write_pdf(report: Report, path: str | Path) -> Path:
    """Write `report` to `path` (whole, or not at all); returns the path."""
    text, images = report_html(report)
    document = QTextDocument()
    for name, data in images.items():
        image = QImage.fromData(data)
        if not image.isNull():
            document.addResource(QTextDocument.ResourceType.ImageResource, QUrl(name), image)
    document.setHtml(text)
    with atomic_target(path) as temp:
        writer = QPdfWriter(str(temp))
        writer.setTitle(report.record.title)
        writer.setCreator("LabPanel")
        writer.setPageLayout(QPageLayout(QPageSize(QPageSize.PageSizeId.A4), QPageLayout.Orientation.Portrait,
                                         QMarginsF(18, 16, 18, 16), QPageLayout.Unit.Millimeter))
        writer.setResolution(120)
        layout = writer.pageLayout()
        page = layout.paintRectPixels(writer.resolution())
        document.setPageSize(QSizeF(page.width(), page.height()))
        document.print_(writer)
        del writer  # closes the file
    return Path(path)
