"""Membership-function editor: a variable's MFs over its range, draggable handles, typed entry.

Dragging a handle changes one parameter of one MF (a triangle's vertex, a Gaussian's centre or
width, ...); the drag is clamped so the MF stays valid (a vertex cannot pass its neighbours, a
width stays positive). Typed entry takes MATLAB's ``[a b c]`` form; an entry the engine refuses is
not applied and the field shows the reason.
"""
from __future__ import annotations

import dataclasses
import math
import re

import numpy as np
import pyqtgraph as pg
from PySide6.QtCore import Signal
from PySide6.QtWidgets import (
    QComboBox, QFormLayout, QHBoxLayout, QLabel, QLineEdit, QListWidget, QPushButton, QVBoxLayout, QWidget,
)

from labpanel.engines.fuzzy import FISError, MF_PARAMS, MembershipFunction, Variable, automf, evaluate_mf
from labpanel.engines.fuzzy.builtin import DEFAULT_NAMES
from labpanel.widgets.fuzzy.document import FISDocument, remove_mf, replace_mf, replace_variable
from labpanel.widgets.style import plot_colour

GAUSS_HALF = math.exp(-0.5)
N_POINTS = 401
MIN_WIDTH = 1e-6
ERROR_STYLE = "QLineEdit { border: 2px solid #d00000; background: #ffe8e8; }"


def _order(i, n):
    """Clamp for position parameters that must stay in order (trimf, trapmf)."""
    def clamp(p, x):
        lo = p[i - 1] if i > 0 else -math.inf
        hi = p[i + 1] if i < n - 1 else math.inf
        return min(max(x, lo), hi)
    return clamp


def handle_specs(mf_type: str):
    """Per handle: (param index, (params -> (x, y)), ((params, x) -> new value of that param))."""
    free = lambda i: (lambda p, x: x)  # noqa: E731
    if mf_type in ("trimf", "trapmf"):
        n = 3 if mf_type == "trimf" else 4
        ys = (0, 1, 0) if n == 3 else (0, 1, 1, 0)
        return [(i, (lambda p, i=i, y=ys[i]: (p[i], y)), _order(i, n)) for i in range(n)]
    if mf_type == "pimf":
        ys = (0, 1, 1, 0)
        return [(i, (lambda p, i=i, y=ys[i]: (p[i], y)), free(i)) for i in range(4)]
    if mf_type == "gaussmf":
        return [(1, lambda p: (p[1], 1.0), free(1)),
                (0, lambda p: (p[1] + abs(p[0]), GAUSS_HALF), lambda p, x: max(x - p[1], MIN_WIDTH))]
    if mf_type == "gauss2mf":
        return [(1, lambda p: (p[1], 1.0), free(1)), (3, lambda p: (p[3], 1.0), free(3)),
                (0, lambda p: (p[1] - abs(p[0]), GAUSS_HALF), lambda p, x: max(p[1] - x, MIN_WIDTH)),
                (2, lambda p: (p[3] + abs(p[2]), GAUSS_HALF), lambda p, x: max(x - p[3], MIN_WIDTH))]
    if mf_type == "gbellmf":
        return [(2, lambda p: (p[2], 1.0), free(2)),
                (0, lambda p: (p[2] + abs(p[0]), 0.5), lambda p, x: max(x - p[2], MIN_WIDTH))]
    if mf_type == "sigmf":
        return [(1, lambda p: (p[1], 0.5), free(1))]
    if mf_type in ("dsigmf", "psigmf"):
        return [(1, lambda p: (p[1], 0.5), free(1)), (3, lambda p: (p[3], 0.5), free(3))]
    if mf_type == "smf":
        return [(0, lambda p: (p[0], 0.0), free(0)), (1, lambda p: (p[1], 1.0), free(1))]
    if mf_type == "zmf":
        return [(0, lambda p: (p[0], 1.0), free(0)), (1, lambda p: (p[1], 0.0), free(1))]
    if mf_type == "constant":
        return [(0, lambda p: (p[0], 1.0), free(0))]
    return []


def default_params(mf_type: str, lo: float, hi: float, n_inputs: int = 1) -> tuple[float, ...]:
    """Reasonable parameters of a new MF of ``mf_type`` centred in [lo, hi]."""
    c, w = (lo + hi) / 2, (hi - lo) / 4
    return {
        "trimf": (c - w, c, c + w), "trapmf": (c - w, c - w / 2, c + w / 2, c + w),
        "gaussmf": (w / 2, c), "gauss2mf": (w / 2, c - w / 4, w / 2, c + w / 4), "gbellmf": (w / 2, 2, c),
        "sigmf": (8 / (hi - lo), c), "dsigmf": (8 / (hi - lo), c - w, 8 / (hi - lo), c + w),
        "psigmf": (8 / (hi - lo), c - w, -8 / (hi - lo), c + w), "pimf": (c - w, c - w / 2, c + w / 2, c + w),
        "smf": (c - w, c + w), "zmf": (c - w, c + w), "constant": (c,), "linear": (0.0,) * n_inputs + (c,),
    }[mf_type]


