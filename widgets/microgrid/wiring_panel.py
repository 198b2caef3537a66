"""The solar-wind wiring panel: terminal posts on a grey board and patch leads hung between them.

The widget is a view. It draws the posts it is given and the leads it is told exist, and asks for
changes through signals (``leadRequested``, ``leadRemoveRequested``); the bench decides and the
app hands the result back with :meth:`WiringPanelView.set_leads`. Mistakes the bench finds are
shown where they are: a red ring around each post involved and a numbered badge that names it.

Mouse: press on a post, drag, release on another post. Click a lead to select it; Delete (or its
right-click menu) removes it. Keyboard: the arrow keys move the focus ring from post to post,
Enter or Space picks up a lead at the focused post and Enter again plugs it in; Escape drops it;
Delete removes the leads on the focused post.
"""
from __future__ import annotations

from dataclasses import dataclass

from PySide6.QtCore import QPointF, QRectF, Qt, Signal
from PySide6.QtGui import QBrush, QColor, QFont, QKeyEvent, QPainter, QPainterPath, QPen
from PySide6.QtWidgets import (QGraphicsEllipseItem, QGraphicsItem, QGraphicsPathItem, QGraphicsRectItem,
                               QGraphicsScene, QGraphicsSimpleTextItem, QGraphicsView, QMenu, QWidget)

BOARD = QColor("#c8c4bc")
BLOCK_FILL = QColor("#e8e4dc")
POST_RADIUS = 9.0
LEAD_WIDTH = 5.0
FAULT = QColor("#d01010")
FOCUS = QColor("#2050c0")
# Patch leads as a lab has them: red between two + posts, black between two - posts, and
# yellow for a series link (+ of one panel to - of the next).
LEAD_COLOURS = {"++": QColor("#c81e1e"), "--": QColor("#202020"), "+-": QColor("#d8b000")}


@dataclass(frozen=True)
class Post:
    """One terminal post: its bench name (``"P1+"``), what the board prints beside it, + or -."""

    name: str
    caption: str
    polarity: str  # "+" or "-"
    x: float
    y: float


@dataclass(frozen=True)
class Block:
    """A labelled frame around a group of posts: one panel, the wind chain, the charger input."""

    caption: str
    x: float
    y: float
    width: float
    height: float


@dataclass(frozen=True)
class Fault:
    """A wiring mistake: the posts it is at and the sentence that explains it."""

    posts: tuple[str, ...]
    message: str


def lead_key(a: str, b: str) -> tuple[str, str]:
    """A lead is the same whichever end was plugged first."""
    return (a, b) if a <= b else (b, a)


def cable_path(start: QPointF, end: QPointF) -> QPainterPath:
    """A lead hanging under its own weight: a cubic that sags below both ends."""
    sag = 30.0 + 0.25 * abs(end.x() - start.x()) + 0.1 * abs(end.y() - start.y())
    path = QPainterPath(start)
    path.cubicTo(QPointF(start.x(), start.y() + sag), QPointF(end.x(), end.y() + sag), end)
    return path


class _PostItem(QGraphicsEllipseItem):
    def __init__(self, post: Post) -> None:
        r = POST_RADIUS
        super().__init__(-r, -r, 2 * r, 2 * r)
        self.post = post
        self.setPos(post.x, post.y)
        colour = QColor("#b01818") if post.polarity == "+" else QColor("#181818")
        self.setBrush(QBrush(colour))
        self.setPen(QPen(QColor("#606060"), 2))
        self.setZValue(2)
        self.setCacheMode(QGraphicsItem.CacheMode.DeviceCoordinateCache)  # a redraw blits, not re-renders
        self.setToolTip(f"{post.caption} ({post.name})")
        self.setAcceptHoverEvents(True)
        hole = QGraphicsEllipseItem(-3, -3, 6, 6, self)
        hole.setBrush(QBrush(QColor("#505050")))
        hole.setPen(QPen(Qt.PenStyle.NoPen))
        label = QGraphicsSimpleTextItem(post.caption, self)
        font = QFont()
        font.setPointSizeF(8)
        label.setFont(font)
        width = label.boundingRect().width()
        label.setPos(-width / 2, -r - 16)


