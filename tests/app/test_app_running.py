"""Running VIs in their windows: charts hold exactly the engine's result; live values; abort; divergence."""
import json
import math
import time

import numpy as np
import pytest
from PySide6.QtCore import Qt

from labpanel.engines.examples import examples
from labpanel.engines.sim import simulate

def _runs_to_an_end(data) -> bool:
    return data["simulation"].get("final_time") != "Inf"


CHARTED = [e for e in examples() if any(b["type"] == "Chart" for b in json.loads(e.path.read_text())["diagram"]["blocks"])
           and _runs_to_an_end(json.loads(e.path.read_text()))]


@pytest.mark.parametrize("example", CHARTED, ids=[e.name for e in CHARTED])
def test_each_built_in_vi_runs_and_its_charts_hold_the_engines_result(qtbot, open_vi, example) -> None:
    controller = open_vi(example.path)
    assert not controller.broken, controller.errors
    with qtbot.waitSignal(controller.runFinished, timeout=60_000) as finished:
        qtbot.keyClick(controller.panel_window, Qt.Key.Key_R, Qt.KeyboardModifier.ControlModifier)
    assert finished.args[0].status == "done", finished.args[0].message
    expected = simulate(example.path)
    charts = controller.panel_window.panel.charts
    assert charts
    for block_id, chart in charts.items():
        t, ys = chart.data()
        keep = chart.history_length
        np.testing.assert_array_equal(t, expected.t[-keep:])
        for k, trace in enumerate(chart.traces):
            np.testing.assert_array_equal(ys[:, k], expected.signals[trace][-keep:])


def paced_pid(vi_copy, speed=0.5):
    """The PID VI running until stopped, paced at `speed` simulated seconds per second."""
    path = vi_copy("dc_motor_pid")
    data = json.loads(path.read_text())
    data["simulation"].update(final_time="Inf", synchronize_to_timing_source=True, speed_factor=speed)
    path.write_text(json.dumps(data))
    return path


def type_into(qtbot, control, text: str) -> None:
    display = control.findChild(type(control._display), f"{control.objectName()}.display")
    display.selectAll()
    qtbot.keyClicks(display, text)
    qtbot.keyClick(display, Qt.Key.Key_Return)


def test_a_setpoint_typed_mid_run_changes_the_response_from_then_on_and_abort_is_prompt(qtbot, open_vi, vi_copy) -> None:
    controller = open_vi(paced_pid(vi_copy))
    setpoint = controller.panel_window.findChild(type(controller.panel_window.panel.controls["setpoint"]), "Setpoint")
    chart = controller.panel_window.panel.charts["omega_chart"]
    controller.run()
    qtbot.waitUntil(lambda: chart.data()[0].size and chart.data()[0][-1] > 0.04, timeout=30_000)
    changed_after = chart.data()[0][-1]
    type_into(qtbot, setpoint, "50")
    qtbot.waitUntil(lambda: chart.data()[0][-1] > changed_after + 0.06, timeout=30_000)
    asked = time.perf_counter()
    with qtbot.waitSignal(controller.runFinished, timeout=5_000) as finished:
        qtbot.keyClick(controller.panel_window, Qt.Key.Key_Period, Qt.KeyboardModifier.ControlModifier)
    latency = time.perf_counter() - asked
    assert finished.args[0].status == "aborted"
    assert latency < 1.0, f"abort took {latency:.3f} s"

    t, ys = chart.data()
    omega, target = ys[:, 0], ys[:, 1]
    before = t <= changed_after
    reference = simulate(vi_copy("dc_motor_pid"), final_time=0.04)  # the same VI, setpoint 100 throughout
    n = min(before.sum(), reference.t.size)
    np.testing.assert_array_equal(omega[:n], reference.signals["omega"][:n])
    assert np.all(target[before] == 100.0) and target[-1] == 50.0
    assert abs(omega[-1] - 50.0) < 5.0, "the speed follows the new setpoint"


def test_closing_the_window_during_a_run_stops_it(qtbot, open_vi, vi_copy) -> None:
    controller = open_vi(paced_pid(vi_copy))
    controller.run()
    qtbot.waitUntil(lambda: controller.panel_window.panel.charts["omega_chart"].data()[0].size > 0, timeout=30_000)
    thread = controller.thread
    assert controller.panel_window.close()
    assert thread.isFinished()
    assert not controller.diagram_window.isVisible()


def test_a_diverging_run_keeps_its_charts_and_says_why(qtbot, open_vi, vi_copy) -> None:
    path = vi_copy("dc_motor")
    data = json.loads(path.read_text())
    data["simulation"].update(final_time=1.0, step_size=0.004)  # Euler is stable only below ~2.4 ms here
    path.write_text(json.dumps(data))
    controller = open_vi(path)
    with qtbot.waitSignal(controller.runFinished, timeout=60_000) as finished:
        controller.run()
    assert finished.args[0].status == "diverged"
    message = controller.panel_window.panel.findChild(type(controller.panel_window.panel.message), "run message")
    assert message.isVisible() and "diverged" in message.text() and "smaller step" in message.text()
    panel = controller.panel_window.panel
    for chart in panel.charts.values():  # the banner pushes the panel down: it covers no chart
        assert not message.geometry().intersects(chart.geometry()), chart.objectName()
    assert message.height() >= message.heightForWidth(message.width())  # the whole text shows
    controller.panel_window.resize(640, 700)  # narrower than the panel: the text wraps to what is seen
    qtbot.waitUntil(lambda: message.geometry().right() <= panel.parentWidget().width())
    assert message.height() >= message.heightForWidth(message.width())
    assert not any(message.geometry().intersects(chart.geometry()) for chart in panel.charts.values())
    panel.show_message("")
    assert panel.message_offset() == 0 and not message.isVisible()
    t, ys = controller.panel_window.panel.charts["i_chart"].data()
    assert t.size > 10 and np.all(np.isfinite(ys)), "what ran before the divergence stays charted"


def test_a_run_faster_than_the_charts_never_queues_more_than_the_chart_history(qtbot) -> None:
    # Final time Inf, not synchronised: the simulation outruns any drawing. While the GUI thread is
    # busy, chunks merge into the one waiting, cut to the longest chart history (50,000 here).
    from labpanel.app.run_worker import RunThread
    from labpanel.engines.diagram import load
    from labpanel.engines.examples import example_path

    vi = load(example_path("dc_motor"))
    thread = RunThread(vi, final_time=math.inf, synchronize_to_timing_source=False)
    delivered = []
    thread.chunkReady.connect(delivered.append)
    thread.start()
    try:
        deadline = time.perf_counter() + 60
        while thread._mailbox is None and time.perf_counter() < deadline:
            time.sleep(0.01)  # compiling; the GUI thread takes no events meanwhile
        time.sleep(0.5)  # about 20 chunks of 25 ms, none taken
        qtbot.wait(1)  # the GUI thread takes what waits: one merged chunk (and any posted since)
        assert 1 <= len(delivered) <= 3
        # Far more than 50,000 samples were simulated; the first delivery holds the last 50,000.
        assert thread.keep_samples == 50_000 and len(delivered[0].t) == 50_000
        assert np.all(np.diff(delivered[0].t) > 0)  # in time order, no gap inside
        assert np.allclose(np.diff(delivered[0].t), 1e-5)
    finally:
        thread.abort()
        thread.wait(5000)
