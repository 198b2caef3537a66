"""A multifunction panel meter: V (L-N), I, P, Q, PF with lag/lead and a reverse-power sign.

Resolution as spec 4.7: V 0.1 V, I 0.01 A, P and Q 0.001 kW/kVAR, PF 0.001. The meter shows what
it is given; the bench filters the values as a real meter's display does.
"""
from __future__ import annotations

from PySide6.QtCore import Qt
from PySide6.QtWidgets import QFrame, QGridLayout, QLabel, QWidget

from labpanel.engines.plants.facts import pf_label

ROWS = (("V", "V"), ("I", "A"), ("P", "kW"), ("Q", "kVAR"), ("PF", ""))


def pf_text(pf: float, q_kvar: float, p_kw: float) -> str:
    """The engine's "0.996 lead" / "0.800 lag" / "1.000" / "---", with "REV" for reverse active power."""
    return pf_label(pf, q_kvar) + (" REV" if p_kw < -0.0005 else "")


class LedReadout(QFrame):
    """A dark panel of named readings in red LED digits (a meter, or a converter's display).

    The value labels are named "<prefix> <name>" ("sending V", "STATCOM angle") for tests and help;
    each has a fixed width, so a changing reading never re-lays the window out.
    """

    def __init__(self, title: str, rows, prefix: str, value_width: int = 116, point_size: int = 12,
                 parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setObjectName(f"{prefix} {'meter' if self.__class__ is not LedReadout else 'display'}")
        self.setFrameShape(QFrame.Shape.StyledPanel)
        self.setStyleSheet("QFrame { background: #1c1c1c; border-radius: 6px; }"
                           "QLabel { color: #e8e8e8; background: transparent; }"
                           "QLabel[role='value'] { color: #ff4030; font-family: monospace; "
                           f"font-size: {point_size}pt; font-weight: bold; }}")
        grid = QGridLayout(self)
        grid.setContentsMargins(10, 6, 10, 6)
        grid.setVerticalSpacing(1)
        grid.addWidget(QLabel(f"<b>{title}</b>"), 0, 0, 1, 3)
        self.values: dict[str, QLabel] = {}
        for row, (name, unit) in enumerate(rows, start=1):
            grid.addWidget(QLabel(name), row, 0)
            value = QLabel("----")
            value.setProperty("role", "value")
            value.setObjectName(f"{prefix} {name}")
            value.setAlignment(Qt.AlignmentFlag.AlignRight | Qt.AlignmentFlag.AlignVCenter)
            value.setFixedWidth(value_width)
            self.values[name] = value
            grid.addWidget(value, row, 1)
            if unit:
                grid.addWidget(QLabel(unit), row, 2)

    def show_values(self, texts: dict[str, str]) -> None:
        for name, text in texts.items():
            if self.values[name].text() != text:
                self.values[name].setText(text)

    def text_of(self, name: str) -> str:
        return self.values[name].text()


class MultifunctionMeter(LedReadout):
    """One end's meter: V, I, P, Q, PF."""

    def __init__(self, title: str, prefix: str, parent: QWidget | None = None) -> None:
        super().__init__(title, ROWS, prefix, value_width=150, point_size=15, parent=parent)

    def show_reading(self, v: float, i: float, p_kw: float, q_kvar: float, pf: float) -> None:
        self.show_values({"V": f"{v:.1f}", "I": f"{i:.2f}", "P": f"{p_kw:.3f}", "Q": f"{q_kvar:.3f}",
                          "PF": pf_text(pf, q_kvar, p_kw) if i >= 0.005 else "---"})
