"""A QGraphicsView for a diagram: drag with the middle button or Space+drag to pan, Ctrl+wheel to zoom.

When it opens the view fits the whole diagram (zooming out if it must, never in beyond 100 %) and
keeps fitting as the window is resized, until the student zooms or clicks into it.
"""
from __future__ import annotations

from PySide6.QtCore import Qt
from PySide6.QtGui import QContextMenuEvent, QKeyEvent, QMouseEvent, QPainter, QResizeEvent, QShowEvent, QWheelEvent
from PySide6.QtWidgets import QGraphicsScene, QGraphicsView, QWidget

MIN_ZOOM, MAX_ZOOM = 0.2, 5.0


class DiagramView(QGraphicsView):
    def __init__(self, scene: QGraphicsScene, parent: QWidget | None = None):
        super().__init__(scene, parent)
        self.setRenderHints(QPainter.RenderHint.Antialiasing | QPainter.RenderHint.TextAntialiasing)
        self.setTransformationAnchor(QGraphicsView.ViewportAnchor.AnchorUnderMouse)
        self.setDragMode(QGraphicsView.DragMode.ScrollHandDrag)  # read-only: a left drag pans
        self.setAlignment(Qt.AlignmentFlag.AlignLeft | Qt.AlignmentFlag.AlignTop)
        self.auto_fit = True  # until the student zooms or clicks

    def zoom(self) -> float:
        return self.transform().m11()

    def zoom_by(self, factor: float) -> None:
        self.auto_fit = False
        target = min(MAX_ZOOM, max(MIN_ZOOM, self.zoom() * factor))
        self.scale(target / self.zoom(), target / self.zoom())

    def reset_zoom(self) -> None:
        self.auto_fit = False
        self.resetTransform()

    def fit_to_diagram(self) -> None:
        """Show the whole diagram: zoom out as far as needed (to MIN_ZOOM), never in beyond 100 %."""
        scene = self.scene()
        if scene is None:
            return
        rect = scene.sceneRect()
        viewport = self.viewport().size()
        if rect.isEmpty() or viewport.width() < 50 or viewport.height() < 50:
            return
        # Room for the scroll bars that appear if the fit is limited by MIN_ZOOM.
        factor = min(1.0, (viewport.width() - 4) / rect.width(), (viewport.height() - 4) / rect.height())
        factor = max(MIN_ZOOM, factor)
        self.resetTransform()
        self.scale(factor, factor)
        self.horizontalScrollBar().setValue(self.horizontalScrollBar().minimum())
        self.verticalScrollBar().setValue(self.verticalScrollBar().minimum())

    def showEvent(self, event: QShowEvent) -> None:  # noqa: N802 (Qt override)
        super().showEvent(event)
        if self.auto_fit:
            self.fit_to_diagram()

    def resizeEvent(self, event: QResizeEvent) -> None:  # noqa: N802 (Qt override)
        super().resizeEvent(event)
        if self.auto_fit and self.isVisible():
            self.fit_to_diagram()

    def mousePressEvent(self, event: QMouseEvent) -> None:  # noqa: N802 (Qt override)
        self.auto_fit = False
        super().mousePressEvent(event)

    def wheelEvent(self, event: QWheelEvent) -> None:  # noqa: N802 (Qt override)
        if event.modifiers() & Qt.KeyboardModifier.ControlModifier:
            self.zoom_by(1.15 if event.angleDelta().y() > 0 else 1 / 1.15)
            event.accept()
            return
        super().wheelEvent(event)

    def keyPressEvent(self, event: QKeyEvent) -> None:  # noqa: N802 (Qt override)
        if event.modifiers() & Qt.KeyboardModifier.ControlModifier and event.key() in (Qt.Key.Key_Plus, Qt.Key.Key_Equal):
            self.zoom_by(1.25)
        elif event.modifiers() & Qt.KeyboardModifier.ControlModifier and event.key() == Qt.Key.Key_Minus:
            self.zoom_by(1 / 1.25)
        elif event.modifiers() & Qt.KeyboardModifier.ControlModifier and event.key() == Qt.Key.Key_0:
            self.reset_zoom()
        else:
            super().keyPressEvent(event)

    def contextMenuEvent(self, event: QContextMenuEvent) -> None:  # noqa: N802 (Qt override)
        scene = self.scene()
        loop = getattr(scene, "loop", None)
        if loop is not None and loop.on_border(self.mapToScene(event.pos())):
            self.show_menu(scene.loop_menu(), event.globalPos())
            event.accept()
            return
        super().contextMenuEvent(event)

    def show_menu(self, menu, global_pos) -> None:
        """Pop up a context menu (its own method so tests can choose an entry without a blocking loop)."""
        menu.exec(global_pos)  # codegen-ok: Qt event loop, not Python exec
        menu.deleteLater()  # its chosen action has run; a menu is made afresh for each right-click
