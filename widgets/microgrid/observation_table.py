"""The battery-charging observation table: one row per "Note down" press, exported as CSV.

The manual gives no table for battery charging; the columns are the spec's proposal (G26), and
the heading says so. The widget shows the rows it is given and asks for a note or an export by
its signals; the table model (engines) keeps the rows and writes the file.
"""
from __future__ import annotations

from PySide6.QtCore import Signal
from PySide6.QtWidgets import (QFileDialog, QGroupBox, QHBoxLayout, QHeaderView, QLabel, QPushButton, QTableWidget,
                               QVBoxLayout, QWidget)

from labpanel.widgets.tables import fill_table

NOT_IN_MANUAL = ("Not in the manual: the manual's battery-charging procedure has no table; these columns "
                 "are LabPanel's proposal (spec G26).")


class ObservationTable(QGroupBox):
    noteRequested = Signal()  # noqa: N815 (Qt signal naming)
    clearRequested = Signal()  # noqa: N815
    exportRequested = Signal(str)  # noqa: N815: the CSV path the student chose

    def __init__(self, title: str = "Observation table: battery charging", parent: QWidget | None = None) -> None:
        super().__init__(title, parent)
        self.setObjectName("observation table")
        note = QLabel(NOT_IN_MANUAL)
        note.setObjectName("not in the manual")
        note.setWordWrap(True)
        note.setStyleSheet("color: #804000; font-style: italic;")
        self.table = QTableWidget()
        self.table.setObjectName("observation rows")
        self.table.setEditTriggers(QTableWidget.EditTrigger.NoEditTriggers)
        self.table.horizontalHeader().setSectionResizeMode(QHeaderView.ResizeMode.ResizeToContents)
        self.note_button = QPushButton("Note down")
        self.note_button.setObjectName("Note down")
        self.note_button.setToolTip("Add a row with the meters' readings now (Ctrl+D)")
        self.note_button.setShortcut("Ctrl+D")
        self.clear_button = QPushButton("Clear")
        self.clear_button.setObjectName("Clear table")
        self.export_button = QPushButton("Export CSV...")
        self.export_button.setObjectName("Export CSV...")
        self.note_button.clicked.connect(self.noteRequested)
        self.clear_button.clicked.connect(self.clearRequested)
        self.export_button.clicked.connect(self._ask_export)
        buttons = QHBoxLayout()
        buttons.addWidget(self.note_button)
        buttons.addWidget(self.clear_button)
        buttons.addStretch(1)
        buttons.addWidget(self.export_button)
        layout = QVBoxLayout(self)
        layout.addWidget(note)
        layout.addWidget(self.table, 1)
        layout.addLayout(buttons)
        self._headers: list[str] = []

    def show_rows(self, headers: list[str], rows: list[list[str]]) -> None:
        """``rows`` as text, one list per row, in ``headers``' order; the newest row is scrolled to."""
        self._headers = list(headers)
        fill_table(self.table, [list(headers), *rows])
        if rows:
            self.table.scrollToBottom()
        self.export_button.setEnabled(bool(rows))

    def row_count(self) -> int:
        return self.table.rowCount()

    def cell(self, row: int, header: str) -> str:
        return self.table.item(row, self._headers.index(header)).text()

    def _ask_export(self) -> None:
        path, _ = QFileDialog.getSaveFileName(self, "Export the observation table", "battery_charging.csv",
                                              "CSV (*.csv)")
        if path:
            if not path.lower().endswith(".csv"):
                path += ".csv"
            self.exportRequested.emit(path)
