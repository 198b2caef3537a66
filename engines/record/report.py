"""A record laid out as the manual's record pages: aim, procedure, observation tables, figures, result.

`build_report` turns a notebook record into plain data that the PDF writer (widgets.record) draws
and `write_table_csvs` writes as one CSV per observation table. Tables keep the order in which their
rows and columns were first noted, which is the order the manual prints them in when the student
follows the procedure; a hand-typed value is marked as such.
"""
from __future__ import annotations

import csv
import io
import re
from dataclasses import dataclass, field
from pathlib import Path

from labpanel.engines.datafiles import atomic_target
from labpanel.engines.record.notebook import Entry, Notebook, Record


@dataclass
class Table:
    name: str  # the manual's heading: "i. Inductive Loading = 100 %"
    columns: list[str] = field(default_factory=list)  # "Without STATCOM", "With STATCOM"
    rows: list[str] = field(default_factory=list)  # "Voltage (V)", ...
    cells: dict[tuple[str, str], Entry] = field(default_factory=dict)

    def text(self, row: str, column: str) -> str:
        entry = self.cells.get((row, column))
        if entry is None:
            return ""
        if entry.value is None:
            return entry.text or ""
        return f"{entry.value:.6g}"


@dataclass
class Report:
    record: Record
    aim: str = ""
    steps: list[Entry] = field(default_factory=list)  # steps done, in order
    events: list[Entry] = field(default_factory=list)  # mistakes and answers (what a teaching assistant reads)
    tables: list[Table] = field(default_factory=list)
    notes: list[Entry] = field(default_factory=list)  # readings noted down outside a table
    figures: list[Entry] = field(default_factory=list)  # charts as PNG
    results: list[str] = field(default_factory=list)  # the student's result lines


def build_report(notebook: Notebook, record_id: int, aim: str = "") -> Report:
    record = notebook.record(record_id)
    report = Report(record, aim)
    tables: dict[str, Table] = {}
    for entry in notebook.iter_entries(record_id):
        if entry.kind == "step":
            report.steps.append(entry)
        elif entry.kind in ("event", "answer"):
            report.events.append(entry)
        elif entry.kind == "note":
            report.notes.append(entry)
        elif entry.kind == "figure":
            report.figures.append(entry)
        elif entry.kind == "result" and entry.text:
            report.results.append(entry.text)
        elif entry.kind == "cell":
            table = tables.setdefault(entry.table_name or "Observations", Table(entry.table_name or "Observations"))
            row, column = entry.row_key or "", entry.column_key or ""
            if row not in table.rows:
                table.rows.append(row)
            if column not in table.columns:
                table.columns.append(column)
            table.cells[(row, column)] = entry  # the latest entry of a cell is its value
    report.tables = list(tables.values())
    return report


def table_csv(table: Table) -> str:
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(["Quantity", *table.columns])
    for row in table.rows:
        writer.writerow([row, *(table.text(row, c) for c in table.columns)])
    return out.getvalue()


def _slug(text: str) -> str:
    return re.sub(r"[^A-Za-z0-9]+", "_", text).strip("_")[:60] or "table"


def write_table_csvs(report: Report, out: str | Path) -> list[Path]:
    """Each table as CSV: `out` itself for a record with one table, else `out`'s stem + the table's name."""
    out = Path(out)
    if not report.tables:
        raise ValueError(f"record {report.record.id} has no observation table yet; note readings into one first "
                         "(or export the record as PDF)")
    paths = [out] if len(report.tables) == 1 else [
        out.with_name(f"{out.stem}_{i + 1}_{_slug(t.name)}{out.suffix or '.csv'}") for i, t in enumerate(report.tables)]
    for table, path in zip(report.tables, paths):
        with atomic_target(path) as temp:
            temp.write_text(f"# {table.name}\n" + table_csv(table), encoding="utf-8")
    return paths
