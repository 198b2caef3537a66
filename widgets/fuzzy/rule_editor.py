"""Rule editor: a textbook rule table for two-input systems and a rule list for any system.

Grid: rows are the first input's MFs, columns the second's; a cell is the output MF of the rule
``IF in1 is row AND in2 is column`` (weight 1), for the output chosen above the grid. An empty
cell (shown "—" on grey) means no rule. Rules the grid cannot show (NOT, don't care, OR, weight below 1)
are listed below it and edited in the list.

List: every rule in MATLAB's verbal form; below it one choice per variable (an MF, "none" = don't
care / no output, and a NOT box), AND/OR and the weight, with Add, Change and Delete.
"""
from __future__ import annotations

import dataclasses

from PySide6.QtCore import Qt
from PySide6.QtGui import QColor
from PySide6.QtWidgets import (
    QCheckBox, QComboBox, QDoubleSpinBox, QGridLayout, QGroupBox, QHBoxLayout, QHeaderView, QLabel, QListWidget,
    QPushButton, QRadioButton, QTableWidget, QTableWidgetItem, QVBoxLayout, QWidget,
)

from labpanel.engines.fuzzy import FIS, FISError, Rule
from labpanel.widgets.fuzzy.document import FISDocument

EMPTY = "—"


def rule_text(fis: FIS, rule: Rule, number: int | None = None) -> str:
    """MATLAB's verbose rule: ``1. If (e is NB) and (de is NB) then (u is NB) (1)``."""
    def clause(var, k):
        name = var.mfs[abs(k) - 1].name
        return f"({var.name} is {'not ' if k < 0 else ''}{name})"
    joiner = " and " if rule.connection == 1 else " or "
    ante = joiner.join(clause(v, k) for v, k in zip(fis.inputs, rule.antecedent) if k)
    cons = ", ".join(clause(v, k) for v, k in zip(fis.outputs, rule.consequent) if k)
    head = f"{number}. " if number is not None else ""
    return f"{head}If {ante} then {cons} ({rule.weight:g})"


def is_grid_rule(rule: Rule) -> bool:
    return (len(rule.antecedent) == 2 and rule.antecedent[0] > 0 and rule.antecedent[1] > 0
            and rule.weight == 1.0 and rule.connection == 1 and all(k >= 0 for k in rule.consequent))


def grid_table(fis: FIS, output: int = 0) -> list[list[str]]:
    """The rule table of a two-input system for one output: names, '' where there is no rule."""
    rows, cols = len(fis.inputs[0].mfs), len(fis.inputs[1].mfs)
    table = [[""] * cols for _ in range(rows)]
    names = [m.name for m in fis.outputs[output].mfs]
    for rule in fis.rules:
        if is_grid_rule(rule) and rule.consequent[output] > 0:
            r, c = rule.antecedent
            table[r - 1][c - 1] = names[rule.consequent[output] - 1]
    return table


def set_grid_cell(fis: FIS, row: int, col: int, output: int, mf: int) -> FIS:
    """The system with the grid cell (row, col) of ``output`` set to MF ``mf`` (1-based; 0 = no rule)."""
    rules = list(fis.rules)
    ante = (row + 1, col + 1)
    at = next((k for k, r in enumerate(rules) if is_grid_rule(r) and r.antecedent == ante), None)
    if at is None:
        if mf == 0:
            return fis
        cons = [0] * fis.n_outputs
        cons[output] = mf
        rules.append(Rule(ante, tuple(cons)))
        rules.sort(key=lambda r: r.antecedent if is_grid_rule(r) else (1 << 30,))
    else:
        cons = list(rules[at].consequent)
        cons[output] = mf
        if any(cons):
            rules[at] = dataclasses.replace(rules[at], consequent=tuple(cons))
        else:
            del rules[at]
    return fis.replace(rules=tuple(rules))


