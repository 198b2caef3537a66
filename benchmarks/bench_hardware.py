"""Device-layer figures: simulated continuous AI at the myDAQ maximum, FieldPoint polling over TCP.

    python -m benchmarks hardware             # 30 s acquisition (the default)
    LABPANEL_BENCH_SECONDS=5 python -m benchmarks hardware

Targets: 0 samples lost and under half a core for 2 channels x 200 kS/s; at least 100 polls/s
of 64 FieldPoint channels over loopback.
"""
from __future__ import annotations

import os
import time

import numpy as np

from labpanel.hardware.fieldpoint.client import FieldPointClient
from labpanel.hardware.fieldpoint.server import FieldPointServer
from labpanel.hardware.sim.mydaq import MAX_RATE, simulated_device
from labpanel.hardware.task import Task


def _seconds() -> float:
    return float(os.environ.get("LABPANEL_BENCH_SECONDS", "30"))


def bench_continuous_ai(seconds: float, rate: float = MAX_RATE) -> dict[str, float]:
    """Acquire 2 channels at `rate` for `seconds`, reading every 50 ms like a chart would."""
    device = simulated_device("myDAQ1")
    device.bench.function_generator.configure(waveform="sine", frequency=1000.0, amplitude=5.0)
    read, gaps = 0, 0
    tail = np.empty(0)
    w = 2 * np.pi * 1000.0 / rate
    with Task("bench") as task:
        task.ai_channels.add_ai_voltage_chan("myDAQ1/ai0:1")
        task.timing.cfg_samp_clk_timing(rate, sample_mode="Continuous Samples")
        cpu0, wall0 = time.process_time(), time.monotonic()
        task.start()
        while time.monotonic() - wall0 < seconds:
            time.sleep(0.05)
            block = task.read()
            read += block.shape[1]
            # a sampled sine obeys x[k+1] + x[k-1] = 2 cos(w) x[k]; a lost or repeated sample breaks it
            x = np.concatenate([tail, block[1]])
            gaps += int(np.count_nonzero(np.abs(x[2:] + x[:-2] - 2 * np.cos(w) * x[1:-1]) > 4 * 20 / 65536))
            tail = x[-2:]
        block = task.read()  # what arrived since the last read
        read += block.shape[1]
        acquired = task.samples_acquired
        wall, cpu = time.monotonic() - wall0, time.process_time() - cpu0
    expected = int(wall * rate)
    return {"seconds": wall, "expected": expected, "acquired": acquired, "read": read,
            "lost": acquired - read + gaps, "gaps": gaps, "cpu_cores": cpu / wall}


def bench_fieldpoint_poll(seconds: float) -> dict[str, float]:
    """Poll 64 analog channels (8 cFP-AI-110 modules) over loopback Modbus/TCP."""
    with FieldPointServer(",".join(["AI-110"] * 8), port=0) as server:
        for slot in range(1, 9):
            for ch in range(8):
                server.backplane.set_input(f"cFP-AI-110@{slot}/ch{ch}", slot + ch / 10)
        with FieldPointClient("127.0.0.1", server.port) as client:
            names = client.channels()
            polls, stale = 0, 0
            t0 = time.monotonic()
            while time.monotonic() - t0 < seconds:
                values = client.read_many(names)
                stale += sum(v.stale for v in values.values())
                polls += 1
            wall = time.monotonic() - t0
            check = np.array([values[n].value for n in names])
    expected = np.array([s + c / 10 for s in range(1, 9) for c in range(8)])
    return {"channels": len(names), "polls_per_s": polls / wall, "stale": stale,
            "values_ok": bool(np.allclose(check, expected, atol=1e-5))}


def main() -> None:
    seconds = _seconds()
    ai = bench_continuous_ai(seconds)
    print(f"simulated myDAQ continuous AI, 2 ch x {MAX_RATE:g} S/s for {ai['seconds']:.1f} s:")
    print(f"  acquired {ai['acquired']} samples/ch (clock says {ai['expected']}), read {ai['read']}, "
          f"lost {ai['lost']} (target 0; waveform breaks {ai['gaps']})")
    print(f"  CPU {ai['cpu_cores']:.3f} cores (process time / wall; target < 0.5)")
    fp = bench_fieldpoint_poll(min(seconds, 5.0))
    print(f"FieldPoint poll of {fp['channels']} channels over loopback Modbus/TCP: "
          f"{fp['polls_per_s']:.0f} polls/s (target >= 100), stale {fp['stale']}, values correct: {fp['values_ok']}")


if __name__ == "__main__":
    main()
