"""Membership functions: MATLAB's definitions and parameter orders, checked against scikit-fuzzy."""
import math

import numpy as np
import pytest
import skfuzzy
from hypothesis import given, settings
from hypothesis import strategies as st

from labpanel.engines import fuzzy
from labpanel.engines.fuzzy import FIS, FISError, MembershipFunction, Rule, Variable
from labpanel.engines.fuzzy.mf import MF_PARAMS
from labpanel.engines.fuzzy.skfuzzy_ref import skfuzzy_mf
from fuzzy_strategies import mf_params

X = np.linspace(-12.0, 12.0, 2401)


def _skfuzzy_accepts(mf_type, p):
    """Where scikit-fuzzy's own preconditions hold (it asserts or divides by zero otherwise)."""
    if mf_type == "gauss2mf":
        return p[1] <= p[3]
    if mf_type in ("smf", "zmf"):
        return p[0] < p[1]
    if mf_type == "pimf":
        return p[0] < p[1] <= p[2] < p[3]
    return True


@pytest.mark.parametrize("mf_type", sorted(MF_PARAMS))
@settings(max_examples=60, deadline=None)
@given(data=st.data())
def test_every_mf_type_equals_skfuzzy(mf_type, data):
    p = data.draw(mf_params(mf_type, -10.0, 10.0))
    if not _skfuzzy_accepts(mf_type, p):
        if mf_type == "gauss2mf":
            p = (p[2], p[3], p[0], p[1]) if p[3] < p[1] else p
        else:
            p = tuple(np.sort(p) + np.arange(len(p)) * 1e-3)
    with np.errstate(all="ignore"):
        ours = getattr(fuzzy, mf_type)(X, p)
        theirs = skfuzzy_mf(mf_type, X, p)
    np.testing.assert_allclose(ours, _bounded(theirs), rtol=0, atol=1e-12)
    # Also at the parameters themselves, where the piecewise definitions switch.
    at = np.array(sorted(set(p)))
    with np.errstate(all="ignore"):
        mine = getattr(fuzzy, mf_type)(at, p)
        np.testing.assert_allclose(mine, _bounded(skfuzzy_mf(mf_type, at, p)), rtol=0, atol=1e-12)
    assert np.all((0.0 <= ours) & (ours <= 1.0)) and np.all((0.0 <= mine) & (mine <= 1.0))


def _bounded(theirs: np.ndarray) -> np.ndarray:
    """scikit-fuzzy's smf/zmf/pimf return 2 where (a+b)/2 rounds onto b (a and b an ulp apart); a
    membership grade is at most 1, as MATLAB's and ours are, so that rounding artefact is clipped."""
    return np.minimum(theirs, 1.0)


def test_skfuzzy_pimf_rounding_artefact_is_pinned():
    p = (-15.999999999999995, -15.999999999999993, -3.999999999999993, 8.000000000000007)
    at = np.array(sorted(set(p)))
    assert skfuzzy_mf("pimf", at, p).max() == 2.0  # theirs: a rounding artefact
    assert fuzzy.pimf(at, p).max() == 1.0  # ours: a grade


def test_parameter_mapping_to_skfuzzy_is_pinned():
    x = np.linspace(-5, 5, 11)
    # gaussmf: MATLAB [sigma c], scikit-fuzzy (mean, sigma).
    np.testing.assert_allclose(fuzzy.gaussmf(x, [2.0, 1.0]), skfuzzy.gaussmf(x, 1.0, 2.0), rtol=0, atol=1e-14)
    assert not np.allclose(fuzzy.gaussmf(x, [2.0, 1.0]), skfuzzy.gaussmf(x, 2.0, 1.0))
    # sigmf: MATLAB [a c] (slope, centre), scikit-fuzzy (b=centre, c=slope).
    np.testing.assert_allclose(fuzzy.sigmf(x, [3.0, 1.0]), skfuzzy.sigmf(x, 1.0, 3.0), rtol=0, atol=1e-14)
    assert fuzzy.sigmf(1.0, [3.0, 1.0]) == 0.5
    # psigmf / dsigmf: MATLAB [a1 c1 a2 c2], scikit-fuzzy (b1, c1, b2, c2) = (c1, a1, c2, a2).
    np.testing.assert_allclose(fuzzy.psigmf(x, [2.0, -1.0, -2.0, 1.0]), skfuzzy.psigmf(x, -1.0, 2.0, 1.0, -2.0), rtol=0, atol=1e-14)
    # gauss2mf: MATLAB [sig1 c1 sig2 c2], scikit-fuzzy (mean1, sigma1, mean2, sigma2).
    np.testing.assert_allclose(fuzzy.gauss2mf(x, [1.0, -1.0, 2.0, 1.0]), skfuzzy.gauss2mf(x, -1.0, 1.0, 1.0, 2.0), rtol=0, atol=1e-14)
    # trimf, trapmf, gbellmf, smf, zmf, pimf: same order.
    np.testing.assert_allclose(fuzzy.gbellmf(x, [2.0, 3.0, 1.0]), skfuzzy.gbellmf(x, 2.0, 3.0, 1.0), rtol=0, atol=1e-14)


