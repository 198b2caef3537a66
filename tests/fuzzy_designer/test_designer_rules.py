"""Rule editor: the textbook grid equals the files' rules; grid cells and the rule list edit rules."""
from __future__ import annotations

from PySide6.QtCore import Qt

from labpanel.engines.fuzzy import Rule, read_fis
from labpanel.engines.fuzzy.builtin import DKD, DKI, DKP, builtin_path
from fuzzy_designer_helpers import open_designer
from labpanel.widgets.fuzzy.rule_editor import EMPTY


def shown_table(grid):
    return [[grid.cell_text(r, c) for c in range(grid.table.columnCount())] for r in range(grid.table.rowCount())]


def test_fuzzy_pid_tables_in_the_grid_equal_the_files_rules(qtbot, monkeypatch):
    path = builtin_path("fuzzy_pid")
    d = open_designer(qtbot, monkeypatch, path)
    grid = d.rule_editor.grid
    fis = read_fis(path)
    for m, textbook in enumerate((DKP, DKI, DKD)):
        grid.output_box.setCurrentIndex(m)
        grid.output_box.activated.emit(m)
        table = shown_table(grid)
        assert table == textbook
        # ... and cell by cell from the file's own rules, not only from the builder's tables
        names = [mf.name for mf in fis.outputs[m].mfs]
        for rule in fis.rules:
            r, c = rule.antecedent
            assert table[r - 1][c - 1] == names[rule.consequent[m] - 1]
    assert grid.table.verticalHeaderItem(0).text() == "e=NB"
    assert grid.table.horizontalHeaderItem(3).text() == "de=ZO"
    assert grid.note.text() == ""


def test_speed_controller_grid(qtbot, monkeypatch):
    d = open_designer(qtbot, monkeypatch, builtin_path("speed_controller"))
    table = shown_table(d.rule_editor.grid)
    names = ["NB", "NM", "NS", "ZE", "PS", "PM", "PB"]
    assert table == [[names[min(6, max(0, r + c - 3))] for c in range(7)] for r in range(7)]
    assert not d.rule_editor.grid.output_box.isEnabled()   # one output


def test_grid_cells_make_change_and_remove_rules(qtbot, monkeypatch):
    d = open_designer(qtbot, monkeypatch)       # new system: e, de (N Z P), u, no rules
    d.tabs.setCurrentWidget(d.rule_editor)
    grid = d.rule_editor.grid
    assert shown_table(grid) == [[""] * 3] * 3
    assert grid.table.item(0, 0).text() == EMPTY
    # double-click cell (e=N, de=P) and choose Z
    rect = grid.table.visualItemRect(grid.table.item(0, 2))
    qtbot.mouseClick(grid.table.viewport(), Qt.MouseButton.LeftButton, pos=rect.center())
    qtbot.mouseDClick(grid.table.viewport(), Qt.MouseButton.LeftButton, pos=rect.center())
    box = grid._editor
    assert box is not None and box.itemText(0) == "(no rule)"
    box.setCurrentText("Z")
    box.activated.emit(box.currentIndex())
    assert d.fis.rules == (Rule((1, 3), (2,)),)
    assert grid.cell_text(0, 2) == "Z"
    grid.set_cell(0, 2, 3)
    assert d.fis.rules == (Rule((1, 3), (3,)),)
    grid.set_cell(0, 2, 0)
    assert d.fis.rules == () and grid.table.item(0, 2).text() == EMPTY
    assert d.fis.evaluate([-1, 1])[0] == 0.0 and d.fis.evaluate([-1, 1]).no_rule_fired[0]


def test_rule_list_not_dont_care_or_and_weight(qtbot, monkeypatch):
    d = open_designer(qtbot, monkeypatch)
    rl = d.rule_editor.rule_list
    (_, e_box, e_not), (_, de_box, _), (_, u_box, _) = rl.boxes
    e_box.setCurrentText("P")
    e_not.setChecked(True)
    de_box.setCurrentText("none")             # don't care
    u_box.setCurrentText("N")
    rl.or_button.setChecked(True)
    rl.weight.setValue(0.5)
    from PySide6.QtWidgets import QPushButton
    qtbot.mouseClick(rl.findChild(QPushButton, "Add rule"), Qt.MouseButton.LeftButton)
    assert d.fis.rules == (Rule((-3, 0), (1,), 0.5, 2),)
    assert rl.list.item(0).text() == "1. If (e is not P) then (u is N) (0.5)"
    # the grid does not show it, and says so
    assert shown_table(d.rule_editor.grid) == [[""] * 3] * 3
    assert "Rules 1 use NOT" in d.rule_editor.grid.note.text()
    # change it, then a rule with no antecedent is refused with the engine's reason
    rl.list.setCurrentRow(0)
    de_box.setCurrentText("Z")
    rl.change_rule()
    assert d.fis.rules[0].antecedent == (-3, 2)
    e_box.setCurrentText("none")
    de_box.setCurrentText("none")
    e_not.setChecked(False)
    rl.add_rule()
    assert len(d.fis.rules) == 1 and "no antecedent" in rl.reason.text()
    rl.list.setCurrentRow(0)
    rl.delete_rule()
    assert d.fis.rules == ()
