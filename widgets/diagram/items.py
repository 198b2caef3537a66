"""QGraphicsItems for one VI's block diagram, drawn in LabVIEW's manner.

`DiagramScene(vi)` builds a `LoopFrameItem` (the Simulation Loop, with its parameter node in the
top-left corner), one `BlockItem` per block (its label above, `BlockType.icon_text(params)` inside,
ports on the left and right edges) and one `WireItem` per wire, routed with right angles.
"""
from __future__ import annotations

from PySide6.QtCore import QPointF, QRectF, Qt, Signal
from PySide6.QtGui import QBrush, QColor, QFont, QFontMetricsF, QPainter, QPainterPath, QPen
from PySide6.QtWidgets import (QGraphicsItem, QGraphicsPathItem, QGraphicsScene, QMenu, QStyleOptionGraphicsItem, QWidget)

from engines.blocks import get_block_type
from engines.diagram import VI, Block, Wire
from engines.diagram.flatten import resolve_subsystem, subsystem_ports

BLOCK_WIDTH = 110.0
BLOCK_HEIGHT = 46.0
PORT_SPACING = 16.0
LOOP_BORDER = 12.0  # the thick frame of the Simulation Loop, as LabVIEW draws it

DIAGRAM_BACKGROUND = QColor("#ffffff")
LOOP_COLOUR = QColor("#8a8f99")
LOOP_NODE = QColor("#f3f3f3")
BLOCK_FILL = QColor("#fdfae8")
TERMINAL_FILL = {"control": QColor("#f5d98b"), "indicator": QColor("#f5d98b"), "chart": QColor("#d7e7f7")}
BROKEN_COLOUR = QColor("#d02020")
WIRE_COLOUR = QColor("#ff7a00")  # LabVIEW's orange: double-precision numeric wires


def block_ports(block: Block, vi: VI | None = None) -> tuple[list[str], list[str]]:
    """(input names, output names) of a block; a subsystem's come from the VI it names."""
    kind = get_block_type(block.type)
    if kind is None:
        return [], []
    params = kind.resolved(block.params)
    if block.type == "Subsystem" and vi is not None:
        sub, _problem = resolve_subsystem(block, vi.folder)
        return subsystem_ports(sub) if sub is not None else ([], [])
    try:
        return list(kind.inputs(params)), list(kind.outputs(params))
    except Exception:  # a block with bad parameters still draws; the Error List says what is wrong
        return [], []


class BlockItem(QGraphicsItem):
    """One block: a rounded box with its icon text, its label above, and its ports."""

    def __init__(self, block: Block, inputs: list[str], outputs: list[str], broken: bool = False):
        super().__init__()
        self.block = block
        self.inputs = inputs
        self.outputs = outputs
        self.broken = broken
        kind = get_block_type(block.type)
        self.panel_kind = kind.panel_kind if kind else ""
        if kind is None:
            self.icon_text = f"? {block.type}"
        else:
            try:
                self.icon_text = kind.icon_text(kind.resolved(block.params))
            except Exception:
                self.icon_text = kind.name
        if self.panel_kind == "control":  # a terminal shows its value, as a numeric constant would
            value = block.params.get("value", 0.0)
            self.icon_text = f"{value:g} {block.params.get('unit', '')}".strip()
        elif self.panel_kind == "indicator":
            self.icon_text = "DBL"
        if block.type == "Subsystem":
            self.icon_text = self.icon_text.rsplit("/", 1)[-1].removesuffix(".lpvi")
        ports = max(len(inputs), len(outputs), 1)
        self.height = max(BLOCK_HEIGHT, PORT_SPACING * (ports + 1))
        self.setPos(QPointF(*block.position))
        self.setToolTip(f"{block.name} ({block.type})\n{kind.description if kind else 'unknown block type'}")
        self.setData(0, block.id)

    def boundingRect(self) -> QRectF:  # noqa: N802 (Qt override)
        return QRectF(-4, -18, BLOCK_WIDTH + 8, self.height + 22)

    def body_rect(self) -> QRectF:
        return QRectF(0, 0, BLOCK_WIDTH, self.height)

    def input_point(self, port: str) -> QPointF:
        """Where a wire enters the named input port, in scene coordinates."""
        return self.mapToScene(QPointF(0, self._port_y(self.inputs, port)))

    def output_point(self, port: str) -> QPointF:
        return self.mapToScene(QPointF(BLOCK_WIDTH, self._port_y(self.outputs, port)))

    def port_at(self, scene_point: QPointF, reach: float = 7.0) -> tuple[str, str] | None:
        """('in' | 'out', port name) of the terminal under a scene point, or None."""
        p = self.mapFromScene(scene_point)
        for names, x, side in ((self.inputs, 0.0, "in"), (self.outputs, BLOCK_WIDTH, "out")):
            for name in names:
                if abs(p.x() - x) <= reach and abs(p.y() - self._port_y(names, name)) <= reach:
                    return side, name
        return None

    def itemChange(self, change, value):  # noqa: N802 (Qt override)
        if change == QGraphicsItem.GraphicsItemChange.ItemPositionHasChanged and self.scene() is not None:
            moved = getattr(self.scene(), "block_moved", None)
            if moved is not None:
                moved(self)
        return super().itemChange(change, value)

    def _port_y(self, names: list[str], port: str) -> float:
        index = names.index(port) if port in names else 0
        return self.height * (index + 1) / (len(names) + 1) if names else self.height / 2

    def paint(self, painter: QPainter, option: QStyleOptionGraphicsItem, widget: QWidget | None = None) -> None:
        painter.setRenderHint(QPainter.RenderHint.Antialiasing)
        body = self.body_rect()
        fill = TERMINAL_FILL.get(self.panel_kind, BLOCK_FILL)
        painter.setBrush(QBrush(fill))
        painter.setPen(QPen(BROKEN_COLOUR if self.broken else QColor("#404040"), 2.0 if self.broken else 1.2))
        painter.drawRoundedRect(body, 4, 4)
        if self.isSelected():  # the Error List's Show Error selects the block
            painter.setBrush(Qt.BrushStyle.NoBrush)
            painter.setPen(QPen(QColor("#2050c0"), 2, Qt.PenStyle.DashLine))
            painter.drawRect(body.adjusted(-4, -4, 4, 4))
        painter.setPen(QColor("#000000"))
        font = QFont(painter.font())
        font.setPointSizeF(8.5)
        painter.setFont(font)
        text = QFontMetricsF(font).elidedText(self.icon_text, Qt.TextElideMode.ElideRight, BLOCK_WIDTH - 12)
        painter.drawText(body.adjusted(6, 2, -6, -2), Qt.AlignmentFlag.AlignCenter, text)
        label_font = QFont(font)
        label_font.setBold(True)
        painter.setFont(label_font)
        painter.drawText(QRectF(-4, -17, BLOCK_WIDTH + 8, 15), Qt.AlignmentFlag.AlignCenter,
                         QFontMetricsF(label_font).elidedText(self.block.name, Qt.TextElideMode.ElideRight,
                                                              BLOCK_WIDTH + 8))
        painter.setPen(QPen(QColor("#404040"), 1))
        painter.setBrush(WIRE_COLOUR)
        for names, x in ((self.inputs, 0.0), (self.outputs, BLOCK_WIDTH)):
            for name in names:
                y = self._port_y(names, name)
                painter.drawRect(QRectF(x - 3, y - 3, 6, 6))