def test_dsigmf_is_the_absolute_difference_as_in_matlab():
    # MATLAB: |f1 - f2|; scikit-fuzzy: f1 - f2, negative where the second sigmoid is larger.
    x = np.linspace(-10, 10, 201)
    p = [5.0, 2.0, 5.0, 7.0]                      # f1 rises before f2: f1 - f2 >= 0
    q = [5.0, 7.0, 5.0, 2.0]                      # swapped: f1 - f2 <= 0
    np.testing.assert_allclose(fuzzy.dsigmf(x, q), fuzzy.dsigmf(x, p), atol=1e-15)
    swapped = skfuzzy.dsigmf(x, 7.0, 5.0, 2.0, 5.0)
    assert swapped.min() < -0.9
    np.testing.assert_allclose(fuzzy.dsigmf(x, q), np.abs(swapped), atol=1e-15)


def test_matlab_definitions_at_known_points():
    # Values worked out by hand from MATLAB's documented formulas.
    assert fuzzy.trimf([0, 2.5, 5, 7.5, 10, 11], [0, 5, 10]).tolist() == [0, 0.5, 1, 0.5, 0, 0]
    assert fuzzy.trimf([0, 0.5, 1], [0, 0, 1]).tolist() == [1, 0.5, 0]          # a == b: left shoulder
    assert fuzzy.trimf([3, 4], [3, 3, 3]).tolist() == [1, 0]                      # a == b == c: a spike
    assert fuzzy.trapmf([0, 1, 2, 5, 8, 9, 10], [1, 3, 7, 9]).tolist() == [0, 0, 0.5, 1, 0.5, 0, 0]
    assert fuzzy.trapmf([0, 1, 2], [1, 1, 1, 1]).tolist() == [0, 1, 0]
    assert fuzzy.gaussmf(3.0, [2.0, 1.0]) == pytest.approx(math.exp(-0.5))
    assert fuzzy.gbellmf(3.0, [2.0, 4.0, 1.0]) == pytest.approx(0.5)              # |x - c| = a
    assert fuzzy.gbellmf(1.0, [2.0, 0.0, 1.0]) == 0.5                              # b = 0 at x = c
    assert fuzzy.smf([1, 2, 3], [1, 3]).tolist() == [0, 0.5, 1]
    assert fuzzy.smf([1.9, 2.0, 2.1], [3, 1]).tolist() == [0, 1, 1]                # a >= b: a step at (a+b)/2
    assert fuzzy.zmf([1, 2, 3], [1, 3]).tolist() == [1, 0.5, 0]
    assert fuzzy.zmf([1.9, 2.0, 2.1], [3, 1]).tolist() == [1, 1, 0]
    assert fuzzy.smf(1.5, [1, 3]) == pytest.approx(2 * 0.25 ** 2)
    assert fuzzy.pimf([0, 1, 2, 5, 8, 9, 10], [0, 2, 8, 10]).tolist() == [0, 0.5, 1, 1, 1, 0.5, 0]
    # gauss2mf with c1 > c2: the product of the two tails, below 1 between them (MATLAB allows it).
    mid = fuzzy.gauss2mf(0.0, [1.0, 1.0, 1.0, -1.0])
    assert mid == pytest.approx(math.exp(-0.5) ** 2)
    assert fuzzy.sigmf(2.0, [1.0, 0.0]) == pytest.approx(1 / (1 + math.exp(-2)))


def test_shapes_follow_the_input():
    assert isinstance(fuzzy.trimf(0.5, [0, 1, 2]), float)
    assert fuzzy.trimf(np.zeros((2, 3)), [0, 1, 2]).shape == (2, 3)
    with pytest.raises(ValueError, match="unknown membership function type"):
        fuzzy.evaluate_mf("tri", 0.0, [0, 1, 2])
    with pytest.raises(ValueError, match="takes 3 parameters"):
        fuzzy.trimf(0.0, [0, 1])


def _system_with(mf: MembershipFunction) -> FIS:
    return FIS("t", inputs=[Variable("x", (0, 10), [mf])], outputs=[Variable("y", (0, 1), [
        MembershipFunction("lo", "trimf", (0, 0, 1))])], rules=[Rule([1], [1])])


@pytest.mark.parametrize("mf, message", [
    (MembershipFunction("a", "triangle", (0, 1, 2)), "unknown membership function type 'triangle'"),
    (MembershipFunction("a", "trimf", (0, 1)), "trimf takes 3 parameters"),
    (MembershipFunction("a", "trimf", (5, 3, 7)), r"trimf needs a <= b <= c, got \[5 3 7\] \(a > b\)"),
    (MembershipFunction("a", "trimf", (1, 3, 2)), r"\(b > c\)"),
    (MembershipFunction("a", "trapmf", (0, 1, 3, 2)), r"trapmf needs a <= b <= c <= d.*\(c > d\)"),
    (MembershipFunction("a", "gaussmf", (0, 1)), "non-zero width sigma"),
    (MembershipFunction("a", "gbellmf", (0, 1, 1)), "non-zero width a"),
    (MembershipFunction("a", "gauss2mf", (1, 0, 0, 1)), "non-zero widths"),
    (MembershipFunction("a", "trimf", (0, float("nan"), 1)), "finite"),
    (MembershipFunction("a", "constant", (1,)), "Sugeno output type"),
])
def test_invalid_mfs_are_refused_at_construction(mf, message):
    with pytest.raises(FISError, match=message) as info:
        _system_with(mf)
    assert "MF1 'a' of input 1 'x'" in str(info.value)
    assert info.value.where == ("input", 0, "mf", 0)
