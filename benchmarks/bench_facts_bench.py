"""FACTS bench figures: one bench step, and the bench window redrawing while a key repeats and a
breaker heats.

    .venv/bin/python -m benchmarks facts_bench

Targets (issue 11): one bench step (key repeats, solve, breakers, protections, display filter)
<= 1 ms; the window at >= 20 frames/s with no GUI stall over 50 ms while SW2 is held (repeating
at 10 presses/s) and MCB 1 heats on a load-end fault. Each line prints a reference measured in the
same run: the bare network solve for the step, the 40 ms frame clock for the window.
"""
from __future__ import annotations

import os
import time

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")


def heating_bench(rig: int = 1):
    """Rig at step 4 (MCB 1 on, 110 V), a bolted fault at R heating MCB 1, and SW2 held: the source
    magnitude falls a press at a time, so every meter, the diagram and the scope change each repeat."""
    from labpanel.hardware.sim.facts_bench import FactsBench
    from labpanel.hardware.sim.facts_procedures import run_procedure

    bench = FactsBench(rig)
    run_procedure(bench, "statcom", load_pct=100, through_step=4)
    bench.set_fault("R")
    bench.press("board", "SW2")
    return bench


def bench_step(steps: int = 2000) -> tuple[float, float]:
    from labpanel.engines.plants.facts import network_for

    bench = heating_bench()
    settings = bench.snapshot().solved.settings
    network = network_for(bench.params)
    t0 = time.perf_counter()
    for _ in range(steps):
        network.solve(settings)
    solve = (time.perf_counter() - t0) / steps
    t0 = time.perf_counter()
    for _ in range(steps):
        bench.step()
    step = (time.perf_counter() - t0) / steps
    return step, solve


def window_frames(seconds: float = 5.0) -> tuple[float, float, float]:
    from PySide6.QtCore import QCoreApplication, QTimer

    from labpanel.app.facts_window import TICK_MS, FactsBenchWindow
    from labpanel.app.launcher import application

    app = application()
    window = FactsBenchWindow(bench=heating_bench(), realtime=True)
    window.show()
    warm = time.perf_counter() + 1.0
    while time.perf_counter() < warm:  # the first paints lay the whole window out once
        QCoreApplication.processEvents()
        time.sleep(0.0005)
    stalls, last = [0.0], [time.perf_counter()]

    def tick():  # a 1 ms timer: the longest gap between its ticks is the GUI's longest stall
        now = time.perf_counter()
        stalls[0] = max(stalls[0], now - last[0])
        last[0] = now

    timer = QTimer()
    timer.timeout.connect(tick)
    timer.start(1)
    frames0, heat0 = window.frames, window.bench.snapshot().breaker(1).heat
    start = time.perf_counter()
    last[0] = start
    while time.perf_counter() - start < seconds:
        QCoreApplication.processEvents()
        time.sleep(0.0005)
    elapsed = time.perf_counter() - start
    fps = (window.frames - frames0) / elapsed
    heated = window.bench.snapshot().breaker(1).heat - heat0
    assert heated > 0, "the breaker did not heat: the benchmark measured an idle bench"
    window.close()
    del app
    return fps, stalls[0], 1000.0 / TICK_MS


def main() -> None:
    step, solve = bench_step()
    print(f"one FACTS bench step (SW2 repeating, solve, 5 MCBs, protections, display filter): {step * 1e6:.0f} us "
          f"(target <= 1000 us; reference: one bare network solve {solve * 1e6:.1f} us, ratio {step / solve:.1f})")
    fps, stall, clock = window_frames()
    print(f"FACTS bench window, SW2 held and MCB 1 heating on a fault: {fps:.1f} frames/s, longest GUI stall "
          f"{stall * 1000:.1f} ms (targets >= 20 frames/s, stall <= 50 ms; reference: the frame clock's "
          f"{clock:.0f} frames/s)")


if __name__ == "__main__":
    main()
