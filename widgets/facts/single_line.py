"""The rig's single-line diagram (spec 4.8) with live values and breaker states.

Drawn on a fixed 1000 x 300 canvas scaled to the widget. Live parts are drawn dark, dead ones
grey; a closed breaker is green, an open one white, a tripped one amber with "TRIP". A fault is
a red flash at its node. Clicking a breaker operates it, as its handle in the MCB row does.
"""
from __future__ import annotations

from PySide6.QtCore import QPointF, QRectF, Qt, Signal
from PySide6.QtGui import QColor, QFont, QPainter, QPen, QPixmap, QPolygonF
from PySide6.QtWidgets import QSizePolicy, QWidget

from labpanel.hardware.sim.facts_bench import BenchSnapshot

W, H = 1000.0, 300.0
LIVE = QColor("#202020")
DEAD = QColor("#b0b0b0")
BREAKER_FILL = {"on": QColor("#30b030"), "off": QColor("#ffffff"), "tripped": QColor("#f0a800")}
LIVE_VOLTS = 5.0
# where each rig's breakers sit on the canvas: (x, y, drawn vertically)
BREAKERS = {1: {1: (320, 70, False), 2: (240, 190, False), 3: (400, 190, False), 4: (840, 210, True),
                5: (320, 258, True)},
            2: {1: (240, 130, False), 2: (520, 200, True)}}


def breaker_box(x: float, y: float, vertical: bool) -> QRectF:
    return QRectF(x - 11, y - 14, 22, 28) if vertical else QRectF(x - 14, y - 11, 28, 22)


