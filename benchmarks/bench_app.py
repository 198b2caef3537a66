"""App benchmark: cold start to the launcher's first frame, abort latency, two charts streaming a run.

    .venv/bin/python benchmarks/bench_app.py

Targets: start under 1.5 s, abort under 100 ms, >= 60 frames/s and no GUI stall over 50 ms while
two 50000-point charts stream the PID VI paced at real time; a PID Tuning slide move to the
redrawn (and painted) response under 33 ms.
"""
from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")
ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

FIRST_FRAME = r"""
import time, os
t0 = float(os.environ["BENCH_T0"])
from PySide6.QtCore import QTimer
from labpanel.app.launcher import Launcher, application
app = application()
w = Launcher(); w.show()
QTimer.singleShot(0, lambda: (w.grab(), print(time.time() - t0), app.quit()))
app.exec()
"""


def cold_start(repeats: int = 3) -> float:
    best = float("inf")
    for _ in range(repeats):
        env = dict(os.environ, BENCH_T0=repr(time.time()))
        out = subprocess.run([sys.executable, "-c", FIRST_FRAME], cwd=ROOT, env=env, capture_output=True, text=True,
                             check=True).stdout
        best = min(best, float(out.strip().splitlines()[-1]))
    return best


def paced_copy(folder: Path, speed: float) -> Path:
    from labpanel.engines.examples import FOLDER

    for path in list(FOLDER.glob("*.lpvi")) + list(FOLDER.glob("*.fis")):
        shutil.copyfile(path, folder / path.name)
    path = folder / "dc_motor_pid.lpvi"
    data = json.loads(path.read_text())
    data["simulation"].update(final_time="Inf", synchronize_to_timing_source=True, speed_factor=speed)
    path.write_text(json.dumps(data))
    return path


def main() -> None:
    from PySide6.QtCore import QCoreApplication, QTimer

    print(f"cold start to the launcher's first frame: {cold_start():.3f} s (target < 1.5 s)")
    from labpanel.app.launcher import application
    from labpanel.app.vi_window import VIController

    app = application()
    with tempfile.TemporaryDirectory() as tmp:
        controller = VIController.open(paced_copy(Path(tmp), speed=0.1))
        controller.panel_window.resize(1000, 900)
        controller.show()
        charts = list(controller.panel_window.panel.charts.values())[:2]
        frames, stalls, last = [0], [0.0], [time.perf_counter()]
        original = [c.refresh for c in charts]

        def counted(refresh):
            def wrapper():
                frames[0] += 1
                refresh()
            return wrapper

        for chart, refresh in zip(charts, original):
            chart.refresh = counted(refresh)  # the shared frame clock calls chart.refresh()

        def tick():  # a 1 ms timer: the gap between ticks is the GUI's longest stall
            now = time.perf_counter()
            stalls[0] = max(stalls[0], now - last[0])
            last[0] = now

        timer = QTimer()
        timer.timeout.connect(tick)
        timer.start(1)
        controller.run()
        deadline = time.perf_counter() + 20
        while not (charts[0].data()[0].size and charts[0].data()[0][-1] > 0.005) and time.perf_counter() < deadline:
            QCoreApplication.processEvents()  # compiling and the first chunk
        frames[0], stalls[0], last[0] = 0, 0.0, time.perf_counter()
        start = time.perf_counter()
        while time.perf_counter() - start < 3.0:
            QCoreApplication.processEvents()
            time.sleep(0.0005)
        elapsed = time.perf_counter() - start
        per_chart_fps = frames[0] / len(charts) / elapsed
        print(f"two charts streaming (PID VI, 0.1x real time): {per_chart_fps:.0f} frames/s per chart, "
              f"longest GUI stall {stalls[0] * 1000:.1f} ms (targets >= 60 frames/s, stall <= 50 ms)")
        latencies = []
        for _ in range(5):
            asked = time.perf_counter()
            controller.abort()
            _wait(lambda: controller.thread is None, "the aborted run to stop")
            latencies.append(time.perf_counter() - asked)
            controller.run()
            _wait(lambda: controller.panel_window.panel.charts["omega_chart"].data()[0].size, "the new run's first data")
        controller.abort()
        controller.wait_for_run()
        print(f"abort latency: median {sorted(latencies)[2] * 1000:.1f} ms, worst {max(latencies) * 1000:.1f} ms "
              "(target < 100 ms)")
        controller.close()
    slider_to_response()
    del app


def _wait(condition, what: str, seconds: float = 30.0) -> None:
    """Process events until `condition()` holds; a benchmark that hangs says what it waited for."""
    from PySide6.QtCore import QCoreApplication

    deadline = time.perf_counter() + seconds
    while not condition():
        if time.perf_counter() > deadline:
            raise RuntimeError(f"benchmark stuck: waited {seconds:g} s for {what}")
        QCoreApplication.processEvents()


def slider_to_response(moves: int = 20) -> None:
    """Move dc_motor_pid's Kp slide; time each move to the new response drawn and painted."""
    from PySide6.QtCore import QCoreApplication

    from labpanel.app.vi_window import VIController
    from labpanel.engines.examples import FOLDER

    controller = VIController.open(FOLDER / "dc_motor_pid.lpvi")
    controller.panel_window.resize(1300, 900)
    controller.show()
    tuning = controller.tuning
    kp = tuning.widget.sliders["pid.Kp"]

    def move(value: float) -> float:
        asked = time.perf_counter()
        kp.setValue(value)
        deadline = time.perf_counter() + 30.0
        while tuning.drawn_seq < tuning.requested_seq:
            if time.perf_counter() > deadline:
                raise RuntimeError("benchmark stuck: a slider move was not redrawn within 30 s")
            QCoreApplication.processEvents()
            time.sleep(0.0002)
        QCoreApplication.processEvents()  # the paint
        return time.perf_counter() - asked

    move(0.2)  # compiles (or loads numba's cache) the first time
    times = sorted(move(0.1 + 0.3 * k / moves) for k in range(moves))
    print(f"PID Tuning slide move to redrawn response (dc_motor_pid, 3 charts of 10001 points): median "
          f"{times[len(times) // 2] * 1000:.1f} ms, worst {times[-1] * 1000:.1f} ms (target < 33 ms)")
    controller.modified = False
    controller.close()


if __name__ == "__main__":
    main()
