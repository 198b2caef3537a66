"""Blocks whose parameters have the wrong type (pasted from the clipboard, or in a VI file) open as
broken blocks listed in the Error List: drawn without crashing, a placeholder on the front panel."""
from __future__ import annotations

import json

import pytest
from PySide6.QtCore import QMimeData, Qt
from PySide6.QtGui import QGuiApplication
from PySide6.QtTest import QTest
from PySide6.QtWidgets import QLabel, QMessageBox

from labpanel.app.cli import main as cli
from labpanel.app.vi_window import VIController
from labpanel.engines.diagram import VI, load, save, validate
from labpanel.engines.diagram import edit


def put_on_clipboard(blocks: list[dict]) -> None:
    mime = QMimeData()
    mime.setData(edit.MIME_TYPE, json.dumps({"format": edit.FRAGMENT_FORMAT, "blocks": blocks,
                                             "wires": []}).encode("utf-8"))
    QGuiApplication.clipboard().setMimeData(mime)


def block(block_type: str, label: str, **params) -> dict:
    return {"id": "b1", "type": block_type, "label": label, "params": params, "position": [200, 200]}


@pytest.mark.parametrize("value", ["abc", [1, 2], None, {"x": 1}])
def test_pasting_a_control_with_a_wrongly_typed_value_gives_a_broken_block(editor, value):
    put_on_clipboard([block("Control", "speed", value=value)])
    QTest.keyClick(editor.view, Qt.Key.Key_V, Qt.KeyboardModifier.ControlModifier)  # used to segfault
    [pasted] = editor.vi.diagram.blocks
    assert pasted.params == {"value": value}  # kept as pasted: the student sees what to correct
    item = editor.scene.blocks[pasted.id]
    assert item.icon_text == "Control"  # its type's name, not a number that is not there
    errors = [e for e in validate(editor.vi) if e.block == pasted.id]
    assert errors and errors[0].kind == "bad parameter" and "'value'" in errors[0].message
    editor.document.undo()
    editor.document.redo()
    assert list(editor.scene.blocks) == [pasted.id]


BAD_TERMINALS = [block("Chart", "chart", traces=7), block("Indicator", "speed", unit=5),
                 block("Control", "torque", minimum="x"), block("Control", "load", value="abc", style="slider")]


@pytest.mark.parametrize("bad", BAD_TERMINALS, ids=lambda b: f"{b['type']}-{next(iter(b['params']))}")
def test_pasting_a_bad_terminal_in_a_vi_window_shows_a_placeholder_and_an_error(qtbot, monkeypatch, bad):
    monkeypatch.setattr(QMessageBox, "question", lambda *a, **k: QMessageBox.StandardButton.Discard)
    c = VIController(VI("bad paste"))
    qtbot.addWidget(c.panel_window)
    qtbot.addWidget(c.diagram_window)
    c.diagram_window.show()
    ed = c.diagram_window.editor
    put_on_clipboard([bad])
    new = ed.paste()
    assert len(new) == 1
    # the panel followed (sync_terminals did not raise): a placeholder saying what is wrong
    placeholder = c.panel_window.panel.findChild(QLabel, bad["label"])
    assert placeholder is not None, "no panel object for the pasted block"
    name = next(iter(bad["params"]))
    assert repr(name) in placeholder.text() and "block diagram" in placeholder.text()
    assert new[0] in ed.broken_blocks and ed.scene.blocks[new[0]].broken
    assert any(e.block == new[0] and e.kind == "bad parameter" for e in c.errors)
    assert not c.run()  # refused with the Error List, as for any broken VI
    c.modified = False
    c.close()


def test_opening_and_screenshotting_a_vi_with_a_bad_control_value_needs_no_traceback(qtbot, tmp_path, capsys):
    vi = VI("bad control")
    control = edit.add_block(vi, "Control", (100.0, 100.0), {"value": "abc"}, label="speed")
    shown = edit.add_block(vi, "Indicator", (400.0, 100.0), label="speed out")
    edit.connect(vi, edit.Endpoint(control.id, "value"), edit.Endpoint(shown.id, "in"))
    save(vi, tmp_path / "bad.lpvi")
    out = tmp_path / "bad.png"
    assert cli(["screenshot", str(tmp_path / "bad.lpvi"), "--view", "panel", "--out", str(out)]) == 0
    assert out.is_file()
    assert cli(["screenshot", str(tmp_path / "bad.lpvi"), "--view", "diagram", "--out", str(out)]) == 0
    assert "Traceback" not in capsys.readouterr().err
    c = VIController(load(tmp_path / "bad.lpvi"))
    qtbot.addWidget(c.panel_window)
    qtbot.addWidget(c.diagram_window)
    assert control.id in c.diagram_window.editor.broken_blocks
    assert control.id not in c.panel_window.panel.controls
    assert c.panel_window.panel.findChild(QLabel, control.name) is not None
    c.modified = False
    c.close()