def parse_vector(text: str) -> tuple[float, ...]:
    """MATLAB's ``[a b c]`` (brackets optional, spaces or commas)."""
    body = text.strip().strip("[]")
    parts = [t for t in re.split(r"[\s,;]+", body) if t]
    if not parts:
        raise FISError("give the parameters as numbers, e.g. [-1 0 1]")
    try:
        return tuple(float(t) for t in parts)
    except ValueError:
        bad = next(t for t in parts if not _is_number(t))
        raise FISError(f"'{bad}' is not a number; give the parameters as numbers, e.g. [-1 0 1]") from None


def _is_number(text: str) -> bool:
    try:
        float(text)
        return True
    except ValueError:
        return False


def format_vector(values) -> str:
    return "[" + " ".join(f"{v:.6g}" for v in values) + "]"


class Handle(pg.TargetItem):
    """A draggable vertex / centre / width point of one MF parameter."""

    def __init__(self, mf_index: int, spec, colour: str) -> None:
        super().__init__(pos=(0, 0), size=11, symbol="s", pen=pg.mkPen("#000000"),
                         brush=pg.mkBrush(colour), hoverBrush=pg.mkBrush("#ffff00"), movable=True)
        self.mf_index = mf_index
        self.param_index, self.locate, self.value_of = spec


