"""MATLAB .fis files: exact round trip, MATLAB's layout, and line-numbered errors."""
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from labpanel.engines.fuzzy import FIS, FISError, MembershipFunction, Rule, Variable, format_fis, parse_fis_text, read_fis, write_fis
from fuzzy_strategies import systems

DATA = Path(__file__).with_name("data")
TIPPER = DATA / "tipper.fis"


@pytest.mark.slow
@settings(max_examples=150, deadline=None)
@given(fis=systems())
def test_round_trip_is_exact(fis):
    fis = fis.replace(num_samples=101)     # an evaluation option, not stored in the file (as in MATLAB)
    text = format_fis(fis)
    back = parse_fis_text(text)
    assert back == fis
    assert format_fis(back) == text


@settings(max_examples=60, deadline=None)
@given(value=st.floats(allow_nan=False, allow_infinity=False, width=64))
def test_any_number_survives_the_file(value):
    fis = FIS("n", inputs=[Variable("x", (min(value, 0.0) - 1, max(value, 0.0) + 1),
                                    [MembershipFunction("g", "gaussmf", (1.0, value))])],
              outputs=[Variable("y", (0, 1), [MembershipFunction("a", "trimf", (0, 0, 1))])],
              rules=[Rule([1], [1], 0.3)])
    assert parse_fis_text(format_fis(fis)).inputs[0].mfs[0].params[1] == value


def test_the_tipper_reads_and_writes_back_in_matlabs_own_layout(tmp_path):
    fis = read_fis(TIPPER)
    assert fis.name == "tipper" and fis.type == "mamdani"
    assert [v.name for v in fis.inputs] == ["service", "food"] and fis.outputs[0].range == (0.0, 30.0)
    assert fis.inputs[0].mfs[1] == MembershipFunction("good", "gaussmf", (1.5, 5.0))
    assert fis.rules[1] == Rule((2, 0), (2,), 1.0, 1)
    assert fis.rules[0].connection == 2
    # MATLAB's tipper.fis, byte for byte, is what we write for it
    out = tmp_path / "tipper.fis"
    write_fis(fis, out)
    assert out.read_text() == TIPPER.read_text()


def test_write_is_atomic(tmp_path, monkeypatch):
    target = tmp_path / "sys.fis"
    target.write_text("old contents\n")
    write_fis(read_fis(TIPPER), target)
    assert read_fis(target) == read_fis(TIPPER)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["sys.fis"]    # no temporary left behind
    with pytest.raises(FISError, match="does not exist"):
        write_fis(read_fis(TIPPER), tmp_path / "missing" / "x.fis")
    # a failure at the last step leaves the old file whole and no temporary behind
    before = target.read_text()
    from labpanel.engines import datafiles

    def refuse(src, dst):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(datafiles.os, "replace", refuse)
    with pytest.raises(FISError, match="No space left"):
        write_fis(read_fis(TIPPER).replace(name="other"), target)
    assert target.read_text() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["sys.fis"]


def test_old_files_without_counts_and_windows_line_endings():
    text = TIPPER.read_text()
    old = "\n".join(line for line in text.splitlines()
                    if not line.startswith(("Version", "NumInputs", "NumOutputs", "NumRules", "NumMFs")))
    assert parse_fis_text(old) == read_fis(TIPPER)
    assert parse_fis_text(text.replace("\n", "\r\n")) == read_fis(TIPPER)
    assert parse_fis_text(text.replace("\n", "\r")) == read_fis(TIPPER)
    # comments, blank lines and extra spaces as hand-edited files have them
    messy = text.replace("[Rules]\n", "[Rules]\n% the rules\n\n").replace("[0 10]", "[0   10]").replace(
        "1 1, 1 (1) : 2", "1  1 ,  1  ( 1 )  :  2")
    assert parse_fis_text(messy) == read_fis(TIPPER)


def test_reads_latin1_files_saved_on_windows(tmp_path):
    path = tmp_path / "w.fis"
    path.write_bytes(TIPPER.read_bytes().replace(b"'tipper'", "'pourboire à'".encode("latin-1")))
    assert read_fis(path).name == "pourboire à"


def test_sugeno_file():
    text = """[System]
Name='sug'
Type='sugeno'
Version=2.0
NumInputs=2
NumOutputs=1
NumRules=2
AndMethod='prod'
OrMethod='probor'
ImpMethod='prod'
AggMethod='sum'
DefuzzMethod='wtaver'

[Input1]
Name='a'
Range=[0 1]
NumMFs=1
MF1='lo':'trimf',[0 0 1]

[Input2]
Name='b'
Range=[-1 1]
NumMFs=1
MF1='any':'gaussmf',[0.5 0]

[Output1]
Name='z'
Range=[-10 10]
NumMFs=2
MF1='k':'constant',[3]
MF2='lin':'linear',[1 -2 0.5]

[Rules]
1 1, 1 (1) : 1
-1 0, 2 (0.25) : 1
"""
    fis = parse_fis_text(text)
    assert fis.outputs[0].mfs[1].params == (1.0, -2.0, 0.5)
    assert format_fis(fis) == text
    x = [0.2, 0.4]
    w1 = 0.8 * np.exp(-0.4 ** 2 / (2 * 0.25))
    w2 = 0.25 * 0.2
    z2 = 0.2 - 2 * 0.4 + 0.5
    assert fis.evaluate(x)[0] == pytest.approx((w1 * 3 + w2 * z2) / (w1 + w2))


