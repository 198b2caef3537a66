"""`.fis` files as MATLAB writes and reads them: padded parameter lists, arithmetic in numbers, a
section or MF given twice, a Sugeno output with the range [0 0]; odd ones read with a warning."""
import math
import warnings
from pathlib import Path

import numpy as np
import pytest

from labpanel.engines.fuzzy import FIS, FISError, FISWarning, MembershipFunction, Rule, Variable, parse_fis_text, read_fis
from labpanel.engines.fuzzy.numbers import parse_numbers

DATA = Path(__file__).with_name("data")


def _read_quietly(path):
    with warnings.catch_warnings():
        warnings.simplefilter("error", FISWarning)  # any warning fails: these files are not odd
        return read_fis(path)


def test_zero_padded_parameters_read_as_matlab_reads_them():
    padded, plain = _read_quietly(DATA / "tipper_matlab_padded.fis"), read_fis(DATA / "tipper.fis")
    assert padded == plain
    grid = np.stack(np.meshgrid(np.linspace(0, 10, 11), np.linspace(0, 10, 11)), -1).reshape(-1, 2)
    np.testing.assert_array_equal(padded.evaluate(grid), plain.evaluate(grid))


def test_arithmetic_and_pi_in_numbers():
    fis = _read_quietly(DATA / "angle_expressions.fis")
    assert fis.inputs[0].range == (-math.pi / 4, math.pi / 4)
    assert fis.inputs[0].mfs[0] == MembershipFunction("left", "zmf", (-math.pi / 8, math.pi / 8))
    assert fis.outputs[0].range == (-4.0, 4.0)
    assert fis.outputs[0].mfs[0].params == (2.0, 4.0, -4.0)  # gbellmf [2 4 -4 0]: a b c, the 0 is padding
    built = FIS("angle", inputs=[Variable("theta", (-math.pi / 4, math.pi / 4),
                                          [MembershipFunction("left", "zmf", (-math.pi / 8, math.pi / 8)),
                                           MembershipFunction("right", "smf", (-math.pi / 8, math.pi / 8))])],
                outputs=[Variable("torque", (-4, 4), [MembershipFunction("push", "gbellmf", (2, 4, -4)),
                                                      MembershipFunction("pull", "gbellmf", (2, 4, 4))])],
                rules=[Rule([1], [2]), Rule([2], [1])])
    x = np.linspace(-1, 1, 41)[:, None]
    np.testing.assert_array_equal(fis.evaluate(x), built.evaluate(x))


def test_a_section_or_mf_given_twice_uses_the_later_one_with_a_warning_and_sugeno_range_zero_is_read():
    with pytest.warns(FISWarning) as caught:
        fis = read_fis(DATA / "sugeno_zero_range_twice.fis")
    said = [str(w.message) for w in caught]
    assert any("line 21: section [Input1] appears twice (first on line 14)" in m for m in said)
    assert any("line 34: MF2 is defined twice (first on line 33)" in m for m in said)
    assert fis.inputs[0].mfs[0].params == (0.0, 0.0, 1.0)  # the second [Input1]
    assert fis.outputs[0].range == (0.0, 0.0) and fis.outputs[0].mfs[1].params == (2.0, 0.5)
    # Sugeno: z1 = 1, z2 = 2x + 0.5, weighted by the grades (1 - x) and x
    for x in (0.0, 0.25, 0.5, 1.0):
        expected = ((1 - x) * 1.0 + x * (2 * x + 0.5)) / 1.0
        assert fis.evaluate([x])[0] == pytest.approx(expected, abs=1e-15)


def test_extra_non_zero_parameters_are_ignored_with_a_warning():
    text = (DATA / "tipper.fis").read_text().replace("'gaussmf',[1.5 5]", "'gaussmf',[1.5 5 2]")
    with pytest.warns(FISWarning, match=r"line 19: MF2 \(gaussmf\) takes 2 parameter\(s\) but has 3; the extra 2"):
        fis = parse_fis_text(text)
    assert fis == read_fis(DATA / "tipper.fis")


@pytest.mark.parametrize("old, new, message", [
    ("Range=[0 10]", "Range=[0 10/0]", "division by zero"),
    ("Range=[0 10]", "Range=[0 exp(1)]", "'exp' is not a number"),
    ("Range=[0 10]", "Range=[0 (10]", r"'\(' is not closed"),
    ("Range=[0 10]", "Range=[0 10^999]", "too large"),
    ("'trimf',[0 5 10]", "'trimf',[0 5]", r"trimf takes 3 parameters \[a b c\], got 2"),
    ("Range=[0 30]", "Range=[30 30]", "inverted range|upper limit larger"),  # a Mamdani output needs a span
])
def test_what_is_truly_broken_is_still_refused_with_its_line(old, new, message):
    text = (DATA / "tipper.fis").read_text().replace(old, new, 1)
    with pytest.raises(FISError, match=message) as info:
        parse_fis_text(text, source="bad.fis")
    assert info.value.line is not None


@pytest.mark.parametrize("text, values", [
    ("-pi/4 pi/4", (-math.pi / 4, math.pi / 4)),
    ("1 -2", (1.0, -2.0)),
    ("1 - 2", (-1.0,)),
    ("1 +2", (1.0, 2.0)),
    ("-2^2", (-4.0,)),
    ("2^-1 3*(1+1)", (0.5, 6.0)),
    ("1,2;3", (1.0, 2.0, 3.0)),
    ("1e-3 -1E+2 .5 5.", (1e-3, -100.0, 0.5, 5.0)),
    ("0.1", (0.1,)),
])
def test_numbers_follow_matlabs_rules(text, values):
    assert parse_numbers(text) == values
