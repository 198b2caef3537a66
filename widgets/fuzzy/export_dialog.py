""""Export to block": choose a VI (an open one, or a .lpvi file) and one of its fuzzy blocks."""
from __future__ import annotations

from PySide6.QtWidgets import (
    QComboBox, QDialog, QDialogButtonBox, QFileDialog, QFormLayout, QHBoxLayout, QLabel, QPushButton, QVBoxLayout,
)

from labpanel.widgets.fuzzy.handover import fuzzy_blocks


class ExportDialog(QDialog):
    """targets: [(title, VI, Simulation or None)]; ``choice()`` -> (VI, block id, simulation, from_file)."""

    def __init__(self, targets, parent=None) -> None:
        super().__init__(parent)
        self.setWindowTitle("Export to block")
        self.setObjectName("Export to block")
        self.targets = list(targets)
        self.from_file: set[int] = set()
        self.vi_box = QComboBox(objectName="Target VI")
        self.block_box = QComboBox(objectName="Target block")
        self.note = QLabel(objectName="Export note")
        self.note.setWordWrap(True)
        browse = QPushButton("VI file…", objectName="Browse VI")
        browse.clicked.connect(self._browse)
        row = QHBoxLayout()
        row.addWidget(self.vi_box, 1)
        row.addWidget(browse)
        form = QFormLayout()
        form.addRow("VI", row)
        form.addRow("Block", self.block_box)
        self.buttons = QDialogButtonBox(QDialogButtonBox.StandardButton.Ok | QDialogButtonBox.StandardButton.Cancel)
        self.buttons.accepted.connect(self.accept)
        self.buttons.rejected.connect(self.reject)
        layout = QVBoxLayout(self)
        layout.addLayout(form)
        layout.addWidget(self.note)
        layout.addWidget(self.buttons)
        self.vi_box.currentIndexChanged.connect(self._fill_blocks)
        self._fill_vis()

    def _fill_vis(self) -> None:
        self.vi_box.blockSignals(True)
        self.vi_box.clear()
        for title, _vi, sim in self.targets:
            self.vi_box.addItem(title + ("  (running)" if sim is not None else ""))
        self.vi_box.blockSignals(False)
        self._fill_blocks()

    def add_vi_file(self, path: str) -> None:
        from labpanel.engines.diagram import load

        vi = load(path)
        self.targets.append((f"{vi.name} ({path})", vi, None))
        self.from_file.add(len(self.targets) - 1)
        self._fill_vis()
        self.vi_box.setCurrentIndex(len(self.targets) - 1)

    def _browse(self) -> None:
        path, _ = QFileDialog.getOpenFileName(self, "VI with a fuzzy block", "", "LabPanel VI (*.lpvi)")
        if path:
            try:
                self.add_vi_file(path)
            except Exception as exc:  # a bad VI file: say so in the dialog
                self.note.setText(f"cannot open {path}: {exc}")

    def _fill_blocks(self, *_args) -> None:
        self.block_box.clear()
        k = self.vi_box.currentIndex()
        if not 0 <= k < len(self.targets):
            self.note.setText("No VI is open; choose a VI file with a Fuzzy Logic Controller or Fuzzy PID block.")
            self.buttons.button(QDialogButtonBox.StandardButton.Ok).setEnabled(False)
            return
        blocks = fuzzy_blocks(self.targets[k][1])
        for block_id, block_type, label in blocks:
            self.block_box.addItem(f"{label} ({block_type})", block_id)
        self.note.setText("" if blocks else "This VI has no Fuzzy Logic Controller or Fuzzy PID block.")
        self.buttons.button(QDialogButtonBox.StandardButton.Ok).setEnabled(bool(blocks))

    def choice(self):
        k = self.vi_box.currentIndex()
        title, vi, sim = self.targets[k]
        return vi, self.block_box.currentData(), sim, k in self.from_file
