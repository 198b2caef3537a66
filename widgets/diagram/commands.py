"""Undo commands of the diagram editor: each edit is one QUndoCommand holding the VI's state
before and after it (`engines.diagram.edit.snapshot`), so undo and redo restore exactly the model
the edit left, and the scene is rebuilt from the model (it never holds state of its own).

Commands with the same `merge` key that follow each other become one (a slide dragged through
fifty values, a chart zoomed step by step: one undo each)."""
from __future__ import annotations

import zlib
from typing import Any, Callable

from PySide6.QtGui import QUndoCommand

from labpanel.engines.diagram.edit import restore


class EditCommand(QUndoCommand):
    """One edit: `before` and `after` snapshots of the VI; `refresh` redraws the scene afterwards."""

    def __init__(self, text: str, vi, before: dict[str, Any], after: dict[str, Any], refresh: Callable[[], None],
                 merge: str | None = None):
        super().__init__(text)
        self.vi = vi
        self.before = before
        self.after = after
        self.refresh = refresh
        self.merge = merge

    def id(self) -> int:  # noqa: A003 (Qt's name) - equal ids are offered to mergeWith
        return -1 if self.merge is None else zlib.crc32(self.merge.encode()) & 0x7FFFFFFF

    def mergeWith(self, other: QUndoCommand) -> bool:  # noqa: N802 (Qt override)
        if not isinstance(other, EditCommand) or other.merge != self.merge:
            return False
        self.after = other.after
        if self.after == self.before:
            self.setObsolete(True)  # moved there and back: no step left to undo
        return True

    def redo(self) -> None:
        restore(self.vi, self.after)
        self.refresh()

    def undo(self) -> None:
        restore(self.vi, self.before)
        self.refresh()
