"""Evaluation follows MATLAB's evalfis: checked against a plain loop-by-loop reference, by hand,
against MATLAB's published tipper values and, for the defuzzifiers, against scikit-fuzzy."""
import math
from pathlib import Path

import numpy as np
import pytest
import skfuzzy
from hypothesis import given, settings
from hypothesis import strategies as st

from labpanel.engines.fuzzy import FIS, FISError, MembershipFunction, Rule, Variable, defuzz, evaluate_mf, read_fis
from fuzzy_strategies import input_batches, systems

TIPPER = Path(__file__).with_name("data") / "tipper.fis"


# --------------------------------------------------------------------------- a plain reference

def reference_evaluate(fis: FIS, x) -> tuple[list[float], list[bool], list[bool]]:
    """MATLAB's algorithm written out loop by loop (after fis.c / evalfis), one input vector.

    Membership grades come from evaluate_mf (checked against scikit-fuzzy elsewhere); everything
    else is written here independently of the engine.
    """
    xs, clipped = [], []
    for var, value in zip(fis.inputs, x):
        lo, hi = var.range
        xs.append(min(max(value, lo), hi))
        clipped.append(value < lo or value > hi)
    grade = [[evaluate_mf(mf.type, xs[i], mf.params) for mf in var.mfs] for i, var in enumerate(fis.inputs)]
    and_op = min if fis.and_method == "min" else (lambda a, b: a * b)
    or_op = max if fis.or_method == "max" else (lambda a, b: a + b - a * b)
    firing = []
    for rule in fis.rules:
        values = []
        for i, k in enumerate(rule.antecedent):
            if k > 0:
                values.append(grade[i][k - 1])
            elif k < 0:
                values.append(1.0 - grade[i][-k - 1])
            else:
                values.append(1.0 if rule.connection == 1 else 0.0)
        out = values[0]
        for v in values[1:]:
            out = and_op(out, v) if rule.connection == 1 else or_op(out, v)
        firing.append(rule.weight * out)
    outputs, none_fired = [], []
    for m, var in enumerate(fis.outputs):
        lo, hi = var.range
        mid = (lo + hi) / 2
        if fis.type == "sugeno":
            num = den = 0.0
            for rule, w in zip(fis.rules, firing):
                k = rule.consequent[m]
                if k == 0:
                    continue
                mf = var.mfs[abs(k) - 1]
                z = mf.params[-1] + sum(p * xi for p, xi in zip(mf.params[:-1], xs)) if mf.type == "linear" \
                    else mf.params[0]
                z = z if k > 0 else 1.0 - z
                num += w * z
                den += w
            outputs.append(mid if den == 0 else (num / den if fis.defuzz_method == "wtaver" else num))
            none_fired.append(den == 0)
            continue
        ys = np.linspace(lo, hi, fis.num_samples).tolist()
        agg = [0.0] * len(ys)
        for rule, w in zip(fis.rules, firing):
            k = rule.consequent[m]
            if k == 0:
                continue
            mf = var.mfs[abs(k) - 1]
            for s, y in enumerate(ys):
                mu = evaluate_mf(mf.type, y, mf.params)
                mu = mu if k > 0 else 1.0 - mu
                implied = min(w, mu) if fis.imp_method == "min" else w * mu
                a = agg[s]
                agg[s] = max(a, implied) if fis.agg_method == "max" else (
                    a + implied if fis.agg_method == "sum" else a + implied - a * implied)
        total = sum(agg)
        if total == 0:
            outputs.append(mid)
            none_fired.append(True)
            continue
        none_fired.append(False)
        method = fis.defuzz_method
        if method == "centroid":
            outputs.append(sum(a * y for a, y in zip(agg, ys)) / total)
        elif method == "bisector":
            running = 0.0
            for a, y in zip(agg, ys):
                running += a
                if running >= total / 2:
                    outputs.append(y)
                    break
        else:
            peak = max(agg)
            at = [y for a, y in zip(agg, ys) if a == peak]
            if method == "mom":
                outputs.append(sum(at) / len(at))
            elif method == "som":
                outputs.append(min(at, key=abs))          # first of the smallest magnitude
            else:
                best = at[0]
                for y in at:
                    if abs(y) > abs(best):
                        best = y
                outputs.append(best)
    return outputs, clipped, none_fired


