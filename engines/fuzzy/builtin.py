"""Built-in fuzzy systems for the DC-motor speed-control experiments, and ``automf``.

Each system is built here in Python and committed as a MATLAB `.fis` file in
``engines/fuzzy/systems/`` (``write_builtins()`` rewrites them; a test checks that the files
match these functions):

* ``speed_controller`` - a 7x7 Mamdani controller: inputs e and de, output u, all on [-1, 1]
  with NB NM NS ZE PS PM PB (evenly spaced triangles, shouldered ends) and the diagonal rule
  table u = e + de (saturated), centroid over 101 samples.
* ``fuzzy_pid`` - a fuzzy-PID gain scheduler: inputs e and de, outputs dKp, dKi, dKd, all on
  [-1, 1] with NB NM NS ZO PS PM PB, 49 rules giving all three outputs.
"""
from __future__ import annotations

import builtins
from importlib import resources
from pathlib import Path

from labpanel.engines.fuzzy.errors import FISError
from labpanel.engines.fuzzy.model import FIS, MembershipFunction, Rule, Variable

DEFAULT_NAMES = {
    3: ("N", "Z", "P"),
    5: ("NB", "NS", "ZE", "PS", "PB"),
    7: ("NB", "NM", "NS", "ZE", "PS", "PM", "PB"),
}
PID_NAMES = ("NB", "NM", "NS", "ZO", "PS", "PM", "PB")


def automf(n: int, names=None, range=(-1.0, 1.0), *, shoulders: bool = True) -> list[MembershipFunction]:
    """``n`` evenly spaced triangular MFs over ``range``, named as textbook rule tables name them.

    Peaks at lo, lo + h, ..., hi (h = (hi - lo)/(n - 1)); each triangle's feet are its neighbours'
    peaks. With ``shoulders`` the two end MFs are trapezoids that stay at 1 out to (and one
    spacing past) the range ends, so values at or beyond the ends belong fully to them.
    Default names: 3 -> N Z P, 5 -> NB NS ZE PS PB, 7 -> NB NM NS ZE PS PM PB; give ``names``
    for other counts or other labels (e.g. ZO for ZE).
    """
    if isinstance(n, bool) or not isinstance(n, int) or n < 2:
        raise FISError(f"automf needs at least 2 MFs, got {n!r}")
    if names is None:
        if n not in DEFAULT_NAMES:
            raise FISError(f"automf has default names for 3, 5 or 7 MFs, not {n}; pass names=[...]")
        names = DEFAULT_NAMES[n]
    names = list(names)
    if len(names) != n:
        raise FISError(f"automf({n}) needs {n} names, got {len(names)}: {names}")
    lo, hi = (float(v) for v in range)
    if not lo < hi:
        raise FISError(f"automf range [{lo:g} {hi:g}] is inverted or empty; give (lower, upper)")
    # Symmetric peaks: (lo (n-1-k) + hi k)/(n-1) gives exact mirror values on a symmetric range.
    peaks = [(lo * (n - 1 - k) + hi * k) / (n - 1) for k in builtins.range(n)]  # `range` is the argument
    step = (hi - lo) / (n - 1)
    mfs = []
    for k, name in enumerate(names):
        left = peaks[k - 1] if k > 0 else lo - step
        right = peaks[k + 1] if k < n - 1 else hi + step
        if shoulders and k == 0:
            mfs.append(MembershipFunction(name, "trapmf", (lo - step, lo - step, lo, right)))
        elif shoulders and k == n - 1:
            mfs.append(MembershipFunction(name, "trapmf", (left, hi, hi + step, hi + step)))
        else:
            mfs.append(MembershipFunction(name, "trimf", (left, peaks[k], right)))
    return mfs


def rules_from_tables(tables, row_names, col_names, out_names) -> list[Rule]:
    """Rules from 2-input rule tables: ``tables[j][r][c]`` is output j's MF name for input 1 =
    ``row_names[r]`` and input 2 = ``col_names[c]``; one rule per cell, naming every output."""
    rules = []
    for r in range(len(row_names)):
        for c in range(len(col_names)):
            consequent = tuple(out_names[j].index(table[r][c]) + 1 for j, table in enumerate(tables))
            rules.append(Rule((r + 1, c + 1), consequent, 1.0, 1))
    return rules


