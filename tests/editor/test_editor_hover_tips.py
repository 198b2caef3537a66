"""Tip strips: the mouse over a terminal names it (tooltip and status line), as LabVIEW's wiring tool
does; over a block body the tip strip gives the block's label, type and terminals."""
from __future__ import annotations

from PySide6.QtCore import QPoint, QPointF

from labpanel.engines.diagram import save


def test_pid_terminals_are_named_when_hovered(editor, student):
    pid = student.place(editor, "PID", (320, 220))
    assert student.hover(editor, student.terminal(editor, pid, "setpoint")) == "setpoint"
    assert '"setpoint"' in editor.status.text() and "input" in editor.status.text()
    assert student.hover(editor, student.terminal(editor, pid, "process variable")) == "process variable"
    assert '"process variable"' in editor.status.text()
    assert student.hover(editor, student.terminal(editor, pid, "output")) == "output"
    assert '"output"' in editor.status.text() and "Create > Indicator" in editor.status.text()


def test_the_status_line_names_the_terminal_only_while_the_mouse_is_over_it(editor, student):
    gain = student.place(editor, "Gain", (320, 220))
    editor.say("Placed a Gain.")
    messages = []
    editor.message.connect(messages.append)
    student.hover(editor, student.terminal(editor, gain, "in"))
    assert editor.status.text().startswith(f'{gain}: input terminal "in"')
    student.hover(editor, student.viewport_point(editor, QPointF(600, 420)))  # empty diagram
    assert editor.status.text() == "Placed a Gain."
    assert len(messages) == 2  # the name, then the line as it was; no chatter while the mouse moves on
    student.hover(editor, student.viewport_point(editor, QPointF(620, 430)))
    assert len(messages) == 2


def test_a_subsystem_block_names_its_ports(editor, student, tmp_path):
    from labpanel.engines.examples.build import electrical_subsystem

    save(electrical_subsystem(), tmp_path / "electrical.lpvi")
    save(editor.vi, tmp_path / "parent.lpvi")
    editor.choose_file = lambda: str(tmp_path / "electrical.lpvi")
    sub = student.place(editor, "Select a VI...", (360, 240))
    assert student.hover(editor, student.terminal(editor, sub, "Theta dot")) == "Theta dot"
    assert '"Theta dot"' in editor.status.text()
    assert student.hover(editor, student.terminal(editor, sub, "i")) == "i"
    tip = student.hover(editor, student.block_centre(editor, sub))
    assert tip.splitlines()[0] == "electrical (Subsystem)"
    assert "Subsystem VI: electrical.lpvi" in tip
    assert "Inputs: Theta dot" in tip and "Outputs: i" in tip


def test_a_block_body_shows_its_label_and_type(editor, student):
    pid = student.place(editor, "PID", (320, 220))
    student.configure(editor, pid, label="speed controller")
    tip = student.hover(editor, student.block_centre(editor, pid))
    lines = tip.splitlines()
    assert lines[0] == "speed controller (PID)"
    assert lines[1].startswith("Continuous PID controller")
    assert all(len(line) <= 72 for line in lines)  # a tip strip, not the manual
    assert "Inputs: setpoint, process variable" in lines and "Outputs: output" in lines


def test_while_a_block_waits_to_be_placed_terminals_do_not_cover_the_hint(editor, student):
    gain = student.place(editor, "Gain", (320, 220))
    editor.palette.blockChosen.emit("Integrator")  # a palette click: the next click places it
    student.hover(editor, student.terminal(editor, gain, "in") + QPoint(0, 0))
    assert editor.status.text() == "Click on the diagram to place an Integrator."
