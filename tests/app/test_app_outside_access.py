"""The app asks before a VI reads files outside its folder or connects to another computer."""
from __future__ import annotations

import json
import shutil

from PySide6.QtWidgets import QMessageBox

from labpanel.engines.examples import FOLDER as EXAMPLES


def _motor_using_files_one_folder_up(tmp_path):
    for name in ("electrical_subsystem.lpvi", "mechanical_subsystem.lpvi"):
        shutil.copyfile(EXAMPLES / name, tmp_path / name)
    lab = tmp_path / "lab1"
    lab.mkdir()
    text = (EXAMPLES / "dc_motor.lpvi").read_text()
    for name in ("electrical_subsystem.lpvi", "mechanical_subsystem.lpvi"):
        text = text.replace(f'"{name}"', f'"../{name}"')
    (lab / "motor.lpvi").write_text(text)
    return lab / "motor.lpvi"


def test_run_asks_before_reading_files_outside_the_folder(open_vi, qtbot, tmp_path, monkeypatch):
    from labpanel.app import outside_access

    controller = open_vi(_motor_using_files_one_folder_up(tmp_path))
    assert controller.broken and any("outside the VI's folder" in str(e) for e in controller.errors)
    asked = []
    monkeypatch.setattr(outside_access.QMessageBox, "question",
                        lambda parent, title, text: asked.append(text) or QMessageBox.StandardButton.No)
    assert controller.run() is False  # refused: the Error List says why
    assert len(asked) == 1 and "electrical_subsystem.lpvi" in asked[0] and "lab1" in asked[0]
    monkeypatch.setattr(outside_access.QMessageBox, "question",
                        lambda parent, title, text: QMessageBox.StandardButton.Yes)
    assert controller.run() is True
    qtbot.waitUntil(lambda: not controller.running, timeout=60_000)
    assert not controller.broken


def test_run_asks_before_connecting_to_another_computer_and_remembers_it(open_vi, tmp_path, monkeypatch):
    from labpanel.app import outside_access
    from labpanel.hardware.fieldpoint.hosts import allowed_hosts

    monkeypatch.setenv("LABPANEL_CONFIG_DIR", str(tmp_path / "config"))
    vi = json.loads((EXAMPLES / "dc_motor.lpvi").read_text())
    vi["diagram"] = {"blocks": [{"id": "fp", "type": "FieldPoint Input", "label": "AI",
                                 "params": {"host": "192.0.2.7", "port": 502, "point": "cFP-AI-110@1/ch0"}},
                                {"id": "y", "type": "Indicator", "label": "y", "params": {}}],
                     "wires": [{"from": {"block": "fp", "port": "value"}, "to": {"block": "y", "port": "in"}}]}
    vi["panel"] = {"items": []}
    path = tmp_path / "remote.lpvi"
    path.write_text(json.dumps(vi))
    controller = open_vi(path)
    asked = []
    monkeypatch.setattr(outside_access.QMessageBox, "question",
                        lambda parent, title, text: asked.append(text) or QMessageBox.StandardButton.No)
    assert controller.run() is False
    assert "192.0.2.7" in asked[0] and not controller.running
    assert "not allowed" in controller.panel_window.statusBar().currentMessage()
    assert allowed_hosts(controller.vi) == set()
    # Yes is remembered for this VI's file (the run itself is not started here: no network in tests)
    outside_access.confirm_outside_access(controller.panel_window, controller.vi,
                                          ask=lambda *a: QMessageBox.StandardButton.Yes)
    assert allowed_hosts(controller.vi) == {"192.0.2.7"}
