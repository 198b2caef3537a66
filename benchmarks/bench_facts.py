"""FACTS engine figures: one network solve of the 11-node rig, and one bench step.

    python -m benchmarks facts

Targets (issue 11): one network solve (11 nodes, meters included) <= 50 us; one bench step (solve +
MCB and converter protections + display filter) <= 1 ms. Each line prints, beside it, a reference
measured in the same run on the same machine: numpy.linalg.solve of one 11x11 complex system (what
a plain nodal solve costs before any meter is derived), so a slow machine shows as a slow
reference, not as a slow engine.
"""
from __future__ import annotations

import timeit

import numpy as np

from labpanel.engines.plants.facts import (FactsRig, RigParams, line_admittance_matrix, network_for,
                                           settings_for_mode)


def _best_us(func, number: int, repeat: int = 7) -> float:
    return min(timeit.repeat(func, number=number, repeat=repeat)) / number * 1e6


def reference_us() -> float:
    """One numpy.linalg.solve of the rig's 11x11 complex nodal matrix."""
    params = RigParams.rig1()
    y = line_admittance_matrix(params.line)
    y[0, 0] += 1e6
    y[-1, -1] += params.load.admittance(100, "RL")
    j = np.zeros(y.shape[0], complex)
    j[0] = 110e6
    return _best_us(lambda: np.linalg.solve(y, j), number=2000)


def main() -> None:
    ref = reference_us()
    params = RigParams.rig1()
    network = network_for(params)
    upfc = settings_for_mode(params, "upfc", load_pct=100, delta_st_deg=-17.0, theta_se_deg=57.3)
    solve_us = _best_us(lambda: network.solve(upfc), number=2000)
    nodes_us = _best_us(lambda: network.node_voltages(upfc), number=2000)

    rig = FactsRig(params)
    for n in (2, 3, 4, 5):
        rig.mcbs[n].switch_on()
    knobs = upfc
    step_us = _best_us(lambda: rig.step(knobs, 0.05), number=500)

    print("rig 1, UPFC running (series injection + STATCOM at R), 100 % R-L load")
    print(f"  one network solve, 11 nodes, meters included   {solve_us:8.1f} us (target <= 50 us)   "
          f"reference np.linalg.solve 11x11: {ref:6.1f} us, ratio {solve_us / ref:5.2f}")
    print(f"    of which the nodal solve (11 node voltages)  {nodes_us:8.1f} us                      "
          f"reference np.linalg.solve 11x11: {ref:6.1f} us, ratio {nodes_us / ref:5.2f}")
    print(f"  one bench step (solve + protections + display)  {step_us:8.1f} us (target <= 1000 us) "
          f"reference np.linalg.solve 11x11: {ref:6.1f} us, ratio {step_us / ref:5.2f}")


if __name__ == "__main__":
    main()
