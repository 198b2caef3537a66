"""Create Simulation Subsystem keeps the result; Error List integration; missing subsystem files;
random edit sequences keep model and scene in step."""
from __future__ import annotations

import dataclasses

import numpy as np
from hypothesis import HealthCheck, given, settings, strategies as st
from PySide6.QtCore import QPointF, Qt
from PySide6.QtTest import QTest
from PySide6.QtWidgets import QMessageBox

from app.vi_window import VIController
from engines.diagram import VI, load, save, validate
from engines.diagram.edit import broken_wires
from engines.examples.build import dc_motor_load_step, electrical_subsystem
from engines.sim import simulate
from widgets.diagram.editor import DiagramEditor


def short(vi):
    vi.simulation = dataclasses.replace(vi.simulation, final_time=0.01)
    return vi


def test_create_subsystem_on_a_selection_keeps_the_result(qtbot, student, tmp_path):
    vi = short(electrical_subsystem())
    save(vi, tmp_path / "electrical.lpvi")
    ed = DiagramEditor(load(tmp_path / "electrical.lpvi"))
    qtbot.addWidget(ed)
    ed.resize(1400, 900)
    ed.show()
    before = simulate(ed.vi)
    # the products, the sum and the division: wires cross the selection's boundary both ways
    student.box_select(ed, (225, 76), (770, 380))  # starts clear of the Vapp wire (y 83): a press on it would drag it
    assert sorted(ed.selected_blocks()) == ["Kemf_w", "R_i", "over_L", "sum"]
    ed.choose_subsystem_path = str  # the save dialog's proposal, accepted
    ed.subsystem_action.trigger()
    sub = next(b for b in ed.vi.diagram.blocks if b.type == "Subsystem")
    assert ed.scene.blocks[sub.id].inputs == ["Kemf", "Theta dot", "R", "∫ di/dt", "Vapp", "L"]
    assert validate(ed.vi) == []
    after = simulate(ed.vi)
    assert np.array_equal(before.signals["i"], after.signals["i"])
    # open it (double-click), nest a second subsystem inside, the parent still gives the same result
    opened = []
    ed.openSubsystemRequested.connect(opened.append)
    QTest.mouseDClick(ed.view.viewport(), Qt.MouseButton.LeftButton, pos=student.block_centre(ed, sub.id))
    inner = DiagramEditor(load(opened[0]))
    qtbot.addWidget(inner)
    inner.resize(1400, 900)
    inner.show()
    inner.select([b.id for b in inner.vi.diagram.blocks if b.type == "Multiplication" and b.id != "over_L"])
    inner.choose_subsystem_path = str
    inner.subsystem_action.trigger()
    save(inner.vi, inner.vi.path)
    assert np.array_equal(simulate(ed.vi).signals["i"], before.signals["i"])
    ed.undo_stack.undo()
    assert [b.id for b in ed.vi.diagram.blocks] == [b.id for b in vi.diagram.blocks]


def test_a_missing_subsystem_file_is_a_broken_block(qtbot, tmp_path, monkeypatch):
    monkeypatch.setattr(QMessageBox, "question", lambda *a, **k: QMessageBox.StandardButton.Discard)
    vi = dc_motor_load_step()
    save(vi, tmp_path / "motor.lpvi")  # its subsystem files are not beside it
    c = VIController(load(tmp_path / "motor.lpvi"))
    qtbot.addWidget(c.panel_window)
    qtbot.addWidget(c.diagram_window)
    assert {"electrical", "mechanical"} <= c.diagram_window.editor.broken_blocks
    assert c.diagram_window.scene.blocks["electrical"].broken
    assert any(e.kind == "missing subsystem file" for e in c.errors)
    assert not c.run()
    c.diagram_window.editor.open_block("electrical")  # says why, opens nothing
    assert "missing" in c.diagram_window.editor.status.text()