class RuleGrid(QWidget):
    def __init__(self, doc: FISDocument, parent=None) -> None:
        super().__init__(parent)
        self.doc = doc
        self.output_box = QComboBox(objectName="Grid output")
        self.output_box.activated.connect(lambda _i: self.refresh())
        self.table = QTableWidget(objectName="Rule table")
        self.table.horizontalHeader().setSectionResizeMode(QHeaderView.ResizeMode.Stretch)
        self.table.verticalHeader().setSectionResizeMode(QHeaderView.ResizeMode.Stretch)
        self.table.setEditTriggers(QTableWidget.EditTrigger.NoEditTriggers)
        self.table.cellDoubleClicked.connect(self._open_cell)
        self.table.setMinimumHeight(230)
        self.note = QLabel(objectName="Grid note")
        self.note.setWordWrap(True)
        self.title = QLabel()
        top = QHBoxLayout()
        top.addWidget(self.title)
        top.addStretch(1)
        top.addWidget(QLabel("Output"))
        top.addWidget(self.output_box)
        layout = QVBoxLayout(self)
        layout.addLayout(top)
        layout.addWidget(self.table, 1)
        layout.addWidget(self.note)
        self._editor: QComboBox | None = None
        doc.changed.connect(lambda what: what != "mf" and self.refresh())
        self.refresh()

    @property
    def output(self) -> int:
        return max(0, self.output_box.currentIndex())

    def refresh(self) -> None:
        fis = self.doc.fis
        self._editor = None
        if fis.n_inputs != 2:
            self.table.clear()
            self.table.setRowCount(0)
            self.table.setColumnCount(0)
            self.title.setText("")
            self.note.setText(f"The rule table is for two-input systems; this one has {fis.n_inputs} input(s). "
                              "Use the rule list.")
            self.output_box.setEnabled(False)
            return
        current = self.output
        self.output_box.blockSignals(True)
        self.output_box.clear()
        self.output_box.addItems([v.name for v in fis.outputs])
        self.output_box.setCurrentIndex(min(current, fis.n_outputs - 1))
        self.output_box.blockSignals(False)
        self.output_box.setEnabled(fis.n_outputs > 1)
        a, b = fis.inputs
        out = fis.outputs[self.output]
        self.title.setText(f"{out.name}: rows {a.name}, columns {b.name} (double-click a cell to choose)")
        table = grid_table(fis, self.output)
        self.table.clear()
        self.table.setRowCount(len(a.mfs))
        self.table.setColumnCount(len(b.mfs))
        self.table.setVerticalHeaderLabels([f"{a.name}={m.name}" for m in a.mfs])
        self.table.setHorizontalHeaderLabels([f"{b.name}={m.name}" for m in b.mfs])
        for r, row in enumerate(table):
            for c, name in enumerate(row):
                item = QTableWidgetItem(name or EMPTY)
                item.setTextAlignment(Qt.AlignmentFlag.AlignCenter)
                if not name:
                    item.setForeground(QColor("#808080"))
                    item.setBackground(QColor("#ececec"))
                    item.setToolTip("no rule")
                self.table.setItem(r, c, item)
        others = [k + 1 for k, r in enumerate(fis.rules) if not is_grid_rule(r)]
        self.note.setText(f"Rules {', '.join(map(str, others))} use NOT, don't care, OR or a weight below 1 and "
                          "are not in the table; edit them in the rule list." if others else "")

    def cell_text(self, row: int, col: int) -> str:
        text = self.table.item(row, col).text()
        return "" if text == EMPTY else text

    def _open_cell(self, row: int, col: int) -> None:
        box = QComboBox(objectName="Cell choice")
        box.addItem("(no rule)", 0)
        for k, mf in enumerate(self.doc.fis.outputs[self.output].mfs, start=1):
            box.addItem(mf.name, k)
        current = self.cell_text(row, col)
        if current:
            box.setCurrentText(current)
        box.activated.connect(lambda _i: self.set_cell(row, col, box.currentData()))
        self.table.setCellWidget(row, col, box)
        self._editor = box
        box.setFocus()
        box.showPopup()

    def set_cell(self, row: int, col: int, mf: int) -> None:
        self.doc.edit("rules", set_grid_cell, row, col, self.output, int(mf))


