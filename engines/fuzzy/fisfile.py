"""MATLAB `.fis` files: ``read_fis``, ``write_fis``, ``parse_fis_text``, ``format_fis``.

The format (Fuzzy Logic Toolbox, ``Version=2.0``)::

    [System]
    Name='tipper'
    Type='mamdani'
    Version=2.0
    NumInputs=2
    NumOutputs=1
    NumRules=3
    AndMethod='min'
    OrMethod='max'
    ImpMethod='min'
    AggMethod='max'
    DefuzzMethod='centroid'

    [Input1]
    Name='service'
    Range=[0 10]
    NumMFs=3
    MF1='poor':'gaussmf',[1.5 0]
    ...

    [Output1]
    ...

    [Rules]
    1 1, 1 (1) : 2

A rule line is the antecedent MF indices, a comma, the consequent MF indices, the weight in
parentheses, a colon and the connection (1 AND, 2 OR). Older files may leave out the Num* counts
and Version; those are inferred from the sections. Unknown keys are ignored.

What MATLAB's ``readfis`` reads is read the same way: numbers may be arithmetic (``[-pi/4 pi/4]``,
engines.fuzzy.numbers, never eval); a parameter list padded to a common length (``trimf [-10 0 10
0]``) gives the MF as many as it takes; a Sugeno output may have the range ``[0 0]``. What is odd but
readable (extra non-zero parameters, a section or MF line given twice: the later one counts) is
read with a ``FISWarning`` (Python's warnings) naming the line.

We write MATLAB's layout unchanged, with numbers in their shortest exact form, so a file we
write reads back to an identical FIS (``num_samples`` is an evaluation option, as in MATLAB's
``evalfisOptions``, and is not stored in the file). A malformed file raises :class:`FISError`
naming the line and what is wrong; nothing is half-loaded.
"""
from __future__ import annotations

import math
import os
import re
import warnings
from dataclasses import dataclass, field
from pathlib import Path

from labpanel.engines.fuzzy.errors import FISError, FISWarning
from labpanel.engines.fuzzy.mf import MF_PARAMS
from labpanel.engines.fuzzy.numbers import parse_numbers
from labpanel.engines.fuzzy.model import DEFAULT_SAMPLES, FIS, MembershipFunction, Rule, Variable

_SECTION = re.compile(r"^\[\s*([A-Za-z]+)\s*(\d*)\s*\]$")
_KEY = re.compile(r"^([A-Za-z][A-Za-z0-9]*)\s*=\s*(.*)$")
_MF = re.compile(r"^'([^']*)'\s*:\s*'([^']*)'\s*,\s*\[([^\]]*)\]$")
_RULE = re.compile(r"^([^,]*),([^(]*)\(([^)]*)\)\s*:\s*(\S+)$")
_NUMBER_SPLIT = re.compile(r"[\s,;]+")


@dataclass
class _Section:
    kind: str           # "system", "input", "output", "rules"
    index: int          # 1-based for inputs/outputs
    line: int
    keys: dict[str, tuple[str, int]] = field(default_factory=dict)   # key -> (value, line)
    mfs: dict[int, tuple[str, int]] = field(default_factory=dict)    # MF number -> (text, line)
    rules: list[tuple[str, int]] = field(default_factory=list)


# --------------------------------------------------------------------------- reading


def read_fis(path: str | os.PathLike, *, num_samples: int = DEFAULT_SAMPLES) -> FIS:
    """Read a MATLAB `.fis` file; a malformed one raises FISError naming the line."""
    from labpanel.engines.userfiles import MAX_FIS_BYTES, UnreadableFile, read_bounded

    source = Path(path)
    try:
        data = read_bounded(source, MAX_FIS_BYTES, ".fis file")
    except UnreadableFile as exc:
        raise FISError(str(exc)) from None
    if b"\0" in data:
        raise FISError(f"'{source}' is a binary file, not a MATLAB .fis text file")
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError:
        text = data.decode("latin-1")   # files saved by MATLAB on Windows
    return parse_fis_text(text, source=str(source), num_samples=num_samples)