@pytest.mark.slow
@settings(max_examples=150, deadline=None)
@given(data=st.data())
def test_engine_matches_the_reference_on_random_systems(data):
    fis = data.draw(systems())
    x = data.draw(input_batches(fis))
    result = fis.evaluate(x)
    assert result.shape == (len(x), fis.n_outputs)
    assert np.isfinite(result).all()
    for n, row in enumerate(x):
        expected, clipped, none = reference_evaluate(fis, row)
        np.testing.assert_allclose(result[n], expected, rtol=1e-10, atol=1e-10)
        assert result.clipped[n].tolist() == clipped
        assert result.no_rule_fired[n].tolist() == none
        single = fis.evaluate(row)
        np.testing.assert_allclose(single, result[n], rtol=1e-12, atol=1e-12)
        detail = fis.evaluate_detailed(row)
        np.testing.assert_allclose(detail.outputs, result[n], rtol=1e-12, atol=1e-12)


# --------------------------------------------------------------------------- by hand

def one_output_fis(rules, *, inputs=None, **kw):
    inputs = inputs or [Variable("a", (0, 1), [MembershipFunction("lo", "trimf", (0, 0, 1)),
                                               MembershipFunction("hi", "trimf", (0, 1, 1))]),
                        Variable("b", (0, 1), [MembershipFunction("lo", "trimf", (0, 0, 1)),
                                               MembershipFunction("hi", "trimf", (0, 1, 1))])]
    out = Variable("y", (0, 10), [MembershipFunction("small", "trimf", (0, 2, 4)),
                                  MembershipFunction("big", "trimf", (6, 8, 10))])
    return FIS("t", inputs=inputs, outputs=[out], rules=rules, **kw)


def test_centroid_is_the_discrete_weighted_mean_over_the_samples():
    fis = one_output_fis([Rule([2, 0], [2], 0.7)])
    y = np.linspace(0, 10, 101)
    mu = np.minimum(0.7 * 0.3, evaluate_mf("trimf", y, (6, 8, 10)))
    assert fis.evaluate([0.3, 0.9])[0] == pytest.approx(np.sum(mu * y) / np.sum(mu), abs=1e-12)
    # with 11 samples the set is sampled coarser and the centroid follows those samples only
    fis11 = fis.replace(num_samples=11)
    y11 = np.linspace(0, 10, 11)
    mu11 = np.minimum(0.21, evaluate_mf("trimf", y11, (6, 8, 10)))
    assert fis11.evaluate([0.3, 0.9])[0] == pytest.approx(np.sum(mu11 * y11) / np.sum(mu11), abs=1e-12)
    assert FIS.__dataclass_fields__["num_samples"].default == 101


def test_rule_weight_not_dont_care_and_or_by_hand():
    x = [0.25, 0.6]            # a: lo 0.75, hi 0.25; b: lo 0.4, hi 0.6
    y = np.linspace(0, 10, 101)
    small, big = evaluate_mf("trimf", y, (0, 2, 4)), evaluate_mf("trimf", y, (6, 8, 10))

    def centroid(mu):
        return np.sum(mu * y) / np.sum(mu)

    # AND (min) of a=lo and b=hi, weight 0.5: firing 0.5 * min(0.75, 0.6)
    fis = one_output_fis([Rule([1, 2], [1], 0.5, 1)])
    assert fis.evaluate_detailed(x).firing[0] == pytest.approx(0.3)
    # OR (max) with NOT: a is NOT hi (0.75) or b is lo (0.4) -> 0.75
    fis = one_output_fis([Rule([-2, 1], [2], 1.0, 2)])
    assert fis.evaluate_detailed(x).firing[0] == pytest.approx(0.75)
    # don't care is neutral: 1 under AND, 0 under OR
    assert one_output_fis([Rule([0, 2], [1], 1, 1)]).evaluate_detailed(x).firing[0] == pytest.approx(0.6)
    assert one_output_fis([Rule([0, 2], [1], 1, 2)]).evaluate_detailed(x).firing[0] == pytest.approx(0.6)
    # prod / probor
    fis = one_output_fis([Rule([1, 2], [1], 1, 1), Rule([1, 2], [2], 1, 2)], and_method="prod", or_method="probor")
    assert fis.evaluate_detailed(x).firing.tolist() == pytest.approx([0.45, 0.75 + 0.6 - 0.45])
    # two rules, max aggregation of min-clipped sets
    fis = one_output_fis([Rule([1, 0], [1]), Rule([0, 2], [2])])
    expected = centroid(np.maximum(np.minimum(0.75, small), np.minimum(0.6, big)))
    assert fis.evaluate(x)[0] == pytest.approx(expected, abs=1e-12)
    # a NOT consequent implies 1 - mf
    fis = one_output_fis([Rule([1, 0], [-1])])
    assert fis.evaluate(x)[0] == pytest.approx(centroid(np.minimum(0.75, 1 - small)), abs=1e-12)
    # sum aggregation and prod implication
    fis = one_output_fis([Rule([1, 0], [1]), Rule([0, 2], [1])], imp_method="prod", agg_method="sum")
    assert fis.evaluate(x)[0] == pytest.approx(centroid(0.75 * small + 0.6 * small), abs=1e-12)
    # a consequent of 0 leaves that output alone
    two = FIS("t", inputs=fis.inputs, outputs=[fis.outputs[0], Variable("z", (0, 1), [
        MembershipFunction("one", "trimf", (0, 1, 1))])], rules=[Rule([1, 0], [1, 0]), Rule([0, 2], [0, 1])])
    r = two.evaluate(x)
    assert r[0] == pytest.approx(centroid(np.minimum(0.75, small)), abs=1e-12)


