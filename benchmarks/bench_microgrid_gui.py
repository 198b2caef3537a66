"""The microgrid window while the Duty up key repeats: frames per second of the wiring panel and curves.

A held key presses ten times a second; the figure asked for is the frame rate the student sees
meanwhile (target >= 30 frames/s). Each measured frame is what the window's frame timer does, plus
a synchronous paint of the wiring panel and both curves (so the paint is counted, not deferred),
with a duty press every third frame (ten a second at 30 frames/s) and the bench stepping on its own
thread at 600x. The reference line is the same frame without any duty press and with the bench
paused: the ratio says what the key repeat and the bench thread cost.
"""
from __future__ import annotations

import os
import time

import numpy as np

FRAMES = 180
PRESS_EVERY = 3  # frames: a press each 100 ms at 30 frames/s, as the key repeats
TARGET_FPS = 30.0


def _frames(app, window, press: bool) -> tuple[float, float]:
    views = (window.wiring.viewport(), window.curves.iv.plot_widget.viewport(),
             window.curves.pv.plot_widget.viewport())
    times = []
    direction = 1
    for frame in range(FRAMES):
        begin = time.perf_counter()
        if press and frame % PRESS_EVERY == 0:
            duty = window.charger.duty.value()
            direction = -1 if duty >= 60 else 1 if duty <= 30 else direction
            (window.charger.duty_up if direction > 0 else window.charger.duty_down).click()
        window.draw_frame()
        for view in views:
            view.repaint()
        app.processEvents()
        times.append(time.perf_counter() - begin)
    return FRAMES / sum(times), max(times) * 1000


def main() -> None:
    os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")
    from labpanel.app.launcher import application
    from labpanel.app.microgrid.scenes import build_scene
    from labpanel.app.microgrid.window import MicrogridWindow

    app = application()
    window = MicrogridWindow(start_clock=False)
    build_scene(window, "charging")
    window.resize(1500, 960)
    window.show()
    app.processEvents()
    window.bench.set_speed(600.0)
    window.bench.start()
    try:
        fps, worst_ms = _frames(app, window, press=True)
        window.bench.stop()
        ref_fps, ref_worst_ms = _frames(app, window, press=False)
    finally:
        window.stop_clock()
        window.close()
    print(f"microgrid window: wiring panel + I-V + P-V repainted each frame, Duty key pressed every "
          f"{PRESS_EVERY} frames, bench at 600x on its thread, {FRAMES} frames")
    print(f"frames per second while the duty key repeats: {fps:.1f} (target >= {TARGET_FPS:.0f}) "
          f"{'OK' if fps >= TARGET_FPS else 'SLOW'}; longest frame {worst_ms:.1f} ms")
    print(f"reference, same frames with no key and the bench paused: {ref_fps:.1f} frames/s, longest "
          f"{ref_worst_ms:.1f} ms; ratio {fps / ref_fps:.2f}")


if __name__ == "__main__":
    np.seterr(all="ignore")
    main()
