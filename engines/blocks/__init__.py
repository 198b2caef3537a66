"""The block library. Each block type is one module here; importing this package registers all.

Add a block: write a module with a `BlockType` subclass decorated with `@register`. Nothing else
needs to change: the palette, the validator and the compiler find it through `REGISTRY`.
"""
from __future__ import annotations

import importlib
import pkgutil

from labpanel.engines.blocks.base import REGISTRY, BlockType, Emit, Param, WidthError, register

for _info in pkgutil.iter_modules(__path__):
    if _info.name != "base":
        importlib.import_module(f"{__name__}.{_info.name}")


def get_block_type(name: str) -> BlockType | None:
    """The registered block type called `name`, or None."""
    return REGISTRY.get(name)


def block_types() -> list[BlockType]:
    """Every registered block type, by category then name."""
    return sorted(REGISTRY.values(), key=lambda b: (b.category, b.name))


__all__ = ["REGISTRY", "BlockType", "Emit", "Param", "WidthError", "register", "get_block_type", "block_types"]