def test_sugeno_weighted_average_and_sum():
    inputs = [Variable("a", (0, 1), [MembershipFunction("lo", "trimf", (0, 0, 1)),
                                     MembershipFunction("hi", "trimf", (0, 1, 1))])]
    out = Variable("y", (-5, 5), [MembershipFunction("c", "constant", (2.0,)),
                                  MembershipFunction("l", "linear", (3.0, 1.0))])
    rules = [Rule([1], [1]), Rule([2], [2], 0.5)]
    fis = FIS("s", type="sugeno", imp_method="prod", agg_method="sum", defuzz_method="wtaver",
              inputs=inputs, outputs=[out], rules=rules)
    w1, w2 = 0.8, 0.5 * 0.2
    z1, z2 = 2.0, 3.0 * 0.2 + 1.0
    assert fis.evaluate([0.2])[0] == pytest.approx((w1 * z1 + w2 * z2) / (w1 + w2))
    assert fis.replace(defuzz_method="wtsum").evaluate([0.2])[0] == pytest.approx(w1 * z1 + w2 * z2)
    detail = fis.evaluate_detailed([0.2])
    assert detail.output_details[0].rule_outputs.tolist() == pytest.approx([z1, z2])
    with pytest.raises(FISError, match="'centroid' is for Mamdani systems"):
        fis.replace(defuzz_method="centroid")


def test_inputs_outside_the_range_are_clipped_and_flagged():
    fis = one_output_fis([Rule([1, 0], [1]), Rule([0, 2], [2])])
    result = fis.evaluate([-3.0, 0.5])
    assert result.clipped.tolist() == [True, False]
    assert result.any_clipped
    np.testing.assert_allclose(result, fis.evaluate([0.0, 0.5]), atol=0)
    batch = fis.evaluate([[-3.0, 0.5], [0.5, 0.5], [0.5, 7.0]])
    assert batch.clipped.tolist() == [[True, False], [False, False], [False, True]]
    assert not fis.evaluate([0.5, 0.5]).any_clipped


def test_no_rule_fired_gives_the_range_midpoint_flagged_never_nan():
    fis = one_output_fis([Rule([2, 2], [1])])          # fires only where a > 0 and b > 0
    result = fis.evaluate([0.0, 0.5])
    assert result[0] == 5.0
    assert result.no_rule_fired.tolist() == [True]
    assert result.any_no_rule_fired
    for method in ("centroid", "bisector", "mom", "som", "lom"):
        assert fis.replace(defuzz_method=method).evaluate([0.0, 0.5])[0] == 5.0
    empty = fis.replace(rules=())                       # no rules at all
    assert empty.evaluate([0.3, 0.3])[0] == 5.0
    sugeno = FIS("s", type="sugeno", defuzz_method="wtaver", inputs=fis.inputs,
                 outputs=[Variable("y", (-1, 3), [MembershipFunction("c", "constant", (2,))])],
                 rules=[Rule([2, 2], [1])])
    r = sugeno.evaluate([[0.0, 0.5], [1.0, 1.0]])
    assert r[:, 0].tolist() == [1.0, 2.0]
    assert r.no_rule_fired[:, 0].tolist() == [True, False]
    assert not np.isnan(r).any()


def test_evaluate_takes_one_vector_or_a_batch():
    fis = one_output_fis([Rule([1, 0], [1])])
    assert fis.evaluate([0.1, 0.2]).shape == (1,)
    assert fis.evaluate(np.zeros((5, 2))).shape == (5, 1)
    assert fis.evaluate(np.zeros((0, 2))).shape == (0, 1)
    with pytest.raises(FISError, match="has 2 input"):
        fis.evaluate([0.1])
    with pytest.raises(FISError, match=r"\(N, 2\)"):
        fis.evaluate(np.zeros((3, 3)))
    with pytest.raises(FISError, match="NaN"):
        fis.evaluate([math.nan, 0.0])
    result = fis.evaluate([0.1, 0.2])
    assert type(result * 2) is np.ndarray         # arithmetic gives plain arrays
    assert isinstance(float(result[0]), float)


