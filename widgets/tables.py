"""Filling a QTableWidget from rows of text, as the metrics tables print them."""
from __future__ import annotations

from PySide6.QtCore import Qt
from PySide6.QtWidgets import QTableWidget, QTableWidgetItem


def fill_table(table: QTableWidget, rows: list[list[str]]) -> None:
    """The first row is the header; numbers (every column after the first) align right."""
    table.setColumnCount(len(rows[0]))
    table.setHorizontalHeaderLabels(rows[0])
    table.setRowCount(len(rows) - 1)
    for r, row in enumerate(rows[1:]):
        for c, text in enumerate(row):
            item = QTableWidgetItem(text)
            if c:
                item.setTextAlignment(Qt.AlignmentFlag.AlignRight | Qt.AlignmentFlag.AlignVCenter)
            table.setItem(r, c, item)