def test_error_list_refuses_run_selects_the_block_and_shows_an_algebraic_loop(qtbot, student, tmp_path, monkeypatch):
    monkeypatch.setattr(QMessageBox, "question", lambda *a, **k: QMessageBox.StandardButton.Discard)
    c = VIController(VI("loop"))
    qtbot.addWidget(c.panel_window)
    qtbot.addWidget(c.diagram_window)
    c.diagram_window.resize(1400, 900)
    c.diagram_window.show()
    ed = c.diagram_window.editor
    k = student.place(ed, "Constant", (120, 120))
    s = student.place(ed, "Summation", (350, 120))
    g = student.place(ed, "Gain", (600, 120))
    student.wire(ed, f"{k}.out", f"{s}.in1")
    student.wire(ed, f"{s}.out", f"{g}.in")
    student.wire(ed, f"{g}.out", f"{s}.in2")  # feedback without an integrator: an algebraic loop
    assert [e.kind for e in c.errors] == ["algebraic loop"]
    assert not c.run()
    dialog = c.error_list
    assert dialog is not None and "algebraic loop" in dialog.entries()[0]
    assert ed.scene.blocks[s].broken and ed.scene.blocks[g].broken and not ed.scene.blocks[k].broken
    ed.scene.clearSelection()
    QTest.mouseClick(dialog.show_button, Qt.MouseButton.LeftButton)
    assert sorted(ed.selected_blocks()) == sorted([s, g])
    # an integrator in the loop mends it; the Run arrow is whole again
    i = student.place(ed, "Integrator", (600, 300))
    wire = next(idx for idx, w in enumerate(ed.vi.diagram.wires) if w.source.block == g)
    ed.scene.clearSelection()
    next(w for w in ed.scene.wires if w.index == wire).setSelected(True)
    QTest.keyClick(ed.view, Qt.Key.Key_Delete)
    student.wire(ed, f"{g}.out", f"{i}.in")
    student.wire(ed, f"{i}.out", f"{s}.in2")
    assert c.errors == [] and c.run()
    c.wait_for_run(60)


OPS = st.lists(st.tuples(st.sampled_from(["place", "wire", "delete", "move", "undo", "redo", "broken", "paste"]),
                         st.integers(0, 30), st.integers(0, 30)), min_size=1, max_size=25)
TYPES = ["Constant", "Gain", "Summation", "Integrator", "Indicator", "Chart", "Multiplication", "Control"]


@settings(max_examples=15, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(ops=OPS)
def test_random_edits_keep_model_and_scene_in_step(editor, ops):
    editor.undo_stack.clear()
    editor.vi.diagram.blocks.clear()
    editor.vi.diagram.wires.clear()
    editor.vi.panel.items.clear()
    editor.refresh()
    for op, a, b in ops:
        blocks = editor.vi.diagram.blocks
        if op == "place":
            editor.arm(TYPES[a % len(TYPES)])
            editor.place_armed((80.0 + 25 * a, 80.0 + 20 * b))
        elif op == "wire" and blocks:
            x, y = blocks[a % len(blocks)], blocks[b % len(blocks)]
            xi, yi = editor.scene.blocks[x.id], editor.scene.blocks[y.id]
            ports_x = xi.outputs + xi.inputs
            ports_y = yi.inputs + yi.outputs
            if ports_x and ports_y:
                from engines.diagram import Endpoint
                editor.wire(Endpoint(x.id, ports_x[a % len(ports_x)]), Endpoint(y.id, ports_y[b % len(ports_y)]))
        elif op == "delete" and blocks:
            editor.select([blocks[a % len(blocks)].id])
            editor.delete_selection()
        elif op == "move" and blocks:
            from engines.diagram.edit import move_blocks
            bid = blocks[a % len(blocks)].id
            editor.apply("Move", lambda vi: move_blocks(vi, {bid: (10.0 * a, 10.0 * b)}))
        elif op == "undo":
            editor.undo_stack.undo()
        elif op == "redo":
            editor.undo_stack.redo()
        elif op == "broken":
            editor.remove_broken_wires()
            assert broken_wires(editor.vi) == []
        elif op == "paste" and blocks:
            editor.select([blocks[a % len(blocks)].id])
            editor.copy()
            editor.paste()
        model_ids = [blk.id for blk in editor.vi.diagram.blocks]
        assert list(editor.scene.blocks) == model_ids
        assert all(editor.scene.blocks[i].block is editor.vi.diagram.block(i) for i in model_ids)
        drawn = sorted(w.index for w in editor.scene.wires)
        assert drawn == list(range(len(editor.vi.diagram.wires)))
        assert {w.index for w in editor.scene.wires if w.broken} == set(broken_wires(editor.vi))
        assert {i.id for i in editor.vi.panel.items} <= set(model_ids)
        validate(editor.vi)  # never raises