class WireItem(QGraphicsPathItem):
    """A wire from an output port to an input port, drawn with right-angle bends."""

    def __init__(self, wire: Wire, start: QPointF, end: QPointF, broken: bool = False, index: int = -1):
        super().__init__()
        self.wire = wire
        self.broken = broken
        self.index = index  # the wire's place in the diagram's list
        self.setPath(self.route(start, end, wire.points))
        pen = QPen(BROKEN_COLOUR if broken else WIRE_COLOUR, 2.0)
        if broken:
            pen.setStyle(Qt.PenStyle.DashLine)
        self.setPen(pen)
        self.setZValue(-1)
        self.setToolTip(f"{wire.source} → {wire.target}")

    @staticmethod
    def route(start: QPointF, end: QPointF, bends: list[tuple[float, float]]) -> QPainterPath:
        path = QPainterPath(start)
        if bends and QPointF(*bends[-1]) == end:
            bends = bends[:-1]  # a dangling wire's loose end: routed like any other end
        for x, y in bends:
            path.lineTo(QPointF(x, y))
        if bends:
            path.lineTo(end)
            return path
        if end.x() >= start.x() + 10:
            middle = (start.x() + end.x()) / 2
            path.lineTo(QPointF(middle, start.y()))
            path.lineTo(QPointF(middle, end.y()))
        else:  # a feedback wire: out to the right, round below, back in from the left
            below = max(start.y(), end.y()) + 70
            path.lineTo(QPointF(start.x() + 14, start.y()))
            path.lineTo(QPointF(start.x() + 14, below))
            path.lineTo(QPointF(end.x() - 14, below))
            path.lineTo(QPointF(end.x() - 14, end.y()))
        path.lineTo(end)
        return path


