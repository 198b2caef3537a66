"""App tests: Qt offscreen, settings in a temporary folder, VI windows closed after each test."""
import os
import shutil
from pathlib import Path

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")

import pytest

from labpanel.engines.examples import FOLDER as EXAMPLES


@pytest.fixture(autouse=True)
def private_settings(tmp_path_factory, monkeypatch):
    """Recent files and layout go to a temporary folder, never the developer's own settings."""
    folder = tmp_path_factory.mktemp("settings")
    monkeypatch.setenv("LABPANEL_CONFIG_DIR", str(folder))
    yield folder


@pytest.fixture
def open_vi(qtbot):
    """open_vi(path) -> a VIController with its windows shown; closed (runs stopped) at the end."""
    from labpanel.app.vi_window import VIController

    opened = []

    def opener(path, show=True):
        controller = VIController.open(path)
        opened.append(controller)
        if show:
            controller.panel_window.resize(1000, 900)
            controller.show()
            qtbot.waitExposed(controller.panel_window)
            controller.panel_window.activateWindow()  # shortcuts act in the active window
            qtbot.waitUntil(controller.panel_window.isActiveWindow, timeout=2000)
        return controller

    yield opener
    for controller in opened:
        controller.modified = False
        controller.close()


@pytest.fixture
def vi_copy(tmp_path):
    """vi_copy(name) -> a copy of a built-in VI (with every subsystem and .fis file) to change."""
    for path in list(EXAMPLES.glob("*.lpvi")) + list(EXAMPLES.glob("*.fis")):
        shutil.copyfile(path, tmp_path / path.name)

    def copier(name: str) -> Path:
        return tmp_path / f"{name}.lpvi"

    return copier
