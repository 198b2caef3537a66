"""Whole Mamdani systems agree with scikit-fuzzy's control API within 1 % of the output range.

scikit-fuzzy interpolates antecedent grades on each input's universe, inserts the cut points into
the output universe and integrates the piecewise-linear set; MATLAB (and we) take the grades
exactly and sum over the output samples. The two agree closely, not exactly: these tests bound
the difference (the exact differences of the defuzzifiers are pinned in test_fuzzy_inference).
"""
import numpy as np
import pytest
from hypothesis import HealthCheck, assume, event, given, settings
from hypothesis import strategies as st

from labpanel.engines.fuzzy import read_fis, speed_controller, fuzzy_pid
from labpanel.engines.fuzzy.skfuzzy_ref import skfuzzy_evaluate, to_skfuzzy
from fuzzy_strategies import input_batches, systems
from test_fuzzy_inference import TIPPER

# scikit-fuzzy 0.5 calls np.maximum with three positional arguments, which numpy deprecates.
pytestmark = pytest.mark.filterwarnings("ignore::DeprecationWarning:skfuzzy")


@pytest.mark.slow
@settings(max_examples=80, deadline=None, suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])
@given(data=st.data())
def test_random_mamdani_systems_agree_with_skfuzzy(data):
    fis = data.draw(systems(kind="mamdani", gentle=True, allow_not_consequent=False, max_rules=6,
                            methods={"imp": "min", "agg": "max", "defuzz": "centroid", "samples": 101}))
    X = data.draw(input_batches(fis, n=3))
    ours = fis.evaluate(X)
    # Only outputs whose set is clearly non-empty: a faint firing (a grade of 1e-6) may exist in
    # one system and not in the other, where antecedent grades are interpolated, and scikit-fuzzy
    # divides a set's moment by max(area, eps), which flattens sets of tiny area towards 0.
    # MATLAB's dsigmf is |sigmf(a1, c1) - sigmf(a2, c2)|, scikit-fuzzy's the signed difference: where the
    # difference goes negative the two libraries define different sets, so such systems are not compared.
    assume(not any(_signed_dsigmf_goes_negative(mf, var.range) for var in fis.inputs + fis.outputs for mf in var.mfs))
    details = [fis.evaluate_detailed(row).output_details for row in X]
    peaks = np.array([[d.aggregate.max() for d in row] for row in details])
    clear = peaks >= 0.05
    assume(clear.any())
    system = to_skfuzzy(fis)
    for row, y, peak in zip(X, ours, clear):
        if not peak.any():
            continue
        theirs = skfuzzy_evaluate(system, fis, row)
        for m, var in enumerate(fis.outputs):
            if peak[m]:
                event("compared an output")
                span = var.range[1] - var.range[0]
                assert abs(y[m] - theirs[m]) <= 0.01 * span, (row, m, y[m], theirs[m])


def _signed_dsigmf_goes_negative(mf, universe) -> bool:
    if mf.type != "dsigmf":
        return False
    a1, c1, a2, c2 = mf.params
    x = np.linspace(universe[0], universe[1], 1001)
    return bool(np.min(1 / (1 + np.exp(-a1 * (x - c1))) - 1 / (1 + np.exp(-a2 * (x - c2)))) < -1e-9)


@pytest.mark.slow
@pytest.mark.parametrize("build", [speed_controller, fuzzy_pid, lambda: read_fis(TIPPER)])
def test_builtin_systems_agree_with_skfuzzy(build):
    fis = build()
    system = to_skfuzzy(fis)
    rng = np.random.default_rng(7)
    lo = np.array([v.range[0] for v in fis.inputs])
    hi = np.array([v.range[1] for v in fis.inputs])
    X = np.vstack([rng.uniform(lo, hi, (12, fis.n_inputs)), lo, hi, (lo + hi) / 2])
    ours = fis.evaluate(X)
    for row, y in zip(X, ours):
        theirs = skfuzzy_evaluate(system, fis, row)
        for m, var in enumerate(fis.outputs):
            assert abs(y[m] - theirs[m]) <= 0.01 * (var.range[1] - var.range[0]), (row, m, y[m], theirs[m])


def test_skfuzzy_bridge_refuses_what_skfuzzy_cannot_model():
    with pytest.raises(ValueError, match="min implication and max"):
        to_skfuzzy(speed_controller().replace(agg_method="sum"))


def test_skfuzzy_control_refines_the_output_universe_at_cut_points():
    # One rule clipping trimf [0 2 10] at 0.35 on 11 output samples. scikit-fuzzy adds the points
    # where the set crosses the cut (y = 0.7 and y = 7.2) to the universe before integrating.
    import skfuzzy

    from labpanel.engines.fuzzy import FIS, MembershipFunction, Rule, Variable, defuzz, evaluate_mf

    fis = FIS("cut", inputs=[Variable("x", (0, 1), [MembershipFunction("up", "trimf", (0, 1, 1))])],
              outputs=[Variable("y", (0, 10), [MembershipFunction("tri", "trimf", (0, 2, 10))])],
              rules=[Rule([1], [1])], num_samples=11)
    samples = np.linspace(0, 10, 11)
    ours = np.minimum(0.35, evaluate_mf("trimf", samples, (0, 2, 10)))
    assert fis.evaluate([0.35])[0] == pytest.approx(defuzz(samples, ours, "centroid"), abs=1e-12)
    refined = np.union1d(samples, [0.7, 7.2])
    theirs_set = np.minimum(0.35, evaluate_mf("trimf", refined, (0, 2, 10)))
    control = skfuzzy_evaluate(to_skfuzzy(fis), fis, [0.35])[0]
    assert control == pytest.approx(skfuzzy.defuzz(refined, theirs_set, "centroid"), abs=1e-9)
    assert control != pytest.approx(skfuzzy.defuzz(samples, ours, "centroid"), abs=1e-3)   # the refinement matters
    assert abs(control - fis.evaluate([0.35])[0]) < 0.01 * 10                              # and stays within 1 %
