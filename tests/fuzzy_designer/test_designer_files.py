"""Files and hand-over: save/reopen, bad files, the unsaved-edits prompt, export to a block, the CLI."""
from __future__ import annotations

import dataclasses
import shutil

import numpy as np
from PySide6.QtWidgets import QMessageBox

from labpanel.app.cli import main as cli_main
from labpanel.engines.diagram import load
from labpanel.engines.examples import __file__ as examples_init
from labpanel.engines.fuzzy import automf, read_fis
from labpanel.engines.sim import simulate
from labpanel.engines.sim.run import Simulation
from fuzzy_designer_helpers import mouse_drag, open_designer
from pathlib import Path

EXAMPLES = Path(examples_init).parent


def test_edit_save_reopen_identical(qtbot, monkeypatch, tmp_path):
    d = open_designer(qtbot, monkeypatch)
    d.fis_editor.name_edit.setText("my_ctrl")
    d.fis_editor.name_edit.editingFinished.emit()
    d.fis_editor.method_boxes["and_method"].setCurrentText("prod")
    d.fis_editor.method_boxes["and_method"].activated.emit(1)
    d.fis_editor.defuzz_box.setCurrentText("bisector")
    d.fis_editor.defuzz_box.activated.emit(1)
    d.rule_editor.grid.set_cell(0, 0, 1)
    d.rule_editor.grid.set_cell(2, 1, 3)
    d.mf_editor.mf_list.setCurrentRow(1)
    mouse_drag(d.mf_editor.plot, (0.0, 1.0), (0.2, 1.0))
    assert d.doc.dirty and d.windowTitle().endswith("*")
    path = tmp_path / "my_ctrl.fis"
    assert d.save_to(path)
    assert not d.doc.dirty and not d.windowTitle().endswith("*")
    edited = d.fis
    assert edited.and_method == "prod" and edited.defuzz_method == "bisector" and len(edited.rules) == 2
    assert read_fis(path) == edited
    d2 = open_designer(qtbot, monkeypatch, path)
    assert d2.fis == edited and d2.last_error == ""


def test_bad_file_shows_the_line_numbered_error(qtbot, monkeypatch, tmp_path):
    good = (EXAMPLES / "speed_controller.fis").read_text().splitlines()
    k = next(i for i, line in enumerate(good) if line.startswith("MF2="))
    good[k] = "MF2='NM':'trimf',[0 -0.5 1]"
    bad = tmp_path / "bad.fis"
    bad.write_text("\n".join(good) + "\n")
    d = open_designer(qtbot, monkeypatch)
    before = d.fis
    assert not d.open_file(bad)
    assert f"line {k + 1}" in d.last_error and "a <= b <= c" in d.last_error
    box = d.findChild(QMessageBox, "Designer error")
    assert box is not None and box.isVisible() and box.text() == d.last_error
    assert "Traceback" not in box.text()
    assert d.fis == before
    box.close()
    # the command line says it in one line, and opens no window
    assert cli_main(["fuzzy", str(bad)]) == 1


def test_unsaved_edits_prompt_before_closing(qtbot, monkeypatch, tmp_path):
    d = open_designer(qtbot, monkeypatch)
    d.rule_editor.grid.set_cell(1, 1, 2)
    asked = []
    answer = {"value": QMessageBox.StandardButton.Cancel}

    def question(*args, **kwargs):
        asked.append(args[2])
        return answer["value"]

    monkeypatch.setattr(QMessageBox, "question", question)
    assert not d.close() and d.isVisible() and len(asked) == 1
    monkeypatch.setattr(type(d), "save_as", lambda self: self.save_to(tmp_path / "kept.fis"))
    answer["value"] = QMessageBox.StandardButton.Save
    assert d.close()
    assert read_fis(tmp_path / "kept.fis").rules == d.fis.rules
    d2 = open_designer(qtbot, monkeypatch)
    d2.rule_editor.grid.set_cell(0, 0, 1)
    monkeypatch.setattr(QMessageBox, "question", question)
    answer["value"] = QMessageBox.StandardButton.Discard
    assert d2.close() and len(asked) == 3


def _vi(tmp_path):
    for name in ("dc_motor_fuzzy.lpvi", "speed_controller.fis", "electrical_subsystem_driven.lpvi",
                 "mechanical_subsystem.lpvi"):
        shutil.copy(EXAMPLES / name, tmp_path / name)
    return load(tmp_path / "dc_motor_fuzzy.lpvi")


def _gentler(fis):
    """The speed controller with u's MFs squeezed into [-0.2, 0.2]: same structure, weaker action."""
    u = fis.outputs[0]
    return fis.replace(outputs=(dataclasses.replace(u, mfs=tuple(automf(7, u.mfs and [m.name for m in u.mfs],
                                                                         (-0.2, 0.2)))),))


