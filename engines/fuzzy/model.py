"""Fuzzy inference systems as plain data, with MATLAB's evaluation semantics.

A :class:`FIS` is immutable: edit one with :func:`dataclasses.replace` (or the ``with_*`` helpers).
Construction validates everything and raises :class:`FISError` saying what is wrong and how to fix
it, so an existing FIS can always be evaluated.

Evaluation follows MATLAB's ``evalfis``:

* inputs are clipped to their ranges (flagged in the result);
* an antecedent index ``j > 0`` takes the grade of MF ``j``, ``-j`` takes ``1 - grade`` (NOT) and
  ``0`` is "don't care" (the neutral element: 1 under AND, 0 under OR); a rule's grades are folded
  left to right with its connection's operator (AND: min/prod, OR: max/probor) and multiplied by
  its weight;
* Mamdani: each rule implies ``imp(w, mf(y))`` (min or prod) on ``num_samples`` evenly spaced
  output points (default 101), a NOT consequent uses ``1 - mf(y)``, consequent 0 leaves that output
  alone; the implied sets are aggregated rule by rule (max, sum or probor) and defuzzified on the
  samples: centroid = the discrete weighted mean sum(mu y)/sum(mu), bisector = the first sample where
  the running sum of mu reaches half the total, mom = the mean of the samples at the maximum,
  som / lom = the maximizing sample of smallest / largest magnitude (first one on a tie);
* Sugeno: each rule's output z is its consequent's constant or linear function of the (clipped)
  inputs; wtaver = sum(w z)/sum(w), wtsum = sum(w z), over the rules that name that output;
* an output for which no rule fired (every weight zero, or an all-zero output set) is the midpoint
  of its range, flagged, never NaN.
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import Sequence

import numpy as np

from labpanel.engines.fuzzy.errors import FISError
from labpanel.engines.fuzzy.mf import MF_CODES, SUGENO_TYPES, check_params, mf_array, padded_params

MAMDANI, SUGENO = "mamdani", "sugeno"
AND_METHODS = ("min", "prod")
OR_METHODS = ("max", "probor")
IMP_METHODS = ("min", "prod")
AGG_METHODS = ("max", "sum", "probor")
MAMDANI_DEFUZZ = ("centroid", "bisector", "mom", "lom", "som")
SUGENO_DEFUZZ = ("wtaver", "wtsum")
DEFAULT_SAMPLES = 101


def _ordinal_name(kind: str, index: int, name: str) -> str:
    return f"{kind} {index + 1} '{name}'"


def _check_name(name: object, what: str, where: tuple) -> None:
    if not isinstance(name, str) or not name.strip():
        raise FISError(f"{what} needs a name; give it a non-empty name", where=where)
    if "'" in name or "\n" in name or "\r" in name:
        raise FISError(f"{what} name {name!r} contains a quote or a line break, which a .fis file "
                       "cannot hold; rename it", where=where)


@dataclass(frozen=True)
class MembershipFunction:
    """One membership function: ``MembershipFunction("NB", "trimf", (-1, -1, -0.5))``.

    ``params`` are in MATLAB's order for ``type`` (see :mod:`engines.fuzzy.mf`); Sugeno outputs use
    ``constant`` [c] and ``linear`` [p1 ... pn c].
    """

    name: str
    type: str
    params: tuple[float, ...]

    def __post_init__(self) -> None:
        try:
            params = tuple(float(v) for v in self.params)
        except (TypeError, ValueError):
            raise FISError(f"MF '{self.name}' has parameters {self.params!r} that are not numbers; "
                           "give a list of numbers") from None
        object.__setattr__(self, "params", params)

    def __call__(self, x):
        """The grade of ``x`` (regular MF types only)."""
        from labpanel.engines.fuzzy.mf import evaluate_mf

        return evaluate_mf(self.type, x, self.params)


@dataclass(frozen=True)
class Variable:
    """An input or output variable: a name, a range ``(lo, hi)`` and its membership functions."""

    name: str
    range: tuple[float, float]
    mfs: tuple[MembershipFunction, ...] = ()

    def __post_init__(self) -> None:
        try:
            rng = tuple(float(v) for v in self.range)
        except (TypeError, ValueError):
            raise FISError(f"variable '{self.name}' has a range {self.range!r} that is not two numbers; "
                           "give it as (lower, upper)") from None
        object.__setattr__(self, "range", rng)
        object.__setattr__(self, "mfs", tuple(self.mfs))

    @property
    def midpoint(self) -> float:
        return (self.range[0] + self.range[1]) / 2.0

    def mf_index(self, name: str) -> int:
        """The 1-based index of the MF called ``name`` (as a rule names it)."""
        for k, mf in enumerate(self.mfs):
            if mf.name == name:
                return k + 1
        raise KeyError(f"variable '{self.name}' has no MF named {name!r}; it has {[m.name for m in self.mfs]}")


@dataclass(frozen=True)
class Rule:
    """``IF antecedent THEN consequent``, as one row of MATLAB's rule list.

    ``antecedent[i]`` is the 1-based MF index of input i (negative: NOT that MF, 0: don't care),
    ``consequent[j]`` likewise for output j (0: this rule says nothing about output j);
    ``weight`` in [0, 1]; ``connection`` 1 = AND, 2 = OR.
    """

    antecedent: tuple[int, ...]
    consequent: tuple[int, ...]
    weight: float = 1.0
    connection: int = 1

    def __post_init__(self) -> None:
        object.__setattr__(self, "antecedent", _indices(self.antecedent, "antecedent"))
        object.__setattr__(self, "consequent", _indices(self.consequent, "consequent"))
        try:
            object.__setattr__(self, "weight", float(self.weight))
        except (TypeError, ValueError):
            raise FISError(f"rule weight {self.weight!r} is not a number; give a number in [0, 1]") from None
        connection = self.connection
        if isinstance(connection, float) and connection.is_integer():
            connection = int(connection)
        object.__setattr__(self, "connection", connection)


def _indices(values, what: str) -> tuple[int, ...]:
    out = []
    for v in values:
        if isinstance(v, bool) or not isinstance(v, (int, float, np.integer, np.floating)) or not float(v).is_integer():
            raise FISError(f"rule {what} entry {v!r} is not a whole number; use MF indices (1, 2, ...), "
                           "negative for NOT, 0 for don't care")
        out.append(int(v))
    return tuple(out)


@dataclass(frozen=True)
class FIS:
    """A Mamdani or Sugeno fuzzy inference system (MATLAB's ``mamfis`` / ``sugfis``).

    ``FIS.evaluate(x)`` takes one input vector (returns the 1-D outputs) or an (N, n_inputs) batch
    (returns (N, n_outputs)); ``FIS.evaluate_detailed(x)`` returns every intermediate result for
    one input vector.
    """

    name: str
    type: str = MAMDANI
    and_method: str = "min"
    or_method: str = "max"
    imp_method: str = "min"
    agg_method: str = "max"
    defuzz_method: str = "centroid"
    inputs: tuple[Variable, ...] = ()
    outputs: tuple[Variable, ...] = ()
    rules: tuple[Rule, ...] = ()
    num_samples: int = DEFAULT_SAMPLES
    _plan: "_Plan" = field(init=False, repr=False, compare=False, hash=False, default=None)

    def __post_init__(self) -> None:
        for name in ("inputs", "outputs", "rules"):
            object.__setattr__(self, name, tuple(getattr(self, name)))
        _validate(self)

    # -- conveniences -------------------------------------------------------------------------
    @property
    def n_inputs(self) -> int:
        return len(self.inputs)

    @property
    def n_outputs(self) -> int:
        return len(self.outputs)

    def replace(self, **changes) -> FIS:
        """A copy with some fields changed (validated again)."""
        return dataclasses.replace(self, **changes)

    @property
    def plan(self) -> "_Plan":
        """The arrays evaluation uses, derived on first use."""
        if self._plan is None:
            object.__setattr__(self, "_plan", _Plan(self))
        return self._plan

    # -- evaluation ---------------------------------------------------------------------------
    def evaluate(self, x) -> EvalResult:
        """Outputs for one input vector (shape (n_inputs,) -> (n_outputs,)) or a batch
        ((N, n_inputs) -> (N, n_outputs)).

        The result is a numpy array that also carries ``clipped`` (which inputs were outside their
        range and clipped, shaped like the input) and ``no_rule_fired`` (which outputs are their
        range midpoint because no rule fired, shaped like the output).
        """
        x, single = self._as_batch(x)
        plan = self.plan
        if single:
            fast = plan.point(x[0])
            if fast is not None:
                return fast
        xc, clipped = plan.clip(x)
        w = plan.firing(xc)
        y, no_fire = plan.outputs(xc, w)
        if single:
            return EvalResult.build(y[0], clipped[0], no_fire[0])
        return EvalResult.build(y, clipped, no_fire)

    def evaluate_detailed(self, x) -> Inference:
        """Every step of the inference for one input vector, for a rule viewer."""
        x, single = self._as_batch(x)
        if not single:
            raise FISError("evaluate_detailed takes one input vector; call it once per row")
        inference = self.plan.detailed(x)
        # The outputs are evaluate()'s to the bit (one point runs compiled; the steps here are numpy's).
        outputs = np.asarray(self.evaluate(x[0]), dtype=np.float64)
        details = tuple(dataclasses.replace(d, value=float(v)) for d, v in zip(inference.output_details, outputs))
        return dataclasses.replace(inference, outputs=outputs, output_details=details)

    def _as_batch(self, x) -> tuple[np.ndarray, bool]:
        try:
            arr = np.asarray(x, dtype=np.float64)
        except (TypeError, ValueError):
            raise FISError(f"FIS '{self.name}' inputs must be numbers, got {x!r}") from None
        n = self.n_inputs
        if arr.ndim == 0 and n == 1:
            arr = arr.reshape(1)
        if arr.ndim == 1:
            if arr.shape[0] != n:
                raise FISError(f"FIS '{self.name}' has {n} input(s) ({', '.join(v.name for v in self.inputs)}) "
                               f"but got {arr.shape[0]} value(s); for a batch pass an (N, {n}) array")
            single, arr = True, arr.reshape(1, n)
        elif arr.ndim == 2 and arr.shape[1] == n:
            single = False
        else:
            raise FISError(f"FIS '{self.name}' takes a vector of {n} input(s) or an (N, {n}) batch, "
                           f"got shape {arr.shape}")
        if np.isnan(arr).any():
            raise FISError(f"FIS '{self.name}' got a NaN input; give numbers")
        return arr, single


class EvalResult(np.ndarray):
    """The outputs of :meth:`FIS.evaluate`, an ordinary array that also says what happened.

    ``clipped``: bool, shaped like the input (True where an input was outside its range and was
    clipped to it, as MATLAB does). ``no_rule_fired``: bool, shaped like the output (True where no
    rule fired and the output is its range midpoint, as MATLAB does). Arithmetic on the result
    gives plain arrays.
    """

    clipped: np.ndarray
    no_rule_fired: np.ndarray

    @classmethod
    def build(cls, y: np.ndarray, clipped: np.ndarray, no_rule_fired: np.ndarray) -> EvalResult:
        out = np.asarray(y, dtype=np.float64).view(cls)
        out.clipped = clipped
        out.no_rule_fired = no_rule_fired
        return out

    def __array_finalize__(self, obj) -> None:
        self.clipped = getattr(obj, "clipped", None)
        self.no_rule_fired = getattr(obj, "no_rule_fired", None)

    def __array_wrap__(self, obj, context=None, return_scalar=False):
        out = np.asarray(obj)
        return out[()] if return_scalar else out

    @property
    def any_clipped(self) -> bool:
        return bool(np.any(self.clipped))

    @property
    def any_no_rule_fired(self) -> bool:
        return bool(np.any(self.no_rule_fired))


@dataclass(frozen=True)
class OutputInference:
    """One output's part of :class:`Inference`."""

    name: str
    value: float
    no_rule_fired: bool
    #: Mamdani: the output sample points (num_samples,).
    samples: np.ndarray | None
    #: Mamdani: each rule's implied output set on the samples (n_rules, num_samples); all zero for
    #: a rule whose consequent for this output is 0.
    rule_sets: np.ndarray | None
    #: Mamdani: the aggregated output set (num_samples,).
    aggregate: np.ndarray | None
    #: Sugeno: each rule's output level z (n_rules,); NaN for a rule that does not name this output.
    rule_outputs: np.ndarray | None


@dataclass(frozen=True)
class Inference:
    """Every intermediate of one evaluation (MATLAB's ``[output, fuzzifiedIn, ruleOut,
    aggregatedOut, ruleFiring] = evalfis(...)``), for the fuzzy designer's rule viewer."""

    inputs: np.ndarray            # as given (n_inputs,)
    used_inputs: np.ndarray       # after clipping (n_inputs,)
    clipped: np.ndarray           # bool (n_inputs,)
    input_grades: tuple[np.ndarray, ...]  # per input: the grade of each of its MFs
    antecedent_grades: np.ndarray  # (n_rules, n_inputs): NOT applied, don't care = the neutral grade
    firing: np.ndarray            # (n_rules,): folded grades times the rule weight
    outputs: np.ndarray           # (n_outputs,) equal to FIS.evaluate(x)
    no_rule_fired: np.ndarray     # bool (n_outputs,)
    output_details: tuple[OutputInference, ...]


# --------------------------------------------------------------------------- validation


def _validate(fis: FIS) -> None:
    _check_name(fis.name, "The FIS", ("system", "Name"))
    if fis.type not in (MAMDANI, SUGENO):
        raise FISError(f"FIS type {fis.type!r} is unknown; use 'mamdani' or 'sugeno'", where=("system", "Type"))
    methods = (("and_method", "AndMethod", AND_METHODS), ("or_method", "OrMethod", OR_METHODS),
               ("imp_method", "ImpMethod", IMP_METHODS), ("agg_method", "AggMethod", AGG_METHODS),
               ("defuzz_method", "DefuzzMethod", MAMDANI_DEFUZZ if fis.type == MAMDANI else SUGENO_DEFUZZ))
    for attr, key, allowed in methods:
        value = getattr(fis, attr)
        if value not in allowed:
            extra = ""
            if attr == "defuzz_method" and value in (MAMDANI_DEFUZZ + SUGENO_DEFUZZ):
                extra = f" ({value!r} is for {'Sugeno' if fis.type == MAMDANI else 'Mamdani'} systems)"
            raise FISError(f"{key} {value!r} is not supported for a {fis.type} FIS{extra}; "
                           f"use one of {', '.join(allowed)}", where=("system", key))
    if isinstance(fis.num_samples, bool) or not isinstance(fis.num_samples, (int, np.integer)) or fis.num_samples < 2:
        raise FISError(f"num_samples must be a whole number of at least 2 (MATLAB's default is 101), "
                       f"got {fis.num_samples!r}", where=("system", "NumSamples"))
    if not fis.inputs:
        raise FISError("the FIS has no inputs; add at least one input variable", where=("system", "NumInputs"))
    if not fis.outputs:
        raise FISError("the FIS has no outputs; add at least one output variable", where=("system", "NumOutputs"))
    for kind, variables in (("input", fis.inputs), ("output", fis.outputs)):
        for i, var in enumerate(variables):
            _validate_variable(fis, kind, i, var)
    for r, rule in enumerate(fis.rules):
        _validate_rule(fis, r, rule)


def _validate_variable(fis: FIS, kind: str, i: int, var: Variable) -> None:
    if not isinstance(var, Variable):
        raise FISError(f"{kind} {i + 1} is a {type(var).__name__}, not a Variable", where=(kind, i))
    _check_name(var.name, f"{kind.capitalize()} {i + 1}", (kind, i, "name"))
    what = _ordinal_name(kind, i, var.name)
    if len(var.range) != 2:
        raise FISError(f"{what} has a range of {len(var.range)} numbers; give [lower upper]", where=(kind, i, "range"))
    lo, hi = var.range
    if not (math.isfinite(lo) and math.isfinite(hi)):
        raise FISError(f"{what} has a range [{lo:g} {hi:g}] that is not finite; give finite limits",
                       where=(kind, i, "range"))
    # A Sugeno output's range only gives the value when no rule fires (its midpoint), so MATLAB
    # accepts, and ships, outputs with the range [0 0].
    sugeno_out = kind == "output" and fis.type == SUGENO
    if lo > hi or (lo == hi and not sugeno_out):
        fix = f"write it as [{hi:g} {lo:g}]" if lo > hi else "make the upper limit larger than the lower"
        raise FISError(f"{what} has an inverted range [{lo:g} {hi:g}]: the lower limit must be less than the "
                       f"upper; {fix}", where=(kind, i, "range"))
    for j, mf in enumerate(var.mfs):
        if not isinstance(mf, MembershipFunction):
            raise FISError(f"MF {j + 1} of {what} is a {type(mf).__name__}, not a MembershipFunction",
                           where=(kind, i, "mf", j))
        _check_name(mf.name, f"MF {j + 1} of {what}", (kind, i, "mf", j))
        label = f"MF{j + 1} '{mf.name}' of {what}"
        if sugeno_out:
            problem = _check_sugeno_mf(mf, fis.n_inputs)
        elif mf.type in MF_CODES:
            problem = check_params(mf.type, mf.params)
        elif mf.type in SUGENO_TYPES:
            problem = (f"'{mf.type}' is a Sugeno output type, but this is "
                       f"{'a Mamdani FIS' if fis.type == MAMDANI else 'an input'}; use one of "
                       f"{', '.join(MF_CODES)}")
        else:
            problem = f"unknown membership function type {mf.type!r}; use one of {', '.join(MF_CODES)}"
        if problem:
            raise FISError(f"{label}: {problem}", where=(kind, i, "mf", j))


def _check_sugeno_mf(mf: MembershipFunction, n_inputs: int) -> str | None:
    if mf.type not in SUGENO_TYPES:
        hint = " (Sugeno outputs are constant or linear functions of the inputs)" if mf.type in MF_CODES else ""
        return f"unknown Sugeno output type {mf.type!r}{hint}; use 'constant' or 'linear'"
    want = 1 if mf.type == "constant" else n_inputs + 1
    shape = "[c]" if mf.type == "constant" else "[" + " ".join(f"p{k + 1}" for k in range(n_inputs)) + " c]"
    if len(mf.params) != want:
        return (f"{mf.type} takes {want} parameter(s) {shape}, got {len(mf.params)}; "
                f"give exactly {want}")
    if not all(math.isfinite(v) for v in mf.params):
        return "its parameters must all be finite numbers"
    return None


def _validate_rule(fis: FIS, r: int, rule: Rule) -> None:
    where = ("rule", r)
    if not isinstance(rule, Rule):
        raise FISError(f"rule {r + 1} is a {type(rule).__name__}, not a Rule", where=where)
    if len(rule.antecedent) != fis.n_inputs:
        raise FISError(f"rule {r + 1} has {len(rule.antecedent)} antecedent entries but the FIS has "
                       f"{fis.n_inputs} input(s); give one MF index per input (0 for don't care)", where=where)
    if len(rule.consequent) != fis.n_outputs:
        raise FISError(f"rule {r + 1} has {len(rule.consequent)} consequent entries but the FIS has "
                       f"{fis.n_outputs} output(s); give one MF index per output (0 for none)", where=where)
    for kind, variables, indices in (("input", fis.inputs, rule.antecedent),
                                     ("output", fis.outputs, rule.consequent)):
        zero = "none" if kind == "output" else "don't care"
        for i, (var, k) in enumerate(zip(variables, indices)):
            if abs(k) > len(var.mfs):
                raise FISError(
                    f"rule {r + 1} names MF {k} of {_ordinal_name(kind, i, var.name)}, which has "
                    f"{len(var.mfs)} MF(s); use 1..{len(var.mfs)} (negative for NOT, 0 for {zero})",
                    where=where)
    if not any(rule.antecedent):
        raise FISError(f"rule {r + 1} has no antecedent (every input is 'don't care'); name an MF "
                       "of at least one input", where=where)
    if not any(rule.consequent):
        raise FISError(f"rule {r + 1} has no consequent (every output is 0); name an MF of at least "
                       "one output", where=where)
    if not (math.isfinite(rule.weight) and 0.0 <= rule.weight <= 1.0):
        raise FISError(f"rule {r + 1} has weight {rule.weight:g}; a rule weight is in [0, 1]", where=where)
    if rule.connection not in (1, 2):
        raise FISError(f"rule {r + 1} has connection {rule.connection!r}; use 1 for AND or 2 for OR",
                       where=where)


# --------------------------------------------------------------------------- evaluation


def _probor(a, b):
    return a + b - a * b


_AND = {"min": np.minimum, "prod": np.multiply}
_OR = {"max": np.maximum, "probor": _probor}
_IMP = {"min": np.minimum, "prod": np.multiply}
_AGG = {"max": np.maximum, "sum": np.add, "probor": _probor}


def mf_grades(var: Variable, x: np.ndarray) -> np.ndarray:
    """The grade of each of ``var``'s MFs at each ``x``: shape (len(x), n_mfs)."""
    x = np.ascontiguousarray(x, dtype=np.float64)
    out = np.empty((len(var.mfs), x.shape[0]))
    for j, mf in enumerate(var.mfs):
        mf_array(MF_CODES[mf.type], *padded_params(mf.params), x, out[j])
    return out.T


def output_samples(var: Variable, num_samples: int) -> np.ndarray:
    """The points an output's fuzzy sets are sampled at: ``num_samples`` evenly spaced over its range."""
    return np.linspace(var.range[0], var.range[1], num_samples)


def term_index(k: int, n_mfs: int) -> int:
    """Row of an output's term table for consequent index ``k``: MF k-1, or n_mfs + |k|-1 for NOT."""
    return k - 1 if k > 0 else n_mfs - k - 1


# (evaluate_packed, pack, work_size) of engines.fuzzy.compiled, which registers them when imported
# (the package's __init__ does): the compiled module builds on this one, so it is not imported here.
_point_evaluator = None


def use_point_evaluator(evaluate_packed, pack, work_size) -> None:
    global _point_evaluator
    _point_evaluator = (evaluate_packed, pack, work_size)


class _Plan:
    """Arrays derived once from a FIS for vectorised evaluation."""

    def __init__(self, fis: FIS) -> None:
        self.fis = fis
        self._compiled = None  # (evaluate_packed, packed FIS, work buffer), made on the first single point
        self.lo = np.array([v.range[0] for v in fis.inputs])
        self.hi = np.array([v.range[1] for v in fis.inputs])
        rules = fis.rules
        self.n_rules = len(rules)
        self.ante = np.array([r.antecedent for r in rules], dtype=np.int64).reshape(self.n_rules, fis.n_inputs)
        self.cons = np.array([r.consequent for r in rules], dtype=np.int64).reshape(self.n_rules, fis.n_outputs)
        self.weight = np.array([r.weight for r in rules], dtype=np.float64)
        self.is_and = np.array([r.connection == 1 for r in rules], dtype=bool)
        # Column of the per-input grade table [1 (AND neutral), 0 (OR neutral), mf..., 1 - mf...].
        self.slots = []
        for i, var in enumerate(fis.inputs):
            k = self.ante[:, i]
            n = len(var.mfs)
            col = np.where(k > 0, 1 + k, np.where(k < 0, 1 + n - k, np.where(self.is_and, 0, 1)))
            self.slots.append(col)
        self.terms = []          # per output: (n_rules,) term row, -1 where the rule names no MF
        self.sampled = []        # Mamdani, per output: (grid (K,), term table (2 n_mfs, K))
        for m, var in enumerate(fis.outputs):
            k = self.cons[:, m]
            n = len(var.mfs)
            self.terms.append(np.where(k > 0, k - 1, np.where(k < 0, n - k - 1, -1)))
            if fis.type == MAMDANI:
                grid = output_samples(var, fis.num_samples)
                table = mf_grades(var, grid).T if n else np.zeros((0, grid.shape[0]))
                self.sampled.append((grid, np.vstack([table, 1.0 - table])))

    def point(self, x: np.ndarray) -> "EvalResult | None":
        """One input vector through the compiled evaluator (engines.fuzzy.compiled, within 1e-12 of the
        vectorised path): a few microseconds instead of a hundred and more of numpy calls, for scripts
        that evaluate in a loop. None when which outputs had no rule firing needs the full path."""
        if _point_evaluator is None:
            return None
        if self._compiled is None:
            evaluate_packed, pack, work_size = _point_evaluator
            packed = pack(self.fis)
            self._compiled = (evaluate_packed, packed, np.zeros(work_size(packed)))
        evaluate_packed, packed, work = self._compiled
        xc = np.ascontiguousarray(x, dtype=np.float64)
        y = np.empty(self.fis.n_outputs)
        evaluate_packed(packed, xc, y, work)
        n_none = int(work[1])
        if 0 < n_none < y.shape[0]:
            return None
        return EvalResult.build(y, (x < self.lo) | (x > self.hi), np.full(y.shape[0], n_none > 0))

    def clip(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        clipped = (x < self.lo) | (x > self.hi)
        return np.clip(x, self.lo, self.hi), clipped

    def antecedent_grades(self, xc: np.ndarray) -> list[np.ndarray]:
        """Per input, the (N, n_rules) grade each rule's antecedent takes for that input."""
        out = []
        for i, var in enumerate(self.fis.inputs):
            g = mf_grades(var, xc[:, i])
            n = xc.shape[0]
            table = np.hstack([np.ones((n, 1)), np.zeros((n, 1)), g, 1.0 - g])
            out.append(table[:, self.slots[i]])
        return out

    def firing(self, xc: np.ndarray) -> np.ndarray:
        """(N, n_rules) firing strengths, rule weight included."""
        grades = self.antecedent_grades(xc)
        if self.n_rules == 0:
            return np.zeros((xc.shape[0], 0))
        f_and = grades[0]
        f_or = grades[0]
        and_op, or_op = _AND[self.fis.and_method], _OR[self.fis.or_method]
        for g in grades[1:]:
            f_and = and_op(f_and, g)
            f_or = or_op(f_or, g)
        return self.weight * np.where(self.is_and, f_and, f_or)

    def outputs(self, xc: np.ndarray, w: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        fis = self.fis
        n = xc.shape[0]
        y = np.empty((n, fis.n_outputs))
        no_fire = np.empty((n, fis.n_outputs), dtype=bool)
        for m, var in enumerate(fis.outputs):
            terms = self.terms[m]
            if fis.type == MAMDANI:
                grid, table = self.sampled[m]
                agg = self._aggregate(w, terms, table)
                y[:, m], no_fire[:, m] = defuzzify_sets(grid, agg, fis.defuzz_method, var.midpoint)
            else:
                y[:, m], no_fire[:, m] = self._sugeno(xc, w, terms, var)
        return y, no_fire

    def _aggregate(self, w: np.ndarray, terms: np.ndarray, table: np.ndarray) -> np.ndarray:
        imp, agg_name = _IMP[self.fis.imp_method], self.fis.agg_method
        agg = np.zeros((w.shape[0], table.shape[1]))
        if agg_name == "max":
            # max over rules of imp(w, set) == max over terms of imp(max w of its rules, set):
            # exact for min and for prod (rounding is monotone), and fewer passes over the samples.
            for t in np.unique(terms[terms >= 0]):
                wt = w[:, terms == t].max(axis=1)
                agg = np.maximum(agg, imp(wt[:, None], table[t]))
            return agg
        op = _AGG[agg_name]
        for r in np.flatnonzero(terms >= 0):
            agg = op(agg, imp(w[:, r:r + 1], table[terms[r]]))
        return agg

    def _sugeno(self, xc, w, terms, var) -> tuple[np.ndarray, np.ndarray]:
        rules = np.flatnonzero(terms >= 0)
        n_mfs = len(var.mfs)
        z_mf = np.empty((xc.shape[0], n_mfs))
        for j, mf in enumerate(var.mfs):
            p = np.asarray(mf.params)
            z_mf[:, j] = p[0] if mf.type == "constant" else xc @ p[:-1] + p[-1]
        z = np.hstack([z_mf, 1.0 - z_mf])[:, terms[rules]]
        wr = w[:, rules]
        num = (wr * z).sum(axis=1)
        den = wr.sum(axis=1)
        no_fire = den == 0.0
        with np.errstate(invalid="ignore", divide="ignore"):
            value = num / den if self.fis.defuzz_method == "wtaver" else num
        return np.where(no_fire, var.midpoint, value), no_fire

    def detailed(self, x: np.ndarray) -> Inference:
        fis = self.fis
        xc, clipped = self.clip(x)
        input_grades = tuple(mf_grades(var, xc[:, i])[0] for i, var in enumerate(fis.inputs))
        ante = np.vstack([g[0] for g in self.antecedent_grades(xc)]).T
        w = self.firing(xc)
        y, no_fire = self.outputs(xc, w)
        details = []
        for m, var in enumerate(fis.outputs):
            terms = self.terms[m]
            if fis.type == MAMDANI:
                grid, table = self.sampled[m]
                imp, op = _IMP[fis.imp_method], _AGG[fis.agg_method]
                sets = np.zeros((self.n_rules, grid.shape[0]))
                agg = np.zeros(grid.shape[0])
                for r in range(self.n_rules):
                    if terms[r] >= 0:
                        sets[r] = imp(w[0, r], table[terms[r]])
                        agg = op(agg, sets[r])
                details.append(OutputInference(var.name, float(y[0, m]), bool(no_fire[0, m]), grid, sets, agg, None))
            else:
                z = np.full(self.n_rules, np.nan)
                for r in range(self.n_rules):
                    if terms[r] >= 0:
                        k = fis.rules[r].consequent[m]
                        mf = var.mfs[abs(k) - 1]
                        p = np.asarray(mf.params)
                        value = p[0] if mf.type == "constant" else float(xc[0] @ p[:-1] + p[-1])
                        z[r] = value if k > 0 else 1.0 - value
                details.append(OutputInference(var.name, float(y[0, m]), bool(no_fire[0, m]), None, None, None, z))
        return Inference(inputs=x[0].copy(), used_inputs=xc[0], clipped=clipped[0], input_grades=input_grades,
                         antecedent_grades=ante, firing=w[0], outputs=y[0], no_rule_fired=no_fire[0],
                         output_details=tuple(details))


def defuzzify_sets(grid: np.ndarray, agg: np.ndarray, method: str, midpoint: float) -> tuple[np.ndarray, np.ndarray]:
    """MATLAB's defuzzification of aggregated sets ``agg`` ((N, K) or (K,)) sampled at ``grid`` (K,).

    Returns (values, no_rule_fired): an all-zero set gives the range midpoint, flagged.
    """
    agg = np.atleast_2d(agg)
    peak = agg.max(axis=1)
    empty = peak == 0.0
    with np.errstate(invalid="ignore", divide="ignore"):
        if method == "centroid":
            value = (agg @ grid) / agg.sum(axis=1)
        elif method == "bisector":
            running = np.cumsum(agg, axis=1)
            value = grid[np.argmax(running >= running[:, -1:] / 2.0, axis=1)]
        else:
            at_max = agg == peak[:, None]
            if method == "mom":
                value = (at_max * grid).sum(axis=1) / at_max.sum(axis=1)
            elif method == "som":
                value = grid[np.argmin(np.where(at_max, np.abs(grid), np.inf), axis=1)]
            elif method == "lom":
                value = grid[np.argmax(np.where(at_max, np.abs(grid), -1.0), axis=1)]
            else:
                raise ValueError(f"unknown defuzzification method {method!r}")
    return np.where(empty, midpoint, value), empty


def defuzz(x: Sequence[float], mf: Sequence[float], method: str) -> float:
    """MATLAB's ``defuzz(x, mf, method)`` for one sampled fuzzy set (x increasing).

    centroid: sum(mf x)/sum(mf); bisector: the first x where the running sum of mf reaches half
    its total; mom: the mean of the x at the maximum; som / lom: the maximizing x of smallest /
    largest magnitude (the first on a tie). An all-zero set raises ValueError, as in MATLAB.
    """
    grid = np.asarray(x, dtype=np.float64)
    values = np.asarray(mf, dtype=np.float64)
    if grid.shape != values.shape or grid.ndim != 1:
        raise ValueError("x and mf must be 1-D arrays of the same length")
    if method not in MAMDANI_DEFUZZ:
        raise ValueError(f"unknown defuzzification method {method!r}; use one of {', '.join(MAMDANI_DEFUZZ)}")
    if not values.any():
        raise ValueError("the fuzzy set is zero everywhere; it has no defuzzified value")
    value, _ = defuzzify_sets(grid, values, method, math.nan)
    return float(value[0])