def parse_fis_text(text: str, *, source: str | None = None, num_samples: int = DEFAULT_SAMPLES) -> FIS:
    """Parse the text of a `.fis` file."""
    try:
        return _Parser(text, source).build(num_samples)
    except FISError as exc:
        raise exc.located(line=exc.line, source=source) from None


def _warn(message: str) -> None:
    warnings.warn(FISWarning(message), stacklevel=5)


def _readable(word: str) -> bool:
    try:
        parse_numbers(word)
    except ValueError:
        return False
    return True


class _Parser:
    def __init__(self, text: str, source: str | None = None) -> None:
        self.source = source
        self.fis_type, self.n_inputs = "mamdani", 0
        self.lines = text.splitlines()
        self.sections: list[_Section] = []
        self.where_lines: dict[tuple, int] = {}
        self._split()

    def error(self, message: str, line: int | None) -> FISError:
        return FISError(message, line=line)

    def warn(self, line: int, message: str) -> None:
        place = f"{self.source}, line {line}" if self.source else f"line {line}"
        _warn(f"{place}: {message.lstrip()}")

    def _split(self) -> None:
        current: _Section | None = None
        seen: dict[tuple[str, int], int] = {}
        for n, raw in enumerate(self.lines, start=1):
            line = raw.strip()
            if not line or line.startswith("%") or line.startswith("#"):
                continue
            if line.startswith("["):
                match = _SECTION.match(line)
                if not match:
                    # Quote the line only once the file has shown itself a .fis file (it may be anyone's).
                    shown = f"'{line[:60]}'" if seen else "this line"
                    raise self.error(f"{shown} is not a section header; write [System], [Input1], "
                                     "[Output1] or [Rules]", n)
                name, number = match.group(1).lower(), match.group(2)
                if name not in ("system", "input", "output", "rules"):
                    shown = f" [{match.group(1)[:30]}{number}]" if seen else ""
                    raise self.error(f"unknown section{shown}; a .fis file has "
                                     "[System], [InputN], [OutputN] and [Rules]", n)
                if name in ("input", "output"):
                    if not number or int(number) < 1:
                        raise self.error(f"section [{match.group(1)}{number}] needs a number from 1, "
                                         f"e.g. [{name.capitalize()}1]", n)
                    index = int(number)
                elif number:
                    raise self.error(f"section [{match.group(1)}{number}] takes no number; write "
                                     f"[{name.capitalize()}]", n)
                else:
                    index = 0
                current = _Section(name, index, n)
                if (name, index) in seen:
                    self.warn(n, f" section [{match.group(1)}{number}] appears twice (first on line "
                          f"{seen[(name, index)]}); the later one is used, as MATLAB reads it")
                    self.sections = [s for s in self.sections if (s.kind, s.index) != (name, index)]
                seen[(name, index)] = n
                self.sections.append(current)
                continue
            if current is None:
                raise self.error("text before the first section; a .fis file starts with [System]", n)
            if current.kind == "rules":
                current.rules.append((line, n))
                continue
            match = _KEY.match(line)
            if not match:
                raise self.error(f"'{line[:60]}' is not a Key=value line", n)
            key, value = match.group(1), match.group(2).strip()
            mf = re.fullmatch(r"MF(\d+)", key, flags=re.IGNORECASE)
            if mf and current.kind in ("input", "output"):
                k = int(mf.group(1))
                if k in current.mfs:
                    self.warn(n, f" MF{k} is defined twice (first on line {current.mfs[k][1]}); the later "
                          "one is used, as MATLAB reads it")
                current.mfs[k] = (value, n)
                continue
            norm = key.lower()
            if norm in current.keys:
                raise self.error(f"{key} is given twice (first on line {current.keys[norm][1]}); keep one", n)
            current.keys[norm] = (value, n)

    # -- building -------------------------------------------------------------------------------
    def build(self, num_samples: int) -> FIS:
        system = self._one("system")
        if system is None:
            raise self.error("the file has no [System] section; is it a MATLAB .fis file?", 1)
        keys = system.keys
        name = self._string(system, "name", required=True)
        fis_type = self._string(system, "type", default="mamdani").lower()
        self.fis_type = fis_type
        if "version" in keys:
            self._number(keys["version"][0], keys["version"][1], "Version")
        inputs = self._variables("input", system)
        self.n_inputs = len(inputs)
        outputs = self._variables("output", system)
        rules_section = self._one("rules")
        if rules_section is None:
            last = len(self.lines) or 1
            raise self.error("the file has no [Rules] section; add a [Rules] line (it may be followed by "
                             "no rules)", last)
        rules = [self._rule(text, line, len(inputs), len(outputs)) for text, line in rules_section.rules]
        declared = self._count(system, "numrules", "NumRules")
        if declared is not None and declared != len(rules):
            raise self.error(f"NumRules={declared} but [Rules] has {len(rules)} rule line(s); "
                             f"set NumRules={len(rules)}", keys["numrules"][1])
        for r, (_, line) in enumerate(rules_section.rules):
            self.where_lines[("rule", r)] = line
        methods = {}
        defaults = {"andmethod": "min", "ormethod": "max", "impmethod": "min" if fis_type == "mamdani" else "prod",
                    "aggmethod": "max" if fis_type == "mamdani" else "sum",
                    "defuzzmethod": "centroid" if fis_type == "mamdani" else "wtaver"}
        for key, default in defaults.items():
            methods[key] = self._string(system, key, default=default).lower()
        for key in ("name", "type", "andmethod", "ormethod", "impmethod", "aggmethod", "defuzzmethod",
                    "numinputs", "numoutputs"):
            if key in keys:
                proper = {"andmethod": "AndMethod", "ormethod": "OrMethod", "impmethod": "ImpMethod",
                          "aggmethod": "AggMethod", "defuzzmethod": "DefuzzMethod", "name": "Name",
                          "type": "Type", "numinputs": "NumInputs", "numoutputs": "NumOutputs"}[key]
                self.where_lines[("system", proper)] = keys[key][1]
        self.where_lines.setdefault(("system", "Name"), system.line)
        try:
            return FIS(name=name, type=fis_type, and_method=methods["andmethod"], or_method=methods["ormethod"],
                       imp_method=methods["impmethod"], agg_method=methods["aggmethod"],
                       defuzz_method=methods["defuzzmethod"], inputs=inputs, outputs=outputs, rules=rules,
                       num_samples=num_samples)
        except FISError as exc:
            raise exc.located(line=self._line_of(exc.where, system.line), source=None) from None

    def _line_of(self, where: tuple, fallback: int) -> int:
        for cut in range(len(where), 0, -1):
            if where[:cut] in self.where_lines:
                return self.where_lines[where[:cut]]
        return fallback

    def _one(self, kind: str) -> _Section | None:
        for section in self.sections:
            if section.kind == kind:
                return section
        return None

    def _string(self, section: _Section, key: str, *, required: bool = False, default: str = "") -> str:
        if key not in section.keys:
            if required:
                raise self.error(f"[{section.kind.capitalize()}{section.index or ''}] has no "
                                 f"{key.capitalize()}= line; add one, e.g. Name='x'", section.line)
            return default
        value, line = section.keys[key]
        if len(value) >= 2 and value[0] == value[-1] == "'":
            return value[1:-1]
        if "'" in value:
            raise self.error(f"the value {value} has unbalanced quotes; write it as '{value.strip(chr(39))}'", line)
        return value

    def _number(self, text: str, line: int, what: str) -> float:
        values = self._numbers(text, line, what)
        if len(values) != 1:
            raise self.error(f"{what}: '{text.strip()[:40]}' should be one number", line)
        return values[0]

    def _numbers(self, text: str, line: int, what: str) -> tuple[float, ...]:
        """Numbers as MATLAB reads them, arithmetic included (engines.fuzzy.numbers; never eval)."""
        try:
            values = parse_numbers(text)
        except ValueError as exc:
            words = [t for t in _NUMBER_SPLIT.split(text.strip()) if t]
            bad = next((w for w in words if not _readable(w)), None)
            shown = f"'{bad[:40]}' is not a number" if bad else f"'{text.strip()[:40]}' cannot be read"
            raise self.error(f"{what}: {shown} ({exc})", line) from None
        for value in values:
            if not math.isfinite(value):
                raise self.error(f"{what}: '{text.strip()[:40]}' is not a finite number", line)
        return values

    def _count(self, section: _Section, key: str, label: str) -> int | None:
        if key not in section.keys:
            return None
        value, line = section.keys[key]
        number = self._number(value, line, label)
        if not number.is_integer() or number < 0:
            raise self.error(f"{label}={value} is not a whole number", line)
        return int(number)

    def _variables(self, kind: str, system: _Section) -> list[Variable]:
        sections = {s.index: s for s in self.sections if s.kind == kind}
        label = "NumInputs" if kind == "input" else "NumOutputs"
        declared = self._count(system, label.lower(), label)
        count = declared if declared is not None else (max(sections) if sections else 0)
        for number in sorted(sections):
            if number > count:
                raise self.error(f"{label}={count} but there is a section [{kind.capitalize()}{number}]; "
                                 f"set {label}={max(sections)} or remove the section", sections[number].line)
        variables = []
        for number in range(1, count + 1):
            if number not in sections:
                line = system.keys[label.lower()][1] if declared is not None else system.line
                raise self.error(f"the section [{kind.capitalize()}{number}] is missing"
                                 + (f" ({label}={count})" if declared is not None else "")
                                 + f"; add it or correct {label}", line)
            variables.append(self._variable(sections[number], kind))
        return variables

    def _variable(self, section: _Section, kind: str) -> Variable:
        i = section.index - 1
        title = f"[{kind.capitalize()}{section.index}]"
        self.where_lines[(kind, i)] = section.line
        name = self._string(section, "name", required=True)
        if "name" in section.keys:
            self.where_lines[(kind, i, "name")] = section.keys["name"][1]
        if "range" not in section.keys:
            raise self.error(f"{title} has no Range= line; add one, e.g. Range=[0 1]", section.line)
        text, line = section.keys["range"]
        self.where_lines[(kind, i, "range")] = line
        inner = text.strip()
        if not (inner.startswith("[") and inner.endswith("]")):
            raise self.error(f"Range={text} should be two numbers in brackets, e.g. Range=[0 10]", line)
        limits = self._numbers(inner[1:-1], line, "Range")
        if len(limits) != 2:
            raise self.error(f"Range={text} should be two numbers [lower upper], got {len(limits)}", line)
        declared = self._count(section, "nummfs", "NumMFs")
        numbers = sorted(section.mfs)
        count = declared if declared is not None else (numbers[-1] if numbers else 0)
        for k in numbers:
            if k > count or k < 1:
                raise self.error(f"MF{k} is beyond NumMFs={count}; set NumMFs={numbers[-1]} or remove it",
                                 section.mfs[k][1])
        mfs = []
        for k in range(1, count + 1):
            if k not in section.mfs:
                line_k = section.keys["nummfs"][1] if declared is not None else section.line
                raise self.error(f"{title} has no MF{k}= line (NumMFs={count}); add it or correct NumMFs", line_k)
            text_k, line_k = section.mfs[k]
            self.where_lines[(kind, i, "mf", k - 1)] = line_k
            match = _MF.match(text_k)
            if not match:
                raise self.error(f"MF{k}={text_k} should look like MF{k}='name':'trimf',[0 0.5 1]", line_k)
            params = self._numbers(match.group(3), line_k, f"parameters of MF{k}")
            mf_type = match.group(2).strip().lower()
            params = self._as_many_as_needed(mf_type, params, kind, k, line_k)
            mfs.append(MembershipFunction(match.group(1), mf_type, params))
        return Variable(name, limits, mfs)

    def _as_many_as_needed(self, mf_type: str, params: tuple[float, ...], kind: str, k: int, line: int
                           ) -> tuple[float, ...]:
        """MATLAB pads every MF's parameters to one length and each MF takes what it needs."""
        if kind == "output" and self.fis_type == "sugeno":
            need = 1 if mf_type == "constant" else self.n_inputs + 1 if mf_type == "linear" else None
        else:
            need = len(MF_PARAMS[mf_type]) if mf_type in MF_PARAMS else None
        if need is None or len(params) <= need:
            return params
        extra = params[need:]
        if any(v != 0 for v in extra):
            self.warn(line, f" MF{k} ({mf_type}) takes {need} parameter(s) but has {len(params)}; the extra "
                  f"{' '.join(f'{v:g}' for v in extra)} are ignored, as MATLAB does")
        return params[:need]

    def _rule(self, text: str, line: int, n_in: int, n_out: int) -> Rule:
        match = _RULE.match(text)
        if not match:
            raise self.error(f"rule '{text}' should look like '1 2, 3 (1) : 1' (input MFs, output MFs, "
                             "(weight) : 1 for AND or 2 for OR)", line)
        ante = self._numbers(match.group(1), line, "rule antecedent")
        cons = self._numbers(match.group(2), line, "rule consequent")
        weight = self._number(match.group(3).strip(), line, "rule weight")
        connection = self._number(match.group(4), line, "rule connection")
        for what, values, want, var in (("input", ante, n_in, "antecedent"), ("output", cons, n_out, "consequent")):
            if len(values) != want:
                raise self.error(f"rule '{text}' has {len(values)} {var} entries but the FIS has {want} "
                                 f"{what}(s); give one MF index per {what}", line)
            for v in values:
                if not v.is_integer():
                    raise self.error(f"rule '{text}': {v:g} is not a whole MF index", line)
        if not connection.is_integer():
            raise self.error(f"rule '{text}': connection {connection:g} should be 1 (AND) or 2 (OR)", line)
        try:
            return Rule(tuple(int(v) for v in ante), tuple(int(v) for v in cons), weight, int(connection))
        except FISError as exc:
            raise exc.located(line=line, source=None) from None


