"""One entry of the Error List: which block and port, what is wrong, how to fix it."""
from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class DiagramError:
    block: str  # the block's id; inside subsystems, 'subsystem/block'
    port: str | None
    message: str  # what is wrong
    fix: str  # how to fix it
    kind: str = "error"  # a short class name, such as 'unwired input' or 'algebraic loop'
    blocks: tuple[str, ...] = ()  # every block involved (an algebraic loop names them all)

    def __str__(self) -> str:
        where = f"{self.block}.{self.port}" if self.port else self.block
        return f"{where}: {self.message}; {self.fix}"
