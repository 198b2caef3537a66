"""The recent files the launcher lists: newest first, kept in the settings (`app.settings`)."""
from __future__ import annotations

import os
from pathlib import Path

from labpanel.app.settings import settings

RECENT_KEY = "recent_files"
RECENT_LIMIT = 8


def recent_files() -> list[str]:
    value = settings().value(RECENT_KEY, [])
    if isinstance(value, str):
        value = [value]
    return [str(v) for v in (value or [])]


def remember_recent(path: str | os.PathLike[str]) -> None:
    text = str(Path(path).resolve())
    files = [text] + [f for f in recent_files() if f != text]
    settings().setValue(RECENT_KEY, files[:RECENT_LIMIT])


def unique_recent(paths: list[str]) -> list[str]:
    """``paths`` (newest first) with each file once, by its resolved path, keeping the newest place."""
    seen: set[str] = set()
    unique = []
    for text in paths:
        try:
            key = str(Path(text).expanduser().resolve())
        except (OSError, RuntimeError):
            key = text
        if os.path.normcase(key) in seen:
            continue
        seen.add(os.path.normcase(key))
        unique.append(key)
    return unique
