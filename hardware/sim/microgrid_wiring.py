"""The solar-wind wiring panel and the patch leads of the battery-charging bench (spec 5.2, 7.3).

Terminals, as printed on the rig:

- wiring panel: the five 90-V panels `P1+ P1-` … `P5+ P5-`, the wind chain's boost output `W+ W-`,
  and the panel's output posts `OUT+ OUT-`;
- battery charger: input `CHG IN+ CHG IN-`, output `CHG OUT+ CHG OUT-`;
- the DC ammeter `A+ A-` and the battery bank `BAT+ BAT-`.

A lead joins two terminals; terminals joined by leads form one node. `analyse()` reads the nodes the
way a meter and the charger would: which panels form strings from the charger's `+` input to its `−`,
strings in parallel, each panel's polarity, open strings, the wind chain in parallel, and the path from
the charger's output through the ammeter into the bank. Mistakes come back as findings with a sentence
each, never as exceptions: a student may patch anything.
"""
from __future__ import annotations

import threading
from dataclasses import dataclass, field

PANEL_COUNT = 5
PANEL_VOLTS = 90.0  # "The voltage rating of each solar panel is 90 volts"
BANK_VOLTS = 300.0  # the bank's rating, which rig 2's step 2 compares the string with


@dataclass(frozen=True)
class Terminal:
    name: str  # e.g. "P3+"
    group: str  # "wiring panel", "charger", "ammeter", "battery bank"
    polarity: int  # +1 for a + terminal, −1 for a − terminal


def _terminals(panel_count: int) -> tuple[Terminal, ...]:
    out = []
    for k in range(1, panel_count + 1):
        out += [Terminal(f"P{k}+", "wiring panel", 1), Terminal(f"P{k}-", "wiring panel", -1)]
    out += [Terminal("W+", "wiring panel", 1), Terminal("W-", "wiring panel", -1),
            Terminal("OUT+", "wiring panel", 1), Terminal("OUT-", "wiring panel", -1),
            Terminal("CHG IN+", "charger", 1), Terminal("CHG IN-", "charger", -1),
            Terminal("CHG OUT+", "charger", 1), Terminal("CHG OUT-", "charger", -1),
            Terminal("A+", "ammeter", 1), Terminal("A-", "ammeter", -1),
            Terminal("BAT+", "battery bank", 1), Terminal("BAT-", "battery bank", -1)]
    return tuple(out)


@dataclass(frozen=True)
class Finding:
    """One thing the wiring check found. severity: "error" (no charging that way), "warning", "note"."""

    severity: str
    message: str
    terminals: tuple[str, ...] = ()


@dataclass(frozen=True)
class StringPatch:
    """A series string from the charger's + input to its − input: panel numbers and which are reversed."""

    panels: tuple[int, ...]
    reversed: tuple[bool, ...]


@dataclass(frozen=True)
class WiringReport:
    """What the leads make of the bench.

    input_polarity: +1 the array's + reaches the charger's + input, −1 the array is reversed at the
    charger (its protection trips), 0 nothing on the input. output_path: "ammeter" (through it, as the
    procedure says), "direct" (the bank is patched but the ammeter is bypassed), "reversed" (charger +
    on the bank's −), "open" (the bank is not patched to the charger). ammeter_sign: how the ammeter
    reads the charging current (+1, −1 when patched the wrong way round, 0 when not in the path).
    """

    strings: tuple[StringPatch, ...] = ()
    wind_polarity: int = 0  # +1 / −1 when the wind chain is across the charger input, 0 when not
    input_polarity: int = 0
    output_path: str = "open"
    ammeter_sign: int = 0
    findings: tuple[Finding, ...] = field(default_factory=tuple)
    at_charger: bool = False  # the strings reach the charger's input (else: read at the OUT posts)
    array_polarity: int = 0  # the strings' polarity where they were read (+1, −1, 0)

    @property
    def errors(self) -> tuple[Finding, ...]:
        return tuple(f for f in self.findings if f.severity == "error")

    @property
    def panels_in_series(self) -> int:
        """Panels in the longest string (the procedure's "number of panels in series")."""
        return max((len(s.panels) for s in self.strings), default=0)

    @property
    def input_connected(self) -> bool:
        """Panels or the wind chain reach the charger's input."""
        return self.at_charger and (bool(self.strings) or self.wind_polarity != 0)


