"""Two waveform charts with 50,000-point histories, redrawn while data streams in.

Prints frames per second and the longest GUI-thread stall of a frame (append + full paint).
Targets: at least 60 frames/s, no frame over 50 ms.
"""
from __future__ import annotations

import os
import time

import numpy as np

FRAMES = 240
CHUNK = 500  # samples per chart per frame: 0.005 s of a 1e-5 s simulation
HISTORY = 50_000
TARGET_FPS = 60.0
TARGET_STALL_MS = 50.0


def main() -> None:
    os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")
    from PySide6.QtWidgets import QApplication, QVBoxLayout, QWidget

    from labpanel.widgets.charts import WaveformChart
    from labpanel.widgets.charts.render import ensure_application

    app = ensure_application()
    panel = QWidget()
    layout = QVBoxLayout(panel)
    charts = [
        WaveformChart(label=name, traces=[name], history_length=HISTORY, x_range=(0.0, 0.5),
                      y_range=limits, autoscale_y=False, update_mode=mode)
        for name, limits, mode in (("i(t)", (0.0, 5.0), "strip"), ("omega", (0.0, 150.0), "sweep"))
    ]
    for chart in charts:
        layout.addWidget(chart)
    panel.resize(1200, 800)
    panel.show()
    QApplication.processEvents()

    rng = np.random.default_rng(0)
    total = FRAMES * CHUNK
    t = np.arange(total) * 1e-5
    signals = [2.5 + 2 * np.sin(t * 40) + 0.05 * rng.normal(size=total), 140 * (1 - np.exp(-t / 0.05))]
    # Fill the histories first, so every measured frame draws full 50,000-point charts.
    for chart, y in zip(charts, signals):
        chart.set_data(t[:HISTORY] - t[HISTORY], y[:HISTORY, None])
    for chart in charts:
        chart.refresh()
    QApplication.processEvents()

    frame_times = []
    start = time.perf_counter()
    for frame in range(FRAMES):
        begin = time.perf_counter()
        chunk = slice(frame * CHUNK, (frame + 1) * CHUNK)
        for chart, y in zip(charts, signals):
            chart.append(t[chunk], y[chunk, None])
            chart.refresh()
            chart.plot_widget.viewport().repaint()  # paint now, synchronously, as the frame's cost
        app.processEvents()
        frame_times.append(time.perf_counter() - begin)
    elapsed = time.perf_counter() - start
    fps = FRAMES / elapsed
    worst_ms = max(frame_times) * 1000
    median_ms = float(np.median(frame_times)) * 1000
    print(f"charts: 2 x {HISTORY:,}-point history, {CHUNK} new samples per chart per frame, {FRAMES} frames")
    print(f"frames per second: {fps:.1f} (target >= {TARGET_FPS:.0f}) {'OK' if fps >= TARGET_FPS else 'SLOW'}")
    print(f"frame time median: {median_ms:.1f} ms, longest GUI stall: {worst_ms:.1f} ms "
          f"(target <= {TARGET_STALL_MS:.0f}) {'OK' if worst_ms <= TARGET_STALL_MS else 'SLOW'}")
    panel.close()


if __name__ == "__main__":
    main()