def _broken(old: str, new: str) -> str:
    text = TIPPER.read_text()
    assert old in text
    return text.replace(old, new, 1)


def _line_of(text: str, fragment: str) -> int:
    """The line holding ``fragment`` (its last occurrence when written 'last:fragment')."""
    last = fragment.startswith("last:")
    fragment = fragment.removeprefix("last:")
    lines = [n for n, line in enumerate(text.splitlines(), start=1) if fragment in line]
    return lines[-1] if last else lines[0]


@pytest.mark.parametrize("old, new, fragment, message", [
    ("'trapmf',[0 0 1 3]", "'trapezoid',[0 0 1 3]", "trapezoid", "unknown membership function type 'trapezoid'"),
    ("'gaussmf',[1.5 5]", "'gaussmf',[1.5]", "[1.5]", r"gaussmf takes 2 parameters \[sigma c\], got 1"),
    ("'trimf',[10 15 20]", "'trimf',[15 10 20]", "[15 10 20]", r"trimf needs a <= b <= c, got \[15 10 20\] \(a > b\)"),
    ("3 2, 3 (1) : 2", "3 4, 3 (1) : 2", "3 4, 3", r"rule 3 names MF 4 of input 2 'food', which has 2 MF\(s\)"),
    ("Range=[0 30]", "Range=[30 0]", "Range=[30 0]", r"output 1 'tip' has an inverted range \[30 0\]"),
    ("[1.5 10]", "[1.5 1O]", "1O]", "'1O' is not a number"),
    ("Range=[0 10]", "Range=[0 ten]", "ten", "'ten' is not a number"),
    ("(1) : 1", "(x) : 1", "(x)", "rule weight: 'x' is not a number"),
    ("(1) : 1", "(2) : 1", "(2) : 1", r"weight 2; a rule weight is in \[0, 1\]"),
    ("2 0, 2 (1) : 1", "2 0 1, 2 (1) : 1", "2 0 1, 2", "has 3 antecedent entries but the FIS has 2 input"),
    ("2 0, 2 (1) : 1", "2 0 2 (1) : 1", "2 0 2 (1)", "should look like"),
    ("MF2='delicious'", "MF3='delicious'", "MF3='delicious'", "MF3 is beyond NumMFs=2"),
    ("NumMFs=3\nMF1='poor'", "NumMFs=4\nMF1='poor'", "NumMFs=4", "has no MF4= line"),
    ("NumInputs=2", "NumInputs=3", "NumInputs=3", r"the section \[Input3\] is missing"),
    ("NumRules=3", "NumRules=4", "NumRules=4", "NumRules=4 but"),
    ("AndMethod='min'", "AndMethod='minimum'", "AndMethod", "AndMethod 'minimum' is not supported"),
    ("DefuzzMethod='centroid'", "DefuzzMethod='wtaver'", "DefuzzMethod", "'wtaver' is for Sugeno"),
    ("[Output1]", "[Outputs1]", "[Outputs1]", "unknown section"),
    ("[Input2]", "[Input1]", "NumInputs=2", r"the section \[Input2\] is missing"),
    ("Name='service'\n", "", "[Input1]", r"\[Input1\] has no Name= line"),
    ("MF1='poor':'gaussmf',[1.5 0]", "MF1='poor' 'gaussmf' [1.5 0]", "MF1='poor'", "should look like MF1="),
    ("Name='food'", "Name='food", "Name='food", "unbalanced quotes"),
])
@pytest.mark.filterwarnings("ignore::labpanel.engines.fuzzy.FISWarning")
def test_malformed_files_name_the_line(old, new, fragment, message):
    text = _broken(old, new)
    with pytest.raises(FISError, match=message) as info:
        parse_fis_text(text, source="bad.fis")
    line = _line_of(text, fragment)
    assert info.value.line == line
    assert str(info.value).startswith(f"bad.fis, line {line}: ")


def test_missing_sections():
    text = TIPPER.read_text()
    with pytest.raises(FISError, match=r"no \[System\] section") as info:
        parse_fis_text(text[text.index("[Input1]"):])
    assert info.value.line is not None
    no_rules = text.split("[Rules]")[0]
    with pytest.raises(FISError, match=r"no \[Rules\] section") as info:
        parse_fis_text(no_rules)
    assert info.value.line == len(no_rules.splitlines())
    with pytest.raises(FISError, match=r"line 1: text before the first section"):
        parse_fis_text("Name='x'\n" + text)
    with pytest.raises(FISError, match="no .System. section"):
        parse_fis_text("")


def test_read_errors_say_what_to_do(tmp_path):
    with pytest.raises(FISError, match="no such file; check the path"):
        read_fis(tmp_path / "nope.fis")
    with pytest.raises(FISError, match="is a folder"):
        read_fis(tmp_path)
    binary = tmp_path / "b.fis"
    binary.write_bytes(b"\x00\x01\x02")
    with pytest.raises(FISError, match="binary file"):
        read_fis(binary)
    bad = tmp_path / "bad.fis"
    bad.write_text(_broken("Range=[0 30]", "Range=[30 0]"))
    line = _line_of(bad.read_text(), "Range=[30 0]")
    with pytest.raises(FISError, match=rf"{bad}, line {line}: output 1 'tip' has an inverted range"):
        read_fis(bad)
