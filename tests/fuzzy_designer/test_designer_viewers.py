"""Rule viewer and surface viewer: the numbers they show are the engine's."""
from __future__ import annotations

import numpy as np
import pytest
from PySide6.QtCore import Qt

from labpanel.engines.fuzzy import load_builtin, speed_controller
from fuzzy_designer_helpers import mouse_drag, open_designer


def test_rule_viewer_output_equals_evaluate_as_sliders_move(qtbot, monkeypatch):
    d = open_designer(qtbot, monkeypatch, load_builtin("fuzzy_pid"))
    d.tabs.setCurrentWidget(d.rule_viewer)
    rv = d.rule_viewer
    e_slider, de_slider = rv.sliders
    e_slider.setFocus()
    for _ in range(3):
        qtbot.keyClick(e_slider, Qt.Key.Key_PageUp)        # +10 steps of 1000 each
    for _ in range(17):
        qtbot.keyClick(de_slider, Qt.Key.Key_Left)
    x = [-1 + 2 * e_slider.value() / 1000, -1 + 2 * de_slider.value() / 1000]
    assert x[0] != 0 and x[1] != 0
    assert rv.values == pytest.approx(x)
    expected = d.fis.evaluate(x)
    assert np.array_equal(rv.output_values(), np.asarray(expected))
    np.testing.assert_array_equal(rv.inference.firing, d.fis.evaluate_detailed(x).firing)
    assert rv.output_label.text().startswith(f"dKp = {float(expected[0]):.6g}")
    # typing a value; the firing bars show the engine's firing strengths
    rv.value_edits[0].clear()
    qtbot.keyClicks(rv.value_edits[0], "-0.42")
    qtbot.keyClick(rv.value_edits[0], Qt.Key.Key_Return)
    assert rv.values[0] == -0.42 and e_slider.value() == 290
    x2 = [-0.42, x[1]]
    np.testing.assert_array_equal(rv.output_values(), d.fis.evaluate(x2))
    np.testing.assert_array_equal(rv.fire_bars.opts["width"], d.fis.evaluate_detailed(x2).firing)
    # the aggregate curve is the engine's aggregate set
    agg_x, agg_y = rv.aggregates[2][0].getData()
    np.testing.assert_array_equal(agg_y, d.fis.evaluate_detailed(x2).output_details[2].aggregate)


def test_rule_viewer_rule_numbers_do_not_overlap_and_fired_ones_show(qtbot, monkeypatch):
    from labpanel.widgets.fuzzy.rule_viewer import LABEL_PX, ROW

    d = open_designer(qtbot, monkeypatch, load_builtin("speed_controller"))
    d.tabs.setCurrentWidget(d.rule_viewer)
    rv = d.rule_viewer
    d.resize(1100, 760)
    qtbot.waitUntil(lambda: rv.fire_plot.getViewBox().height() > 100)
    for inputs in ([0.0, 0.0], [0.3, -0.1], [-0.77, 0.52]):
        rv.set_inputs(inputs)
        view = rv.fire_plot.getViewBox()
        low, high = view.viewRange()[1]
        row_px = ROW * view.height() / (high - low)
        numbers = rv.shown_rule_numbers
        assert numbers and all((b - a) * row_px >= LABEL_PX for a, b in zip(numbers, numbers[1:])), numbers
        firing = rv.inference.firing
        strongest = int(np.argmax(firing)) + 1
        assert strongest in numbers  # on the scale left of its bar, not under it
        ticks = {text for _y, text in rv.fire_plot.getAxis("left")._tickLevels[0]}
        assert ticks == {str(k) for k in numbers}
        fired = [k + 1 for k in range(len(firing)) if firing[k] > 0]
        assert all(f"rule {k} (" in rv.fired_label.text() for k in fired)


def test_rule_viewer_follows_an_mf_edit(qtbot, monkeypatch):
    d = open_designer(qtbot, monkeypatch, speed_controller())
    rv = d.rule_viewer
    rv.set_inputs([0.1, -0.05])
    before = rv.output_values().copy()
    d.tabs.setCurrentWidget(d.mf_editor)
    ed = d.mf_editor
    ed.variables.setCurrentRow(2)          # output u
    ed.mf_list.setCurrentRow(4)            # PS: trimf [0 1/3 2/3]
    mouse_drag(ed.plot, (1 / 3, 1.0), (0.55, 1.0))
    assert d.fis.outputs[0].mfs[4].params[1] == pytest.approx(0.55, abs=0.02)
    after = rv.output_values()
    assert after[0] != before[0]
    np.testing.assert_array_equal(after, d.fis.evaluate([0.1, -0.05]))