class MFEditor(QWidget):
    """Edit the MFs of one variable at a time; ``select(kind, index)`` picks the variable."""

    mf_selected = Signal(int)

    def __init__(self, doc: FISDocument, parent=None) -> None:
        super().__init__(parent)
        self.doc = doc
        self.kind, self.var_index, self.mf_index = "input", 0, 0
        self._dragging = False
        self.variables = QListWidget(objectName="Variables")
        self.variables.setMaximumWidth(170)
        self.variables.currentRowChanged.connect(self._variable_row)
        self.plot = pg.PlotWidget(background="#ffffff")
        self.plot.setObjectName("MF plot")
        self.plot.setMenuEnabled(False)
        self.plot.getPlotItem().hideButtons()
        self.plot.setMouseEnabled(False, False)
        self.plot.setLabel("left", "membership")
        self.plot.showGrid(x=True, y=True, alpha=0.25)
        self.curves: list[pg.PlotDataItem] = []
        self.labels: list[pg.TextItem] = []
        self.handles: list[Handle] = []
        self.mf_list = QListWidget(objectName="MFs")
        self.mf_list.setMaximumWidth(170)
        self.mf_list.currentRowChanged.connect(self._mf_row)
        # typed entry
        self.name_edit = QLineEdit(objectName="MF name")
        self.type_box = QComboBox(objectName="MF type")
        self.params_edit = QLineEdit(objectName="MF params")
        self.params_hint = QLabel()
        self.reason = QLabel(objectName="MF error")
        self.reason.setStyleSheet("color: #c00000;")
        self.reason.setWordWrap(True)
        self.name_edit.editingFinished.connect(self._typed_name)
        self.params_edit.editingFinished.connect(self._typed_params)
        self.type_box.activated.connect(self._typed_type)
        self.add_button = QPushButton("Add MF", objectName="Add MF")
        self.remove_button = QPushButton("Remove MF", objectName="Remove MF")
        self.automf_box = QComboBox(objectName="Automf count")
        for n in (3, 5, 7):
            self.automf_box.addItem(f"{n}: {' '.join(DEFAULT_NAMES[n])}", n)
        self.automf_button = QPushButton("Replace with evenly spaced MFs", objectName="Automf")
        self.add_button.clicked.connect(self.add_mf)
        self.remove_button.clicked.connect(self.remove_selected)
        self.automf_button.clicked.connect(lambda: self.apply_automf(self.automf_box.currentData()))

        left = QVBoxLayout()
        left.addWidget(QLabel("Variables"))
        left.addWidget(self.variables)
        left.addWidget(QLabel("Membership functions"))
        left.addWidget(self.mf_list)
        form = QFormLayout()
        form.addRow("Name", self.name_edit)
        form.addRow("Type", self.type_box)
        form.addRow("Params", self.params_edit)
        form.addRow("", self.params_hint)
        form.addRow("", self.reason)
        buttons = QHBoxLayout()
        for w in (self.add_button, self.remove_button, self.automf_box, self.automf_button):
            buttons.addWidget(w)
        buttons.addStretch(1)
        right = QVBoxLayout()
        right.addWidget(self.plot, 1)
        right.addLayout(form)
        right.addLayout(buttons)
        layout = QHBoxLayout(self)
        layout.addLayout(left)
        layout.addLayout(right, 1)
        doc.changed.connect(self._doc_changed)
        self.rebuild()

    # -- what is shown ----------------------------------------------------------------------
    @property
    def variable(self) -> Variable:
        return getattr(self.doc.fis, self.kind + "s")[self.var_index]

    @property
    def sugeno_output(self) -> bool:
        return self.kind == "output" and self.doc.fis.type == "sugeno"

    def select(self, kind: str, var_index: int, mf_index: int = 0) -> None:
        self.kind, self.var_index, self.mf_index = kind, var_index, mf_index
        self.rebuild()

    def _entries(self):
        fis = self.doc.fis
        return [("input", i, v) for i, v in enumerate(fis.inputs)] + [("output", i, v) for i, v in enumerate(fis.outputs)]

    def rebuild(self) -> None:
        entries = self._entries()
        keys = [(k, i) for k, i, _ in entries]
        if (self.kind, self.var_index) not in keys:
            self.kind, self.var_index = keys[0]
        self.variables.blockSignals(True)
        self.variables.clear()
        for kind, i, var in entries:
            self.variables.addItem(f"{kind} {i + 1}: {var.name}")
        self.variables.setCurrentRow(keys.index((self.kind, self.var_index)))
        self.variables.blockSignals(False)
        var = self.variable
        self.mf_index = min(self.mf_index, max(0, len(var.mfs) - 1))
        self.mf_list.blockSignals(True)
        self.mf_list.clear()
        for mf in var.mfs:
            self.mf_list.addItem(f"{mf.name}  ({mf.type})")
        if var.mfs:
            self.mf_list.setCurrentRow(self.mf_index)
        self.mf_list.blockSignals(False)
        self.type_box.blockSignals(True)
        self.type_box.clear()
        self.type_box.addItems(["constant", "linear"] if self.sugeno_output else list(MF_PARAMS))
        self.type_box.blockSignals(False)
        self._rebuild_plot()
        self._show_fields()

    def _rebuild_plot(self) -> None:
        plot = self.plot.getPlotItem()
        plot.clear()
        self.curves, self.labels, self.handles = [], [], []
        var = self.variable
        lo, hi = var.range
        plot.setXRange(lo, hi, padding=0.02)
        plot.setYRange(-0.05, 1.2, padding=0)
        plot.setLabel("bottom", f"{self.kind} variable \"{var.name}\"")
        self._x = np.linspace(lo, hi, N_POINTS)
        for j, mf in enumerate(var.mfs):
            colour = plot_colour(j + 1) if j + 1 != 4 else "#ff8000"
            colour = "#000000" if colour in ("#ffffff", "#ffff00") else colour
            curve = pg.PlotDataItem(pen=pg.mkPen(colour, width=1))
            curve.curve.setClickable(True, width=6)
            curve.sigClicked.connect(lambda _item, *_, j=j: self.select_mf(j))
            plot.addItem(curve)
            label = pg.TextItem(mf.name, color=colour, anchor=(0.5, 1.0))
            plot.addItem(label)
            self.curves.append(curve)
            self.labels.append(label)
            self._update_curve(j)
        self._make_handles()

    def _make_handles(self) -> None:
        plot = self.plot.getPlotItem()
        for h in self.handles:
            plot.removeItem(h)
        self.handles = []
        self._handle_type = None
        var = self.variable
        if not var.mfs:
            return
        mf = var.mfs[self.mf_index]
        self._handle_type = mf.type
        for spec in handle_specs(mf.type):
            h = Handle(self.mf_index, spec, "#2050c0")
            h.sigPositionChanged.connect(self._handle_moved)
            h.sigPositionChangeFinished.connect(self._handle_released)
            plot.addItem(h)
            self.handles.append(h)
        self._place_handles()
        for j, curve in enumerate(self.curves):
            pen = curve.opts["pen"]
            colour = pen.color() if hasattr(pen, "color") else pg.mkColor(pen)
            curve.setPen(pg.mkPen(colour, width=3 if j == self.mf_index else 1))

    def _place_handles(self) -> None:
        if not self.handles:
            return
        params = self.variable.mfs[self.mf_index].params
        for h in self.handles:
            x, y = h.locate(params)
            h.blockSignals(True)
            h.setPos(x, y)
            h.blockSignals(False)

    def _update_curve(self, j: int) -> None:
        mf = self.variable.mfs[j]
        if mf.type == "constant":
            c = mf.params[0]
            xs, ys = np.array([c, c]), np.array([0.0, 1.0])
        elif mf.type == "linear":
            xs, ys = np.array([]), np.array([])
        else:
            xs, ys = self._x, evaluate_mf(mf.type, self._x, mf.params)
        self.curves[j].setData(xs, ys)
        lo, hi = self.variable.range
        if len(xs):
            k = int(np.argmax(ys))
            self.labels[j].setPos(min(max(float(xs[k]), lo), hi), float(ys[k]) + 0.02)
        else:
            self.labels[j].setPos(self.variable.midpoint, 1.0)

    def _show_fields(self) -> None:
        var = self.variable
        has = bool(var.mfs)
        for w in (self.name_edit, self.type_box, self.params_edit, self.remove_button):
            w.setEnabled(has)
        self.reason.clear()
        self.params_edit.setStyleSheet("")
        self.name_edit.setStyleSheet("")
        if not has:
            self.name_edit.clear()
            self.params_edit.clear()
            self.params_hint.clear()
            return
        mf = var.mfs[self.mf_index]
        self.name_edit.setText(mf.name)
        self.type_box.setCurrentText(mf.type)
        self.params_edit.setText(format_vector(mf.params))
        if mf.type in MF_PARAMS:
            names = MF_PARAMS[mf.type]
        elif mf.type == "linear":
            names = tuple(f"p{k + 1}" for k in range(self.doc.fis.n_inputs)) + ("c",)
        else:
            names = ("c",)
        self.params_hint.setText(f"{mf.type} [{' '.join(names)}]")

    # -- document ----------------------------------------------------------------------------
    def _doc_changed(self, what: str) -> None:
        if what == "rules":
            return
        if what == "mf" and self._dragging:
            return  # the drag redraws just what it moved
        if what == "mf" and len(self.curves) == len(self.variable.mfs):
            for j in range(len(self.curves)):
                self._update_curve(j)
            if self._handle_type != self.variable.mfs[self.mf_index].type:
                self._make_handles()
            self._place_handles()
            self._show_fields()
            return
        self.rebuild()

    def _variable_row(self, row: int) -> None:
        entries = self._entries()
        if 0 <= row < len(entries):
            self.kind, self.var_index = entries[row][0], entries[row][1]
            self.mf_index = 0
            self.rebuild()

    def _mf_row(self, row: int) -> None:
        if row >= 0:
            self.select_mf(row)

    def select_mf(self, j: int) -> None:
        if j == self.mf_index and self.handles:
            return
        self.mf_index = j
        self.mf_list.blockSignals(True)
        self.mf_list.setCurrentRow(j)
        self.mf_list.blockSignals(False)
        self._make_handles()
        self._show_fields()
        self.mf_selected.emit(j)

    # -- dragging ----------------------------------------------------------------------------
    def _handle_moved(self, handle: Handle) -> None:
        mf = self.variable.mfs[handle.mf_index]
        params = list(mf.params)
        params[handle.param_index] = float(handle.value_of(mf.params, float(handle.pos().x())))
        new = dataclasses.replace(mf, params=tuple(params))
        try:
            self._dragging = True
            self.doc.edit("mf", replace_mf, self.kind, self.var_index, handle.mf_index, new, merge=True)
        except FISError as exc:  # cannot happen with the clamps, but never let a drag raise
            self.reason.setText(exc.message)
        finally:
            self._dragging = False
        self._update_curve(handle.mf_index)
        self._place_handles()
        self.params_edit.setText(format_vector(self.variable.mfs[handle.mf_index].params))

    def _handle_released(self, handle: Handle) -> None:
        self._show_fields()

    def drag_handle_to(self, handle_number: int, x: float) -> None:
        """Programmatic drag (benchmark, scripting): move one handle as the mouse would."""
        h = self.handles[handle_number]
        h.setPos(x, h.pos().y())

    # -- typed entry ---------------------------------------------------------------------------
    def _refuse(self, field: QLineEdit, message: str) -> None:
        field.setStyleSheet(ERROR_STYLE)
        field.setToolTip(message)
        self.reason.setText(message)

    def _accept(self, field: QLineEdit) -> None:
        field.setStyleSheet("")
        field.setToolTip("")
        self.reason.clear()

    def _current(self) -> MembershipFunction | None:
        var = self.variable
        return var.mfs[self.mf_index] if var.mfs else None

    def _apply_mf(self, field: QLineEdit, new: MembershipFunction) -> bool:
        try:
            self.doc.edit("mf" if new.name == self._current().name else "system",
                          replace_mf, self.kind, self.var_index, self.mf_index, new)
        except FISError as exc:
            self._refuse(field, exc.message)
            return False
        self._accept(field)
        return True

    def _typed_params(self) -> None:
        mf = self._current()
        if mf is None:
            return
        try:
            params = parse_vector(self.params_edit.text())
        except FISError as exc:
            self._refuse(self.params_edit, exc.message)
            return
        if params != mf.params:
            self._apply_mf(self.params_edit, dataclasses.replace(mf, params=params))
        else:
            self._accept(self.params_edit)

    def _typed_name(self) -> None:
        mf = self._current()
        name = self.name_edit.text().strip()
        if mf is None or name == mf.name:
            return
        if name in [m.name for m in self.variable.mfs]:
            self._refuse(self.name_edit, f"'{self.variable.name}' already has an MF called '{name}'; give another name")
            return
        self._apply_mf(self.name_edit, dataclasses.replace(mf, name=name))

    def _typed_type(self, _index: int = 0) -> None:
        mf = self._current()
        new_type = self.type_box.currentText()
        if mf is None or new_type == mf.type:
            return
        lo, hi = self.variable.range
        params = _convert_params(mf, new_type, lo, hi, self.doc.fis.n_inputs)
        if self._apply_mf(self.params_edit, MembershipFunction(mf.name, new_type, params)):
            self._make_handles()
            self._show_fields()

    # -- add / remove / automf ---------------------------------------------------------------
    def add_mf(self) -> None:
        var = self.variable
        taken = {m.name for m in var.mfs}
        n = len(var.mfs) + 1
        while f"mf{n}" in taken:
            n += 1
        lo, hi = var.range
        mf_type = "constant" if self.sugeno_output else "trimf"
        new = MembershipFunction(f"mf{n}", mf_type, default_params(mf_type, lo, hi, self.doc.fis.n_inputs))
        self.mf_index = len(var.mfs)
        self.doc.edit("system", replace_variable, self.kind, self.var_index,
                      dataclasses.replace(var, mfs=var.mfs + (new,)))

    def remove_selected(self) -> None:
        if self.variable.mfs:
            self.doc.edit("system", remove_mf, self.kind, self.var_index, self.mf_index)

    def apply_automf(self, n: int) -> None:
        """Replace the variable's MFs by ``n`` evenly spaced ones named as the manual's tables
        (rules naming MFs beyond the new count are dropped)."""
        var = self.variable
        lo, hi = var.range
        if self.sugeno_output:
            mfs = tuple(MembershipFunction(name, "constant", ((lo * (n - 1 - k) + hi * k) / (n - 1),))
                        for k, name in enumerate(DEFAULT_NAMES[n]))
        else:
            mfs = tuple(automf(n, range=var.range))
        new_var = dataclasses.replace(var, mfs=mfs)
        rules = []
        for rule in self.doc.fis.rules:
            items = list(rule.antecedent if self.kind == "input" else rule.consequent)
            if abs(items[self.var_index]) > n:
                items[self.var_index] = 0
            ante, cons = ((tuple(items), rule.consequent) if self.kind == "input" else (rule.antecedent, tuple(items)))
            if any(ante) and any(cons):
                rules.append(dataclasses.replace(rule, antecedent=ante, consequent=cons))
        self.mf_index = 0
        self.doc.edit("system", replace_variable, self.kind, self.var_index, new_var, rules)


def _convert_params(mf: MembershipFunction, new_type: str, lo: float, hi: float, n_inputs: int) -> tuple[float, ...]:
    """Parameters for ``mf`` changed to ``new_type``, keeping its centre and spread where it can."""
    old = mf.params
    if mf.type in ("trimf", "trapmf", "pimf") and len(old) >= 3:
        a, d = old[0], old[-1]
        c = (old[1] + old[-2]) / 2
        w = max((d - a) / 2, MIN_WIDTH)
        table = {"trimf": (a, c, d), "trapmf": (a, (a + c) / 2, (c + d) / 2, d), "gaussmf": (w / 2, c),
                 "gbellmf": (w, 2.0, c), "pimf": (a, (a + c) / 2, (c + d) / 2, d), "smf": (a, d), "zmf": (a, d),
                 "gauss2mf": (w / 2, c, w / 2, c)}
        if new_type in table:
            return table[new_type]
    return default_params(new_type, lo, hi, n_inputs)
