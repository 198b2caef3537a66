"""The compiled form of a FIS, for use inside the numba simulation kernel.

Contract (the kernel generator depends on exactly this)::

    packed = pack(fis)                 # float64 1-D: the whole FIS, structure and values
    work = np.empty(work_size(packed)) # scratch buffer
    evaluate_packed(packed, x, y, work)  # @njit(cache=True): x float64[n_in] -> y float64[n_out]

One compiled function serves every FIS (a FIS change only repacks, never recompiles), no call
allocates, it can be called from another njit function, and it equals :meth:`FIS.evaluate` within
1e-12. Inputs are clipped to their ranges; afterwards ``work[0]`` holds the number of clipped
inputs and ``work[1]`` the number of outputs that fell back to their range midpoint because no
rule fired (see :func:`packed_flags`).

Speed: the output sample grid and every output MF sampled on it are precomputed at pack time
(with each sampled set's support); AND rules are grouped under one of their antecedent MFs and a
group is visited only when that MF's grade is positive, so a rule that cannot fire costs nothing
(with overlapping triangles about 4 of 49 fire); with max aggregation the rules naming the same
output MF are merged first (exact: max over rules of imp(w, mu) equals imp(max w, mu) for min and
prod); only the samples inside the union of the fired sets' supports are aggregated and
defuzzified, in loops LLVM vectorizes. The results equal FIS.evaluate's within 1e-12 (the
centroid's sums run in another order; every comparison-based step is bit-identical).

A NaN input is not checked here (FIS.evaluate refuses one): check signals upstream.

:class:`LookupTableFIS` is the optional table form: outputs precomputed on a grid and
interpolated (multilinearly), with its maximum error against the exact form reported.
"""
from __future__ import annotations

import hashlib
from pathlib import Path

import numpy as np
from numba import njit, uint64

from labpanel.engines.fuzzy.errors import FISError
from labpanel.engines.fuzzy.mf import MF_CODES, TRIMF, mf_scalar, padded_params
from labpanel.engines.fuzzy.model import (
    AGG_METHODS, AND_METHODS, FIS, IMP_METHODS, MAMDANI, MAMDANI_DEFUZZ, OR_METHODS, SUGENO_DEFUZZ,
    mf_grades, output_samples, term_index, use_point_evaluator,
)

# The packed layouts carry their version in their first element, so code compiled for another
# layout refuses an array instead of misreading it. Bump the version when a layout changes.
PACK_VERSION = 3
MAGIC = 46_100.0 + PACK_VERSION          # packed FIS
LUT_MAGIC = 47_100.0 + PACK_VERSION      # packed lookup table


def _abi_tag() -> str:
    digest = hashlib.sha256()
    for module in (Path(__file__), Path(mf_scalar.py_func.__code__.co_filename)):
        digest.update(module.read_bytes())
    return digest.hexdigest()[:16]


#: Changes whenever this module or the MF kernels change. numba's on-disk cache keys a cached
#: function on its own source file only, so a kernel compiled with ``cache=True`` that calls
#: ``evaluate_packed`` keeps the ``evaluate_packed`` it was compiled with: put ``ABI_TAG`` into
#: the generated kernel's source (a comment will do) so that a change here recompiles it.
ABI_TAG = _abi_tag()

# Header slots.
H_MAGIC, H_TYPE, H_NIN, H_NOUT, H_NRULES = 0, 1, 2, 3, 4
H_AND, H_OR, H_IMP, H_AGG, H_DEFUZZ, H_K = 5, 6, 7, 8, 9, 10
H_OFF_IN, H_OFF_OUT, H_OFF_RULES, H_RULE_LEN = 11, 12, 13, 14
H_W_FIRE, H_W_ACT, H_W_TERMS, H_W_AGG, H_WORK, H_LEN, H_W_LEVELS = 15, 16, 17, 18, 19, 20, 21
H_OFF_GROUPS, H_N_GROUPS = 22, 23
HEADER = 24
IN_REC, MF_REC, OUT_REC = 5, 5, 8
# Work slots.
W_NCLIP, W_NNOFIRE, W_X = 0, 1, 2

