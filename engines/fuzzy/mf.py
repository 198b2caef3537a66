"""Membership functions with MATLAB's definitions and parameter orders.

Each public function takes ``(x, params)`` as MATLAB's does (``trimf(x, [a b c])``) and returns an
array shaped like ``x`` (a float for a scalar ``x``). All of them evaluate one compiled scalar
kernel, :func:`mf_scalar`, which the compiled FIS evaluator calls too, so the exact and compiled
engines see bit-identical membership grades.

Definitions (MATLAB Fuzzy Logic Toolbox):

=========  ======================  ==========================================================
type       params                  value
=========  ======================  ==========================================================
trimf      [a b c], a<=b<=c         0 outside (a, c), rising (x-a)/(b-a), falling (c-x)/(c-b), 1 at b
trapmf     [a b c d], a<=b<=c<=d    min(rising (x-a)/(b-a) capped at 1, falling (d-x)/(d-c) capped at 1)
gaussmf    [sigma c]                exp(-(x-c)^2 / (2 sigma^2))
gauss2mf   [sig1 c1 sig2 c2]        gaussian(sig1, c1) left of c1 (else 1) times gaussian(sig2, c2) right of c2 (else 1)
gbellmf    [a b c]                  1 / (1 + ((x-c)/a)^(2b))
sigmf      [a c]                    1 / (1 + exp(-a (x-c)))
dsigmf     [a1 c1 a2 c2]            |sigmf(a1, c1) - sigmf(a2, c2)|
psigmf     [a1 c1 a2 c2]            sigmf(a1, c1) * sigmf(a2, c2)
smf        [a b]                    0 up to a, 2((x-a)/(b-a))^2 to (a+b)/2, 1-2((x-b)/(b-a))^2 to b, then 1; a>=b: step at (a+b)/2
zmf        [a b]                    the mirror of smf: 1 up to a, ..., 0 from b; a>=b: step down at (a+b)/2
pimf       [a b c d]                smf(a, b) * zmf(c, d)
=========  ======================  ==========================================================

Sugeno output "membership functions" are not functions of one variable: ``constant`` [c] and
``linear`` [p1 ... pn c] (z = p1 x1 + ... + pn xn + c); see :func:`sugeno_value`.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

# Type codes shared with the packed (compiled) form.
TRIMF, TRAPMF, GAUSSMF, GAUSS2MF, GBELLMF, SIGMF, DSIGMF, PSIGMF, PIMF, SMF, ZMF = range(1, 12)

MF_CODES: dict[str, int] = {
    "trimf": TRIMF, "trapmf": TRAPMF, "gaussmf": GAUSSMF, "gauss2mf": GAUSS2MF,
    "gbellmf": GBELLMF, "sigmf": SIGMF, "dsigmf": DSIGMF, "psigmf": PSIGMF,
    "pimf": PIMF, "smf": SMF, "zmf": ZMF,
}

#: Parameter names in MATLAB's order, per membership-function type.
MF_PARAMS: dict[str, tuple[str, ...]] = {
    "trimf": ("a", "b", "c"),
    "trapmf": ("a", "b", "c", "d"),
    "gaussmf": ("sigma", "c"),
    "gauss2mf": ("sigma1", "c1", "sigma2", "c2"),
    "gbellmf": ("a", "b", "c"),
    "sigmf": ("a", "c"),
    "dsigmf": ("a1", "c1", "a2", "c2"),
    "psigmf": ("a1", "c1", "a2", "c2"),
    "pimf": ("a", "b", "c", "d"),
    "smf": ("a", "b"),
    "zmf": ("a", "b"),
}

SUGENO_TYPES = ("constant", "linear")
MAX_PARAMS = 4


@njit(cache=True)
def _sig(a, c, x):
    return 1.0 / (1.0 + math.exp(-a * (x - c)))


@njit(cache=True)
def _smf(a, b, x):
    if a >= b:
        return 1.0 if x >= (a + b) / 2.0 else 0.0
    if x <= a:
        return 0.0
    if x >= b:                  # first, as MATLAB's last assignment: (a+b)/2 may round to b
        return 1.0
    if x <= (a + b) / 2.0:
        t = (x - a) / (b - a)
        return 2.0 * t * t
    t = (x - b) / (b - a)
    return 1.0 - 2.0 * t * t


@njit(cache=True)
def _zmf(a, b, x):
    if a >= b:
        return 1.0 if x <= (a + b) / 2.0 else 0.0
    if x <= a:
        return 1.0
    if x >= b:                  # first, as MATLAB's last assignment: (a+b)/2 may round to b
        return 0.0
    if x <= (a + b) / 2.0:
        t = (x - a) / (b - a)
        return 1.0 - 2.0 * t * t
    t = (x - b) / (b - a)
    return 2.0 * t * t


@njit(cache=True)
def mf_scalar(code, p0, p1, p2, p3, x):
    """The grade of ``x`` in the membership function of type ``code`` with parameters p0..p3."""
    if code == TRIMF:
        a, b, c = p0, p1, p2
        if a < b < c:
            # The piecewise definition, branch-free: min(rise, fall) clipped at 0 is exactly the
            # rising or falling value inside (a, c), 1 at b and 0 outside.
            rise = (x - a) / (b - a)
            fall = (c - x) / (c - b)
            y = rise if rise < fall else fall
            return y if y > 0.0 else 0.0
        if x == b:
            return 1.0
        if x <= a or x >= c:
            return 0.0
        if x < b:
            return (x - a) / (b - a)
        return (c - x) / (c - b)
    if code == TRAPMF:
        a, b, c, d = p0, p1, p2, p3
        if a < b and c < d:
            # min(rise capped at 1, fall) clipped at 0: the piecewise definition, branch-free.
            rise = (x - a) / (b - a)
            rise = rise if rise < 1.0 else 1.0
            fall = (d - x) / (d - c)
            y = rise if rise < fall else fall
            return y if y > 0.0 else 0.0
        if x >= b:
            y1 = 1.0
        elif x < a:
            y1 = 0.0
        else:
            y1 = (x - a) / (b - a)
        if x <= c:
            y2 = 1.0
        elif x > d:
            y2 = 0.0
        else:
            y2 = (d - x) / (d - c)
        return y1 if y1 < y2 else y2
    if code == GAUSSMF:
        t = x - p1
        return math.exp(-(t * t) / (2.0 * p0 * p0))
    if code == GAUSS2MF:
        y1 = 1.0
        if x <= p1:
            t = x - p1
            y1 = math.exp(-(t * t) / (2.0 * p0 * p0))
        y2 = 1.0
        if x >= p3:
            t = x - p3
            y2 = math.exp(-(t * t) / (2.0 * p2 * p2))
        return y1 * y2
    if code == GBELLMF:
        t = (x - p2) / p0
        t = t * t
        if t == 0.0:
            if p1 == 0.0:
                return 0.5
            return 0.0 if p1 < 0.0 else 1.0
        return 1.0 / (1.0 + t ** p1)
    if code == SIGMF:
        return _sig(p0, p1, x)
    if code == DSIGMF:
        return abs(_sig(p0, p1, x) - _sig(p2, p3, x))
    if code == PSIGMF:
        return _sig(p0, p1, x) * _sig(p2, p3, x)
    if code == PIMF:
        return _smf(p0, p1, x) * _zmf(p2, p3, x)
    if code == SMF:
        return _smf(p0, p1, x)
    if code == ZMF:
        return _zmf(p0, p1, x)
    return math.nan


@njit(cache=True)
def mf_array(code, p0, p1, p2, p3, x, out):
    """``out[i] = mf_scalar(code, p..., x[i])`` for 1-D float64 arrays."""
    for i in range(x.shape[0]):
        out[i] = mf_scalar(code, p0, p1, p2, p3, x[i])


def padded_params(params) -> tuple[float, float, float, float]:
    p = [float(v) for v in params] + [0.0] * (MAX_PARAMS - len(params))
    return p[0], p[1], p[2], p[3]


def evaluate_mf(mf_type: str, x, params):
    """The grade of ``x`` (scalar or array) in an MF of type ``mf_type`` with MATLAB's ``params``."""
    try:
        code = MF_CODES[mf_type]
    except KeyError:
        raise ValueError(f"unknown membership function type {mf_type!r}; use one of {', '.join(MF_CODES)}") from None
    if len(params) != len(MF_PARAMS[mf_type]):
        raise ValueError(f"{mf_type} takes {len(MF_PARAMS[mf_type])} parameters "
                         f"[{' '.join(MF_PARAMS[mf_type])}], got {len(params)}")
    arr = np.asarray(x, dtype=np.float64)
    flat = np.ascontiguousarray(arr.reshape(-1))
    out = np.empty_like(flat)
    mf_array(code, *padded_params(params), flat, out)
    if arr.ndim == 0:
        return float(out[0])
    return out.reshape(arr.shape)


