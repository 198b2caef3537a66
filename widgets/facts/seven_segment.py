"""A seven-segment LED display, as on the FPGA and DSP kits.

Letters are drawn the way such kits spell them ("StAt", "SSSC", "nonE"); a '.' lights the
decimal point of the digit before it. Characters a seven-segment digit cannot show are blank.
"""
from __future__ import annotations

from PySide6.QtCore import QPointF, QSize, Qt
from PySide6.QtGui import QColor, QPainter, QPolygonF
from PySide6.QtWidgets import QSizePolicy, QWidget

# segments a (top), b (top right), c (bottom right), d (bottom), e (bottom left), f (top left), g (middle)
SEGMENTS = {
    "0": "abcdef", "1": "bc", "2": "abged", "3": "abgcd", "4": "fgbc", "5": "afgcd", "6": "afgedc",
    "7": "abc", "8": "abcdefg", "9": "abcdfg", "-": "g", "_": "d", " ": "",
    "A": "abcefg", "b": "cdefg", "C": "adef", "c": "deg", "d": "bcdeg", "E": "adefg", "F": "aefg",
    "G": "acdef", "H": "bcefg", "h": "cefg", "I": "ef", "J": "bcde", "L": "def", "n": "ceg", "N": "abcef",
    "o": "cdeg", "O": "abcdef", "P": "abefg", "r": "eg", "S": "afgcd", "t": "defg", "U": "bcdef",
    "u": "cde", "y": "bcdfg", "=": "dg",
}
LIT = QColor("#ff2a1a")
UNLIT = QColor("#3a0c08")
BACKGROUND = QColor("#140404")


def cells(text: str) -> list[tuple[str, bool]]:
    """`text` as (character, decimal point lit) per digit."""
    out: list[tuple[str, bool]] = []
    for ch in text:
        if ch == "." and out and not out[-1][1]:
            out[-1] = (out[-1][0], True)
        elif ch == ".":
            out.append((" ", True))
        else:
            out.append((ch, False))
    return out


def segments_of(ch: str) -> str:
    return SEGMENTS.get(ch, SEGMENTS.get(ch.upper(), SEGMENTS.get(ch.lower(), "")))


class SevenSegmentDisplay(QWidget):
    """`digits` seven-segment digits showing `text()` right-aligned (as a kit's display does)."""

    def __init__(self, digits: int = 10, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self._digits = digits
        self._text = ""
        self._geometry: tuple[tuple[int, int], list] | None = None  # the digits' polygons at this size
        self.setSizePolicy(QSizePolicy.Policy.Preferred, QSizePolicy.Policy.Fixed)
        self.setMinimumHeight(40)

    def text(self) -> str:
        return self._text

    def setText(self, text: str) -> None:  # noqa: N802 (Qt naming)
        if text != self._text:
            self._text = text
            self.update()

    def sizeHint(self) -> QSize:  # noqa: N802 (Qt override)
        return QSize(26 * self._digits + 12, 46)

    def paintEvent(self, _event) -> None:  # noqa: N802 (Qt override)
        painter = QPainter(self)
        painter.setRenderHint(QPainter.RenderHint.Antialiasing)
        painter.fillRect(self.rect(), BACKGROUND)
        shown = cells(self._text)[-self._digits:]
        shown = [(" ", False)] * (self._digits - len(shown)) + shown
        size = (self.width(), self.height())
        if self._geometry is None or self._geometry[0] != size:
            h = self.height() - 10.0
            w = min((self.width() - 12.0) / self._digits, h * 0.62)
            x0 = (self.width() - w * self._digits) / 2
            self._geometry = (size, [self._digit_shapes(x0 + k * w, 5.0, w * 0.78, h) for k in range(self._digits)])
        painter.setPen(Qt.PenStyle.NoPen)
        for (ch, dot), (shapes, dot_centre, dot_radius) in zip(shown, self._geometry[1]):
            lit = segments_of(ch)
            for name, poly in shapes.items():
                painter.setBrush(LIT if name in lit else UNLIT)
                painter.drawPolygon(poly)
            painter.setBrush(LIT if dot else UNLIT)
            painter.drawEllipse(dot_centre, dot_radius, dot_radius)
        painter.end()

    @staticmethod
    def _digit_shapes(x: float, y: float, w: float, h: float):
        """The seven segments' polygons and the decimal point of one digit cell."""
        t = max(2.0, w * 0.16)  # segment thickness
        slant = w * 0.12
        half = h / 2

        def bar(x1, y1, x2, y2):  # a segment from (x1, y1) to (x2, y2), horizontal or vertical
            if abs(y1 - y2) < 1e-6:
                pts = [(x1, y1), (x1 + t / 2, y1 - t / 2), (x2 - t / 2, y1 - t / 2), (x2, y1),
                       (x2 - t / 2, y1 + t / 2), (x1 + t / 2, y1 + t / 2)]
            else:
                pts = [(x1, y1), (x1 + t / 2, y1 + t / 2), (x2 + t / 2, y2 - t / 2), (x2, y2),
                       (x2 - t / 2, y2 - t / 2), (x1 - t / 2, y1 + t / 2)]
            return QPolygonF([QPointF(px + slant * (1 - (py - y) / h), py) for px, py in pts])

        left, right, top, mid, bottom = x + t / 2, x + w - t / 2, y + t / 2, y + half, y + h - t / 2
        shapes = {"a": bar(left, top, right, top), "g": bar(left, mid, right, mid), "d": bar(left, bottom, right, bottom),
                  "f": bar(left, top, left, mid), "b": bar(right, top, right, mid),
                  "e": bar(left, mid, left, bottom), "c": bar(right, mid, right, bottom)}
        return shapes, QPointF(x + w + t * 0.6, bottom), t * 0.55
