"""The undo history of a VI document: each step holds the VI's state before and after it.

The states are `engines.diagram.edit.snapshot`s, so undo and redo give back exactly the model an
edit left. It keeps the rules of Qt's QUndoStack, which the editor used before: steps with the
same `merge` key that follow each other become one (a slide dragged through fifty values: one
undo), never across the saved state; a merged step that ends where it began is dropped; a new step
ends the redo history; the clean index marks the state that was saved.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any


@dataclass
class Step:
    text: str
    before: dict[str, Any]
    after: dict[str, Any]
    merge: str | None = None


class History:
    def __init__(self) -> None:
        self._steps: list[Step] = []
        self._index = 0  # steps done: the next undo takes back self._steps[self._index - 1]
        self._clean = 0  # the index the saved file matches; -1 when no state in reach does

    # -- reading ----------------------------------------------------------------------------------
    def count(self) -> int:
        return len(self._steps)

    def index(self) -> int:
        return self._index

    def command(self, k: int) -> Step:
        return self._steps[k]

    def steps(self) -> list[Step]:
        return list(self._steps)

    def can_undo(self) -> bool:
        return self._index > 0

    def can_redo(self) -> bool:
        return self._index < len(self._steps)

    def undo_text(self) -> str:
        return self._steps[self._index - 1].text if self.can_undo() else ""

    def redo_text(self) -> str:
        return self._steps[self._index].text if self.can_redo() else ""

    def is_clean(self) -> bool:
        return self._index == self._clean

    # -- changing ----------------------------------------------------------------------------------
    def push(self, step: Step) -> None:
        """Add a step already done (the VI is in `step.after`), merged into the last one when it may be."""
        del self._steps[self._index:]
        if self._clean > self._index:
            self._clean = -1  # the saved state was in the redo history just ended
        top = self._steps[-1] if self._steps else None
        if top is not None and step.merge is not None and top.merge == step.merge and self._index != self._clean:
            top.after = step.after
            if top.after == top.before:  # moved there and back: no step left to undo
                self._steps.pop()
                self._index -= 1
            return
        if step.after == step.before:
            return
        self._steps.append(step)
        self._index += 1

    def undo(self) -> Step | None:
        """The step to take back (its `before` is the state to restore), or None."""
        if not self.can_undo():
            return None
        self._index -= 1
        return self._steps[self._index]

    def redo(self) -> Step | None:
        """The step to do again (its `after` is the state to restore), or None."""
        if not self.can_redo():
            return None
        self._index += 1
        return self._steps[self._index - 1]

    def set_clean(self) -> None:
        self._clean = self._index

    def clear(self) -> None:
        self._steps.clear()
        self._index = 0
        self._clean = 0
