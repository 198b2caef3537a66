"""Undo commands of the diagram editor: each edit is one QUndoCommand holding the VI's state
before and after it (`engines.diagram.edit.snapshot`), so undo and redo restore exactly the model
the edit left, and the scene is rebuilt from the model (it never holds state of its own)."""
from __future__ import annotations

from typing import Any, Callable

from PySide6.QtGui import QUndoCommand

from engines.diagram.edit import restore


class EditCommand(QUndoCommand):
    """One edit: `before` and `after` snapshots of the VI; `refresh` redraws the scene afterwards."""

    def __init__(self, text: str, vi, before: dict[str, Any], after: dict[str, Any], refresh: Callable[[], None]):
        super().__init__(text)
        self.vi = vi
        self.before = before
        self.after = after
        self.refresh = refresh

    def redo(self) -> None:
        restore(self.vi, self.after)
        self.refresh()

    def undo(self) -> None:
        restore(self.vi, self.before)
        self.refresh()
