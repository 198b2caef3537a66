"""The Compare window: the three speed controls overlaid, metrics side by side as metrics_table."""
import numpy as np
import pytest
from PySide6.QtCore import Qt

from labpanel.engines.analysis import metrics_table
from labpanel.engines.analysis.vi_metrics import result_metrics
from labpanel.engines.examples import FOLDER
from labpanel.engines.sim import simulate


@pytest.mark.slow
def test_compare_from_the_operate_menu_equals_metrics_table(qtbot, open_vi):
    controller = open_vi(FOLDER / "dc_motor_pid.lpvi")
    controller.tuning.widget.sliders["pid.Kp"].setValue(0.3)  # the tuned VI is compared as it is now
    operate = next(a.menu() for a in controller.panel_window.menuBar().actions() if a.text() == "&Operate")
    assert controller.compare_action in operate.actions()
    controller.compare_action.trigger()
    window = controller.compare_window
    qtbot.addWidget(window)
    names = [window.vis.item(k).text() for k in range(window.vis.count())]
    assert names == ["DC motor speed control: PID (this VI)", "dc_motor_fuzzy", "dc_motor_fuzzy_pid"]
    with qtbot.waitSignal(window.compared, timeout=60000):
        qtbot.mouseClick(window.run_button, Qt.MouseButton.LeftButton)
    runs = {"DC motor speed control: PID (this VI)": simulate(FOLDER / "dc_motor_pid.lpvi", values={"pid.Kp": 0.3}),
            "dc_motor_fuzzy": simulate(FOLDER / "dc_motor_fuzzy.lpvi"),
            "dc_motor_fuzzy_pid": simulate(FOLDER / "dc_motor_fuzzy_pid.lpvi")}
    expected = metrics_table({name: result_metrics(r)["omega"] for name, r in runs.items()})
    assert window.table_rows() == expected
    t, ys = window.chart.data()
    assert window.chart.traces == [f"{name}: omega" for name in runs] + ["Setpoint"]
    for k, r in enumerate(runs.values()):
        np.testing.assert_array_equal(t, r.t)
        np.testing.assert_array_equal(ys[:, k], r.signals["omega"])
    window.close()


def test_compare_unchecked_vi_is_left_out(qtbot):
    from labpanel.app.compare_window import CompareWindow

    window = CompareWindow()
    qtbot.addWidget(window)
    window.vis.item(1).setCheckState(Qt.CheckState.Unchecked)
    with qtbot.waitSignal(window.compared, timeout=60000):
        window.compare()
    assert window.table_rows()[0] == ["Metric", "dc_motor_pid", "dc_motor_fuzzy_pid"]
    window.vis.item(0).setCheckState(Qt.CheckState.Unchecked)
    window.vis.item(2).setCheckState(Qt.CheckState.Unchecked)
    assert not window.compare()
    assert "Check at least one" in window.message.text()


def test_compare_before_a_run_shows_what_will_be_compared(qtbot):
    from labpanel.app.compare_window import CompareWindow

    window = CompareWindow()
    qtbot.addWidget(window)
    header = [window.table.horizontalHeaderItem(c).text() for c in range(window.table.columnCount())]
    assert header == ["Metric", "dc_motor_pid", "dc_motor_fuzzy", "dc_motor_fuzzy_pid"]
    labels = [window.table.item(r, 0).text() for r in range(window.table.rowCount())]
    assert labels[:3] == ["Setpoint (rad/s)", "Initial value (rad/s)", "Rise time 10-90 % (s)"]
    assert all(window.table.item(r, 1).text() == "" for r in range(window.table.rowCount()))
    assert "Run and compare" in window.message.text() and "0.1 s" in window.message.text()
    assert window.chart.shown_range("x") == (0.0, 0.1)  # the runs' final time, not 0-10 s
    assert window.chart.shown_range("y") == (0.0, 150.0)  # the VIs' chart range
    window.vis.item(1).setCheckState(Qt.CheckState.Unchecked)
    assert window.table.columnCount() == 3


def test_compare_after_a_run_keeps_traces_off_the_frame_and_the_setpoint_visible(qtbot):
    from labpanel.app.compare_window import SETPOINT_COLOUR, CompareWindow

    window = CompareWindow()
    qtbot.addWidget(window)
    window.show()
    with qtbot.waitSignal(window.compared, timeout=60000):
        window.compare()
    t, ys = window.chart.data()
    low, high = window.chart.shown_range("y")
    assert low < np.nanmin(ys) and high > np.nanmax(ys) + 2  # a margin above 100 rad/s
    assert window.chart.shown_range("x") == (0.0, 0.1)
    setpoint = [c for c in window.chart.plot_item.listDataItems() if c.name() == "Setpoint"]
    assert len(setpoint) == 1
    pen = setpoint[0].opts["pen"]
    assert pen.style() == Qt.PenStyle.DashLine and pen.color().name() == SETPOINT_COLOUR
    others = [c for c in window.chart.plot_item.listDataItems() if c.name() and c.name() != "Setpoint"]
    assert all(setpoint[0].zValue() > c.zValue() for c in others)
    # the legend sits inside the plot, not in the title row over the chart's label
    legend = window.chart.legend
    assert legend.parentItem() is window.chart.plot_item.getViewBox()
    window.close()
