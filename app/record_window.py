"""File > Lab Record: the student's notebook, its records and their observation tables.

Pick a record on the left; its tables are on the right, one tab each, with the manual's headings.
A value typed into a cell goes into the notebook at once, marked as typed by hand. Check my table
compares every hand-typed value with what the simulator reads at the recorded settings
(engines.record.check) and marks those that disagree. Export writes the record as the manual's
record pages (PDF) or its tables as CSV.
"""
from __future__ import annotations

from pathlib import Path

from PySide6.QtCore import Qt
from PySide6.QtGui import QBrush, QColor
from PySide6.QtWidgets import (QFileDialog, QHBoxLayout, QLabel, QListWidget, QListWidgetItem, QMainWindow,
                               QPushButton, QSplitter, QTableWidget, QTableWidgetItem, QTabWidget, QVBoxLayout, QWidget)

from labpanel.engines.record import Notebook, NotebookError, default_notebook_path
from labpanel.engines.record.check import check_table
from labpanel.engines.record.report import Report, Table, build_report, write_table_csvs

DISAGREES = QColor("#f7c6c6")
AGREES = QColor("#cdeccd")
TYPED = QColor("#7a3e00")
ROLE_RECORD = Qt.ItemDataRole.UserRole


class RecordWindow(QMainWindow):
    def __init__(self, notebook_path: str | Path | None = None, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setObjectName("Lab Record")
        self.setWindowTitle("Lab Record - LabPanel")
        self.notebook_path = Path(notebook_path) if notebook_path else default_notebook_path()
        self.notebook: Notebook | None = None
        self.report: Report | None = None
        self.records = QListWidget(objectName="records")
        self.records.setWordWrap(True)  # a record's whole title, on two lines if need be
        self.records.currentItemChanged.connect(lambda item, _old: self.show_record(item.data(ROLE_RECORD))
                                                if item is not None else None)
        self.heading = QLabel("", objectName="record heading")
        self.heading.setWordWrap(True)
        self.tabs = QTabWidget(objectName="tables")
        self.check_button = QPushButton("Check my table", objectName="Check my table")
        self.check_button.setToolTip("Compare each value you typed with what the simulator reads at the recorded settings")
        self.check_button.clicked.connect(lambda _=False: self.check_current_table())
        pdf = QPushButton("Export PDF...", objectName="Export PDF")
        pdf.clicked.connect(lambda _=False: self.export_pdf())
        csv = QPushButton("Export CSV...", objectName="Export CSV")
        csv.clicked.connect(lambda _=False: self.export_csv())
        self.result = QLabel("", objectName="check result")
        self.result.setWordWrap(True)
        buttons = QHBoxLayout()
        for b in (self.check_button, pdf, csv):
            buttons.addWidget(b)
        buttons.addStretch(1)
        right = QWidget()
        column = QVBoxLayout(right)
        column.addWidget(self.heading)
        column.addWidget(self.tabs, 1)
        column.addWidget(self.result)
        column.addLayout(buttons)
        split = QSplitter()
        split.addWidget(self.records)
        split.addWidget(right)
        split.setSizes([300, 800])
        self.setCentralWidget(split)
        self.statusBar()
        self.resize(1150, 620)
        self.reload()

    # -- reading ---------------------------------------------------------------------------------
    def reload(self) -> None:
        if self.notebook is not None:
            self.notebook.close()
            self.notebook = None
        self.records.clear()
        try:
            self.notebook = Notebook.open(self.notebook_path, create=False)
        except NotebookError as exc:
            self.heading.setText(str(exc) if self.notebook_path.exists() else
                                 "No records yet: open an experiment from the launcher and do its procedure.")
            return
        for record in reversed(self.notebook.records()):
            item = QListWidgetItem(f"{record.id}.  {record.title}\n     {record.started_at[:16].replace('T', ' ')}, "
                                   f"{record.mode}, {record.student_name or 'no name'}")
            item.setData(ROLE_RECORD, record.id)
            self.records.addItem(item)
        if self.records.count():
            self.records.setCurrentRow(0)

    def show_record(self, record_id: int) -> None:
        self.report = build_report(self.notebook, record_id)
        r = self.report.record
        self.heading.setText(f"<b>{r.title}</b><br>{r.student_name or 'no name'} {r.roll_number} · {r.mode} · "
                             f"{len(self.report.steps)} steps done · {len(self.report.tables)} tables")
        self.tabs.clear()
        for table in self.report.tables:
            self.tabs.addTab(self._table_widget(table), table.name)
        self.result.setText("" if self.report.tables else "No observation table in this record yet.")

    def _table_widget(self, table: Table) -> QTableWidget:
        widget = QTableWidget(len(table.rows), len(table.columns))
        widget.setObjectName(table.name)
        widget.setHorizontalHeaderLabels(table.columns)
        widget.setVerticalHeaderLabels(table.rows)
        for i, row in enumerate(table.rows):
            for j, column in enumerate(table.columns):
                item = QTableWidgetItem(table.text(row, column))
                cell = table.cells.get((row, column))
                if cell is not None and cell.by_hand:
                    item.setForeground(QBrush(TYPED))
                widget.setItem(i, j, item)
        widget.resizeColumnsToContents()
        widget.itemChanged.connect(lambda item, t=table: self._typed(t, item))
        return widget

    # -- writing ---------------------------------------------------------------------------------
    def _typed(self, table: Table, item: QTableWidgetItem) -> None:
        """A value typed into a cell: kept at once, marked as typed by hand."""
        row, column = table.rows[item.row()], table.columns[item.column()]
        text = item.text().strip()
        try:
            value = float(text.split()[0]) if text else None
        except ValueError:
            self.statusBar().showMessage(f"'{text}' is not a number: type the reading as the meter shows it, "
                                         "such as 110.0", 8000)
            item.tableWidget().blockSignals(True)
            item.setText(table.text(row, column))
            item.tableWidget().blockSignals(False)
            return
        if value is None:
            return
        try:
            entry = self.notebook.add(self.report.record.id, "cell", table_name=table.name, row_key=row,
                                      column_key=column, value=value, by_hand=True)
        except NotebookError as exc:
            self.statusBar().showMessage(str(exc), 8000)
            return
        table.cells[(row, column)] = entry
        widget = item.tableWidget()
        widget.blockSignals(True)  # a colour change is an item change too: not another typed value
        item.setForeground(QBrush(TYPED))
        widget.blockSignals(False)
        self.statusBar().showMessage(f"Kept {value:g} in {table.name}, {row}, {column}.", 4000)

    # -- checking ----------------------------------------------------------------------------------
    def check_current_table(self) -> list:
        if self.report is None or not self.report.tables:
            return []
        index = self.tabs.currentIndex()
        table = self.report.tables[index]
        widget: QTableWidget = self.tabs.widget(index)
        entries = self.notebook.entries(self.report.record.id, "cell")
        checks = check_table(self.report.record, table, entries)
        wrong = [c for c in checks if c.agrees is False]
        widget.blockSignals(True)
        for c in checks:
            item = widget.item(table.rows.index(c.row), table.columns.index(c.column))
            if c.agrees is not None:
                item.setBackground(QBrush(DISAGREES if not c.agrees else AGREES))
            item.setToolTip(c.message)
        widget.blockSignals(False)
        if not checks:
            self.result.setText("You typed nothing by hand in this table: nothing to check.")
        elif wrong:
            self.result.setText(f"{len(wrong)} of {len(checks)} typed values disagree with the simulator (red): "
                                + "; ".join(c.message for c in wrong[:3]) + ("; ..." if len(wrong) > 3 else ""))
        else:
            unknown = sum(c.agrees is None for c in checks)
            self.result.setText(f"All {len(checks) - unknown} typed values agree with the simulator."
                                + (f" {unknown} could not be checked." if unknown else ""))
        return checks

    # -- export --------------------------------------------------------------------------------------
    def export_pdf(self, path: str | None = None) -> Path | None:
        from labpanel.widgets.record.pdf import write_pdf

        if self.report is None:
            return None
        path = path or QFileDialog.getSaveFileName(self, "Export the record as PDF", "record.pdf", "PDF (*.pdf)")[0]
        if not path:
            return None
        try:
            written = write_pdf(build_report(self.notebook, self.report.record.id), path)
        except Exception as exc:  # noqa: BLE001 - a file system refusal, said in one line
            self.statusBar().showMessage(f"Could not write {path}: {exc}", 8000)
            return None
        self.statusBar().showMessage(f"Wrote {written}", 6000)
        return written

    def export_csv(self, path: str | None = None) -> list[Path]:
        if self.report is None:
            return []
        path = path or QFileDialog.getSaveFileName(self, "Export the tables as CSV", "tables.csv", "CSV (*.csv)")[0]
        if not path:
            return []
        try:
            written = write_table_csvs(build_report(self.notebook, self.report.record.id), path)
        except (ValueError, OSError) as exc:
            self.statusBar().showMessage(str(exc), 8000)
            return []
        self.statusBar().showMessage("Wrote " + ", ".join(str(p) for p in written), 6000)
        return written

    def closeEvent(self, event) -> None:  # noqa: N802 (Qt override)
        if self.notebook is not None:
            self.notebook.close()
            self.notebook = None
        super().closeEvent(event)