def _table(text: str) -> list[list[str]]:
    return [row.split(":", 1)[1].split() for row in text.strip().split("|")]


def speed_controller() -> FIS:
    """The 7x7 Mamdani speed controller: e, de -> u on [-1, 1], u = sat(e + de) rule table."""
    names = DEFAULT_NAMES[7]
    var = lambda name: Variable(name, (-1.0, 1.0), automf(7, names))  # noqa: E731
    table = [[names[min(6, max(0, r + c - 3))] for c in range(7)] for r in range(7)]
    return FIS(
        name="speed_controller", type="mamdani", and_method="min", or_method="max", imp_method="min",
        agg_method="max", defuzz_method="centroid",
        inputs=(var("e"), var("de")), outputs=(var("u"),),
        rules=tuple(rules_from_tables([table], names, names, [names])),
    )


DKP = _table("""
NB: PB PB PM PM PS ZO ZO | NM: PB PB PM PS PS ZO NS | NS: PM PM PM PS ZO NS NS |
ZO: PM PM PS ZO NS NM NM | PS: PS PS ZO NS NS NM NM | PM: PS ZO NS NM NM NM NB |
PB: ZO ZO NM NM NM NB NB""")
DKI = _table("""
NB: NB NB NM NM NS ZO ZO | NM: NB NB NM NS NS ZO ZO | NS: NB NM NS NS ZO PS PS |
ZO: NM NM NS ZO PS PM PM | PS: NM NS ZO PS PS PM PB | PM: ZO ZO PS PS PM PB PB |
PB: ZO ZO PS PM PM PB PB""")
DKD = _table("""
NB: PS NS NB NB NB NM PS | NM: PS NS NB NM NM NS ZO | NS: ZO NS NM NM NS NS ZO |
ZO: ZO NS NS NS NS NS ZO | PS: ZO ZO ZO ZO ZO ZO ZO | PM: PB NS PS PS PS PS PB |
PB: PB PM PM PM PS PS PB""")


def fuzzy_pid() -> FIS:
    """The fuzzy-PID gain scheduler: e, de -> dKp, dKi, dKd on [-1, 1] (rows e, columns de)."""
    var = lambda name: Variable(name, (-1.0, 1.0), automf(7, PID_NAMES))  # noqa: E731
    return FIS(
        name="fuzzy_pid", type="mamdani", and_method="min", or_method="max", imp_method="min",
        agg_method="max", defuzz_method="centroid",
        inputs=(var("e"), var("de")), outputs=(var("dKp"), var("dKi"), var("dKd")),
        rules=tuple(rules_from_tables([DKP, DKI, DKD], PID_NAMES, PID_NAMES, [PID_NAMES] * 3)),
    )


BUILDERS = {"speed_controller": speed_controller, "fuzzy_pid": fuzzy_pid}


def builtin_names() -> list[str]:
    return sorted(BUILDERS)


def builtin_path(name: str) -> Path:
    """The committed `.fis` file of a built-in system."""
    if name not in BUILDERS:
        raise FISError(f"there is no built-in fuzzy system {name!r}; use one of {', '.join(builtin_names())}")
    return Path(str(resources.files("labpanel.engines.fuzzy.systems") / f"{name}.fis"))


def load_builtin(name: str) -> FIS:
    """A built-in system, read from its committed `.fis` file."""
    from labpanel.engines.fuzzy.fisfile import read_fis

    return read_fis(builtin_path(name))


def write_builtins(folder: str | Path | None = None) -> list[Path]:
    """(Re)write the committed `.fis` files from the builder functions."""
    from labpanel.engines.fuzzy.fisfile import write_fis

    target = Path(folder) if folder is not None else Path(__file__).with_name("systems")
    written = []
    for name, build in sorted(BUILDERS.items()):
        path = target / f"{name}.fis"
        write_fis(build(), path)
        written.append(path)
    return written

