"""A 'student' fixture: drives the diagram editor with simulated mouse and keyboard, as a student would."""
from __future__ import annotations

import pytest
from PySide6.QtCore import QPoint, QPointF, Qt
from PySide6.QtTest import QTest
from PySide6.QtWidgets import QApplication, QLineEdit

from labpanel.engines.diagram import VI
from labpanel.widgets.diagram.editor import DiagramEditor


class Student:
    def __init__(self, qtbot):
        self.qtbot = qtbot

    # -- where things are on screen ---------------------------------------------------------------
    @staticmethod
    def viewport_point(editor: DiagramEditor, scene_point: QPointF) -> QPoint:
        editor.view.ensureVisible(scene_point.x() - 5, scene_point.y() - 5, 10, 10, 20, 20)
        return editor.view.mapFromScene(scene_point)

    def block_centre(self, editor: DiagramEditor, block_id: str) -> QPoint:
        item = editor.scene.blocks[block_id]
        return self.viewport_point(editor, item.mapToScene(item.body_rect().center()))

    def terminal(self, editor: DiagramEditor, block_id: str, port: str) -> QPoint:
        item = editor.scene.blocks[block_id]
        point = item.output_point(port) if port in item.outputs else item.input_point(port)
        assert port in item.outputs or port in item.inputs, f"{block_id} has no terminal {port!r}"
        return self.viewport_point(editor, point)

    # -- gestures ------------------------------------------------------------------------------------
    def place_loop(self, editor: DiagramEditor, at: tuple[float, float]) -> None:
        """Step 3: click the palette's Simulation Loop, then the diagram where its top-left corner goes."""
        item = editor.palette.entry("Simulation Loop")
        assert item is not None
        tree = editor.palette.tree
        tree.scrollToItem(item)
        QTest.mouseClick(tree.viewport(), Qt.MouseButton.LeftButton, pos=tree.visualItemRect(item).center())
        QTest.mouseClick(editor.view.viewport(), Qt.MouseButton.LeftButton,
                         pos=self.viewport_point(editor, QPointF(*at)))

    def place(self, editor: DiagramEditor, entry: str, at: tuple[float, float]) -> str:
        """Click the palette entry, then click the diagram: the new block's id."""
        item = editor.palette.entry(entry)
        assert item is not None, entry
        tree = editor.palette.tree
        tree.scrollToItem(item)
        QTest.mouseClick(tree.viewport(), Qt.MouseButton.LeftButton, pos=tree.visualItemRect(item).center())
        before = {b.id for b in editor.vi.diagram.blocks}
        QTest.mouseClick(editor.view.viewport(), Qt.MouseButton.LeftButton,
                         pos=self.viewport_point(editor, QPointF(*at)))
        new = [b.id for b in editor.vi.diagram.blocks if b.id not in before]
        assert len(new) == 1, f"placing {entry} made {new}"
        return new[0]

    def drag_from_palette(self, editor: DiagramEditor, entry: str, at: tuple[float, float]) -> None:
        """Press on a palette entry, drag it out of the palette and drop it on the diagram at `at`.

        Qt's drag loop blocks (and offscreen it drops nothing), so the drag the palette starts is
        caught at `run_drag` and its drop is delivered to the diagram as the window system would."""
        from PySide6.QtGui import QDragEnterEvent, QDragMoveEvent, QDropEvent

        item = editor.palette.entry(entry)
        assert item is not None, entry
        tree = editor.palette.tree
        tree.scrollToItem(item)
        drags = []
        tree.run_drag = drags.append
        start = tree.visualItemRect(item).center()
        QTest.mousePress(tree.viewport(), Qt.MouseButton.LeftButton, pos=start)
        for k in range(1, 4):
            QTest.mouseMove(tree.viewport(), start + QPoint(15 * k, 4 * k))
        QTest.mouseRelease(tree.viewport(), Qt.MouseButton.LeftButton, pos=start + QPoint(45, 12))
        del tree.run_drag
        assert drags, f"dragging {entry} started no drag"
        mime = drags[0].mimeData()
        vp = editor.view.viewport()
        target = QPointF(self.viewport_point(editor, QPointF(*at)))
        copy, left = Qt.DropAction.CopyAction, Qt.MouseButton.LeftButton
        for event in (QDragEnterEvent(target, copy, mime, left, Qt.KeyboardModifier.NoModifier),
                      QDragMoveEvent(target, copy, mime, left, Qt.KeyboardModifier.NoModifier)):
            QApplication.sendEvent(vp, event)
            assert event.isAccepted(), "the diagram refused the palette entry"
        QApplication.sendEvent(vp, QDropEvent(target, copy, mime, left, Qt.KeyboardModifier.NoModifier))

    def drag(self, editor: DiagramEditor, start: QPoint, end: QPoint) -> None:
        vp = editor.view.viewport()
        QTest.mousePress(vp, Qt.MouseButton.LeftButton, pos=start)
        for k in range(1, 5):
            QTest.mouseMove(vp, start + (end - start) * (k / 4))
        QTest.mouseRelease(vp, Qt.MouseButton.LeftButton, pos=end)

    def wire(self, editor: DiagramEditor, a: str, b: str) -> None:
        """Drag from terminal 'block.port' to terminal 'block.port'."""
        (ab, ap), (bb, bp) = a.split(".", 1), b.split(".", 1)
        start = self.terminal(editor, ab, ap)
        end = self.terminal(editor, bb, bp)
        n = len(editor.vi.diagram.wires)
        self.drag(editor, start, end)
        assert len(editor.vi.diagram.wires) == n + 1, f"no wire from {a} to {b}"

    def box_select(self, editor: DiagramEditor, top_left: tuple[float, float], bottom_right: tuple[float, float]):
        editor.view.ensureVisible(top_left[0], top_left[1], 1, 1)
        start = editor.view.mapFromScene(QPointF(*top_left))
        end = editor.view.mapFromScene(QPointF(*bottom_right))
        self.drag(editor, start, end)

    def configure(self, editor: DiagramEditor, block_id: str, label: str | None = None, **fields) -> None:
        """Double-click the block, type into its parameter fields, click OK."""
        dialogs = []
        editor.dialog_hook = dialogs.append
        QTest.mouseDClick(editor.view.viewport(), Qt.MouseButton.LeftButton, pos=self.block_centre(editor, block_id))
        editor.dialog_hook = None
        assert dialogs, f"double-clicking {block_id} opened no dialog"
        dialog = dialogs[0]
        dialog.show()
        if label is not None:
            self.type_into(dialog.label_edit, label)
        for name, text in fields.items():
            field = dialog.fields[name]
            if isinstance(field, QLineEdit):
                self.type_into(field, str(text))
            else:
                field.setCurrentText(str(text))
        ok = dialog.buttons.button(dialog.buttons.StandardButton.Ok)
        assert ok.isEnabled(), dialog.summary.text() or [p.text() for p in dialog.problems.values() if p.text()]
        QTest.mouseClick(ok, Qt.MouseButton.LeftButton)

    @staticmethod
    def type_into(field: QLineEdit, text: str) -> None:
        field.setFocus()
        field.selectAll()
        QTest.keyClick(field, Qt.Key.Key_Delete)
        QTest.keyClicks(field, text)

    def terminal_menu_choose(self, editor: DiagramEditor, block_id: str, port: str, choice: str) -> None:
        """Right-click a terminal and choose Create > choice."""
        menus = []
        editor.view.show_menu = lambda menu, _pos: menus.append(menu)
        pos = self.terminal(editor, block_id, port)
        from PySide6.QtGui import QContextMenuEvent
        event = QContextMenuEvent(QContextMenuEvent.Reason.Mouse, pos, editor.view.viewport().mapToGlobal(pos))
        QApplication.sendEvent(editor.view.viewport(), event)
        assert menus, "no terminal menu"
        create = next(a.menu() for a in menus[0].actions() if a.text() == "Create")
        next(a for a in create.actions() if a.text() == choice).trigger()

    # -- hovering and context menus -------------------------------------------------------------------
    @staticmethod
    def hover(editor: DiagramEditor, pos: QPoint) -> str:
        """Move the mouse (no button) to `pos` and wait for the tip strip: its text ('' when none shows)."""
        from PySide6.QtCore import QEvent
        from PySide6.QtGui import QHelpEvent
        from PySide6.QtWidgets import QToolTip

        vp = editor.view.viewport()
        QToolTip.hideText()
        QTest.mouseMove(vp, pos)
        # what Qt sends once the mouse has rested there
        QApplication.sendEvent(vp, QHelpEvent(QEvent.Type.ToolTip, pos, vp.mapToGlobal(pos)))
        return QToolTip.text() if QToolTip.isVisible() else ""

    @staticmethod
    def right_click(editor: DiagramEditor, pos: QPoint):
        """Right-click the diagram at `pos`: the context menu it pops up (None when there is none)."""
        from PySide6.QtGui import QContextMenuEvent

        menus = []
        editor.view.show_menu = lambda menu, _pos: menus.append(menu)
        vp = editor.view.viewport()
        QTest.mousePress(vp, Qt.MouseButton.RightButton, pos=pos)
        QTest.mouseRelease(vp, Qt.MouseButton.RightButton, pos=pos)
        QApplication.sendEvent(vp, QContextMenuEvent(QContextMenuEvent.Reason.Mouse, pos, vp.mapToGlobal(pos)))
        del editor.view.show_menu
        assert len(menus) <= 1, "one right-click popped up several menus"
        return menus[0] if menus else None

    @staticmethod
    def menu_texts(menu) -> list[str]:
        return [a.text() for a in menu.actions() if not a.isSeparator()]

    @staticmethod
    def choose(menu, path: str) -> None:
        """Choose an entry such as "Signal Arithmetic > Gain" from a menu (and its submenus)."""
        *submenus, last = path.split(" > ")
        for name in submenus:
            menu = next(a.menu() for a in menu.actions() if a.text() == name and a.menu() is not None)
        action = next((a for a in menu.actions() if a.text() == last), None)
        assert action is not None, f"{path!r} not in {[a.text() for a in menu.actions()]}"
        assert action.isEnabled(), f"{path!r} is disabled"
        action.trigger()


@pytest.fixture
def student(qtbot):
    return Student(qtbot)


@pytest.fixture
def editor(qtbot):
    ed = DiagramEditor(VI("Untitled"))
    qtbot.addWidget(ed)
    ed.resize(1400, 900)
    ed.show()
    qtbot.waitExposed(ed)
    return ed
