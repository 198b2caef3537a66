"""The manual's LabVIEW Steps 3-9 done in LabPanel's Block Diagram window with mouse and keyboard."""
from __future__ import annotations

from pathlib import Path

import pytest
import numpy as np
from PySide6.QtCore import Qt
from PySide6.QtTest import QTest
from PySide6.QtWidgets import QDialogButtonBox, QMessageBox

from labpanel.app.launcher import blank_vi
from labpanel.app.vi_window import VIController
from labpanel.engines.diagram import VI, load, validate
from labpanel.engines.examples import FOLDER
from labpanel.engines.sim import simulate
from labpanel.engines.sim.params import SimulationParams

EULER = SimulationParams(final_time=0.1, solver="Runge-Kutta 1 (Euler)", step_size=1e-5)


def open_new(qtbot, student, path: Path) -> VIController:
    """File > New VI, Step 3's Simulation Loop from the palette, and Step 4's save."""
    c = VIController(blank_vi())
    qtbot.addWidget(c.panel_window)
    qtbot.addWidget(c.diagram_window)
    c.diagram_window.resize(1500, 900)
    c.diagram_window.show_window()
    qtbot.waitExposed(c.diagram_window)
    ed = c.diagram_window.editor
    assert ed.scene.loop is None and c.broken  # no loop yet: nothing can run
    student.place_loop(ed, (30, 30))
    assert ed.scene.loop is not None and c.vi.diagram.loop_bounds[:2] == (30.0, 30.0)
    assert c.save_as(path)  # Step 4: save the VI before implementing the equations
    return c


def build_equation(student, ed, constants, control, mults, signs, output):
    """Constants and a control on the left, products, a sum, ÷, an integrator and the indicator."""
    ids = {}
    for k, (name, value) in enumerate(constants):
        ids[name] = student.place(ed, "Constant", (110, 80 + 65 * k))
        student.configure(ed, ids[name], label=name, value=repr(value))
    ids[control] = student.place(ed, "Control", (110, 80 + 65 * len(constants)))
    student.configure(ed, ids[control], label=control)
    for k, name in enumerate(mults):
        ids[name] = student.place(ed, "Multiplication", (300, 90 + 90 * k))
    ids["sum"] = student.place(ed, "Summation", (460, 150))
    student.configure(ed, ids["sum"], signs=signs)
    ids["div"] = student.place(ed, "Multiplication", (600, 170))
    student.configure(ed, ids["div"], operations="*/")
    ids["int"] = student.place(ed, "Integrator", (730, 170))
    ids[output] = student.place(ed, "Indicator", (880, 170))
    student.configure(ed, ids[output], label=output)
    return ids