class WiringPanel:
    """The patch leads between the bench's terminals; thread-safe (a GUI drags, the loop reads)."""

    def __init__(self, panel_count: int = PANEL_COUNT) -> None:
        self.panel_count = int(panel_count)
        self._terminals = {t.name: t for t in _terminals(self.panel_count)}
        self._leads: list[tuple[str, str]] = []
        self._lock = threading.Lock()
        self._version = 0

    @property
    def version(self) -> int:
        """Goes up by one at every change of the leads (a view redraws when it moves)."""
        with self._lock:
            return self._version

    def terminals(self) -> tuple[Terminal, ...]:
        return tuple(self._terminals.values())

    def _check(self, name: str) -> str:
        key = str(name).strip().upper().replace("  ", " ")
        if key not in self._terminals:
            raise ValueError(f"there is no terminal {name!r} on the bench; the terminals are "
                             + ", ".join(self._terminals))
        return key

    def connect(self, a: str, b: str) -> None:
        """Patch a lead from terminal a to terminal b."""
        a, b = self._check(a), self._check(b)
        if a == b:
            raise ValueError(f"a lead from {a} back to {a} does nothing; patch it to another terminal")
        with self._lock:
            if (a, b) in self._leads or (b, a) in self._leads:
                raise ValueError(f"{a} and {b} are already joined by a lead")
            self._leads.append((a, b))
            self._version += 1

    def disconnect(self, a: str, b: str) -> None:
        """Pull the lead between a and b."""
        a, b = self._check(a), self._check(b)
        with self._lock:
            for lead in ((a, b), (b, a)):
                if lead in self._leads:
                    self._leads.remove(lead)
                    self._version += 1
                    return
        raise ValueError(f"there is no lead between {a} and {b}")

    def clear(self) -> None:
        with self._lock:
            self._leads.clear()
            self._version += 1

    def leads(self) -> list[tuple[str, str]]:
        with self._lock:
            return list(self._leads)

    # ---- reading the circuit ---------------------------------------------------------------------
    def nodes(self) -> dict[str, int]:
        """Node number of every terminal (terminals joined by leads share one)."""
        parent = {name: name for name in self._terminals}

        def root(x: str) -> str:
            while parent[x] != x:
                parent[x] = parent[parent[x]]
                x = parent[x]
            return x

        for a, b in self.leads():
            parent[root(a)] = root(b)
        roots: dict[str, int] = {}
        return {name: roots.setdefault(root(name), len(roots)) for name in self._terminals}

    def analyse(self) -> WiringReport:
        node = self.nodes()
        findings: list[Finding] = []
        sources = [(f"P{k}", k) for k in range(1, self.panel_count + 1)] + [("W", 0)]
        at_node: dict[int, list[tuple[str, int]]] = {}  # node -> [(source, end polarity)]
        for name, _ in sources:
            plus, minus = node[f"{name}+"], node[f"{name}-"]
            if plus == minus:
                if name != "W" or self._touched("W+"):
                    what = "the wind chain" if name == "W" else f"panel {name[1:]}"
                    findings.append(Finding("error", f"{what} is short-circuited: a lead joins its + and − "
                                                     "(directly or through other leads)", (f"{name}+", f"{name}-")))
                continue
            at_node.setdefault(plus, []).append((name, 1))
            at_node.setdefault(minus, []).append((name, -1))
        strings, wind_polarity, polarity_votes = self._strings_between("CHG IN", node, at_node, findings)
        at_charger = bool(polarity_votes)
        if not at_charger and node["OUT+"] != node["OUT-"]:
            # nothing at the charger yet: read the array at the wiring panel's output posts (procedure step 2)
            strings, wind_polarity, polarity_votes = self._strings_between("OUT", node, at_node, findings)
        if polarity_votes and len(set(polarity_votes)) > 1:
            findings.append(Finding("error", "strings (or the wind chain) are patched against each other across the "
                                             "charger input: the reversed one's bypass diodes short the others",
                                    ("CHG IN+", "CHG IN-")))
            input_polarity = 0
            strings, wind_polarity = [], 0
        else:
            input_polarity = polarity_votes[0] if polarity_votes else 0
        array_polarity = input_polarity
        if not at_charger:
            input_polarity = 0
        if input_polarity < 0:
            findings.append(Finding("error", "the array reaches the charger with + and − swapped: its reverse-input "
                                             "protection trips; swap the leads at CHG IN+ and CHG IN-",
                                    ("CHG IN+", "CHG IN-")))
        lengths = sorted({len(s.panels) for s in strings})
        if len(lengths) > 1:
            findings.append(Finding("warning", "strings of different lengths are in parallel "
                                               f"({' and '.join(map(str, lengths))} panels): the shorter one takes "
                                               "current back and the array gives less than their sum"))
        if not at_charger and not any(f.severity == "error" for f in findings):
            findings.append(Finding("note", "nothing is patched to the charger's input yet: patch the panels in "
                                            "series to OUT+ and OUT−, then OUT+ to CHG IN+ and OUT− to CHG IN−"))
        series = max((len(s.panels) for s in strings), default=0)
        if series and array_polarity > 0:
            nominal = series * PANEL_VOLTS
            if not 1.1 * BANK_VOLTS <= nominal <= 1.2 * BANK_VOLTS:
                findings.append(Finding("note", f"{series} panels in series make {nominal:.0f} V: the manual asks "
                                                f"for 10-20 % more than the bank's {BANK_VOLTS:.0f} V "
                                                f"({1.1 * BANK_VOLTS:.0f}-{1.2 * BANK_VOLTS:.0f} V), that is 4 "
                                                "panels; the buck-boost charger still charges from this string"))
        unused = [k for k in range(1, self.panel_count + 1) if not any(k in s.panels for s in strings)
                  and (self._touched(f"P{k}+") or self._touched(f"P{k}-"))]
        for k in unused:
            if not any(f"P{k}+" in f.terminals for f in findings):
                findings.append(Finding("warning", f"panel {k} is patched but its string does not reach both charger "
                                                   "inputs: it is an open string and gives no power",
                                        (f"P{k}+", f"P{k}-")))
        path, amm = self._output_path(node, findings)
        return WiringReport(tuple(strings), wind_polarity, input_polarity, path, amm, tuple(findings), at_charger,
                            array_polarity)

    def _strings_between(self, prefix, node, at_node, findings):
        """The strings (and the wind chain) patched from terminal `prefix`+ to `prefix`-: (strings, wind, votes)."""
        n_in_plus, n_in_minus = node[f"{prefix}+"], node[f"{prefix}-"]
        strings: list[StringPatch] = []
        wind_polarity = 0
        polarity_votes: list[int] = []
        if n_in_plus == n_in_minus:
            if prefix == "CHG IN":
                findings.append(Finding("error", "the charger's input + and − are joined: the input is short-circuited",
                                        ("CHG IN+", "CHG IN-")))
        else:
            used: set[str] = set()
            for start_node, sign in ((n_in_plus, 1), (n_in_minus, -1)):
                end_node = n_in_minus if sign == 1 else n_in_plus
                for src, end in list(at_node.get(start_node, [])):
                    if src in used:
                        continue
                    chain, ok = self._walk(src, end, start_node, end_node, at_node, node, findings)
                    for s, _ in chain:
                        used.add(s)
                    if not ok:
                        continue
                    # end = +1: this string's + is on start_node; from CHG IN+ that is the right way
                    oriented = [(s, e * sign) for s, e in chain]
                    forward = sum(1 for _, e in oriented if e > 0)
                    backward = len(oriented) - forward
                    string_sign = 1 if forward >= backward else -1
                    if any(s == "W" for s, _ in chain):
                        if len(chain) > 1:
                            findings.append(Finding("error", "the wind chain is patched in series with panels; its "
                                                             "boost converter holds its own voltage, so patch W+ and W− "
                                                             "across the array's output (in parallel)", ("W+", "W-")))
                            continue
                        wind_polarity = oriented[0][1]
                        polarity_votes.append(wind_polarity)
                        continue
                    numbers = tuple(int(s[1:]) for s, _ in oriented)
                    rev = tuple((e > 0) != (string_sign > 0) for _, e in oriented)
                    for k, r in zip(numbers, rev):
                        if r:
                            findings.append(Finding("warning", f"panel {k} is patched the wrong way round in its "
                                                               "string: it subtracts its voltage and is driven backwards",
                                                    (f"P{k}+", f"P{k}-")))
                    strings.append(StringPatch(numbers, rev))
                    polarity_votes.append(string_sign)
        return strings, wind_polarity, polarity_votes

    def _touched(self, terminal: str) -> bool:
        return any(terminal in lead for lead in self.leads())

    def _walk(self, src, end, start_node, end_node, at_node, node, findings):
        """Follow a series chain from start_node through `src` until end_node; ([(src, end)], reached?)."""
        chain = [(src, end)]
        current = src
        here = node[f"{src}{'-' if end > 0 else '+'}"]
        visited = {start_node}
        while here != end_node:
            if here in visited:
                return chain, False
            visited.add(here)
            others = [(s, e) for s, e in at_node.get(here, []) if s != current]
            if self._posts_at(here, node):
                findings.append(Finding("error", "a string's middle joint is patched to the charger or the bank; "
                                                 "only the string's ends go to the output", ()))
                return chain, False
            if not others:
                name = f"P{current[1:]}" if current != "W" else "W"
                findings.append(Finding("warning", f"open string: {name}{'-' if chain[-1][1] > 0 else '+'} goes "
                                                   "nowhere, so the string gives no output",
                                        (f"{name}{'-' if chain[-1][1] > 0 else '+'}",)))
                return chain, False
            if len(others) > 1:
                findings.append(Finding("error", "three or more panel terminals meet in the middle of a string; "
                                                 "patch each string in series and join strings only at the output",
                                        tuple(f"{s}{'+' if e > 0 else '-'}" for s, e in others)))
                return chain, False
            nxt, nxt_end = others[0]
            chain.append((nxt, nxt_end))
            current = nxt
            here = node[f"{nxt}{'-' if nxt_end > 0 else '+'}"]
        return chain, True

    def _posts_at(self, n: int, node: dict[str, int]) -> bool:
        return any(node[t] == n for t in ("CHG OUT+", "CHG OUT-", "A+", "A-", "BAT+", "BAT-"))

    def _output_path(self, node, findings) -> tuple[str, int]:
        out_p, out_m = node["CHG OUT+"], node["CHG OUT-"]
        a_p, a_m = node["A+"], node["A-"]
        bat_p, bat_m = node["BAT+"], node["BAT-"]
        if bat_p == bat_m:
            findings.append(Finding("error", "the bank's + and − are joined: that short-circuits the battery",
                                    ("BAT+", "BAT-")))
            return "open", 0
        if (a_p == bat_p and a_m == bat_m) or (a_p == bat_m and a_m == bat_p):
            findings.append(Finding("error", "the ammeter is across the bank: an ammeter goes in series with one "
                                             "lead, never across the battery", ("A+", "A-")))
            return "open", 0
        reach = {lead: self._reach(o, a_p, a_m, bat_p, bat_m) for lead, o in (("+", out_p), ("-", out_m))}
        if any(r is not None and r[0] != lead for lead, r in reach.items()):
            findings.append(Finding("error", "the charger's output is patched to the bank the wrong way round: "
                                             "CHG OUT+ must reach BAT+ (through the ammeter) and CHG OUT- BAT-",
                                    ("CHG OUT+", "BAT+")))
            return "reversed", 0
        if reach["+"] is None or reach["-"] is None:
            if self._touched("CHG OUT+") or self._touched("CHG OUT-") or self._touched("BAT+"):
                findings.append(Finding("warning", "the charger's output does not reach the bank: patch CHG OUT+ to "
                                                   "A+, A- to BAT+ and CHG OUT- to BAT-", ("CHG OUT+", "BAT+")))
            return "open", 0
        # the charging current flows out of CHG OUT+ and back into CHG OUT-
        lead_ok = {"+": (reach["+"][1], reach["+"][2]), "-": (reach["-"][1], -reach["-"][2])}
        kinds = [lead_ok["+"][0], lead_ok["-"][0]]
        if kinds == ["direct", "direct"]:
            findings.append(Finding("note", "the bank is patched straight to the charger: the ammeter is not in the "
                                            "lead, so it reads nothing", ("A+", "A-")))
            return "direct", 0
        if kinds == ["ammeter", "ammeter"]:
            findings.append(Finding("error", "the ammeter cannot be in both leads", ("A+", "A-")))
            return "open", 0
        sign = lead_ok["+"][1] or lead_ok["-"][1]
        if sign < 0:
            findings.append(Finding("note", "the ammeter is patched the wrong way round: it reads the charging "
                                            "current as negative", ("A+", "A-")))
        return "ammeter", sign

    @staticmethod
    def _reach(o, a_p, a_m, bat_p, bat_m):
        """Which bank terminal the charger output node o reaches: ("+"/"-", "direct"/"ammeter", sign), or None.

        sign is +1 when the current leaving o enters the ammeter at A+ (the ammeter reads it positive)."""
        for bank, b in (("+", bat_p), ("-", bat_m)):
            if o == b:
                return bank, "direct", 0
        for bank, b in (("+", bat_p), ("-", bat_m)):
            if o == a_p and a_m == b:
                return bank, "ammeter", 1
            if o == a_m and a_p == b:
                return bank, "ammeter", -1
        return None