def _make(name: str):
    def mf(x, params):
        return evaluate_mf(name, x, params)

    mf.__name__ = mf.__qualname__ = name
    mf.__doc__ = (f"MATLAB's {name}(x, [{' '.join(MF_PARAMS[name])}]): the membership grade of x "
                  "(scalar or array, result shaped like x).")
    return mf


trimf = _make("trimf")
trapmf = _make("trapmf")
gaussmf = _make("gaussmf")
gauss2mf = _make("gauss2mf")
gbellmf = _make("gbellmf")
sigmf = _make("sigmf")
dsigmf = _make("dsigmf")
psigmf = _make("psigmf")
pimf = _make("pimf")
smf = _make("smf")
zmf = _make("zmf")

MF_FUNCTIONS = {name: globals()[name] for name in MF_CODES}


def sugeno_value(mf_type: str, params, x) -> np.ndarray:
    """A Sugeno output MF's value at inputs ``x`` ((n_inputs,) or (N, n_inputs)).

    ``constant`` [c] -> c; ``linear`` [p1 ... pn c] -> p1 x1 + ... + pn xn + c.
    """
    x = np.asarray(x, dtype=np.float64)
    p = np.asarray(params, dtype=np.float64)
    if mf_type == "constant":
        return np.full(x.shape[:-1], p[0])
    if mf_type == "linear":
        return x @ p[:-1] + p[-1]
    raise ValueError(f"unknown Sugeno output type {mf_type!r}; use 'constant' or 'linear'")


