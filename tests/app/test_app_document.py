"""One VI document, many views: a parameter changed in one view reaches every other one and a running
simulation (issue 16). Each view is checked against what the engine computes for the changed VI."""
import copy

import numpy as np
import pytest
from PySide6.QtCore import Qt
from PySide6.QtTest import QTest

from labpanel.engines.sim import simulate

from tests.app.test_app_running import paced_pid
from tests.app.test_app_tuning import drag_slide, wait_drawn


def set_in_properties_dialog(qtbot, controller, block_id: str, **typed: str) -> None:
    """Double-click the block on the Block Diagram, type the values into its Properties dialog, OK."""
    editor = controller.diagram_window.editor
    dialogs = []
    editor.dialog_hook = dialogs.append
    editor.open_block(block_id)
    [dialog] = dialogs
    dialog.show()
    for name, text in typed.items():
        field = dialog.fields[name]
        field.selectAll()
        QTest.keyClick(field, Qt.Key.Key_Delete)
        QTest.keyClicks(field, text)
    QTest.mouseClick(dialog.buttons.button(dialog.buttons.StandardButton.Ok), Qt.MouseButton.LeftButton)
    editor.dialog_hook = None


def engine_result(controller, **params_by_block):
    """The engine's run of the VI as the window holds it, with those block parameters."""
    vi = copy.deepcopy(controller.vi)
    vi.path = controller.vi.path
    for block_id, params in params_by_block.items():
        vi.diagram.block(block_id).params.update(params)
    return simulate(vi)


@pytest.mark.slow
def test_a_limit_typed_in_the_pid_dialog_reaches_the_tuning_the_compare_window_and_undo(qtbot, open_vi, vi_copy):
    controller = open_vi(vi_copy("dc_motor_pid"))
    tuning = controller.tuning
    kp = tuning.widget.sliders["pid.Kp"]
    drag_slide(qtbot, kp, 0.5)  # a tuning response on the charts
    wait_drawn(qtbot, tuning)
    compare = controller.show_compare()
    qtbot.addWidget(compare)
    for k in range(1, compare.vis.count()):
        compare.vis.item(k).setCheckState(Qt.CheckState.Unchecked)  # only this VI

    drawn = tuning.drawn_seq
    set_in_properties_dialog(qtbot, controller, "pid", output_high="3")

    # the model and the diagram hold it, as one undo step shared by both windows
    assert controller.vi.diagram.block("pid").params["output_high"] == 3.0
    assert controller.diagram_window.scene.blocks["pid"].block.params["output_high"] == 3.0
    assert controller.modified and controller.diagram_window.editor.undo_stack.undo_text() == "Configure"
    # the PID Tuning panel re-simulated the VI as it is now: the engine's response with the limit
    qtbot.waitUntil(lambda: tuning.drawn_seq > drawn and tuning.drawn_seq == tuning.requested_seq, timeout=30_000)
    limited = engine_result(controller)
    assert limited.signals["Vapp"].max() <= 3.0 + 1e-12 < engine_result(controller, pid={"output_high": 12.0}
                                                                        ).signals["Vapp"].max()
    t, ys = controller.panel_window.panel.charts["v_chart"].data()
    np.testing.assert_array_equal(t, limited.t)
    np.testing.assert_array_equal(ys[:, 0], limited.signals["Vapp"])
    # the compare window runs the VI as it is now too
    with qtbot.waitSignal(compare.compared, timeout=60_000):
        assert compare.compare()
    [run] = compare.runs
    np.testing.assert_array_equal(run.result.signals["omega"], limited.signals["omega"])

    # Ctrl+Z on the Front Panel takes it back everywhere, the tuning's response included
    drawn = tuning.drawn_seq
    compare.close()
    controller.panel_window.activateWindow()  # shortcuts act in the active window
    qtbot.waitUntil(controller.panel_window.isActiveWindow, timeout=2000)
    QTest.keyClick(controller.panel_window, Qt.Key.Key_Z, Qt.KeyboardModifier.ControlModifier)
    assert controller.vi.diagram.block("pid").params["output_high"] == 12.0
    qtbot.waitUntil(lambda: tuning.drawn_seq > drawn and tuning.drawn_seq == tuning.requested_seq, timeout=30_000)
    t, ys = controller.panel_window.panel.charts["v_chart"].data()
    np.testing.assert_array_equal(ys[:, 0], engine_result(controller).signals["Vapp"])


@pytest.mark.slow
def test_a_setpoint_and_a_limit_changed_on_the_diagram_reach_the_panel_and_the_running_model(qtbot, open_vi, vi_copy):
    controller = open_vi(paced_pid(vi_copy, speed=0.5))
    panel = controller.panel_window.panel
    setpoint = panel.controls["setpoint"]
    chart = panel.charts["omega_chart"]
    controller.run()
    qtbot.waitUntil(lambda: chart.data()[0].size and chart.data()[0][-1] > 0.03, timeout=30_000)
    running = controller.thread.simulation

    set_in_properties_dialog(qtbot, controller, "setpoint", value="50")
    # the front panel shows it on the same control (the run's charts are kept) ...
    assert controller.panel_window.panel is panel and setpoint.value() == 50.0
    # ... and the running model takes it from its next chunk, without a recompile
    changed_at = chart.data()[0][-1]
    qtbot.waitUntil(lambda: chart.data()[1][-1, 1] == 50.0, timeout=10_000)
    assert controller.thread.simulation is running and running.analysis.nodes["setpoint"].params["value"] == 50.0
    t, ys = chart.data()
    assert np.all(ys[t <= changed_at, 1] == 100.0)

    set_in_properties_dialog(qtbot, controller, "pid", output_high="3")
    qtbot.waitUntil(lambda: running.analysis.nodes["pid"].params["output_high"] == 3.0, timeout=10_000)
    applied_at = controller.panel_window.panel.charts["v_chart"].data()[0][-1]
    qtbot.waitUntil(lambda: controller.panel_window.panel.charts["v_chart"].data()[0][-1] > applied_at + 0.01,
                    timeout=30_000)
    t, ys = controller.panel_window.panel.charts["v_chart"].data()
    assert ys[t > applied_at, 0].max() <= 3.0 + 1e-12  # the running PID is held to its new limit
    with qtbot.waitSignal(controller.runFinished, timeout=5_000):
        controller.abort()
    assert controller.modified
