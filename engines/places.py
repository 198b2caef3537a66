"""Where LabPanel keeps its files on this computer: the platform's user folders (platformdirs).

On Linux ~/.cache/labpanel, ~/.config/labpanel and ~/.local/share/labpanel (XDG variables
honoured); on Windows the user's AppData folders, so the same install works on the lab PCs that
run NI's drivers. An environment variable moves each one (tests, CI, a shared lab account):

    LABPANEL_CACHE_DIR   compiled kernels (in its kernels/ folder)
    LABPANEL_CONFIG_DIR  settings: window layout, recent files
    LABPANEL_DATA_DIR    data LabPanel writes for the student
"""
from __future__ import annotations

import os
from pathlib import Path

import platformdirs

APP = "labpanel"


def _place(variable: str, default: str) -> Path:
    root = os.environ.get(variable)
    return Path(root) if root else Path(default)


def cache_dir() -> Path:
    """What can be rebuilt at any time (compiled kernels)."""
    return _place("LABPANEL_CACHE_DIR", platformdirs.user_cache_dir(APP, appauthor=False))


def kernel_cache_dir() -> Path:
    return cache_dir() / "kernels"


def config_dir() -> Path:
    """Settings: window layout and recent files."""
    return _place("LABPANEL_CONFIG_DIR", platformdirs.user_config_dir(APP, appauthor=False))


def data_dir() -> Path:
    """Data LabPanel keeps for the student."""
    return _place("LABPANEL_DATA_DIR", platformdirs.user_data_dir(APP, appauthor=False))
