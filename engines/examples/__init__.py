"""The built-in VIs: the lab manual's DC motor, its subsystems, and (later) controllers.

The `.lpvi` files in this folder are the examples students open and copy; `build.py` is what
made them (a test checks the two agree).
"""
from __future__ import annotations

import json
import shutil
from dataclasses import dataclass
from pathlib import Path

FOLDER = Path(__file__).resolve().parent


@dataclass(frozen=True)
class Example:
    name: str
    path: Path
    title: str
    description: str


def examples() -> list[Example]:
    """Every built-in VI, in the order the manual meets them."""
    from labpanel.engines.examples.build import ORDER

    found = []
    for name in ORDER:
        path = FOLDER / f"{name}.lpvi"
        if path.exists():
            data = json.loads(path.read_text(encoding="utf-8"))
            found.append(Example(name, path, data.get("name", name), data.get("description", "")))
    return found


def example_path(name: str) -> Path:
    """The file of the example called `name` (with or without .lpvi); KeyError lists the names."""
    stem = name[:-5] if name.endswith(".lpvi") else name
    path = FOLDER / f"{stem}.lpvi"
    if not path.exists():
        raise KeyError(f"no example called {name!r}; examples are: {', '.join(e.name for e in examples())}")
    return path


def copy_examples(folder: Path) -> list[Path]:
    """Copy every example (and the subsystem files they use) into `folder`."""
    folder.mkdir(parents=True, exist_ok=True)
    copied = []
    for path in sorted(FOLDER.glob("*.lpvi")) + sorted(FOLDER.glob("*.fis")):
        target = folder / path.name
        shutil.copyfile(path, target)
        copied.append(target)
    return copied