@pytest.mark.slow
def test_steps_3_to_9(qtbot, student, tmp_path, monkeypatch):
    monkeypatch.setattr(QMessageBox, "question", lambda *a, **k: QMessageBox.StandardButton.Discard)
    # Steps 4-6: the electrical subsystem, di/dt = (Vapp - R·i - Kemf·θ̇)/L
    elec = open_new(qtbot, student, tmp_path / "electrical.lpvi")
    ed = elec.diagram_window.editor
    ids = build_equation(student, ed, [("Vapp", 6.0), ("Kemf", 4.24e-2), ("R", 1.85), ("L", 1.95e-3)],
                         "Theta dot", ["Kemf_w", "R_i"], "+--", "i")
    for a, b in (("Kemf.out", "Kemf_w.in1"), ("Theta dot.value", "Kemf_w.in2"), ("R.out", "R_i.in1"),
                 ("int.out", "R_i.in2"), ("Vapp.out", "sum.in1"), ("R_i.out", "sum.in2"), ("Kemf_w.out", "sum.in3"),
                 ("sum.out", "div.in1"), ("L.out", "div.in2"), ("div.out", "int.in"), ("int.out", "i.in")):
        (x, p), (y, q) = a.split(".", 1), b.split(".", 1)
        student.wire(ed, f"{ids[x]}.{p}", f"{ids[y]}.{q}")
    assert validate(elec.vi) == []
    student.box_select(ed, (40, 40), (1000, 400))  # drag a box around everything in the loop
    assert len(ed.selected_blocks()) == len(elec.vi.diagram.blocks)
    # Edit > Create Simulation Subsystem; the student names the subsystem VI in the save dialog
    ed.choose_subsystem_path = lambda proposed: str(proposed.with_name("electrical subsystem"))
    ed.subsystem_action.trigger()
    [sub_block] = elec.vi.diagram.blocks
    electrical_file = elec.vi.folder / sub_block.params["path"]
    assert electrical_file.is_file() and not Path(sub_block.params["path"]).is_absolute()
    assert electrical_file.name == "electrical subsystem.lpvi"

    # Step 7: the mechanical subsystem, dω/dt = (Kt·i - B·ω)/J
    mech = open_new(qtbot, student, tmp_path / "mechanical.lpvi")
    ed = mech.diagram_window.editor
    ids = build_equation(student, ed, [("Kt", 4.24e-2), ("B", 3.7e-6), ("J", 8.5e-6)], "i", ["Kt_i", "B_w"], "+-",
                         "Theta dot")
    for a, b in (("Kt.out", "Kt_i.in1"), ("i.value", "Kt_i.in2"), ("B.out", "B_w.in1"), ("int.out", "B_w.in2"),
                 ("Kt_i.out", "sum.in1"), ("B_w.out", "sum.in2"), ("sum.out", "div.in1"), ("J.out", "div.in2"),
                 ("div.out", "int.in"), ("int.out", "Theta dot.in")):
        (x, p), (y, q) = a.split(".", 1), b.split(".", 1)
        student.wire(ed, f"{ids[x]}.{p}", f"{ids[y]}.{q}")
    student.box_select(ed, (40, 40), (1000, 400))
    ed.choose_subsystem_path = lambda proposed: str(proposed.with_name("mechanical subsystem.lpvi"))
    ed.subsystem_action.trigger()
    mechanical_file = mech.vi.folder / mech.vi.diagram.blocks[0].params["path"]

    # Step 8: a new VI, Select a VI... for both, interconnect, two charts, loop parameters, run
    motor = open_new(qtbot, student, tmp_path / "motor.lpvi")
    ed = motor.diagram_window.editor
    ed.choose_file = lambda: str(electrical_file)
    e = student.place(ed, "Select a VI...", (250, 150))
    ed.choose_file = lambda: str(mechanical_file)
    m = student.place(ed, "Select a VI...", (500, 150))
    assert ed.scene.blocks[e].inputs == ["Theta dot"] and ed.scene.blocks[e].outputs == ["i"]
    student.wire(ed, f"{e}.i", f"{m}.i")
    student.wire(ed, f"{m}.Theta dot", f"{e}.Theta dot")  # the feedback wire
    ci = student.place(ed, "Chart", (800, 100))
    student.configure(ed, ci, label="i(t)", traces="i(t)", history_length="50000")
    co = student.place(ed, "Chart", (800, 300))
    student.configure(ed, co, label="omega", traces="omega", history_length="50000")
    student.wire(ed, f"{e}.i", f"{ci}.i(t)")
    student.wire(ed, f"{m}.Theta dot", f"{co}.omega")
    assert set(motor.panel_window.panel.charts) == {ci, co}  # the charts are on the front panel too
    # Right-click the loop border > Configure Simulation Parameters...: Euler, 1e-5 s, final time 0.1 s
    loop = ed.scene.loop
    border = loop.mapToScene(loop.rect.left() + 4, loop.rect.center().y())
    menu = student.right_click(ed, ed.view.mapFromScene(border))
    student.choose(menu, "Configure Simulation Parameters...")
    dialog = motor.params_dialog
    for name, text in (("final_time", "0.1"), ("step_size", "1e-5")):
        dialog.edits[name].selectAll()
        QTest.keyClicks(dialog.edits[name], text)
    dialog.solver.setCurrentText("Runge-Kutta 1 (Euler)")
    QTest.mouseClick(dialog.buttons.button(QDialogButtonBox.StandardButton.Ok), Qt.MouseButton.LeftButton)
    assert motor.vi.simulation == EULER
    assert "Runge-Kutta 1 (Euler), final 0.1 s, step 1e-05 s" in ed.scene.loop.solver_text  # the input node
    assert motor.modified and "*" in motor.diagram_window.windowTitle()
    motor.save_action.trigger()  # File > Save
    assert not motor.modified
    assert motor.run()
    assert motor.wait_for_run(120).status == "done"
    ours = simulate(load(motor.vi.path))
    ref = simulate(load(FOLDER / "dc_motor.lpvi"))
    for name in ("i(t)", "omega"):
        assert np.max(np.abs(ours.signals[name] - ref.signals[name])) <= 1e-12
    assert np.array_equal(ours.t, ref.t)

    # Step 9: replace the input voltage by a PID block
    opened = []
    motor.open_subsystem = lambda path, _orig=motor.open_subsystem: opened.append(_orig(path)) or opened[-1]
    ed.openSubsystemRequested.disconnect()
    ed.openSubsystemRequested.connect(motor.open_subsystem)
    QTest.mouseDClick(ed.view.viewport(), Qt.MouseButton.LeftButton, pos=student.block_centre(ed, e))
    [sub] = opened
    qtbot.addWidget(sub.panel_window)
    qtbot.addWidget(sub.diagram_window)
    sub.diagram_window.resize(1500, 900)
    sed = sub.diagram_window.editor
    vapp = next(b.id for b in sub.vi.diagram.blocks if b.label == "Vapp")
    summ = next(w.target for w in sub.vi.diagram.wires if w.source.block == vapp)
    sed.select([vapp])
    QTest.keyClick(sed.view, Qt.Key.Key_Delete)
    student.terminal_menu_choose(sed, summ.block, summ.port, "Control")
    new_control = next(b.id for b in sub.vi.diagram.blocks if b.type == "Control" and b.label == summ.port)
    student.configure(sed, new_control, label="Vapp")
    assert validate(sub.vi) == []
    assert sub.save()
    assert ed.scene.blocks[e].inputs == ["Theta dot", "Vapp"]
    pid = student.place(ed, "PID", (100, 380))
    student.configure(ed, pid, Kp="0.14", Ki="19", output_low="-12", output_high="12")
    student.terminal_menu_choose(ed, pid, "setpoint", "Control")
    sp = next(b.id for b in motor.vi.diagram.blocks if b.type == "Control")
    student.configure(ed, sp, label="Setpoint", value="100")
    assert sp in motor.panel_window.panel.controls  # one object: a terminal and a panel control
    student.wire(ed, f"{m}.Theta dot", f"{pid}.process variable")
    student.wire(ed, f"{pid}.output", f"{e}.Vapp")
    assert motor.errors == []
    assert motor.run()
    assert motor.wait_for_run(120).status == "done"
    omega = simulate(motor.vi).signals["omega"]
    assert abs(omega[-1] - 100.0) < 1.0 and np.max(omega) < 110.0