class LoopFrameItem(QGraphicsItem):
    """The Simulation Loop: a thick grey frame with the parameter node at its top-left corner.

    Right-clicking the border (see `DiagramView.contextMenuEvent`) offers "Configure Simulation
    Parameters..."; the scene's `configureRequested` signal carries that to whoever owns the VI.
    """

    def __init__(self, bounds: tuple[float, float, float, float], solver_text: str = ""):
        super().__init__()
        self.rect = QRectF(*bounds)
        self.solver_text = solver_text
        self.setZValue(-2)
        self.setToolTip("Simulation Loop: right-click the border to configure the simulation parameters")

    def boundingRect(self) -> QRectF:  # noqa: N802 (Qt override)
        return self.rect.adjusted(-2, -2, 2, 2)

    def shape(self) -> QPainterPath:
        # Only the border is the loop; clicks inside belong to the diagram.
        outer, inner = QPainterPath(), QPainterPath()
        outer.addRect(self.rect)
        inner.addRect(self.rect.adjusted(LOOP_BORDER, LOOP_BORDER, -LOOP_BORDER, -LOOP_BORDER))
        return outer.subtracted(inner)

    def on_border(self, scene_point: QPointF) -> bool:
        return self.shape().contains(self.mapFromScene(scene_point))

    def paint(self, painter: QPainter, option: QStyleOptionGraphicsItem, widget: QWidget | None = None) -> None:
        painter.setPen(Qt.PenStyle.NoPen)
        painter.setBrush(LOOP_COLOUR)
        painter.drawPath(self.shape())
        node = QRectF(self.rect.left() + 2, self.rect.top() + 2, 150, 34)
        painter.setBrush(LOOP_NODE)
        painter.setPen(QPen(QColor("#404040"), 1))
        painter.drawRect(node)
        font = QFont(painter.font())
        font.setPointSizeF(7.5)
        painter.setFont(font)
        painter.drawText(node.adjusted(4, 1, -2, -1), Qt.AlignmentFlag.AlignLeft | Qt.AlignmentFlag.AlignVCenter,
                         "Simulation Loop\n" + self.solver_text)


class DiagramScene(QGraphicsScene):
    """The items of one VI's diagram. Broken blocks (named by the Error List) are outlined red."""

    configureRequested = Signal()

    def __init__(self, vi: VI, broken_blocks: set[str] | frozenset[str] = frozenset(), parent=None,
                 editable: bool = False):
        super().__init__(parent)
        self.vi = vi
        self.editable = editable  # the editor's scene: blocks selectable and movable, wires selectable
        self.setBackgroundBrush(DIAGRAM_BACKGROUND)
        self.loop: LoopFrameItem | None = None
        self.blocks: dict[str, BlockItem] = {}
        self.wires: list[WireItem] = []
        self.rebuild(broken_blocks)

    def rebuild(self, broken_blocks: set[str] | frozenset[str] = frozenset()) -> None:
        from engines.diagram.edit import broken_wires

        selected = {i.block.id for i in self.selectedItems() if isinstance(i, BlockItem)}
        self.clear()
        vi = self.vi
        broken_indices = set(broken_wires(vi))
        prm = vi.simulation
        self.loop = LoopFrameItem(vi.diagram.loop_bounds, f"{prm.solver}, {prm.step_size:g} s")
        self.addItem(self.loop)
        self.blocks = {}
        for block in vi.diagram.blocks:
            inputs, outputs = block_ports(block, vi)
            item = BlockItem(block, inputs, outputs, broken=block.id in broken_blocks)
            if self.editable:
                item.setFlag(QGraphicsItem.GraphicsItemFlag.ItemIsSelectable, True)
                item.setFlag(QGraphicsItem.GraphicsItemFlag.ItemIsMovable, True)
                item.setFlag(QGraphicsItem.GraphicsItemFlag.ItemSendsGeometryChanges, True)
                item.setSelected(block.id in selected)
            self.blocks[block.id] = item
            self.addItem(item)
        self.wires = []
        for index, wire in enumerate(vi.diagram.wires):
            ends = self._wire_ends(wire)
            if ends is None:
                continue  # a wire to a missing block, with nowhere to draw it: the Error List names it
            item = WireItem(wire, ends[0], ends[1], index in broken_indices, index)
            if self.editable:
                item.setFlag(QGraphicsItem.GraphicsItemFlag.ItemIsSelectable, True)
            self.wires.append(item)
            self.addItem(item)
        self.setSceneRect(self.itemsBoundingRect().adjusted(-20, -20, 20, 20))

    def _wire_ends(self, wire: Wire) -> tuple[QPointF, QPointF] | None:
        """Where a wire starts and ends; a dangling end (no such block) sits at its last routing point."""
        source, target = self.blocks.get(wire.source.block), self.blocks.get(wire.target.block)
        if source is None and target is None:
            return None
        if (source is None or target is None) and not wire.points:
            return None
        loose = QPointF(*wire.points[-1]) if wire.points else QPointF()
        start = source.output_point(wire.source.port) if source is not None else loose
        end = target.input_point(wire.target.port) if target is not None else loose
        return start, end

    def block_moved(self, item: BlockItem) -> None:
        """Wires follow a block while it is dragged."""
        for wire_item in self.wires:
            w = wire_item.wire
            if item.block.id in (w.source.block, w.target.block):
                ends = self._wire_ends(w)
                if ends is not None:
                    bends = w.points if w.source.block in self.blocks and w.target.block in self.blocks else w.points[:-1]
                    wire_item.setPath(WireItem.route(ends[0], ends[1], bends))

    def loop_menu(self) -> QMenu:
        menu = QMenu()
        menu.setObjectName("Simulation Loop.menu")
        menu.addAction("Configure Simulation Parameters...").triggered.connect(lambda _=False: self.configureRequested.emit())
        return menu
