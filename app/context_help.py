"""Context Help (Ctrl+H), as LabVIEW's: a window that describes the object under the mouse or
selected, a front-panel control, indicator or chart, a PID Tuning slide, or a diagram block,
from its block type's description and its parameters' descriptions."""
from __future__ import annotations

import html

from PySide6.QtCore import QEvent, QObject, Qt
from PySide6.QtWidgets import QApplication, QDockWidget, QTextBrowser, QWidget

from labpanel.engines.blocks import get_block_type


def block_help(block) -> str:
    """HTML: the block's name and type, its type's description, and each parameter's description."""
    kind = get_block_type(block.type)
    if kind is None:
        return f"<b>{html.escape(block.name)}</b><p>Unknown block type {html.escape(block.type)}.</p>"
    params = kind.resolved(block.params)
    rows = []
    for p in kind.params:
        if not p.description:
            continue
        value = params.get(p.name)
        unit = f" {p.unit}" if p.unit else ""
        shown = html.escape(f"{value!r}{unit}") if not isinstance(value, (list, dict)) or len(repr(value)) < 60 else "…"
        rows.append(f"<li><b>{html.escape(p.name)}</b> = {shown}: {html.escape(p.description)}</li>")
    return (f"<h3>{html.escape(block.name)} <small>({html.escape(kind.name)})</small></h3>"
            f"<p>{html.escape(kind.description)}</p>" + (f"<ul>{''.join(rows)}</ul>" if rows else ""))


class ContextHelp(QObject):
    """The help dock of a VI's front panel window; follows the hovered or selected object."""

    def __init__(self, controller):
        super().__init__(controller)
        self.controller = controller
        window = controller.panel_window
        self.browser = QTextBrowser()
        self.browser.setObjectName("context help")
        self.dock = QDockWidget("Context Help", window)
        self.dock.setObjectName("Context Help dock")
        self.dock.setWidget(self.browser)
        window.addDockWidget(Qt.DockWidgetArea.RightDockWidgetArea, self.dock)
        self.dock.hide()
        self.block_id: str | None = None
        self.show_vi()
        QApplication.instance().installEventFilter(self)
        controller.diagram_window.scene.selectionChanged.connect(self._selection_changed)

    def toggle(self) -> None:
        self.dock.setVisible(not self.dock.isVisible())
        if self.dock.isVisible():
            self.dock.raise_()

    def show_vi(self) -> None:
        vi = self.controller.vi
        self.block_id = None
        self.browser.setHtml(f"<h3>{html.escape(vi.name)}</h3><p>{html.escape(vi.description or 'No description.')}</p>"
                             "<p><i>Move the mouse over a control, chart or slide, or select a block on the "
                             "diagram, to see its description here.</i></p>")

    def show_block(self, block_id: str) -> bool:
        block = self.controller.vi.diagram.block(block_id)
        if block is None:
            return False
        self.block_id = block_id
        self.browser.setHtml(block_help(block))
        return True

    def block_of(self, widget: QWidget | None) -> str | None:
        """The block a panel widget (or any widget inside it) shows."""
        panel = self.controller.panel_window.panel
        owners = {id(w): bid for bid, w in {**panel.controls, **panel.indicators, **panel.charts}.items()}
        tuning = self.controller.tuning
        if tuning is not None:
            owners.update({id(w): key.rsplit(".", 1)[0] for key, w in tuning.widget.sliders.items()})
        while widget is not None:
            if id(widget) in owners:
                return owners[id(widget)]
            widget = widget.parentWidget()
        return None

    def eventFilter(self, watched: QObject, event: QEvent) -> bool:  # noqa: N802 (Qt override)
        if event.type() == QEvent.Type.Enter and self.dock.isVisible() and isinstance(watched, QWidget):
            block_id = self.block_of(watched)
            if block_id is not None and block_id != self.block_id:
                self.show_block(block_id)
        return False

    def _selection_changed(self) -> None:
        try:
            items = self.controller.diagram_window.scene.selectedItems()
        except RuntimeError:
            return
        scene = self.controller.diagram_window.scene
        ids = {id(item): bid for bid, item in getattr(scene, "blocks", {}).items()}
        for item in items:
            if id(item) in ids:
                self.show_block(ids[id(item)])
                return

    def close(self) -> None:
        app = QApplication.instance()
        if app is not None:
            app.removeEventFilter(self)


def context_help(controller) -> ContextHelp:
    helper = getattr(controller, "_context_help", None)
    if helper is None:
        helper = controller._context_help = ContextHelp(controller)
    return helper
