"""The frame every front-panel object shares: its label above, its body, its unit, its tooltip."""
from __future__ import annotations

from PySide6.QtCore import Qt
from PySide6.QtWidgets import QBoxLayout, QHBoxLayout, QLabel, QSizePolicy, QVBoxLayout, QWidget

from labpanel.widgets.style import apply_panel_style


class LabelledWidget(QWidget):
    """A panel object: the label on top, then a row of body and unit.

    ``objectName`` is the label, as the app and the tests find controls by their label.
    Subclasses build their body and call :meth:`_set_body`.
    """

    def __init__(self, label: str, unit: str = "", tooltip: str = "", parent: QWidget | None = None) -> None:
        super().__init__(parent)
        if not label:
            raise ValueError("A panel object needs a label: it is how the diagram and the tests find it.")
        self.setObjectName(label)
        self.setProperty("class", "LabelledWidget")
        apply_panel_style(self)
        self._label = QLabel(label, self)
        self._label.setProperty("role", "label")
        self._unit = QLabel(unit, self)
        self._unit.setProperty("role", "unit")
        self._unit.setVisible(bool(unit))
        self._row = QHBoxLayout()
        self._row.setContentsMargins(0, 0, 0, 0)
        self._row.setSpacing(4)
        outer = QVBoxLayout(self)
        outer.setContentsMargins(4, 2, 4, 2)
        outer.setSpacing(2)
        outer.addWidget(self._label, 0, Qt.AlignmentFlag.AlignLeft)
        outer.addLayout(self._row)
        self.setSizePolicy(QSizePolicy.Policy.Maximum, QSizePolicy.Policy.Maximum)
        self.setToolTip(tooltip or (f"{label} [{unit}]" if unit else label))

    # The label and unit are part of the VI: both readable and editable.
    def label(self) -> str:
        return self._label.text()

    def unit(self) -> str:
        return self._unit.text()

    def set_unit(self, unit: str) -> None:
        self._unit.setText(unit)
        self._unit.setVisible(bool(unit))

    def _set_body(self, body: QWidget, row: QBoxLayout | None = None) -> None:
        """Put ``body`` in the row, followed by the unit label; focus goes to the body."""
        layout = row or self._row
        layout.addWidget(body)
        layout.addWidget(self._unit, 0, Qt.AlignmentFlag.AlignVCenter)
        layout.addStretch(1)
        self.setFocusProxy(body)
