"""Chart redraw pacing: one shared frame clock, one paint per redraw, min/max decimation per pixel."""
import os

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")

import numpy as np
from PySide6.QtWidgets import QApplication

from labpanel.widgets.charts import WaveformChart
from labpanel.widgets.charts.base import DECIMATE_ABOVE, decimate


def test_decimate_keeps_each_columns_min_and_max_and_gaps():
    x = np.arange(10000) * 1e-5
    y = np.sin(x * 2000)[None, :].copy()
    y[0, 5000] = 7.0  # a spike must survive decimation
    y[0, 6000] = np.nan  # and a gap stays a gap
    dx, dy = decimate(x, y, (0.0, x[-1]), 100)
    assert dx.size <= 2 * 100 + DECIMATE_ABOVE * 100 and dx.size < x.size
    assert np.nanmax(dy) == 7.0 and np.nanmin(dy) == np.min(np.delete(y[0], 6000))
    assert np.isnan(dy).any()
    assert np.all(np.diff(dx) >= 0)
    # a narrow view keeps the samples inside it plus one beyond each edge, undecimated
    vx, vy = decimate(x, y, (0.02, 0.021), 100)
    np.testing.assert_array_equal(vx, x[1999:2102])
    np.testing.assert_array_equal(vy, y[:, 1999:2102])


def test_two_charts_redraw_in_the_same_frame_with_one_paint_each(qtbot):
    charts = [WaveformChart(label=f"c{k}", traces=["a"], history_length=50000, x_range=[0, 0.1],
                            y_range=[-1, 1], autoscale_x=False, autoscale_y=False) for k in range(2)]
    paints = []
    for chart in charts:
        qtbot.addWidget(chart)
        chart.resize(560, 270)
        chart.show()
        qtbot.waitExposed(chart)
        original = chart.plot_widget.paintEvent
        chart.plot_widget.paintEvent = lambda event, c=chart, o=original: (paints.append(c), o(event))
    # Let the first exposures and any paints still queued from earlier tests settle before counting.
    qtbot.wait(250)
    QApplication.processEvents()
    t = np.arange(0.2, 0.21, 1e-5)
    refreshed = []
    for chart in charts:
        original = chart.refresh
        chart.refresh = lambda c=chart, o=original: (refreshed.append(c), o())
    paints.clear()
    for chart in charts:
        chart.append(t, np.sin(t)[:, None])  # strip mode scrolls: the x range changes
        assert chart.refresh_pending()
    qtbot.waitUntil(lambda: len(refreshed) == 2, timeout=1000)
    qtbot.wait(60)
    assert refreshed == charts or refreshed == charts[::-1]
    assert sorted(paints, key=id) == sorted(charts, key=id), "one paint per chart per redraw"
    assert charts[0].shown_range("x") == (t[-1] - 0.1, t[-1])