def test_evaluate_detailed_gives_every_step():
    fis = one_output_fis([Rule([1, 0], [1]), Rule([0, 2], [2], 0.5), Rule([2, 1], [-1], 1, 2)])
    d = fis.evaluate_detailed([0.25, 0.6])
    assert d.firing.shape == (3,)
    assert d.antecedent_grades.shape == (3, 2)
    assert d.antecedent_grades[0].tolist() == pytest.approx([0.75, 1.0])   # don't care under AND -> 1
    assert [g.tolist() for g in d.input_grades] == [pytest.approx([0.75, 0.25]), pytest.approx([0.4, 0.6])]
    out = d.output_details[0]
    assert out.samples.shape == (101,) and out.rule_sets.shape == (3, 101)
    np.testing.assert_allclose(out.aggregate, out.rule_sets.max(axis=0))
    np.testing.assert_allclose(out.rule_sets[1], np.minimum(0.3, evaluate_mf("trimf", out.samples, (6, 8, 10))))
    assert out.value == pytest.approx(np.sum(out.aggregate * out.samples) / np.sum(out.aggregate))
    with pytest.raises(FISError, match="one input vector"):
        fis.evaluate_detailed(np.zeros((2, 2)))


# --------------------------------------------------------------------------- the tipper

def tipper_by_hand(service: float, food: float, n: int = 101) -> float:
    """MATLAB's tipper.fis computed directly from its definition."""
    s = min(max(service, 0.0), 10.0)
    f = min(max(food, 0.0), 10.0)
    gauss = lambda x, c: math.exp(-((x - c) ** 2) / (2 * 1.5 ** 2))  # noqa: E731

    def trap(x, a, b, c, d):
        return max(min((x - a) / (b - a) if b > a else 1.0, 1.0, (d - x) / (d - c) if d > c else 1.0), 0.0) \
            if a <= x <= d else 0.0

    def tri(x, a, b, c):
        return max(min((x - a) / (b - a), (c - x) / (c - b)), 0.0)

    poor, good, excellent = gauss(s, 0), gauss(s, 5), gauss(s, 10)
    rancid, delicious = trap(f, 0, 0, 1, 3), trap(f, 7, 9, 10, 10)
    w = [max(poor, rancid), good, max(excellent, delicious)]          # rules 1 and 3 are OR rules
    num = den = 0.0
    for k in range(n):
        y = 30.0 * k / (n - 1)
        mu = max(min(w[0], tri(y, 0, 5, 10)), min(w[1], tri(y, 10, 15, 20)), min(w[2], tri(y, 20, 25, 30)))
        num += mu * y
        den += mu
    return num / den


def test_tipper_fixture_evaluates_to_what_its_definition_implies():
    fis = read_fis(TIPPER)
    points = [(2, 1), (4, 5), (7, 8), (5, 5), (0, 0), (10, 10), (3.3, 8.8), (12, -4)]
    values = fis.evaluate(points)[:, 0]
    for (s, f), v in zip(points, values):
        assert v == pytest.approx(tipper_by_hand(s, f), abs=1e-10)
    assert values[3] == pytest.approx(15.0, abs=1e-9)                   # symmetric at (5, 5)


def test_tipper_matches_matlabs_published_values():
    # MATLAB's evalfis documentation: evalfis(readfis("tipper"), [2 1; 4 5; 7 8]) = 7.0169 14.4585 20.3414
    values = read_fis(TIPPER).evaluate([[2, 1], [4, 5], [7, 8]])[:, 0]
    assert np.round(values, 4).tolist() == [7.0169, 14.4585, 20.3414]


# --------------------------------------------------------------------------- defuzzifiers vs scikit-fuzzy

@settings(max_examples=150, deadline=None)
@given(data=st.data())
def test_defuzzifiers_agree_with_skfuzzy_where_defined_alike(data):
    n = data.draw(st.integers(2, 60))
    lo = data.draw(st.floats(0, 50))                    # a non-negative universe: som/lom coincide
    x = np.linspace(lo, lo + data.draw(st.floats(1, 100)), n)
    levels = data.draw(st.lists(st.sampled_from([0.0, 0.25, 0.5, 0.8, 1.0]), min_size=n, max_size=n))
    mf = np.array(levels)
    if not mf.any():
        mf[data.draw(st.integers(0, n - 1))] = 0.5
    for method in ("mom", "som", "lom"):
        assert defuzz(x, mf, method) == pytest.approx(skfuzzy.defuzz(x, mf, method), abs=1e-12)
    # centroid and bisector differ by design (see below) but agree as the sampling is refined
    # for a shape that is piecewise linear between the samples.