DEFUZZ_CODES = {name: k for k, name in enumerate(MAMDANI_DEFUZZ + SUGENO_DEFUZZ)}


def pack(fis: FIS) -> np.ndarray:
    """The whole FIS, structure and values, as one float64 array for :func:`evaluate_packed`."""
    if not isinstance(fis, FIS):
        raise TypeError(f"pack() takes a FIS, got {type(fis).__name__}")
    n_in, n_out, n_rules = fis.n_inputs, fis.n_outputs, len(fis.rules)
    mamdani = fis.type == MAMDANI
    K = fis.num_samples if mamdani else 0
    rule_len = 3 + n_in + n_out
    body: list[float] = []
    header = np.zeros(HEADER)

    def here() -> int:
        return HEADER + len(body)

    # Work layout: flags, clipped x, grades (per input: mf..., NOT mf...), firing strengths, the
    # list of rules that fired, one output's contributions (term rows, levels), its aggregated set.
    grade_base, w = [], W_X + n_in
    for var in fis.inputs:
        grade_base.append(w)
        w += 2 * len(var.mfs)
    w_fire = w
    w_act = w_fire + n_rules
    w_terms = w_act + n_rules          # the contributions to one output's set: term rows ...
    w_levels = w_terms + n_rules       # ... and their levels
    w_agg = w_levels + n_rules
    work_len = w_agg + K

    header[H_OFF_IN] = here()
    mf_off = here() + IN_REC * n_in
    for i, var in enumerate(fis.inputs):
        body += [var.range[0], var.range[1], len(var.mfs), mf_off, grade_base[i]]
        mf_off += MF_REC * len(var.mfs)
    for var in fis.inputs:
        for mf in var.mfs:
            body += [MF_CODES[mf.type], *padded_params(mf.params)]

    header[H_OFF_OUT] = here()
    records_at = len(body)
    body += [0.0] * (OUT_REC * n_out)
    for m, var in enumerate(fis.outputs):
        n = len(var.mfs)
        rec = [var.range[0], var.range[1], n, 0.0, 0.0, 0.0, var.midpoint, 0.0]
        if mamdani:
            grid = output_samples(var, K)
            table = mf_grades(var, grid).T if n else np.zeros((0, K))
            table = np.vstack([table, 1.0 - table])
            rec[3] = here()
            body += grid.tolist()
            rec[4] = here()
            body += table.ravel().tolist()
            rec[5] = here()
            for row in table:
                nz = np.flatnonzero(row)
                body += [nz[0], nz[-1]] if nz.size else [K, -1]
        else:
            rec[7] = here()
            for mf in var.mfs:
                coef = [0.0] * n_in + [mf.params[0]] if mf.type == "constant" else list(mf.params)
                body += coef
        body[records_at + OUT_REC * m: records_at + OUT_REC * (m + 1)] = rec

    header[H_OFF_RULES] = here()
    for rule in fis.rules:
        slots = []
        for i, (var, k) in enumerate(zip(fis.inputs, rule.antecedent)):
            if k > 0:
                slots.append(grade_base[i] + k - 1)
            elif k < 0:
                slots.append(grade_base[i] + len(var.mfs) - k - 1)
        terms = [term_index(k, len(var.mfs)) if k else -1 for var, k in zip(fis.outputs, rule.consequent)]
        body += [rule.weight, rule.connection, len(slots), *slots, *([0] * (n_in - len(slots))), *terms]

    # Dispatch: an AND rule cannot fire while the grade of one of its (non-NOT) antecedent MFs is
    # zero, so rules are grouped under such a grade ("key") and a group is visited only when its
    # key grade is positive. OR rules and all-NOT AND rules are always visited.
    groups: dict[int, list[int]] = {}
    always: list[int] = []
    for r, rule in enumerate(fis.rules):
        key = next((grade_base[i] + k - 1 for i, k in enumerate(rule.antecedent) if k > 0), None)
        if rule.connection == 1 and key is not None:
            groups.setdefault(key, []).append(r)
        else:
            always.append(r)
    header[H_OFF_GROUPS] = here()
    header[H_N_GROUPS] = len(groups)
    lists_at = here() + 2 + 3 * len(groups)
    body += [lists_at, len(always)]
    start = lists_at + len(always)
    for key in sorted(groups):
        body += [key, start, len(groups[key])]
        start += len(groups[key])
    body += always
    for key in sorted(groups):
        body += groups[key]

    header[[H_MAGIC, H_TYPE, H_NIN, H_NOUT, H_NRULES]] = [MAGIC, 0 if mamdani else 1, n_in, n_out, n_rules]
    header[[H_AND, H_OR, H_IMP, H_AGG, H_DEFUZZ, H_K]] = [
        AND_METHODS.index(fis.and_method), OR_METHODS.index(fis.or_method), IMP_METHODS.index(fis.imp_method),
        AGG_METHODS.index(fis.agg_method), DEFUZZ_CODES[fis.defuzz_method], K]
    header[H_RULE_LEN] = rule_len
    header[[H_W_FIRE, H_W_ACT, H_W_TERMS, H_W_AGG, H_WORK]] = [w_fire, w_act, w_terms, w_agg, work_len]
    header[H_W_LEVELS] = w_levels
    header[H_LEN] = HEADER + len(body)
    return np.concatenate([header, np.asarray(body, dtype=np.float64)])


