"""Create Simulation Subsystem keeps the result; Error List integration; missing subsystem files;
random edit sequences keep model and scene in step."""
from __future__ import annotations

import dataclasses

import pytest
import numpy as np
from hypothesis import HealthCheck, example, given, settings, strategies as st
from PySide6.QtCore import QPointF, Qt
from PySide6.QtTest import QTest
from PySide6.QtWidgets import QMessageBox

from labpanel.app.vi_window import VIController
from labpanel.engines.diagram import VI, load, save, validate
from labpanel.engines.diagram.edit import broken_wires
from labpanel.engines.examples.build import dc_motor_load_step, electrical_subsystem
from labpanel.engines.sim import simulate
from labpanel.widgets.diagram.editor import DiagramEditor


def short(vi):
    vi.simulation = dataclasses.replace(vi.simulation, final_time=0.01)
    return vi


@pytest.mark.slow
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
    ed.document.undo()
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


OPS = st.lists(st.tuples(st.sampled_from(["place", "wire", "delete", "move", "undo", "redo", "broken", "paste",
                                           "dangle_out", "dangle_in", "subsystem", "align", "distribute", "route",
                                           "loop"]),
                         st.integers(0, 30), st.integers(0, 30)), min_size=6, max_size=30)
TYPES = ["Constant", "Gain", "Summation", "Integrator", "Indicator", "Chart", "Multiplication", "Control"]
# The reviewer's sequence that desynchronised them: Constant -> Gain1, Gain1.out let go on empty
# space, a wire into Gain2.in from empty space, both Gains made a subsystem (model 3 wires, scene 1).
BROKEN_WIRES_INTO_A_SUBSYSTEM = [("place", 0, 0), ("place", 1, 5), ("place", 9, 10), ("wire", 0, 4),
                                 ("dangle_out", 1, 0), ("dangle_in", 2, 0), ("subsystem", 1, 2)]


def expected_end(editor, wire, role: int):
    """Where a wire's end must be drawn: at the terminal it names, on the side that terminal is on
    (role +1 for the source, -1 for the target decides only for a port the block lacks), or at the
    loose end of a dangling wire."""
    end = wire.source if role > 0 else wire.target
    item = editor.scene.blocks.get(end.block)
    if item is None:
        return wire.points[-1]
    if end.port in item.outputs or (end.port not in item.inputs and role > 0):
        point = item.output_point(end.port)
    else:
        point = item.input_point(end.port)
    return point.x(), point.y()


def assert_model_and_scene_in_step(editor):
    model_ids = [blk.id for blk in editor.vi.diagram.blocks]
    assert list(editor.scene.blocks) == model_ids
    assert all(editor.scene.blocks[i].block is editor.vi.diagram.block(i) for i in model_ids)
    wires = editor.vi.diagram.wires
    drawn = sorted(w.index for w in editor.scene.wires)
    assert drawn == list(range(len(wires))), f"{len(wires)} wires in the model, {len(drawn)} drawn"
    for item in editor.scene.wires:
        assert item.wire is wires[item.index]
        points = item.vertices()
        for got, role in ((points[0], 1), (points[-1], -1)):
            want = expected_end(editor, item.wire, role)
            assert abs(got[0] - want[0]) < 0.5 and abs(got[1] - want[1]) < 0.5, (item.wire, role, got, want)
    assert {w.index for w in editor.scene.wires if w.broken} == set(broken_wires(editor.vi))
    assert {i.id for i in editor.vi.panel.items} <= set(model_ids)
    validate(editor.vi)  # never raises