def test_som_and_lom_differ_from_skfuzzy_by_design():
    # MATLAB picks the maximizing x of smallest / largest MAGNITUDE; scikit-fuzzy the smallest /
    # largest x. The example is the one MATLAB Answers reports (som 0, lom -0.5, mom 0).
    x = np.array([-1, -0.5, 0, 0.5, 1])
    mf = np.array([0.1, 0.8, 0.8, 0.8, 0.1])
    assert [defuzz(x, mf, m) for m in ("som", "lom", "mom")] == [0.0, -0.5, 0.0]
    assert [skfuzzy.defuzz(x, mf, m) for m in ("som", "lom", "mom")] == [-0.5, 0.5, 0.0]


def test_centroid_and_bisector_differ_from_skfuzzy_by_design():
    # Ours: MATLAB's discrete sums over the samples. scikit-fuzzy: the exact area of the
    # piecewise-linear set through the samples.
    x = np.array([0.0, 1.0, 2.0])
    mf = np.array([1.0, 1.0, 0.0])
    assert defuzz(x, mf, "centroid") == 0.5                               # (0*1 + 1*1) / 2
    assert skfuzzy.defuzz(x, mf, "centroid") == pytest.approx(7 / 9)      # (0.5*1 + (4/3)*0.5) / 1.5
    assert defuzz(x, mf, "bisector") == 0.0                               # running sum 1 >= 2/2 at x=0
    assert skfuzzy.defuzz(x, mf, "bisector") == pytest.approx(0.75)       # area 1.5 split at 0.75
    # Both converge to the continuous value as the universe is refined (trimf [0 2 10]: centroid 4).
    fine = np.linspace(0, 10, 20001)
    tri = evaluate_mf("trimf", fine, (0, 2, 10))
    assert defuzz(fine, tri, "centroid") == pytest.approx(4.0, abs=1e-3)
    assert skfuzzy.defuzz(fine, tri, "centroid") == pytest.approx(4.0, abs=1e-3)
    half = 10 - math.sqrt(40)                                             # area to the right = 2.5 of 5
    assert defuzz(fine, tri, "bisector") == pytest.approx(half, abs=1e-3)
    assert skfuzzy.defuzz(fine, tri, "bisector") == pytest.approx(half, abs=1e-3)


def test_defuzz_refuses_an_empty_set():
    with pytest.raises(ValueError, match="zero everywhere"):
        defuzz([0, 1], [0, 0], "centroid")


# --------------------------------------------------------------------------- validation

@pytest.mark.parametrize("change, message", [
    (dict(type="tsk"), "type 'tsk' is unknown"),
    (dict(and_method="max"), "AndMethod 'max' is not supported"),
    (dict(agg_method="avg"), "AggMethod 'avg'"),
    (dict(defuzz_method="wtaver"), "'wtaver' is for Sugeno systems"),
    (dict(num_samples=1), "num_samples must be"),
    (dict(inputs=()), "has no inputs"),
    (dict(rules=(Rule([3, 0], [1]),)), r"rule 1 names MF 3 of input 1 'a', which has 2 MF\(s\)"),
    (dict(rules=(Rule([0, 0], [1]),)), "rule 1 has no antecedent"),
    (dict(rules=(Rule([1, 0], [0]),)), "rule 1 has no consequent"),
    (dict(rules=(Rule([1], [1]),)), "rule 1 has 1 antecedent entries but the FIS has 2 input"),
    (dict(rules=(Rule([1, 0], [1], 1.5),)), r"weight 1.5; a rule weight is in \[0, 1\]"),
    (dict(rules=(Rule([1, 0], [1], 1, 3),)), "connection 3; use 1 for AND or 2 for OR"),
])
def test_invalid_systems_raise_fiserror_saying_what_to_fix(change, message):
    base = one_output_fis([Rule([1, 0], [1])])
    with pytest.raises(FISError, match=message):
        base.replace(**change)


def test_inverted_range_is_refused():
    with pytest.raises(FISError, match=r"inverted range \[10 0\].*write it as \[0 10\]") as info:
        FIS("t", inputs=[Variable("x", (10, 0))], outputs=[Variable("y", (0, 1))])
    assert info.value.where == ("input", 0, "range")
    with pytest.raises(FISError, match="not a whole number"):
        Rule([1.5], [1])