def work_size(packed_or_fis) -> int:
    """Length of the scratch buffer :func:`evaluate_packed` needs for this FIS."""
    packed = pack(packed_or_fis) if isinstance(packed_or_fis, FIS) else np.asarray(packed_or_fis)
    if packed.ndim != 1 or packed.shape[0] < HEADER or packed[H_MAGIC] != MAGIC:
        raise ValueError("work_size() takes a FIS or an array made by pack()")
    return int(packed[H_WORK])


def packed_flags(work: np.ndarray) -> tuple[int, int]:
    """After :func:`evaluate_packed`: (number of clipped inputs, number of outputs where no rule fired)."""
    return int(work[W_NCLIP]), int(work[W_NNOFIRE])


@njit(cache=True)
def evaluate_packed(packed, x, y, work):
    """Evaluate the packed FIS at ``x`` (float64[n_in], clipped internally) into ``y`` (float64[n_out])."""
    if packed.shape[0] < HEADER or packed[H_MAGIC] != MAGIC:
        raise ValueError("evaluate_packed: not a packed FIS; make it with engines.fuzzy.compiled.pack(fis)")
    n_in = int(packed[H_NIN])
    n_out = int(packed[H_NOUT])
    n_rules = int(packed[H_NRULES])
    if x.shape[0] < n_in or y.shape[0] < n_out:
        raise ValueError("evaluate_packed: x or y is shorter than the FIS's inputs or outputs")
    if work.shape[0] < int(packed[H_WORK]):
        raise ValueError("evaluate_packed: work is too short; allocate work_size(packed) elements")
    and_prod = packed[H_AND] == 1.0
    or_probor = packed[H_OR] == 1.0
    imp_prod = packed[H_IMP] == 1.0
    agg = int(packed[H_AGG])
    dz = int(packed[H_DEFUZZ])
    K = int(packed[H_K])
    off_in = int(packed[H_OFF_IN])
    off_out = int(packed[H_OFF_OUT])
    off_r = int(packed[H_OFF_RULES])
    rl = int(packed[H_RULE_LEN])
    w_fire = int(packed[H_W_FIRE])
    w_act = int(packed[H_W_ACT])
    w_terms = int(packed[H_W_TERMS])
    w_agg = int(packed[H_W_AGG])
    w_levels = int(packed[H_W_LEVELS])

    # Fuzzify the (clipped) inputs: grade and NOT-grade of every input MF.
    n_clip = 0
    for i in range(n_in):
        rec = off_in + IN_REC * i
        xi = x[i]
        if xi < packed[rec]:
            xi = packed[rec]
            n_clip += 1
        elif xi > packed[rec + 1]:
            xi = packed[rec + 1]
            n_clip += 1
        work[W_X + i] = xi
        nmf = int(packed[rec + 2])
        mo = int(packed[rec + 3])
        gb = int(packed[rec + 4])
        for j in range(nmf):
            q = mo + MF_REC * j
            pa = packed[q + 1]
            pb = packed[q + 2]
            pc = packed[q + 3]
            if packed[q] == TRIMF and pa < pb and pb < pc:
                # mf_scalar's trimf, written out for the common case (the same expression).
                rise = (xi - pa) / (pb - pa)
                fall = (pc - xi) / (pc - pb)
                grade = rise if rise < fall else fall
                grade = grade if grade > 0.0 else 0.0
            else:
                grade = mf_scalar(int(packed[q]), pa, pb, pc, packed[q + 4], xi)
            work[gb + j] = grade
            work[gb + nmf + j] = 1.0 - grade

    # Firing strengths of the rules that can fire (see the dispatch table in pack()): the
    # always-visited list, then each group whose key grade is positive. The active list collects
    # the rules that fired. (One loop body, written out: a helper function here would cost its
    # array reference counting on every rule.)
    gt = int(packed[H_OFF_GROUPS])
    n_groups = int(packed[H_N_GROUPS])
    n_act = 0
    lst = int(packed[gt])
    count = int(packed[gt + 1])
    grp = 0
    while True:
        for q in range(count):
            r = int(packed[lst + q])
            rec = off_r + rl * r
            na = int(packed[rec + 2])
            f = work[int(packed[rec + 3])]
            if na == 2 and packed[rec + 1] == 1.0 and not and_prod:
                v = work[int(packed[rec + 4])]
                f = v if v < f else f
            elif packed[rec + 1] == 1.0:
                if and_prod:
                    for a in range(1, na):
                        f = f * work[int(packed[rec + 3 + a])]
                else:
                    for a in range(1, na):
                        v = work[int(packed[rec + 3 + a])]
                        f = v if v < f else f
            elif or_probor:
                for a in range(1, na):
                    v = work[int(packed[rec + 3 + a])]
                    f = f + v - f * v
            else:
                for a in range(1, na):
                    v = work[int(packed[rec + 3 + a])]
                    f = v if v > f else f
            wr = packed[rec] * f
            work[w_fire + r] = wr
            work[w_act + n_act] = r
            n_act += 1 if wr > 0.0 else 0
        while grp < n_groups and work[int(packed[gt + 2 + 3 * grp])] <= 0.0:
            grp += 1
        if grp >= n_groups:
            break
        lst = int(packed[gt + 3 + 3 * grp])
        count = int(packed[gt + 4 + 3 * grp])
        grp += 1
    for a in range(1, n_act):                       # insertion sort: few rules fire
        v = work[w_act + a]
        b = a - 1
        while b >= 0 and work[w_act + b] > v:
            work[w_act + b + 1] = work[w_act + b]
            b -= 1
        work[w_act + b + 1] = v

    n_nofire = 0
    for m in range(n_out):
        orec = off_out + OUT_REC * m
        nmf = int(packed[orec + 2])
        mid = packed[orec + 6]
        cons = off_r + 3 + n_in + m     # + rl * r: the term row rule r names for this output

        if packed[H_TYPE] == 1.0:       # Sugeno
            sg = int(packed[orec + 7])
            num = 0.0
            den = 0.0
            for a in range(n_act):
                r = int(work[w_act + a])
                t = int(packed[cons + rl * r])
                if t < 0:
                    continue
                q = sg + (n_in + 1) * (t if t < nmf else t - nmf)
                z = 0.0
                for i in range(n_in):
                    z += packed[q + i] * work[W_X + i]
                z += packed[q + n_in]
                if t >= nmf:
                    z = 1.0 - z
                wr = work[w_fire + r]
                num += wr * z
                den += wr
            if den == 0.0:
                y[m] = mid
                n_nofire += 1
            elif dz == 5:
                y[m] = num / den
            else:
                y[m] = num
            continue

        grid = int(packed[orec + 3])
        tab = int(packed[orec + 4])
        sup = int(packed[orec + 5])
        # The contributions to this output's set: (term row, level) pairs. With max
        # aggregation the rules naming the same term merge into one (their largest firing);
        # otherwise one per fired rule, in rule order (sum and probor depend on the order).
        n_c = 0
        kmin = K
        kmax = -1
        for a in range(n_act):
            r = int(work[w_act + a])
            t = int(packed[cons + rl * r])
            if t < 0 or packed[sup + 2 * t + 1] < 0.0:
                continue                     # no consequent for this output, or an empty set
            wr = work[w_fire + r]
            c = 0
            if agg == 0:
                while c < n_c and work[w_terms + c] != t:
                    c += 1
            else:
                c = n_c
            if c < n_c:
                if wr > work[w_levels + c]:
                    work[w_levels + c] = wr
            else:
                work[w_terms + n_c] = t
                work[w_levels + n_c] = wr
                n_c += 1
                kmin = min(kmin, int(packed[sup + 2 * t]))
                kmax = max(kmax, int(packed[sup + 2 * t + 1]))

        # Implication and aggregation into work[w_agg + k], contribution by contribution, over
        # each one's support only; then the sums the defuzzifier needs.
        # (The sample loops are written out here, not in helpers: a helper taking arrays costs
        # reference counting per call. They index with unsigned integers so that numba skips
        # its negative-index wraparound and LLVM vectorizes them.)
        ua = uint64(w_agg)
        k = uint64(kmin)
        end = uint64(kmax + 1)
        while k < end:
            work[ua + k] = 0.0
            k += uint64(1)
        for c in range(n_c):
            t = int(work[w_terms + c])
            lev = work[w_levels + c]
            ur = uint64(tab + K * t)
            k = uint64(int(packed[sup + 2 * t]))
            end = uint64(int(packed[sup + 2 * t + 1]) + 1)
            if agg == 0 and not imp_prod:
                while k < end:
                    mu = packed[ur + k]
                    u = lev if lev < mu else mu
                    cur = work[ua + k]
                    work[ua + k] = u if u > cur else cur
                    k += uint64(1)
            elif agg == 0:
                while k < end:
                    u = lev * packed[ur + k]
                    cur = work[ua + k]
                    work[ua + k] = u if u > cur else cur
                    k += uint64(1)
            elif agg == 1 and not imp_prod:
                while k < end:
                    mu = packed[ur + k]
                    work[ua + k] = work[ua + k] + (lev if lev < mu else mu)
                    k += uint64(1)
            elif agg == 1:
                while k < end:
                    work[ua + k] = work[ua + k] + lev * packed[ur + k]
                    k += uint64(1)
            else:
                while k < end:
                    mu = packed[ur + k]
                    u = lev * mu if imp_prod else (lev if lev < mu else mu)
                    cur = work[ua + k]
                    work[ua + k] = cur + u - cur * u
                    k += uint64(1)

        # The sums the defuzzifier needs; the centroid's in four interleaved partial sums.
        s = 0.0
        sw = 0.0
        peak = 0.0
        if dz == 0:
            s1 = s2 = s3 = 0.0
            w1 = w2 = w3 = 0.0
            ug = uint64(grid)
            k = uint64(kmin)
            end = uint64(kmax + 1)
            while k + uint64(4) <= end:
                v0 = work[ua + k]
                v1 = work[ua + k + uint64(1)]
                v2 = work[ua + k + uint64(2)]
                v3 = work[ua + k + uint64(3)]
                s += v0 * packed[ug + k]
                s1 += v1 * packed[ug + k + uint64(1)]
                s2 += v2 * packed[ug + k + uint64(2)]
                s3 += v3 * packed[ug + k + uint64(3)]
                sw += v0
                w1 += v1
                w2 += v2
                w3 += v3
                k += uint64(4)
            while k < end:
                v0 = work[ua + k]
                s += v0 * packed[ug + k]
                sw += v0
                k += uint64(1)
            s = (s + s1) + (s2 + s3)
            sw = (sw + w1) + (w2 + w3)
        else:
            for k in range(kmin, kmax + 1):
                v = work[w_agg + k]
                sw += v
                peak = v if v > peak else peak

        value = mid
        empty = sw == 0.0
        if empty:
            pass
        elif dz == 0:                     # centroid
            value = s / sw
        elif dz == 1:                     # bisector: first sample where the running sum reaches half
            half = sw / 2.0
            run = 0.0
            for k in range(kmin, kmax + 1):
                run += work[w_agg + k]
                if run >= half:
                    value = packed[grid + k]
                    break
        elif dz == 2:                     # mom
            s = 0.0
            c = 0
            for k in range(kmin, kmax + 1):
                if work[w_agg + k] == peak:
                    s += packed[grid + k]
                    c += 1
            value = s / c
        else:                             # som (4) / lom (3): by magnitude, first on a tie
            best = np.inf if dz == 4 else -1.0
            for k in range(kmin, kmax + 1):
                if work[w_agg + k] == peak:
                    d = abs(packed[grid + k])
                    if (dz == 4 and d < best) or (dz == 3 and d > best):
                        best = d
                        value = packed[grid + k]
        if empty:
            n_nofire += 1
        y[m] = value
    work[W_NCLIP] = n_clip
    work[W_NNOFIRE] = n_nofire