def test_export_to_a_block_changes_its_response(qtbot, monkeypatch, tmp_path):
    vi = _vi(tmp_path)
    before = simulate(vi, final_time=0.04).signals["omega"]
    d = open_designer(qtbot, monkeypatch, tmp_path / "speed_controller.fis")
    d.doc.apply(_gentler(d.fis))
    result = d.export_to_block(vi, "flc")
    assert result is not None and result.mode == "vi"
    block = vi.diagram.block("flc")
    assert block.params["fis_source"] == "embedded"
    from labpanel.engines.fuzzy import parse_fis_text

    assert parse_fis_text(block.params["fis_text"]) == d.fis
    after = simulate(vi, final_time=0.04).signals["omega"]
    assert before.shape == after.shape
    assert np.abs(after - before).max() > 5.0       # rad/s: a visibly different response
    assert after[before.size // 4] < before[before.size // 4]   # the weaker controller rises more slowly
    # a Fuzzy PID block refuses a 2-in 1-out system, with the reason
    pid_vi = load(EXAMPLES / "dc_motor_fuzzy_pid.lpvi")
    block_id = next(b.id for b in pid_vi.diagram.blocks if b.type == "Fuzzy PID")
    assert d.export_to_block(pid_vi, block_id) is None
    assert "needs a FIS with 2 inputs (e, de) and 3 outputs" in d.last_error


def test_export_to_a_running_simulation(qtbot, monkeypatch, tmp_path):
    vi = _vi(tmp_path)
    base = simulate(vi, final_time=0.04)
    d = open_designer(qtbot, monkeypatch, tmp_path / "speed_controller.fis")
    d.doc.apply(_gentler(d.fis))
    sim = Simulation(vi, final_time=0.04)
    chunks = sim.chunks()
    first = next(chunks)
    result = d.export_to_block(vi, "flc", sim)
    assert result.mode == "in place" and result.simulation is sim and "no recompile" in result.message
    rest = [c.values for c in chunks]
    omega = np.concatenate([first.values] + rest)[:, sim.model.record_names.index("omega")]
    n0 = first.values.shape[0]
    np.testing.assert_array_equal(omega[:n0], base.signals["omega"][:n0])
    assert np.abs(omega[n0:] - base.signals["omega"][n0:]).max() > 0.5
    # a system of another structure: the run is stopped and the model recompiled
    sim2 = Simulation(vi, final_time=0.04)
    d.mf_editor.select("output", 0)
    d.mf_editor.apply_automf(5)
    result2 = d.export_to_block(vi, "flc", sim2)
    assert result2.mode == "recompiled" and sim2.aborted and result2.simulation is not sim2
    out = result2.simulation.run().signals["omega"]
    assert np.isfinite(out).all() and out.shape == base.signals["omega"].shape


def test_cli_screenshot(tmp_path, capsys):
    out = tmp_path / "designer.png"
    assert cli_main(["fuzzy", "fuzzy_pid", "--screenshot", str(out), "--tab", "Rules"]) == 0
    assert out.stat().st_size > 10_000


def test_export_dialog_lists_the_fuzzy_blocks_of_a_vi_file(qtbot, tmp_path):
    from labpanel.widgets.fuzzy.export_dialog import ExportDialog

    vi = _vi(tmp_path)
    dialog = ExportDialog([("open VI", vi, None)])
    qtbot.addWidget(dialog)
    assert dialog.block_box.count() == 1 and dialog.block_box.currentData() == "flc"
    dialog.add_vi_file(str(EXAMPLES / "dc_motor_fuzzy_pid.lpvi"))
    pid_vi, block_id, sim, from_file = dialog.choice()
    assert from_file and sim is None and pid_vi.diagram.block(block_id).type == "Fuzzy PID"
    dialog.add_vi_file(str(EXAMPLES / "dc_motor_pid.lpvi"))
    assert dialog.block_box.count() == 0 and "no Fuzzy Logic Controller" in dialog.note.text()


def test_fis_editor_refuses_an_inverted_range_with_the_reason(qtbot, monkeypatch):
    d = open_designer(qtbot, monkeypatch)
    table = d.fis_editor.tables["input"]
    before = d.fis
    table.item(0, 1).setText("2")            # lower limit of e above its upper limit
    assert d.fis == before
    assert "inverted range [2 1]" in d.fis_editor.reason.text()
    assert table.item(0, 1).text() == "-1"   # the table shows the system again
    table.item(0, 2).setText("5")
    assert d.fis.inputs[0].range == (-1.0, 5.0) and d.fis_editor.reason.text() == ""
    table.item(0, 0).setText("error")
    assert d.fis.inputs[0].name == "error"
    assert d.mf_editor.variables.item(0).text() == "input 1: error"


def test_cli_opens_a_new_system(tmp_path):
    out = tmp_path / "new.png"
    assert cli_main(["fuzzy", "--screenshot", str(out)]) == 0 and out.stat().st_size > 5_000