class RuleList(QWidget):
    def __init__(self, doc: FISDocument, parent=None) -> None:
        super().__init__(parent)
        self.doc = doc
        self.list = QListWidget(objectName="Rules")
        self.list.currentRowChanged.connect(self._show_rule)
        self.choices = QGridLayout()
        self.boxes: list[tuple[str, QComboBox, QCheckBox]] = []
        self.and_button = QRadioButton("and", objectName="AND")
        self.or_button = QRadioButton("or", objectName="OR")
        self.and_button.setChecked(True)
        self.weight = QDoubleSpinBox(objectName="Weight")
        self.weight.setRange(0.0, 1.0)
        self.weight.setSingleStep(0.1)
        self.weight.setDecimals(3)
        self.weight.setValue(1.0)
        self.reason = QLabel(objectName="Rule error")
        self.reason.setStyleSheet("color: #c00000;")
        self.reason.setWordWrap(True)
        buttons = QHBoxLayout()
        for text, slot in (("Add rule", self.add_rule), ("Change rule", self.change_rule),
                           ("Delete rule", self.delete_rule)):
            b = QPushButton(text, objectName=text)
            b.clicked.connect(slot)
            buttons.addWidget(b)
        buttons.addStretch(1)
        buttons.addWidget(QLabel("Connection"))
        buttons.addWidget(self.and_button)
        buttons.addWidget(self.or_button)
        buttons.addWidget(QLabel("Weight"))
        buttons.addWidget(self.weight)
        self.choice_box = QWidget()
        self.choice_box.setLayout(self.choices)
        layout = QVBoxLayout(self)
        layout.addWidget(self.list, 1)
        layout.addWidget(self.choice_box)
        layout.addLayout(buttons)
        layout.addWidget(self.reason)
        doc.changed.connect(lambda what: what != "mf" and self.refresh())
        self.refresh()

    def refresh(self) -> None:
        fis = self.doc.fis
        row = self.list.currentRow()
        self.list.blockSignals(True)
        self.list.clear()
        for k, rule in enumerate(fis.rules, start=1):
            self.list.addItem(rule_text(fis, rule, k))
        self.list.blockSignals(False)
        signature = tuple((v.name, tuple(m.name for m in v.mfs)) for v in fis.inputs + fis.outputs) + (fis.n_inputs,)
        if signature != getattr(self, "_signature", None):
            self._signature = signature
            self._build_choices()
        if fis.rules:
            self.list.setCurrentRow(min(max(row, 0), len(fis.rules) - 1))

    def _build_choices(self) -> None:
        fis = self.doc.fis
        while self.choices.count():
            w = self.choices.takeAt(0).widget()
            if w is not None:
                w.hide()
                w.setParent(None)
                w.deleteLater()
        self.boxes = []
        for col, (kind, var) in enumerate([("input", v) for v in fis.inputs] + [("output", v) for v in fis.outputs]):
            head = "If" if kind == "input" and col == 0 else ("and" if kind == "input" else "Then")
            label = QLabel(f"{head} {var.name} is")
            box = QComboBox(objectName=f"Rule {var.name}")
            box.addItems([m.name for m in var.mfs] + ["none"])
            box.setCurrentIndex(len(var.mfs))
            negate = QCheckBox("not", objectName=f"Not {var.name}")
            self.choices.addWidget(label, 0, col)
            self.choices.addWidget(box, 1, col)
            self.choices.addWidget(negate, 2, col)
            self.boxes.append((kind, box, negate))

    def _show_rule(self, row: int) -> None:
        fis = self.doc.fis
        if not 0 <= row < len(fis.rules):
            return
        rule = fis.rules[row]
        for (kind, box, negate), k in zip(self.boxes, rule.antecedent + rule.consequent):
            box.setCurrentIndex(abs(k) - 1 if k else box.count() - 1)
            negate.setChecked(k < 0)
        (self.and_button if rule.connection == 1 else self.or_button).setChecked(True)
        self.weight.setValue(rule.weight)

    def rule_from_fields(self) -> Rule:
        values = []
        for kind, box, negate in self.boxes:
            k = 0 if box.currentIndex() == box.count() - 1 else box.currentIndex() + 1
            values.append(-k if negate.isChecked() else k)
        n = self.doc.fis.n_inputs
        return Rule(tuple(values[:n]), tuple(values[n:]), self.weight.value(), 1 if self.and_button.isChecked() else 2)

    def _apply(self, build) -> None:
        try:
            self.doc.edit("rules", build)
        except FISError as exc:
            self.reason.setText(exc.message)
            return
        self.reason.clear()

    def add_rule(self) -> None:
        rule = self.rule_from_fields()
        self._apply(lambda f: f.replace(rules=f.rules + (rule,)))
        self.list.setCurrentRow(len(self.doc.fis.rules) - 1)

    def change_rule(self) -> None:
        row = self.list.currentRow()
        if row < 0:
            self.reason.setText("select the rule to change in the list first")
            return
        rule = self.rule_from_fields()
        self._apply(lambda f: f.replace(rules=f.rules[:row] + (rule,) + f.rules[row + 1:]))

    def delete_rule(self) -> None:
        row = self.list.currentRow()
        if row >= 0:
            self._apply(lambda f: f.replace(rules=f.rules[:row] + f.rules[row + 1:]))


class RuleEditor(QWidget):
    def __init__(self, doc: FISDocument, parent=None) -> None:
        super().__init__(parent)
        self.grid = RuleGrid(doc)
        self.rule_list = RuleList(doc)
        g1, g2 = QGroupBox("Rule table"), QGroupBox("Rule list")
        QVBoxLayout(g1).addWidget(self.grid)
        QVBoxLayout(g2).addWidget(self.rule_list)
        layout = QHBoxLayout(self)
        layout.addWidget(g1, 1)
        layout.addWidget(g2, 1)