@njit(cache=True)
def evaluate_packed_batch(packed, X, Y, work):
    """``evaluate_packed`` for each row of X (N, n_in) into Y (N, n_out)."""
    for n in range(X.shape[0]):
        evaluate_packed(packed, X[n], Y[n], work)


class CompiledFIS:
    """A FIS packed once, with its buffers: ``CompiledFIS(fis)(x)`` returns the outputs."""

    def __init__(self, fis: FIS) -> None:
        self.fis = fis
        self.packed = pack(fis)
        self.work = np.zeros(work_size(self.packed))

    def __call__(self, x) -> np.ndarray:
        x = np.asarray(x, dtype=np.float64)
        if x.ndim == 2:
            out = np.empty((x.shape[0], self.fis.n_outputs))
            evaluate_packed_batch(self.packed, np.ascontiguousarray(x), out, self.work)
            return out
        out = np.empty(self.fis.n_outputs)
        evaluate_packed(self.packed, np.ascontiguousarray(x.reshape(-1)), out, self.work)
        return out


# --------------------------------------------------------------------------- lookup table

L_MAGIC, L_NIN, L_NOUT, L_AXES = 0, 1, 2, 3     # then per input (lo, hi, G), then the table
MAX_TABLE = 20_000_000


class LookupTableFIS:
    """A FIS tabulated on a regular grid of ``grid_size`` points per input and interpolated.

    ``max_error`` (per output) is the largest absolute difference from the exact FIS found at the
    check points (every grid cell's centre when there are at most 100,000 cells, else as many
    random points, plus 2,000 random points); ``max_error_at`` is the input where each occurred.
    Interpolation smooths what the exact form has as steps (mom/som/lom, bisector), so check
    ``max_error`` before trusting a table. ``pack()`` gives the array for :func:`evaluate_table`.
    """

    def __init__(self, fis: FIS, grid_size: int = 33, *, seed: int = 0) -> None:
        if isinstance(grid_size, bool) or not isinstance(grid_size, (int, np.integer)) or grid_size < 2:
            raise FISError(f"grid_size must be a whole number of at least 2, got {grid_size!r}")
        n_in = fis.n_inputs
        cells = grid_size ** n_in * fis.n_outputs
        if cells > MAX_TABLE:
            raise FISError(f"a {grid_size}-point grid over {n_in} inputs needs {cells:,} table entries "
                           f"(limit {MAX_TABLE:,}); use a smaller grid_size")
        self.fis = fis
        self.grid_size = int(grid_size)
        self.lo = np.array([v.range[0] for v in fis.inputs])
        self.hi = np.array([v.range[1] for v in fis.inputs])
        axes = [np.linspace(lo, hi, grid_size) for lo, hi in zip(self.lo, self.hi)]
        points = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, n_in)
        self.table = np.asarray(fis.evaluate(points)).reshape((grid_size,) * n_in + (fis.n_outputs,))
        rng = np.random.default_rng(seed)
        n_cells = (grid_size - 1) ** n_in
        if n_cells <= 100_000:
            centres = [(a[:-1] + a[1:]) / 2.0 for a in axes]
            check = np.stack(np.meshgrid(*centres, indexing="ij"), axis=-1).reshape(-1, n_in)
        else:
            check = rng.uniform(self.lo, self.hi, size=(100_000, n_in))
        check = np.vstack([check, rng.uniform(self.lo, self.hi, size=(2_000, n_in))])
        err = np.abs(self.evaluate(check) - np.asarray(fis.evaluate(check)))
        worst = np.argmax(err, axis=0)
        self.max_error = err[worst, np.arange(fis.n_outputs)]
        self.max_error_at = check[worst]

    def evaluate(self, x) -> np.ndarray:
        """Interpolated outputs for one vector ((n_inputs,) -> (n_outputs,)) or a batch."""
        x = np.asarray(x, dtype=np.float64)
        single = x.ndim == 1
        x = np.atleast_2d(x)
        G = self.grid_size
        u = (np.clip(x, self.lo, self.hi) - self.lo) / (self.hi - self.lo) * (G - 1)
        cell = np.minimum(u.astype(np.int64), G - 2)
        frac = u - cell
        out = np.zeros((x.shape[0], self.fis.n_outputs))
        n_in = self.fis.n_inputs
        for corner in range(2 ** n_in):
            bits = [(corner >> i) & 1 for i in range(n_in)]
            weight = np.ones(x.shape[0])
            for i, b in enumerate(bits):
                weight = weight * (frac[:, i] if b else 1.0 - frac[:, i])
            index = tuple(cell[:, i] + b for i, b in enumerate(bits))
            out += weight[:, None] * self.table[index]
        return out[0] if single else out

    def pack(self) -> np.ndarray:
        head = [LUT_MAGIC, self.fis.n_inputs, self.fis.n_outputs]
        for lo, hi in zip(self.lo, self.hi):
            head += [lo, hi, self.grid_size]
        return np.concatenate([np.asarray(head, dtype=np.float64), self.table.ravel()])