class _LeadItem(QGraphicsPathItem):
    def __init__(self, key: tuple[str, str], path: QPainterPath, colour: QColor) -> None:
        super().__init__(path)
        self.key = key
        self.colour = colour
        self.setFlag(QGraphicsItem.GraphicsItemFlag.ItemIsSelectable, True)
        self.setZValue(3)
        self.setCacheMode(QGraphicsItem.CacheMode.DeviceCoordinateCache)
        self.setToolTip(f"Lead {key[0]} - {key[1]} (click, then Delete to remove it)")
        self._restyle()

    def _restyle(self) -> None:
        pen = QPen(self.colour.lighter(160) if self.isSelected() else self.colour, LEAD_WIDTH)
        pen.setCapStyle(Qt.PenCapStyle.RoundCap)
        self.setPen(pen)

    def itemChange(self, change, value):  # noqa: N802 (Qt override)
        if change == QGraphicsItem.GraphicsItemChange.ItemSelectedHasChanged:
            self._restyle()
        return super().itemChange(change, value)

    def shape(self) -> QPainterPath:
        # Clickable along the cable's whole thickness, not its enclosed area.
        from PySide6.QtGui import QPainterPathStroker

        stroker = QPainterPathStroker()
        stroker.setWidth(LEAD_WIDTH + 6)
        return stroker.createStroke(self.path())


