"""The built-in speed controller and fuzzy-PID scheduler, their committed .fis files, and automf."""
from importlib import resources

import numpy as np
import pytest

from labpanel.engines.fuzzy import FISError, automf, format_fis, fuzzy_pid, load_builtin, read_fis, speed_controller
from labpanel.engines.fuzzy.builtin import BUILDERS, builtin_path, write_builtins

NAMES7 = ["NB", "NM", "NS", "ZE", "PS", "PM", "PB"]
PID = ["NB", "NM", "NS", "ZO", "PS", "PM", "PB"]

# The rule tables as the issue gives them (rows e, columns de, both NB..PB).
DKP = """NB: PB PB PM PM PS ZO ZO | NM: PB PB PM PS PS ZO NS | NS: PM PM PM PS ZO NS NS |
ZO: PM PM PS ZO NS NM NM | PS: PS PS ZO NS NS NM NM | PM: PS ZO NS NM NM NM NB | PB: ZO ZO NM NM NM NB NB"""
DKI = """NB: NB NB NM NM NS ZO ZO | NM: NB NB NM NS NS ZO ZO | NS: NB NM NS NS ZO PS PS |
ZO: NM NM NS ZO PS PM PM | PS: NM NS ZO PS PS PM PB | PM: ZO ZO PS PS PM PB PB | PB: ZO ZO PS PM PM PB PB"""
DKD = """NB: PS NS NB NB NB NM PS | NM: PS NS NB NM NM NS ZO | NS: ZO NS NM NM NS NS ZO |
ZO: ZO NS NS NS NS NS ZO | PS: ZO ZO ZO ZO ZO ZO ZO | PM: PB NS PS PS PS PS PB | PB: PB PM PM PM PS PS PB"""


def table(text):
    rows = {}
    for part in text.replace("\n", " ").split("|"):
        head, cells = part.split(":")
        rows[head.strip()] = cells.split()
    return rows


def test_committed_files_match_the_builders(tmp_path):
    for name, build in BUILDERS.items():
        path = builtin_path(name)
        assert path.read_text() == format_fis(build()), f"{path} is stale: run engines.fuzzy.builtin.write_builtins()"
        assert load_builtin(name) == build()
    # found as package data
    files = sorted(p.name for p in resources.files("labpanel.engines.fuzzy.systems").iterdir() if p.name.endswith(".fis"))
    assert files == ["fuzzy_pid.fis", "speed_controller.fis"]
    assert [p.name for p in write_builtins(tmp_path)] == ["fuzzy_pid.fis", "speed_controller.fis"]
    with pytest.raises(FISError, match="no built-in fuzzy system 'pid'"):
        builtin_path("pid")


def test_speed_controller_is_the_7x7_diagonal_table():
    fis = speed_controller()
    assert fis.type == "mamdani" and fis.defuzz_method == "centroid" and fis.num_samples == 101
    assert [v.name for v in fis.inputs] == ["e", "de"] and [v.name for v in fis.outputs] == ["u"]
    for var in fis.inputs + fis.outputs:
        assert var.range == (-1.0, 1.0)
        assert [m.name for m in var.mfs] == NAMES7
    assert len(fis.rules) == 49
    for rule in fis.rules:
        i, j = rule.antecedent
        assert rule.consequent == (min(7, max(1, i + j - 4)),)          # u = sat(e + de)
    f = lambda e, de: float(fis.evaluate([e, de])[0])  # noqa: E731
    assert f(0, 0) == pytest.approx(0, abs=1e-12)
    assert f(1, 1) > 0.7 and f(-1, -1) < -0.7
    rng = np.random.default_rng(0)
    for e, de in rng.uniform(-1, 1, (50, 2)):
        assert f(e, de) == pytest.approx(-f(-e, -de), abs=1e-12)          # odd symmetry
        assert f(e, de) == pytest.approx(f(de, e), abs=1e-12)             # the table is symmetric
    line = [f(e, 0.0) for e in np.linspace(-1, 1, 41)]
    assert all(b >= a - 1e-12 for a, b in zip(line, line[1:]))             # monotone in e


def test_fuzzy_pid_tables_are_the_ones_specified():
    fis = fuzzy_pid()
    assert [v.name for v in fis.inputs] == ["e", "de"]
    assert [v.name for v in fis.outputs] == ["dKp", "dKi", "dKd"]
    for var in fis.inputs + fis.outputs:
        assert var.range == (-1.0, 1.0) and [m.name for m in var.mfs] == PID
    assert len(fis.rules) == 49
    expected = [table(DKP), table(DKI), table(DKD)]
    for rule in fis.rules:
        i, j = rule.antecedent
        e, de = PID[i - 1], PID[j - 1]
        for m, k in enumerate(rule.consequent):
            assert PID[k - 1] == expected[m][e][PID.index(de)], (fis.outputs[m].name, e, de)
    # the rule tables read the same from the committed file
    assert read_fis(builtin_path("fuzzy_pid")).rules == fis.rules
    # at e = de = 0 the tables say ZO, NS... : dKp ZO, dKi ZO, dKd NS
    y = fis.evaluate([0.0, 0.0])
    assert y[0] == pytest.approx(0, abs=1e-12) and y[1] == pytest.approx(0, abs=1e-12) and y[2] < -0.2


@pytest.mark.parametrize("n, names", [(3, "N Z P"), (5, "NB NS ZE PS PB"), (7, "NB NM NS ZE PS PM PB")])
def test_automf_names_and_spacing(n, names):
    mfs = automf(n, range=(-1, 1))
    assert [m.name for m in mfs] == names.split()
    step = 2 / (n - 1)
    peaks = [m.params[1] if m.type == "trimf" else None for m in mfs]
    for k, p in enumerate(peaks[1:-1], start=1):
        assert p == pytest.approx(-1 + k * step, abs=1e-15)
        assert mfs[k].params == pytest.approx((p - step, p, p + step))
    assert mfs[0].type == mfs[-1].type == "trapmf"
    x = np.linspace(-1, 1, 401)
    grades = np.array([m(x) for m in mfs])
    np.testing.assert_allclose(grades.sum(axis=0), 1.0, atol=1e-12)      # a partition of unity
    assert grades[0][0] == 1.0 and grades[-1][-1] == 1.0                   # shoulders at the ends
    # symmetric about the middle of a symmetric range
    np.testing.assert_allclose(grades[::-1, ::-1], grades, atol=1e-12)
    assert all(m.params == tuple(-v for v in reversed(r.params)) for m, r in zip(mfs, reversed(mfs)))


def test_automf_options_and_errors():
    mfs = automf(4, ["a", "b", "c", "d"], (0, 3), shoulders=False)
    assert [m.type for m in mfs] == ["trimf"] * 4
    assert mfs[0].params == (-1.0, 0.0, 1.0)
    assert [m.name for m in automf(7, ["NB", "NM", "NS", "ZO", "PS", "PM", "PB"])][3] == "ZO"
    with pytest.raises(FISError, match="default names for 3, 5 or 7"):
        automf(4)
    with pytest.raises(FISError, match="needs 3 names"):
        automf(3, ["a", "b"])
    with pytest.raises(FISError, match="inverted"):
        automf(3, range=(1, -1))