def check_params(mf_type: str, params: tuple[float, ...]) -> str | None:
    """Why ``params`` are not valid for a membership function of ``mf_type`` (None if they are).

    Only the regular (input / Mamdani output) types; the caller checks Sugeno outputs.
    """
    names = MF_PARAMS[mf_type]
    shown = "[" + " ".join(f"{v:g}" for v in params) + "]"
    if len(params) != len(names):
        return (f"{mf_type} takes {len(names)} parameters [{' '.join(names)}], got {len(params)} {shown}; "
                f"give exactly {len(names)}")
    if not all(math.isfinite(v) for v in params):
        return f"its parameters {shown} must all be finite numbers"
    if mf_type in ("trimf", "trapmf"):
        for (n1, v1), (n2, v2) in zip(zip(names, params), zip(names[1:], params[1:])):
            if v1 > v2:
                order = " <= ".join(names)
                return (f"{mf_type} needs {order}, got {shown} ({n1} > {n2}); "
                        f"put the parameters in increasing order")
    if mf_type == "gaussmf" and params[0] == 0:
        return f"gaussmf [sigma c] needs a non-zero width sigma, got {shown}; make sigma positive"
    if mf_type == "gauss2mf" and (params[0] == 0 or params[2] == 0):
        return f"gauss2mf [sigma1 c1 sigma2 c2] needs non-zero widths sigma1 and sigma2, got {shown}; make them positive"
    if mf_type == "gbellmf" and params[0] == 0:
        return f"gbellmf [a b c] needs a non-zero width a, got {shown}; make a positive"
    return None
