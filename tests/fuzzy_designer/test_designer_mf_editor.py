"""MF editor: dragging a handle, typed entry (refused with the reason), add/remove/rename, automf."""
from __future__ import annotations

import numpy as np
import pytest
from PySide6.QtCore import Qt

from labpanel.engines.fuzzy import speed_controller
from fuzzy_designer_helpers import mouse_drag, open_designer


@pytest.fixture
def designer(qtbot, monkeypatch):
    d = open_designer(qtbot, monkeypatch, speed_controller())
    d.tabs.setCurrentWidget(d.mf_editor)
    return d


def type_into(qtbot, field, text):
    field.selectAll()
    field.clear()
    qtbot.keyClicks(field, text)
    qtbot.keyClick(field, Qt.Key.Key_Return)


def test_dragging_a_vertex_changes_exactly_that_parameter(designer, qtbot):
    ed = designer.mf_editor
    before = designer.fis
    ed.mf_list.setCurrentRow(1)            # NM of e: trimf [-1 -2/3 -1/3]
    a, b, c = before.inputs[0].mfs[1].params
    mouse_drag(ed.plot, (b, 1.0), (-0.5, 0.9))   # drag the peak right (and a little down: y is kept)
    after = designer.fis
    new = after.inputs[0].mfs[1].params
    assert new[0] == a and new[2] == c
    assert new[1] == pytest.approx(-0.5, abs=0.02) and new[1] != b
    # nothing else changed
    assert after.inputs[0].mfs[:1] + after.inputs[0].mfs[2:] == before.inputs[0].mfs[:1] + before.inputs[0].mfs[2:]
    assert after.inputs[1] == before.inputs[1] and after.outputs == before.outputs and after.rules == before.rules
    # the handle stayed on the peak, the curve was redrawn and the field shows the new value
    assert ed.handles[1].pos().y() == 1.0
    xs, ys = ed.curves[1].getData()
    assert xs[np.argmax(ys)] == pytest.approx(new[1], abs=0.01)
    assert ed.params_edit.text() == f"[{a:.6g} {new[1]:.6g} {c:.6g}]"
    # the drag is one undo step
    designer.doc.undo()
    assert designer.fis == before


def test_a_drag_cannot_push_a_vertex_past_its_neighbour(designer):
    ed = designer.mf_editor
    ed.mf_list.setCurrentRow(1)
    a, b, c = designer.fis.inputs[0].mfs[1].params
    mouse_drag(ed.plot, (b, 1.0), (0.5, 1.0))
    assert designer.fis.inputs[0].mfs[1].params == (a, c, c)


def test_typed_params_are_applied_and_invalid_ones_refused_with_the_reason(designer, qtbot):
    ed = designer.mf_editor
    ed.mf_list.setCurrentRow(3)            # ZE
    type_into(qtbot, ed.params_edit, "[-0.4 0.1 0.4]")
    assert designer.fis.inputs[0].mfs[3].params == (-0.4, 0.1, 0.4)
    before = designer.fis
    type_into(qtbot, ed.params_edit, "[0.2 -0.5 0.4]")
    assert designer.fis == before
    assert "a <= b <= c" in ed.reason.text() and "a > b" in ed.reason.text()
    assert "d00000" in ed.params_edit.styleSheet()
    type_into(qtbot, ed.params_edit, "[0 x 1]")
    assert "'x' is not a number" in ed.reason.text() and designer.fis == before
    # a zero-width Gaussian
    ed.type_box.setCurrentText("gaussmf")
    ed.type_box.activated.emit(ed.type_box.currentIndex())
    assert designer.fis.inputs[0].mfs[3].type == "gaussmf"
    gauss = designer.fis
    type_into(qtbot, ed.params_edit, "[0 0]")
    assert designer.fis == gauss and "non-zero width sigma" in ed.reason.text()
    type_into(qtbot, ed.params_edit, "[0.2 0]")
    assert designer.fis.inputs[0].mfs[3].params == (0.2, 0.0) and ed.reason.text() == ""


def test_rename_add_remove_and_automf(designer, qtbot):
    ed = designer.mf_editor
    ed.variables.setCurrentRow(2)           # output u
    assert ed.kind == "output"
    ed.mf_list.setCurrentRow(0)
    type_into(qtbot, ed.name_edit, "NL")
    assert designer.fis.outputs[0].mfs[0].name == "NL"
    type_into(qtbot, ed.name_edit, "NM")     # taken
    assert designer.fis.outputs[0].mfs[0].name == "NL" and "already has an MF called 'NM'" in ed.reason.text()
    qtbot.mouseClick(ed.add_button, Qt.MouseButton.LeftButton)
    assert [m.name for m in designer.fis.outputs[0].mfs][-1] == "mf8"
    assert ed.mf_list.count() == 8 and len(ed.curves) == 8
    qtbot.mouseClick(ed.remove_button, Qt.MouseButton.LeftButton)
    assert len(designer.fis.outputs[0].mfs) == 7
    ed.variables.setCurrentRow(0)
    for n, names in ((3, "N Z P"), (5, "NB NS ZE PS PB"), (7, "NB NM NS ZE PS PM PB")):
        ed.automf_box.setCurrentIndex((3, 5, 7).index(n))
        qtbot.mouseClick(ed.automf_button, Qt.MouseButton.LeftButton)
        mfs = designer.fis.inputs[0].mfs
        assert " ".join(m.name for m in mfs) == names
        peaks = [m.params[1] if m.type == "trimf" else (m.params[1] + m.params[2]) / 2 for m in mfs]
        inner = [m.params[1] for m in mfs[1:-1]]
        assert np.allclose(np.diff(inner), 2 / (n - 1)) if len(inner) > 1 else True
        assert len(peaks) == n
    # after 3 MFs, rules naming e's MFs 4..7 were dropped clauses; every rule still valid
    assert all(abs(r.antecedent[0]) <= 7 for r in designer.fis.rules)


def test_gaussian_centre_and_width_handles(designer, qtbot):
    ed = designer.mf_editor
    ed.mf_list.setCurrentRow(3)
    type_into(qtbot, ed.params_edit, "[0 0 0]")   # trimf with a zero-width is valid (a spike): accepted
    ed.type_box.setCurrentText("gaussmf")
    ed.type_box.activated.emit(ed.type_box.currentIndex())
    type_into(qtbot, ed.params_edit, "[0.2 0]")
    assert [h.param_index for h in ed.handles] == [1, 0]
    mouse_drag(ed.plot, (0.0, 1.0), (0.3, 1.0))           # the centre
    sigma, c = designer.fis.inputs[0].mfs[3].params
    assert sigma == 0.2 and c == pytest.approx(0.3, abs=0.02)
    width_x = c + sigma
    mouse_drag(ed.plot, (width_x, np.exp(-0.5)), (c + 0.1, np.exp(-0.5)))   # the width
    sigma2, c2 = designer.fis.inputs[0].mfs[3].params
    assert c2 == c and sigma2 == pytest.approx(0.1, abs=0.02)
    # dragging the width through the centre keeps it positive
    mouse_drag(ed.plot, (c2 + sigma2, np.exp(-0.5)), (c2 - 0.3, np.exp(-0.5)))
    assert 0 < designer.fis.inputs[0].mfs[3].params[0] < 1e-3
