"""Hypothesis strategies for random fuzzy inference systems, shared by the fuzzy tests."""
from __future__ import annotations

import numpy as np
from hypothesis import strategies as st

from labpanel.engines.fuzzy import FIS, MembershipFunction, Rule, Variable
from labpanel.engines.fuzzy.mf import MF_PARAMS

MF_TYPES = sorted(MF_PARAMS)


def _frac(lo=0.0, hi=1.0):
    return st.floats(lo, hi, allow_nan=False, allow_infinity=False)


@st.composite
def mf_params(draw, mf_type: str, lo: float, hi: float, gentle: bool = False):
    """Valid MATLAB parameters for ``mf_type`` on the range [lo, hi].

    ``gentle``: no step edges inside the range and slopes spanning at least 5% of it, so a
    membership function sampled on a fine grid and interpolated stays close to the exact one.
    """
    w = hi - lo
    gap = 0.05 * w if gentle else 0.0

    def points(n):
        # n increasing points around the range, consecutive ones at least `gap` apart.
        start = lo - 0.3 * w + draw(_frac()) * 1.2 * w
        out = [start]
        for _ in range(n - 1):
            step = gap + draw(_frac()) * 0.6 * w
            if not gentle and draw(st.booleans()) and draw(st.booleans()):
                step = 0.0                       # equal neighbours: a vertical edge
            out.append(out[-1] + step)
        return out

    centre = lambda: lo + draw(_frac()) * w  # noqa: E731
    width = lambda: (0.05 + draw(_frac()) * 0.45) * w  # noqa: E731
    slope = lambda: (1 if draw(st.booleans()) else -1) * (1.0 + draw(_frac()) * 19.0) / w  # noqa: E731
    if mf_type in ("trimf", "trapmf", "pimf", "smf", "zmf"):
        return tuple(points(len(MF_PARAMS[mf_type])))
    if mf_type == "gaussmf":
        return (width(), centre())
    if mf_type == "gauss2mf":
        return (width(), centre(), width(), centre())
    if mf_type == "gbellmf":
        return (width() * (2 if gentle else 1), 0.5 + draw(_frac()) * (2.5 if gentle else 4.5), centre())
    if mf_type == "sigmf":
        return (slope(), centre())
    return (slope(), centre(), slope(), centre())        # dsigmf, psigmf


@st.composite
def variables(draw, name: str, n_mfs: int, *, types=MF_TYPES, gentle=False, sugeno_inputs: int | None = None,
              min_mfs: int = 0):
    lo = draw(st.floats(-10, 10, allow_nan=False))
    hi = lo + draw(st.floats(0.5, 20, allow_nan=False))
    mfs = []
    for j in range(max(n_mfs, min_mfs)):
        if sugeno_inputs is not None:
            if draw(st.booleans()):
                mfs.append(MembershipFunction(f"c{j}", "constant", (draw(st.floats(lo, hi)),)))
            else:
                coef = tuple(draw(st.floats(-2, 2, allow_nan=False)) for _ in range(sugeno_inputs))
                mfs.append(MembershipFunction(f"l{j}", "linear", coef + (draw(st.floats(lo, hi)),)))
            continue
        mf_type = draw(st.sampled_from(types))
        mfs.append(MembershipFunction(f"{name}_mf{j}", mf_type, draw(mf_params(mf_type, lo, hi, gentle))))
    return Variable(name, (lo, hi), mfs)


@st.composite
def systems(draw, *, kind=None, max_inputs=3, max_outputs=2, max_rules=8, gentle=False,
            methods=None, allow_not_consequent=True, types=MF_TYPES):
    """A random valid FIS. ``methods`` fixes some of and/or/imp/agg/defuzz (a dict)."""
    kind = kind or draw(st.sampled_from(["mamdani", "sugeno"]))
    n_in = draw(st.integers(1, max_inputs))
    n_out = draw(st.integers(1, max_outputs))
    inputs = [draw(variables(f"in{i}", draw(st.integers(1, 4)), types=types, gentle=gentle)) for i in range(n_in)]
    if kind == "mamdani":
        outputs = [draw(variables(f"out{j}", draw(st.integers(1, 4)), types=types, gentle=gentle))
                   for j in range(n_out)]
    else:
        outputs = [draw(variables(f"out{j}", draw(st.integers(1, 3)), sugeno_inputs=n_in)) for j in range(n_out)]
    rules = []
    for _ in range(draw(st.integers(0 if not gentle else 1, max_rules))):
        ante = [draw(st.integers(-len(v.mfs), len(v.mfs))) for v in inputs]
        if not any(ante):
            ante[draw(st.integers(0, n_in - 1))] = 1
        low = -1 if allow_not_consequent else 0
        cons = [draw(st.integers(low * len(v.mfs), len(v.mfs))) for v in outputs]
        if not any(cons):
            cons[draw(st.integers(0, n_out - 1))] = 1
        weight = draw(st.one_of(st.just(1.0), st.floats(0, 1, allow_nan=False)))
        rules.append(Rule(ante, cons, weight, draw(st.sampled_from([1, 2]))))
    chosen = dict(methods or {})
    defuzz = ["centroid", "bisector", "mom", "lom", "som"] if kind == "mamdani" else ["wtaver", "wtsum"]
    return FIS(
        name="random",
        type=kind,
        and_method=chosen.get("and", draw(st.sampled_from(["min", "prod"]))),
        or_method=chosen.get("or", draw(st.sampled_from(["max", "probor"]))),
        imp_method=chosen.get("imp", draw(st.sampled_from(["min", "prod"]))),
        agg_method=chosen.get("agg", draw(st.sampled_from(["max", "sum", "probor"]))),
        defuzz_method=chosen.get("defuzz", draw(st.sampled_from(defuzz))),
        inputs=inputs, outputs=outputs, rules=rules,
        num_samples=chosen.get("samples", draw(st.sampled_from([101, 101, 11, 57, 201]))),
    )


@st.composite
def input_batches(draw, fis: FIS, n: int = 6, outside: bool = True):
    """Input rows: inside each range, at its ends and (with ``outside``) beyond it."""
    rows = []
    for _ in range(n):
        row = []
        for var in fis.inputs:
            lo, hi = var.range
            choice = draw(st.sampled_from(["in", "in", "in", "lo", "hi", "out"] if outside else ["in"]))
            if choice == "lo":
                row.append(lo)
            elif choice == "hi":
                row.append(hi)
            elif choice == "out":
                row.append(draw(st.sampled_from([lo - 1.0, hi + 2.5])))
            else:
                row.append(lo + draw(_frac()) * (hi - lo))
        rows.append(row)
    return np.array(rows, dtype=np.float64)
