"""LabVIEW's Error List: why the Run arrow is broken, one entry per problem, naming block and fix."""
from __future__ import annotations

from PySide6.QtCore import Qt, Signal
from PySide6.QtWidgets import (QDialog, QDialogButtonBox, QLabel, QListWidget, QListWidgetItem, QPushButton,
                               QTextEdit, QVBoxLayout, QWidget)

from labpanel.engines.diagram import DiagramError


def error_title(error: DiagramError, labels: dict[str, str]) -> str:
    """'Label (block id).port: message' as one line of the list."""
    top = error.block.split("/", 1)[0]
    name = labels.get(top, top)
    where = name if name == error.block else f"{name} ({error.block})"
    if error.port:
        where += f", port {error.port}"
    return f"{where}: {error.message}"


def error_heading(vi_name: str, count: int) -> str:
    """'1 error keeps “x” from running:', '2 errors keep ...', or that it can run."""
    if count == 0:
        return f"“{vi_name}” has no errors; it can run."
    if count == 1:
        return f"1 error keeps “{vi_name}” from running:"
    return f"{count} errors keep “{vi_name}” from running:"


class ErrorListDialog(QDialog):
    """Lists the VI's errors; selecting one shows its details and how to fix it.

    `showBlockRequested(block_id)` fires on Show Error (double-click or the button), so the
    diagram can select the block, as LabVIEW highlights it.
    """

    showBlockRequested = Signal(str)

    def __init__(self, vi_name: str, errors: list[DiagramError], labels: dict[str, str] | None = None,
                 parent: QWidget | None = None):
        super().__init__(parent)
        self.setWindowTitle(f"Error List: {vi_name}")
        self.setObjectName("Error List")
        self.errors = list(errors)
        labels = labels or {}
        heading = QLabel(error_heading(vi_name, len(errors)))
        heading.setObjectName("Error heading")
        heading.setWordWrap(True)
        self.list = QListWidget()
        self.list.setObjectName("errors")
        for error in self.errors:
            item = QListWidgetItem(error_title(error, labels))
            item.setData(Qt.ItemDataRole.UserRole, error.block)
            item.setToolTip(error.kind)
            self.list.addItem(item)
        self.details = QTextEdit()
        self.details.setObjectName("details")
        self.details.setReadOnly(True)
        self.details.setMaximumHeight(110)
        self.list.currentRowChanged.connect(self._show_details)
        self.list.itemDoubleClicked.connect(lambda _item: self.show_error())
        buttons = QDialogButtonBox(QDialogButtonBox.StandardButton.Close)
        self.show_button = QPushButton("Show Error")
        self.show_button.clicked.connect(self.show_error)
        buttons.addButton(self.show_button, QDialogButtonBox.ButtonRole.ActionRole)
        buttons.rejected.connect(self.reject)
        layout = QVBoxLayout(self)
        layout.addWidget(heading)
        layout.addWidget(self.list)
        layout.addWidget(QLabel("Details"))
        layout.addWidget(self.details)
        layout.addWidget(buttons)
        self.resize(640, 380)
        if self.errors:
            self.list.setCurrentRow(0)
        self.show_button.setEnabled(bool(self.errors))

    def entries(self) -> list[str]:
        return [self.list.item(k).text() for k in range(self.list.count())]

    def _show_details(self, row: int) -> None:
        if 0 <= row < len(self.errors):
            e = self.errors[row]
            self.details.setPlainText(f"{e.kind}: {e.message}.\n\nHow to fix it: {e.fix}.")

    def show_error(self) -> None:
        row = self.list.currentRow()
        if 0 <= row < len(self.errors):
            self.showBlockRequested.emit(self.errors[row].block.split("/", 1)[0])