@njit(cache=True)
def evaluate_table(packed, x, y):
    """Multilinear interpolation in a table made by :meth:`LookupTableFIS.pack`; no allocation."""
    if packed[L_MAGIC] != LUT_MAGIC:
        raise ValueError("evaluate_table: not a packed lookup table; make it with LookupTableFIS(...).pack()")
    n_in = int(packed[L_NIN])
    n_out = int(packed[L_NOUT])
    base = L_AXES + 3 * n_in
    for m in range(n_out):
        y[m] = 0.0
    for corner in range(1 << n_in):
        weight = 1.0
        offset = 0
        stride = n_out
        for i in range(n_in - 1, -1, -1):
            lo = packed[L_AXES + 3 * i]
            hi = packed[L_AXES + 3 * i + 1]
            G = int(packed[L_AXES + 3 * i + 2])
            xi = min(max(x[i], lo), hi)
            u = (xi - lo) / (hi - lo) * (G - 1)
            c = min(int(u), G - 2)
            f = u - c
            if (corner >> i) & 1:
                weight *= f
                c += 1
            else:
                weight *= 1.0 - f
            offset += c * stride
            stride *= G
        if weight != 0.0:
            for m in range(n_out):
                y[m] += weight * packed[base + offset + m]


# FIS.evaluate runs one input vector through this evaluator (engines.fuzzy.model has no import of it).
use_point_evaluator(evaluate_packed, pack, work_size)