# --------------------------------------------------------------------------- writing


def _num(value: float) -> str:
    """A number as MATLAB reads it back exactly: integers without a decimal point, else shortest repr."""
    value = float(value)
    if value.is_integer() and abs(value) < 1e15:
        return str(int(value))
    return repr(value)


def _vector(values) -> str:
    return "[" + " ".join(_num(v) for v in values) + "]"


def format_fis(fis: FIS) -> str:
    """The FIS as the text of a MATLAB `.fis` file."""
    lines = [
        "[System]",
        f"Name='{fis.name}'",
        f"Type='{fis.type}'",
        "Version=2.0",
        f"NumInputs={fis.n_inputs}",
        f"NumOutputs={fis.n_outputs}",
        f"NumRules={len(fis.rules)}",
        f"AndMethod='{fis.and_method}'",
        f"OrMethod='{fis.or_method}'",
        f"ImpMethod='{fis.imp_method}'",
        f"AggMethod='{fis.agg_method}'",
        f"DefuzzMethod='{fis.defuzz_method}'",
    ]
    for kind, variables in (("Input", fis.inputs), ("Output", fis.outputs)):
        for i, var in enumerate(variables, start=1):
            lines += ["", f"[{kind}{i}]", f"Name='{var.name}'", f"Range={_vector(var.range)}",
                      f"NumMFs={len(var.mfs)}"]
            lines += [f"MF{k}='{mf.name}':'{mf.type}',{_vector(mf.params)}" for k, mf in enumerate(var.mfs, start=1)]
    lines += ["", "[Rules]"]
    for rule in fis.rules:
        lines.append(f"{' '.join(_num(k) for k in rule.antecedent)}, {' '.join(_num(k) for k in rule.consequent)} "
                     f"({_num(rule.weight)}) : {rule.connection}")
    return "\n".join(lines) + "\n"


def write_fis(fis: FIS, path: str | os.PathLike) -> None:
    """Write the FIS as a MATLAB `.fis` file, atomically (the old file stays whole on failure)."""
    from labpanel.engines.datafiles import DataFileError, write_text_atomic

    text = format_fis(fis)
    try:
        write_text_atomic(path, text)
    except DataFileError as exc:
        raise FISError(str(exc)) from None