class WiringPanelView(QGraphicsView):
    """The board, its posts and its leads; see the module text for mouse and keys."""

    leadRequested = Signal(str, str)  # noqa: N815 (Qt signal naming)
    leadRemoveRequested = Signal(str, str)  # noqa: N815
    postFocused = Signal(str)  # noqa: N815

    def __init__(self, blocks: list[Block], posts: list[Post], parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setObjectName("wiring panel")
        self.setScene(QGraphicsScene(self))
        self.setRenderHint(QPainter.RenderHint.Antialiasing)
        self.setBackgroundBrush(QBrush(BOARD))
        self.setFocusPolicy(Qt.FocusPolicy.StrongFocus)
        self.setViewportUpdateMode(QGraphicsView.ViewportUpdateMode.MinimalViewportUpdate)
        self._posts: dict[str, _PostItem] = {}
        self._leads: dict[tuple[str, str], _LeadItem] = {}
        self._fault_items: list[QGraphicsItem] = []
        self._faults: list[Fault] = []
        self._drag_from: str | None = None  # the post a lead is being carried from
        self._drag_item: QGraphicsPathItem | None = None
        for block in blocks:
            frame = QGraphicsRectItem(block.x, block.y, block.width, block.height)
            frame.setBrush(QBrush(BLOCK_FILL))
            frame.setPen(QPen(QColor("#707070"), 1.5))
            frame.setCacheMode(QGraphicsItem.CacheMode.DeviceCoordinateCache)
            title = QGraphicsSimpleTextItem(block.caption, frame)
            font = QFont()
            font.setBold(True)
            title.setFont(font)
            # The title at the top: the leads hang down from the posts, so they never cross it.
            title.setPos(block.x + (block.width - title.boundingRect().width()) / 2, block.y + 4)
            self.scene().addItem(frame)
        for post in posts:
            item = _PostItem(post)
            self._posts[post.name] = item
            self.scene().addItem(item)
        order = sorted(posts, key=lambda p: (p.y, p.x))
        self._focus_post = order[0].name if order else None
        self._focus_ring = QGraphicsEllipseItem(-POST_RADIUS - 5, -POST_RADIUS - 5, 2 * POST_RADIUS + 10,
                                                2 * POST_RADIUS + 10)
        self._focus_ring.setPen(QPen(FOCUS, 2.5, Qt.PenStyle.DashLine))
        self._focus_ring.setZValue(5)
        self._focus_ring.setVisible(False)
        self.scene().addItem(self._focus_ring)
        rect = self.scene().itemsBoundingRect().adjusted(-20, -20, 20, 60)
        self.scene().setSceneRect(rect)
        self.setMinimumSize(420, 240)

    # -- what the app tells it -----------------------------------------------------------------
    def post_names(self) -> list[str]:
        return list(self._posts)

    def post_position(self, name: str) -> QPointF:
        """Where a post is drawn, in view (widget) coordinates, for tests that drag as a student does."""
        return self.mapFromScene(self._posts[name].pos()).toPointF()

    def leads(self) -> list[tuple[str, str]]:
        return list(self._leads)

    def set_leads(self, leads: list[tuple[str, str]]) -> None:
        """Draw exactly these leads (the bench's list), keeping the ones already drawn."""
        wanted = {lead_key(a, b) for a, b in leads}
        for key in list(self._leads):
            if key not in wanted:
                self.scene().removeItem(self._leads.pop(key))
        for key in wanted - set(self._leads):
            a, b = (self._posts[k] for k in key)
            ends = a.post.polarity + b.post.polarity
            item = _LeadItem(key, cable_path(a.pos(), b.pos()), LEAD_COLOURS[ends if ends in LEAD_COLOURS else "+-"])
            self._leads[key] = item
            self.scene().addItem(item)

    def faults(self) -> list[Fault]:
        return list(self._faults)

    def set_faults(self, faults: list[Fault]) -> None:
        """Ring each post of each mistake in red and number it; the numbers match the app's list."""
        for item in self._fault_items:
            self.scene().removeItem(item)
        self._fault_items.clear()
        self._faults = list(faults)
        for number, fault in enumerate(faults, start=1):
            for name in fault.posts:
                post = self._posts.get(name)
                if post is None:
                    continue
                r = POST_RADIUS + 8
                ring = QGraphicsEllipseItem(post.x() - r, post.y() - r, 2 * r, 2 * r)
                ring.setPen(QPen(FAULT, 3))
                ring.setZValue(4)
                ring.setToolTip(fault.message)
                badge = QGraphicsSimpleTextItem(str(number))
                font = QFont()
                font.setBold(True)
                badge.setFont(font)
                badge.setBrush(QBrush(FAULT))
                badge.setPos(post.x() + r - 2, post.y() + 2)
                badge.setZValue(4)
                for item in (ring, badge):
                    self.scene().addItem(item)
                    self._fault_items.append(item)

    def fault_posts(self) -> set[str]:
        return {name for fault in self._faults for name in fault.posts}

    # -- mouse -------------------------------------------------------------------------------------
    def _post_at(self, view_pos) -> str | None:
        for item in self.items(view_pos):
            while item is not None and not isinstance(item, _PostItem):
                item = item.parentItem()
            if isinstance(item, _PostItem):
                return item.post.name
        return None

    def _lead_at(self, view_pos) -> _LeadItem | None:
        for item in self.items(view_pos):
            if isinstance(item, _LeadItem):
                return item
        return None

    def mousePressEvent(self, event) -> None:  # noqa: N802 (Qt override)
        name = self._post_at(event.position().toPoint())
        if event.button() == Qt.MouseButton.LeftButton and name is not None:
            self._set_focus_post(name)
            self._start_carry(name)
            event.accept()
            return
        super().mousePressEvent(event)

    def mouseMoveEvent(self, event) -> None:  # noqa: N802 (Qt override)
        if self._drag_from is not None:
            self._carry_to(self.mapToScene(event.position().toPoint()))
            event.accept()
            return
        super().mouseMoveEvent(event)

    def mouseReleaseEvent(self, event) -> None:  # noqa: N802 (Qt override)
        if self._drag_from is not None and event.button() == Qt.MouseButton.LeftButton:
            target = self._post_at(event.position().toPoint())
            if target is not None and target != self._drag_from:
                self._plug(target)
            elif target is None:
                self._drop_carry()
            # Released on the post it started from: a click, the lead stays in hand as with Enter.
            event.accept()
            return
        super().mouseReleaseEvent(event)

    def contextMenuEvent(self, event) -> None:  # noqa: N802 (Qt override)
        lead = self._lead_at(event.pos())
        if lead is None:
            return
        menu = QMenu(self)
        remove = menu.addAction(f"Remove lead {lead.key[0]} - {lead.key[1]}")
        if menu.exec(event.globalPos()) is remove:  # codegen-ok: Qt menu, not Python exec
            self.leadRemoveRequested.emit(*lead.key)
        menu.deleteLater()

    # -- keyboard ------------------------------------------------------------------------------------
    def keyPressEvent(self, event: QKeyEvent) -> None:  # noqa: N802 (Qt override)
        key = event.key()
        arrows = {Qt.Key.Key_Left: (-1, 0), Qt.Key.Key_Right: (1, 0), Qt.Key.Key_Up: (0, -1), Qt.Key.Key_Down: (0, 1)}
        if key in arrows and self._focus_post is not None:
            self._move_focus(*arrows[key])
        elif key in (Qt.Key.Key_Return, Qt.Key.Key_Enter, Qt.Key.Key_Space) and self._focus_post is not None:
            if self._drag_from is None:
                self._start_carry(self._focus_post)
            elif self._focus_post != self._drag_from:
                self._plug(self._focus_post)
        elif key == Qt.Key.Key_Escape and self._drag_from is not None:
            self._drop_carry()
        elif key in (Qt.Key.Key_Delete, Qt.Key.Key_Backspace):
            selected = [item for item in self.scene().selectedItems() if isinstance(item, _LeadItem)]
            targets = [item.key for item in selected] or [k for k in self._leads if self._focus_post in k]
            for lead in targets:
                self.leadRemoveRequested.emit(*lead)
        else:
            super().keyPressEvent(event)
            return
        event.accept()

    def focusInEvent(self, event) -> None:  # noqa: N802 (Qt override)
        self._show_focus_ring()
        super().focusInEvent(event)

    def focusOutEvent(self, event) -> None:  # noqa: N802 (Qt override)
        self._focus_ring.setVisible(False)
        super().focusOutEvent(event)

    def focused_post(self) -> str | None:
        return self._focus_post

    def carrying_from(self) -> str | None:
        """The post whose lead is in hand (picked up, not yet plugged), or None."""
        return self._drag_from

    def _move_focus(self, dx: int, dy: int) -> None:
        """To the nearest post in the arrow's direction (within a 45-degree cone), if there is one."""
        here = self._posts[self._focus_post].pos()
        best, best_score = None, None
        for name, item in self._posts.items():
            d = item.pos() - here
            along = d.x() * dx + d.y() * dy
            across = abs(d.x() * dy) + abs(d.y() * dx)
            if along <= 0 or across > along:
                continue
            score = along + 2 * across
            if best_score is None or score < best_score:
                best, best_score = name, score
        if best is not None:
            self._set_focus_post(best)
            if self._drag_from is not None:
                self._carry_to(self._posts[best].pos())

    def _set_focus_post(self, name: str) -> None:
        self._focus_post = name
        self._show_focus_ring()
        self.postFocused.emit(name)

    def _show_focus_ring(self) -> None:
        if self._focus_post is not None:
            self._focus_ring.setPos(self._posts[self._focus_post].pos())
            self._focus_ring.setVisible(self.hasFocus())

    # -- carrying a lead -----------------------------------------------------------------------------
    def _start_carry(self, name: str) -> None:
        self._drop_carry()
        self._drag_from = name
        self._drag_item = QGraphicsPathItem()
        pen = QPen(QColor("#606060"), LEAD_WIDTH, Qt.PenStyle.DashLine)
        pen.setCapStyle(Qt.PenCapStyle.RoundCap)
        self._drag_item.setPen(pen)
        self._drag_item.setZValue(6)
        self.scene().addItem(self._drag_item)
        self._carry_to(self._posts[name].pos() + QPointF(1, 1))

    def _carry_to(self, scene_pos: QPointF) -> None:
        if self._drag_item is not None:
            self._drag_item.setPath(cable_path(self._posts[self._drag_from].pos(), scene_pos))

    def _plug(self, target: str) -> None:
        source = self._drag_from
        self._drop_carry()
        self.leadRequested.emit(source, target)

    def _drop_carry(self) -> None:
        if self._drag_item is not None:
            self.scene().removeItem(self._drag_item)
        self._drag_item = None
        self._drag_from = None

    def resizeEvent(self, event) -> None:  # noqa: N802 (Qt override)
        super().resizeEvent(event)
        self.fitInView(self.sceneRect(), Qt.AspectRatioMode.KeepAspectRatio)


BLOCK_HEIGHT = 100.0
POST_Y = 64.0  # posts sit this far below a block's top, under the title and their + / - caption
# The bench's lower row, left to right: the charger (input, then output), the ammeter, the bank.
LOWER_ROW = (
    ("charger", "Battery charger", (("CHG IN+", "IN +"), ("CHG IN-", "IN -"), ("CHG OUT+", "OUT +"),
                                    ("CHG OUT-", "OUT -"))),
    ("ammeter", "DC ammeter", (("A+", "+"), ("A-", "-"))),
    ("battery bank", "Battery bank 300 V", (("BAT+", "+"), ("BAT-", "-"))),
)


def board_layout(terminals) -> tuple[list[Block], list[Post]]:
    """Where to draw the bench's terminals (objects with ``name``, ``group`` and ``polarity`` > 0 for
    +): the solar-wind wiring panel's posts in a row (a block per 90-V panel, the wind chain's boost
    output, the panel's output posts), and below them the charger, the ammeter and the bank, as the
    leads run from the roof's terminals to the battery."""
    names = {t.name: t for t in terminals}
    blocks, posts = [], []
    x = 0.0

    def block(caption: str, members: list[tuple[str, str]], width: float, top: float) -> None:
        nonlocal x
        blocks.append(Block(caption, x, top, width, BLOCK_HEIGHT))
        spacing = width / len(members)
        for k, (name, caption_text) in enumerate(members):
            polarity = "+" if names[name].polarity > 0 else "-"
            posts.append(Post(name, caption_text, polarity, x + spacing * (k + 0.5), top + POST_Y))
        x += width + 18.0

    panels = sorted({int(n[1:-1]) for n in names if n.startswith("P") and n[1:-1].isdigit()})
    for k in panels:
        block(f"Panel {k} (90 V)", [(f"P{k}+", "+"), (f"P{k}-", "-")], 90.0, 0.0)
    if "W+" in names:
        block("Wind (boost out)", [("W+", "+"), ("W-", "-")], 110.0, 0.0)
    if "OUT+" in names:
        block("Panel output", [("OUT+", "+"), ("OUT-", "-")], 110.0, 0.0)
    top_width = x
    placed = {p.name for p in posts}
    lower = [(caption, [(n, c) for n, c in members if n in names])
             for _group, caption, members in LOWER_ROW]
    lower = [(caption, members) for caption, members in lower if members]
    widths = [max(150.0, 60.0 * len(members)) for _caption, members in lower]
    x = max(0.0, (top_width - sum(widths) - 18.0 * (len(widths) - 1)) / 2)
    for (caption, members), width in zip(lower, widths):
        block(caption, members, width, 230.0)
    placed |= {n for _c, members in lower for n, _ in members}
    others = [n for n in names if n not in placed]
    if others:  # terminals this layout does not know: shown on a row of their own, never hidden
        x = 0.0
        block("Other terminals", [(n, n) for n in others], 60.0 * len(others), 400.0)
    return blocks, posts
