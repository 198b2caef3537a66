"""Microgrid models: a 10-hour charge at the loop's step, one PV operating point, one I-V curve.

Targets (issue 12): 10 h at 0.05 s (720,000 steps) under 2 s; one PV operating point under 20 µs; an
I-V curve of 200 points under 1 ms. Each line prints a reference measured in the same run: the
charge beside the same kernel driven one step at a time from Python, the PV figures beside pvlib
(the independent implementation the tests check against).

Run: ``.venv/bin/python -m benchmarks microgrid``.
"""
from __future__ import annotations

import time

import numpy as np

from labpanel.engines.plants.microgrid.model import MicrogridModel
from labpanel.engines.plants.microgrid.pv import PanelConditions, PVArray, panel_parameters


def _best(fn, repeat: int = 5, number: int = 1) -> float:
    best = float("inf")
    for _ in range(repeat):
        t0 = time.perf_counter()
        for _ in range(number):
            fn()
        best = min(best, (time.perf_counter() - t0) / number)
    return best


def _charging_model() -> MicrogridModel:
    model = MicrogridModel(soc=0.5)
    model.set_array(PVArray.uniform(4))
    model.converting = True
    model.mppt = True
    model.duty = 0.30
    model.wind_connected = True
    model.wind_speed = 8.0
    return model


def bench_charge() -> tuple[float, float, float]:
    _charging_model().advance(60.0)  # compile (or load from the cache) first
    seconds = _best(lambda: _charging_model().advance(10 * 3600.0, record_every_s=60.0), repeat=3)
    model = _charging_model()
    steps = 7200
    records = np.zeros((0, 13))
    t0 = time.perf_counter()
    for _ in range(steps):
        model.advance_steps(1, 0, records)
    per_step_python = (time.perf_counter() - t0) / steps
    soc = _charging_model()
    soc.advance(10 * 3600.0)
    return seconds, per_step_python * 720_000, soc.soc


def bench_pv() -> dict[str, float]:
    import pvlib

    array = PVArray.uniform(4, 1, PanelConditions(800.0, 45.0))
    array.current(300.0)
    array.iv_curve(10)
    params = panel_parameters(PanelConditions(800.0, 45.0))
    il, i0, rs, rsh, a = params
    point = _best(lambda: array.current(300.0), number=2000)
    fresh = _best(lambda: PVArray.uniform(4, 1, PanelConditions(800.0, 45.0)).current(300.0), number=500)
    curve = _best(lambda: array.iv_curve(200), number=200)
    mpp = _best(lambda: PVArray.uniform(4, 1, PanelConditions(800.0, 45.0)).mpp(), number=500)
    volts = np.linspace(0.0, array.voc() / 4, 200)
    ref_point = _best(lambda: pvlib.pvsystem.i_from_v(75.0, il, i0, rs, rsh, a), number=500)
    ref_curve = _best(lambda: pvlib.pvsystem.i_from_v(volts, il, i0, rs, rsh, a), number=200)
    ref_mpp = _best(lambda: pvlib.pvsystem.singlediode(il, i0, rs, rsh, a), number=200)
    return {"point": point, "fresh": fresh, "curve": curve, "mpp": mpp, "ref_point": ref_point,
            "ref_curve": ref_curve, "ref_mpp": ref_mpp}


def main() -> None:
    seconds, python_seconds, soc = bench_charge()
    print("10-hour charge, 4 panels + wind at 8 m/s, MPPT, 0.05 s steps (720,000 steps; bank 50 -> "
          f"{100 * soc:.1f} %)")
    print(f"  compiled loop            {seconds:8.3f} s  (target < 2 s)   reference: one step at a time "
          f"from Python {python_seconds:7.1f} s, {python_seconds / seconds:,.0f}x slower")
    pv = bench_pv()
    print("PV, 4 panels in series at 800 W/m², 45 °C")
    print(f"  one operating point      {pv['point'] * 1e6:8.2f} µs (target < 20 µs; a new array each time "
          f"{pv['fresh'] * 1e6:.2f} µs)   reference: pvlib i_from_v {pv['ref_point'] * 1e6:.1f} µs")
    print(f"  I-V curve, 200 points    {pv['curve'] * 1e6:8.2f} µs (target < 1000 µs)   reference: pvlib "
          f"i_from_v on 200 points {pv['ref_curve'] * 1e6:.1f} µs")
    print(f"  maximum power point      {pv['mpp'] * 1e6:8.2f} µs                     reference: pvlib "
          f"singlediode {pv['ref_mpp'] * 1e6:.1f} µs")


if __name__ == "__main__":
    main()
