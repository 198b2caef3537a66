"""The Functions palette for the diagram, shaped after LabVIEW's Control Design & Simulation >
Simulation palette, with a quick-drop search box (Ctrl+Space in the editor).

Clicking an entry arms it: the next click on the diagram places the block there, as in LabVIEW.
`Subsystems > Select a VI...` asks for a subsystem file instead. `blockChosen(type name)` fires;
the editor does the placing.
"""
from __future__ import annotations

from PySide6.QtCore import Qt, Signal
from PySide6.QtWidgets import QLabel, QLineEdit, QTreeWidget, QTreeWidgetItem, QVBoxLayout, QWidget

from engines.blocks import block_types

CATEGORIES = ("Continuous Linear Systems", "Signal Arithmetic", "Signal Generation", "Nonlinear", "Controllers",
              "Graph Utilities", "Utilities", "Subsystems", "Measurement I/O")
SELECT_VI = "Select a VI..."


class Palette(QWidget):
    blockChosen = Signal(str)  # a block type name, or SELECT_VI

    def __init__(self, parent: QWidget | None = None):
        super().__init__(parent)
        self.setObjectName("Functions palette")
        title = QLabel("Functions: Control Design & Simulation > Simulation")
        title.setWordWrap(True)
        self.search = QLineEdit()
        self.search.setObjectName("Quick Drop")
        self.search.setPlaceholderText("Quick Drop: type a block name, Enter places it (Ctrl+Space)")
        self.search.textChanged.connect(self.filter)
        self.search.returnPressed.connect(self.choose_first)
        self.tree = QTreeWidget()
        self.tree.setObjectName("palette tree")
        self.tree.setHeaderHidden(True)
        groups: dict[str, QTreeWidgetItem] = {}
        for name in CATEGORIES:
            groups[name] = QTreeWidgetItem(self.tree, [name])
        for kind in block_types():
            group = groups.get(kind.category)
            if group is None:
                group = groups[kind.category] = QTreeWidgetItem(self.tree, [kind.category])
            entry = SELECT_VI if kind.name == "Subsystem" else kind.name
            item = QTreeWidgetItem(group, [entry])
            item.setData(0, Qt.ItemDataRole.UserRole, entry)
            item.setToolTip(0, kind.description)
        self.tree.expandAll()
        self.tree.itemClicked.connect(self._clicked)
        layout = QVBoxLayout(self)
        layout.setContentsMargins(4, 4, 4, 4)
        layout.addWidget(title)
        layout.addWidget(self.search)
        layout.addWidget(self.tree)
        self.setMinimumWidth(220)

    def entries(self) -> list[QTreeWidgetItem]:
        out = []
        for k in range(self.tree.topLevelItemCount()):
            group = self.tree.topLevelItem(k)
            out.extend(group.child(j) for j in range(group.childCount()))
        return out

    def entry(self, name: str) -> QTreeWidgetItem | None:
        return next((e for e in self.entries() if e.data(0, Qt.ItemDataRole.UserRole) == name), None)

    def filter(self, text: str) -> None:
        text = text.strip().lower()
        for k in range(self.tree.topLevelItemCount()):
            group = self.tree.topLevelItem(k)
            shown = 0
            for j in range(group.childCount()):
                child = group.child(j)
                hit = not text or text in child.text(0).lower() or text in group.text(0).lower()
                child.setHidden(not hit)
                shown += hit
            group.setHidden(shown == 0)

    def visible_entries(self) -> list[str]:
        return [e.text(0) for e in self.entries() if not e.isHidden() and not e.parent().isHidden()]

    def choose_first(self) -> None:
        text = self.search.text().strip().lower()
        visible = self.visible_entries()
        exact = [v for v in visible if v.lower() == text]
        starts = [v for v in visible if v.lower().startswith(text)]
        pick = (exact or starts or visible or [None])[0]
        if pick:
            self.blockChosen.emit(pick)
            self.search.clear()

    def _clicked(self, item: QTreeWidgetItem, _column: int) -> None:
        name = item.data(0, Qt.ItemDataRole.UserRole)
        if name:
            self.blockChosen.emit(name)