class SingleLineDiagram(QWidget):
    breakerClicked = Signal(int)  # the MCB number clicked

    def __init__(self, rig: int, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setObjectName("single-line diagram")
        self.rig = rig
        self.snapshot: BenchSnapshot | None = None
        self._breaker_boxes = {n: breaker_box(*where) for n, where in BREAKERS[rig].items()}
        self._cached: QPixmap | None = None
        self._cached_key: tuple | None = None
        self._static_pass = True
        self.setMinimumSize(640, 240)
        self.setSizePolicy(QSizePolicy.Policy.Expanding, QSizePolicy.Policy.Preferred)

    def show_snapshot(self, snapshot: BenchSnapshot) -> None:
        self.snapshot = snapshot
        self.update()

    def sizeHint(self):  # noqa: N802 (Qt override)
        from PySide6.QtCore import QSize

        return QSize(1000, 270)

    # -- geometry --------------------------------------------------------------------------------
    def _scale(self) -> tuple[float, float, float]:
        k = min(self.width() / W, self.height() / H)
        return k, (self.width() - W * k) / 2, (self.height() - H * k) / 2

    def mousePressEvent(self, event) -> None:  # noqa: N802 (Qt override)
        k, dx, dy = self._scale()
        point = QPointF((event.position().x() - dx) / k, (event.position().y() - dy) / k)
        for number, box in self._breaker_boxes.items():
            if box.adjusted(-6, -6, 6, 6).contains(point):
                self.breakerClicked.emit(number)
                return

    def breaker_centre(self, number: int) -> QPointF:
        """Where MCB `number` is drawn, in widget pixels (for tests and help)."""
        k, dx, dy = self._scale()
        c = self._breaker_boxes[number].center()
        return QPointF(c.x() * k + dx, c.y() * k + dy)

    # -- drawing ----------------------------------------------------------------------------------
    # Two passes: the drawing (wires, breakers, boxes, the line) is cached in a pixmap until a breaker,
    # a converter, the load or what is live changes; the values are drawn over it on every frame.
    def _static_key(self, s: BenchSnapshot) -> tuple:
        return (self.width(), self.height(), self.devicePixelRatioF(), tuple(b.handle for b in s.breakers),
                tuple((c.running, c.tripped) for c in s.converters), s.fault, s.load_kind, s.load_pct,
                s.solved.sssc.state, s.sending.V > LIVE_VOLTS, s.receiving.V > LIVE_VOLTS,
                s.displayed.v_midpoint > LIVE_VOLTS, s.solved.sending.I > 1e-4)

    def _begin(self, p: QPainter) -> None:
        p.setRenderHint(QPainter.RenderHint.Antialiasing)
        k, dx, dy = self._scale()
        p.translate(dx, dy)
        p.scale(k, k)
        font = QFont(self.font())
        font.setPointSizeF(8.5)
        p.setFont(font)

    def _draw(self, p: QPainter, s: BenchSnapshot, static: bool) -> None:
        self._static_pass = static
        if self.rig == 1:
            self._rig1(p, s)
        else:
            self._rig2(p, s)

    def paintEvent(self, _event) -> None:  # noqa: N802 (Qt override)
        s = self.snapshot
        if s is None:
            QPainter(self).fillRect(self.rect(), QColor("#fbfbf6"))
            return
        key = self._static_key(s)
        if key != self._cached_key:
            ratio = self.devicePixelRatioF()
            self._cached = QPixmap(int(self.width() * ratio), int(self.height() * ratio))
            self._cached.setDevicePixelRatio(ratio)
            self._cached.fill(QColor("#fbfbf6"))
            painter = QPainter(self._cached)
            self._begin(painter)
            self._draw(painter, s, static=True)
            painter.end()
            self._cached_key = key
        p = QPainter(self)
        p.drawPixmap(0, 0, self._cached)
        self._begin(p)
        self._draw(p, s, static=False)
        p.end()

    def _text(self, p: QPainter, rect: QRectF, align, text: str) -> None:
        """A value: drawn on every frame, over the cached drawing."""
        if not self._static_pass:
            p.setPen(QColor("#000000"))
            p.drawText(rect, align, text)

    def _wire(self, p: QPainter, live: bool, *points: tuple[float, float]) -> None:
        if not self._static_pass:
            return
        p.setPen(QPen(LIVE if live else DEAD, 3 if live else 2))
        for a, b in zip(points, points[1:]):
            p.drawLine(QPointF(*a), QPointF(*b))

    def _breaker(self, p: QPainter, s: BenchSnapshot, number: int) -> bool:
        state = s.breaker(number).handle
        x, y, vertical = BREAKERS[self.rig][number]
        box = self._breaker_boxes[number]
        if not self._static_pass:
            return state == "on"
        p.setPen(QPen(QColor("#404040"), 1.5))
        p.setBrush(BREAKER_FILL[state])
        p.drawRect(box)
        p.setPen(QColor("#000000"))
        label = f"MCB{number}" + (" TRIP" if state == "tripped" else "")
        if vertical:
            p.drawText(QRectF(x + 14, y - 9, 80, 18), Qt.AlignmentFlag.AlignVCenter, label)
        else:
            p.drawText(QRectF(x - 40, y - 30, 80, 16), Qt.AlignmentFlag.AlignCenter, label)
        return state == "on"

    def _box(self, p: QPainter, rect: QRectF, title: str, lines: list[str], live: bool, tripped: bool = False) -> None:
        if not self._static_pass:
            for n, text in enumerate(lines):
                self._text(p, QRectF(rect.left() + 2, rect.top() + 17 + 14 * n, rect.width() - 4, 14),
                           Qt.AlignmentFlag.AlignCenter, text)
            return
        p.setPen(QPen(QColor("#c00000") if tripped else (LIVE if live else DEAD), 2))
        p.setBrush(QColor("#ffe4e0") if tripped else QColor("#eef3ff") if live else QColor("#f2f2f2"))
        p.drawRoundedRect(rect, 4, 4)
        p.setPen(QColor("#000000"))
        bold = QFont(p.font())
        bold.setBold(True)
        normal = p.font()
        p.setFont(bold)
        p.drawText(QRectF(rect.left() + 2, rect.top() + 2, rect.width() - 4, 15), Qt.AlignmentFlag.AlignCenter, title)
        p.setFont(normal)

    def _meter(self, p: QPainter, x: float, y: float, name: str) -> None:
        if not self._static_pass:
            return
        p.setPen(QPen(QColor("#303030"), 1.5))
        p.setBrush(QColor("#ffffff"))
        p.drawEllipse(QPointF(x, y), 13, 13)
        p.drawText(QRectF(x - 13, y - 8, 26, 16), Qt.AlignmentFlag.AlignCenter, name)

    def _line(self, p: QPainter, x0: float, x1: float, y: float, live: bool, label: str) -> None:
        """The π sections as a chain of inductor humps with shunt capacitors."""
        if not self._static_pass:
            return
        self._wire(p, live, (x0, y), (x0 + 6, y))
        n = 5
        span = (x1 - x0 - 12) / n
        pen = QPen(LIVE if live else DEAD, 2)
        for k in range(n):
            left = x0 + 6 + k * span
            p.setPen(pen)
            p.setBrush(Qt.BrushStyle.NoBrush)
            for hump in range(3):
                p.drawArc(QRectF(left + 4 + hump * (span - 14) / 3, y - 7, (span - 14) / 3, 14), 0, 180 * 16)
            p.drawLine(QPointF(left + span - 10, y), QPointF(left + span, y))
            p.drawLine(QPointF(left + span, y), QPointF(left + span, y + 12))
            p.drawLine(QPointF(left + span - 6, y + 12), QPointF(left + span + 6, y + 12))
            p.drawLine(QPointF(left + span - 6, y + 16), QPointF(left + span + 6, y + 16))
        p.setPen(QColor("#404040"))
        p.drawText(QRectF(x0, y + 18, x1 - x0, 14), Qt.AlignmentFlag.AlignCenter, label)

    def _fault(self, p: QPainter, x: float, y: float) -> None:
        if not self._static_pass:
            return
        p.setPen(QPen(QColor("#e00000"), 2))
        p.setBrush(QColor("#ffd000"))
        bolt = QPolygonF([QPointF(x, y), QPointF(x + 10, y + 16), QPointF(x + 3, y + 16), QPointF(x + 12, y + 34),
                          QPointF(x - 4, y + 12), QPointF(x + 3, y + 12), QPointF(x - 4, y)])
        p.drawPolygon(bolt)
        p.drawText(QRectF(x - 30, y + 34, 70, 14), Qt.AlignmentFlag.AlignCenter, "FAULT")

    def _load_and_values(self, p: QPainter, s: BenchSnapshot, x: float, y: float, live: bool) -> None:
        kind = "R-L" if s.load_kind == "RL" else "R-C"
        self._wire(p, live, (x, y), (x + 50, y), (x + 50, y + 20))
        self._box(p, QRectF(x + 10, y + 20, 80, 48), "Load", [f"{kind} {s.load_pct:.0f} %"], live)

    def _source(self, p: QPainter, s: BenchSnapshot) -> bool:
        """The source inverter's box; True if the sending end is live."""
        src = s.converter("source")
        live = s.sending.V > LIVE_VOLTS
        self._box(p, QRectF(10, 100, 110, 60), "Source inverter",
                  [f"{s.sending.V:.1f} V", "running" if src.running else "tripped" if src.tripped else "stopped"],
                  live, src.tripped)
        return live

    def _statcom(self, p: QPainter, s: BenchSnapshot, breaker_on: bool, wire, rect: QRectF, title: str) -> None:
        """The STATCOM's box and its lead from its breaker."""
        st = s.converter("statcom")
        self._wire(p, breaker_on and st.running, *wire)
        self._box(p, rect, title, [f"I {s.displayed.statcom.I:.2f} A  Q {s.displayed.statcom.Q_kVAR:+.3f} kVAR",
                                   f"m {s.kit.m_st * 100:.1f} %  δ {s.kit.delta_st_deg:+.0f}°"], st.running, st.tripped)

    def _receiving_end(self, p: QPainter, s: BenchSnapshot, live: bool, meter_x: float) -> None:
        """R: the receiving-end meter, the load bank and a fault there."""
        self._wire(p, live, (760, 130), (840, 130))
        self._meter(p, meter_x, 130, "RE")
        self._text(p, QRectF(740, 96, 110, 14), Qt.AlignmentFlag.AlignCenter, f"R  {s.receiving.V:.1f} V")
        self._load_and_values(p, s, 840, 130, live)
        if s.fault == "R":
            self._fault(p, 870, 60)

    def _rig1(self, p: QPainter, s: BenchSnapshot) -> None:
        solved = s.solved
        v_s_live = self._source(p, s)
        self._wire(p, v_s_live, (120, 130), (200, 130))
        self._meter(p, 160, 130, "SE")
        on1 = self._breaker(p, s, 1)
        self._wire(p, v_s_live, (200, 130), (200, 70), (306, 70))
        series = s.solved.sssc.state
        live_after = solved.sending.I > 1e-4 or s.receiving.V > LIVE_VOLTS
        self._wire(p, v_s_live and on1, (334, 70), (450, 70), (450, 130))
        on2 = self._breaker(p, s, 2)
        self._wire(p, v_s_live, (200, 130), (200, 190), (226, 190))
        # the series transformer: line winding between MCB 2 and MCB 3, inverter winding down to MCB 5
        tr_live = v_s_live and on2
        self._wire(p, tr_live, (254, 190), (300, 190))
        if self._static_pass:
            p.setPen(QPen(LIVE if tr_live else DEAD, 2))
            p.setBrush(Qt.BrushStyle.NoBrush)
            p.drawEllipse(QPointF(320, 190), 16, 16)
            p.drawEllipse(QPointF(320, 214), 16, 16)
        on3 = self._breaker(p, s, 3)
        self._wire(p, tr_live, (336, 190), (386, 190))
        self._wire(p, live_after and on3, (414, 190), (450, 190), (450, 130))
        self._text(p, QRectF(250, 150, 140, 14), Qt.AlignmentFlag.AlignCenter, f"series tr. 2:1 - {series}")
        on5 = self._breaker(p, s, 5)
        self._wire(p, tr_live, (320, 230), (320, 244))
        sssc = s.converter("sssc")
        self._wire(p, on5 and sssc.running, (320, 272), (320, 280), (370, 280))
        self._box(p, QRectF(370, 250, 150, 46), "SSSC inverter",
                  [f"|Vse| {s.displayed.sssc.amplitude_V:.1f} V  θ {s.kit.theta_se_deg:+.0f}°"], sssc.running, sssc.tripped)
        # S' and the line
        self._text(p, QRectF(420, 104, 60, 14), Qt.AlignmentFlag.AlignCenter, "S'")
        line_live = s.receiving.V > LIVE_VOLTS or s.displayed.v_midpoint > LIVE_VOLTS
        self._line(p, 450, 760, 130, line_live, "10 π sections, 300 km")
        self._text(p, QRectF(560, 96, 100, 14), Qt.AlignmentFlag.AlignCenter, f"M  {s.displayed.v_midpoint:.1f} V")
        if s.fault == "M":
            self._fault(p, 600, 90)
        self._receiving_end(p, s, line_live, meter_x=790)
        # the STATCOM at R through MCB 4
        on4 = self._breaker(p, s, 4)
        self._wire(p, line_live, (840, 130), (840, 196))
        self._statcom(p, s, on4, ((840, 224), (840, 250), (760, 250)), QRectF(610, 228, 150, 60), "STATCOM inverter")
        self._text(p, QRectF(150, 30, 140, 14), Qt.AlignmentFlag.AlignCenter, f"I_S {s.sending.I:.2f} A")
        self._text(p, QRectF(760, 150, 80, 14), Qt.AlignmentFlag.AlignCenter, f"I_R {s.receiving.I:.2f} A")

    def _rig2(self, p: QPainter, s: BenchSnapshot) -> None:
        v_s_live = self._source(p, s)
        self._wire(p, v_s_live, (120, 130), (226, 130))
        self._meter(p, 170, 130, "SE")
        on1 = self._breaker(p, s, 1)
        line_live = s.receiving.V > LIVE_VOLTS or s.displayed.v_midpoint > LIVE_VOLTS
        self._wire(p, v_s_live and on1, (254, 130), (290, 130))
        self._text(p, QRectF(260, 104, 60, 14), Qt.AlignmentFlag.AlignCenter, "S'")
        self._line(p, 290, 520, 130, line_live, "π1 ... π5 (150 km)")
        self._line(p, 520, 760, 130, line_live, "π6 ... π10 (150 km)")
        self._text(p, QRectF(470, 96, 100, 14), Qt.AlignmentFlag.AlignCenter, f"M  {s.displayed.v_midpoint:.1f} V")
        if s.fault == "M":
            self._fault(p, 540, 60)
        on2 = self._breaker(p, s, 2)
        self._wire(p, line_live, (520, 130), (520, 186))
        self._statcom(p, s, on2, ((520, 214), (520, 240), (440, 240)), QRectF(270, 220, 170, 62),
                      "STATCOM (110:127 V)")
        self._receiving_end(p, s, line_live, meter_x=800)
        self._text(p, QRectF(130, 150, 100, 14), Qt.AlignmentFlag.AlignCenter, f"I_S {s.sending.I:.2f} A")
        self._text(p, QRectF(760, 150, 80, 14), Qt.AlignmentFlag.AlignCenter, f"I_R {s.receiving.I:.2f} A")