# Each example takes a few milliseconds (about 12 s in all here). At this many the search found the
# broken-wires subsystem desync on its own (tried without the explicit example below, which pins it).
@pytest.mark.slow
@settings(max_examples=1000, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(ops=OPS)
@example(ops=BROKEN_WIRES_INTO_A_SUBSYSTEM)
def test_random_edits_keep_model_and_scene_in_step(editor, tmp_path, ops):
    from labpanel.engines.diagram import Endpoint, edit

    editor.document.clear_history()
    editor.vi.diagram.blocks.clear()
    editor.vi.diagram.wires.clear()
    editor.vi.panel.items.clear()
    editor.vi.diagram.loop_bounds = (20.0, 20.0, 760.0, 420.0)
    editor.vi.path = tmp_path / "random.lpvi"  # Create Simulation Subsystem saves beside it
    editor.choose_subsystem_path = str  # the proposed free name, accepted
    editor.refresh()
    for op, a, b in ops:
        blocks = editor.vi.diagram.blocks

        def pick(k: int) -> list[str]:  # k blocks (fewer when there are fewer), from a and b
            ids = [blk.id for blk in blocks]
            return list(dict.fromkeys(ids[(a + j * (b + 1)) % len(ids)] for j in range(k))) if ids else []

        if op == "place":
            editor.arm(TYPES[a % len(TYPES)])
            editor.place_armed((80.0 + 25 * a, 80.0 + 20 * b))
        elif op == "wire" and blocks:
            x, y = blocks[a % len(blocks)], blocks[b % len(blocks)]
            xi, yi = editor.scene.blocks[x.id], editor.scene.blocks[y.id]
            ports_x = xi.outputs + xi.inputs
            ports_y = yi.inputs + yi.outputs
            if ports_x and ports_y:
                editor.wire(Endpoint(x.id, ports_x[a % len(ports_x)]), Endpoint(y.id, ports_y[b % len(ports_y)]))
        elif op in ("dangle_out", "dangle_in") and blocks:  # a drag from a terminal let go on empty diagram
            x = blocks[a % len(blocks)]
            item = editor.scene.blocks[x.id]
            names = item.outputs if op == "dangle_out" else item.inputs
            if names:
                start = Endpoint(x.id, names[b % len(names)])
                loose = (item.pos().x() + (160.0 if op == "dangle_out" else -60.0), item.pos().y() + 10.0 * b)
                editor.apply("Wire", lambda vi: edit.connect_dangling(vi, start, loose))
        elif op == "delete" and blocks:
            editor.select([blocks[a % len(blocks)].id])
            editor.delete_selection()
        elif op == "move" and blocks:
            bid = blocks[a % len(blocks)].id
            editor.apply("Move", lambda vi: edit.move_blocks(vi, {bid: (10.0 * a, 10.0 * b)}))
        elif op == "undo":
            editor.document.undo()
        elif op == "redo":
            editor.document.redo()
        elif op == "broken":
            editor.remove_broken_wires()
            assert broken_wires(editor.vi) == []
        elif op == "paste" and blocks:
            editor.select([blocks[a % len(blocks)].id])
            editor.copy()
            editor.paste()
        elif op == "subsystem" and blocks:
            editor.select(pick(1 + b % 3))
            editor.create_subsystem()
        elif op == "align" and blocks:
            editor.select(pick(2 + b % 2))
            editor.align(edit.ALIGNMENTS[a % len(edit.ALIGNMENTS)])
        elif op == "distribute" and blocks:
            editor.select(pick(3))
            editor.distribute(edit.DISTRIBUTIONS[a % len(edit.DISTRIBUTIONS)])
        elif op == "route" and editor.scene.wires:
            item = editor.scene.wires[a % len(editor.scene.wires)]
            polyline = item.vertices()
            if len(polyline) >= 2:
                segment = b % (len(polyline) - 1)
                bends = edit.moved_segment(polyline, segment, (8.0 * (a % 5) - 16.0, 6.0 * (b % 5) - 12.0))
                editor.set_wire_route(item.index, bends)  # a dangling wire's is refused, with a message
        elif op == "loop":
            x0, y0, _w, _h = editor.vi.diagram.loop_bounds
            hold = editor.scene.loop_must_hold()
            must = None if hold is None else (hold.x(), hold.y(), hold.width(), hold.height())
            bounds, clamped = edit.clamped_loop_bounds((x0, y0, 150.0 + 40 * a, 100.0 + 30 * b), must)
            editor.resize_loop(bounds, clamped)
        assert_model_and_scene_in_step(editor)
