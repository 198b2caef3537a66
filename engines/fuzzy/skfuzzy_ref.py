"""The scikit-fuzzy equivalent of a FIS: the reference the tests and the benchmark compare against.

scikit-fuzzy is a test/benchmark dependency only; it is imported when these functions run.
Its ``control`` API covers Mamdani systems with min implication and max aggregation (AND and OR
may be any functions); antecedent grades are interpolated on each input's universe, so give
inputs a fine universe (``input_points``) and outputs our own sample grid.

Parameter conventions differ from MATLAB's for some MF types; :data:`SKFUZZY_CALLS` maps a
MATLAB-style ``(type, params)`` to the scikit-fuzzy call (pinned by the tests).
"""
from __future__ import annotations

import numpy as np

from labpanel.engines.fuzzy.mf import evaluate_mf
from labpanel.engines.fuzzy.model import FIS, MAMDANI, output_samples

#: MATLAB ``type(x, params)`` -> the equivalent scikit-fuzzy call.
SKFUZZY_CALLS = {
    "trimf": lambda fz, x, p: fz.trimf(x, [p[0], p[1], p[2]]),
    "trapmf": lambda fz, x, p: fz.trapmf(x, [p[0], p[1], p[2], p[3]]),
    "gaussmf": lambda fz, x, p: fz.gaussmf(x, p[1], p[0]),                      # [sigma c] -> (mean, sigma)
    "gauss2mf": lambda fz, x, p: fz.gauss2mf(x, p[1], p[0], p[3], p[2]),       # needs c1 <= c2
    "gbellmf": lambda fz, x, p: fz.gbellmf(x, p[0], p[1], p[2]),
    "sigmf": lambda fz, x, p: fz.sigmf(x, p[1], p[0]),                         # [a c] -> (b=c, c=a)
    "dsigmf": lambda fz, x, p: np.abs(fz.dsigmf(x, p[1], p[0], p[3], p[2])),   # MATLAB takes |f1 - f2|
    "psigmf": lambda fz, x, p: fz.psigmf(x, p[1], p[0], p[3], p[2]),
    "pimf": lambda fz, x, p: fz.pimf(x, p[0], p[1], p[2], p[3]),               # needs a < b <= c < d
    "smf": lambda fz, x, p: fz.smf(x, p[0], p[1]),                             # needs a < b
    "zmf": lambda fz, x, p: fz.zmf(x, p[0], p[1]),                             # needs a < b
}


def skfuzzy_mf(mf_type: str, x, params) -> np.ndarray:
    """scikit-fuzzy's value of the MATLAB MF ``mf_type(x, params)``."""
    import skfuzzy

    return SKFUZZY_CALLS[mf_type](skfuzzy, np.asarray(x, dtype=np.float64), list(params))


def _probor(a, b):
    return a + b - a * b


def to_skfuzzy(fis: FIS, *, input_points: int = 2001):
    """A ``skfuzzy.control.ControlSystem`` equivalent to a Mamdani ``fis`` (min implication, max
    aggregation, no NOT consequents). Antecedent universes have ``input_points`` points; each
    consequent's universe is our output sample grid. Term labels are ``mf1``, ``mf2``, ..."""
    from skfuzzy import control as ctrl

    if fis.type != MAMDANI or fis.imp_method != "min" or fis.agg_method != "max":
        raise ValueError("scikit-fuzzy's control API models Mamdani systems with min implication and max "
                         "aggregation only")
    antecedents = []
    for var in fis.inputs:
        universe = np.linspace(var.range[0], var.range[1], input_points)
        a = ctrl.Antecedent(universe, var.name)
        for j, mf in enumerate(var.mfs):
            a[f"mf{j + 1}"] = evaluate_mf(mf.type, universe, mf.params)
        antecedents.append(a)
    consequents = []
    for var in fis.outputs:
        universe = output_samples(var, fis.num_samples)
        c = ctrl.Consequent(universe, var.name, defuzzify_method=fis.defuzz_method)
        for j, mf in enumerate(var.mfs):
            c[f"mf{j + 1}"] = evaluate_mf(mf.type, universe, mf.params)
        consequents.append(c)
    and_func = np.fmin if fis.and_method == "min" else np.multiply
    or_func = np.fmax if fis.or_method == "max" else _probor
    rules = []
    for r, rule in enumerate(fis.rules):
        expr = None
        for a, k in zip(antecedents, rule.antecedent):
            if k == 0:
                continue
            term = a[f"mf{abs(k)}"] if k > 0 else ~a[f"mf{abs(k)}"]
            expr = term if expr is None else (expr & term if rule.connection == 1 else expr | term)
        then = []
        for c, k in zip(consequents, rule.consequent):
            if k < 0:
                raise ValueError("scikit-fuzzy cannot negate a consequent")
            if k > 0:
                then.append(c[f"mf{k}"] % rule.weight)
        rules.append(ctrl.Rule(expr, then, label=f"rule{r + 1}", and_func=and_func, or_func=or_func))
    return ctrl.ControlSystem(rules)


def skfuzzy_evaluate(system, fis: FIS, x) -> np.ndarray:
    """Evaluate a system made by :func:`to_skfuzzy` at one input vector (NaN where it gives no output)."""
    from skfuzzy import control as ctrl

    sim = ctrl.ControlSystemSimulation(system, cache=False)
    used = {a.label for a in system.antecedents}      # scikit-fuzzy knows only the inputs rules use
    for var, value in zip(fis.inputs, x):
        if var.name in used:
            sim.input[var.name] = float(value)
    sim.compute()
    return np.array([sim.output.get(var.name, np.nan) for var in fis.outputs])