@pytest.mark.slow
def test_surface_equals_a_batch_evaluation_and_follows_a_drag(qtbot, monkeypatch):
    d = open_designer(qtbot, monkeypatch, load_builtin("fuzzy_pid"))
    sv = d.surface
    sv.out_box.setCurrentIndex(2)
    sv.out_box.activated.emit(2)
    sv.grid_box.setValue(31)
    qtbot.waitSignal(sv.computed, timeout=5000) if sv._timer.isActive() else None
    qtbot.waitUntil(lambda: sv.Z is not None and sv.Z.shape == (31, 31), timeout=5000)

    def batch():
        g = np.linspace(-1, 1, 31)
        X, Y = np.meshgrid(g, g)
        return np.asarray(d.fis.evaluate(np.column_stack([X.ravel(), Y.ravel()])))[:, 2].reshape(31, 31)

    np.testing.assert_allclose(sv.Z, batch(), rtol=0, atol=1e-12)
    assert sv.image.image.shape == (31, 31)
    # drag an MF of e: the surface is recomputed from the edited system
    old = sv.Z.copy()
    d.tabs.setCurrentWidget(d.mf_editor)
    d.mf_editor.mf_list.setCurrentRow(2)        # NS of e
    with qtbot.waitSignal(sv.computed, timeout=5000):
        mouse_drag(d.mf_editor.plot, (-1 / 3, 1.0), (-0.1, 1.0))
    qtbot.waitUntil(lambda: not sv._busy and not sv._timer.isActive(), timeout=5000)
    np.testing.assert_allclose(sv.Z, batch(), rtol=0, atol=1e-12)
    assert np.abs(sv.Z - old).max() > 1e-3


def test_surface_of_a_three_input_system_holds_the_other_input(qtbot, monkeypatch):
    from labpanel.widgets.fuzzy.document import add_variable

    fis = add_variable(speed_controller(), "input")
    d = open_designer(qtbot, monkeypatch, fis)
    sv = d.surface
    sv.reference_boxes[2].setValue(0.8)
    qtbot.waitUntil(lambda: not sv._timer.isActive(), timeout=5000)
    g = np.linspace(-1, 1, 51)
    X, Y = np.meshgrid(g, g)
    want = np.asarray(fis.evaluate(np.column_stack([X.ravel(), Y.ravel(), np.full(X.size, 0.8)])))[:, 0]
    np.testing.assert_allclose(sv.Z.ravel(), want, atol=1e-12)


def test_sugeno_system_in_the_viewers(qtbot, monkeypatch):
    d = open_designer(qtbot, monkeypatch, speed_controller())
    fe = d.fis_editor
    fe.type_box.setCurrentText("sugeno")
    fe.type_box.activated.emit(1)
    fis = d.fis
    assert fis.type == "sugeno" and fis.defuzz_method == "wtaver"
    assert [m.type for m in fis.outputs[0].mfs] == ["constant"] * 7
    d.tabs.setCurrentWidget(d.rule_viewer)
    d.rule_viewer.set_inputs([0.3, -0.7])
    np.testing.assert_array_equal(d.rule_viewer.output_values(), fis.evaluate([0.3, -0.7]))
    d.tabs.setCurrentWidget(d.surface)
    d.surface.recompute(sync=True)
    g = np.linspace(-1, 1, 51)
    X, Y = np.meshgrid(g, g)
    np.testing.assert_allclose(d.surface.Z.ravel(), np.asarray(fis.evaluate(np.column_stack([X.ravel(), Y.ravel()])))[:, 0],
                               atol=1e-12)


@pytest.mark.slow
def test_surface_beside_the_mf_editor_follows_a_drag_in_view(qtbot, monkeypatch):
    d = open_designer(qtbot, monkeypatch, speed_controller())
    d.actions["Surface beside the editors"].trigger()      # View > Surface beside the editors
    assert d.surface_dock.isVisible() and d.tabs.indexOf(d.surface) == -1
    d.tabs.setCurrentWidget(d.mf_editor)
    assert d.surface.isVisible() and d.mf_editor.isVisible()
    d.mf_editor.mf_list.setCurrentRow(3)
    with qtbot.waitSignal(d.surface.computed, timeout=5000):
        mouse_drag(d.mf_editor.plot, (0.0, 1.0), (0.2, 1.0))
    qtbot.waitUntil(lambda: not d.surface._timer.isActive() and not d.surface._busy, timeout=5000)
    g = np.linspace(-1, 1, 51)
    X, Y = np.meshgrid(g, g)
    np.testing.assert_allclose(d.surface.Z.ravel(),
                               np.asarray(d.fis.evaluate(np.column_stack([X.ravel(), Y.ravel()])))[:, 0], atol=1e-12)
    d.set_surface_beside(False)
    assert d.tabs.indexOf(d.surface) == 4 and not d.surface_dock.isVisible()
