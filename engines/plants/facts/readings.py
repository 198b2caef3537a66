"""What the bench's meters and displays show after one solve (spec 4.7), as plain frozen data.

Conventions (spec section 0): V line-to-neutral rms, I line current rms, P and Q three-phase totals
in kW / kVAR, positive in the meter's arrow direction (source -> line -> load) and, for a converter,
positive when it supplies the network; PF is a magnitude, Q's sign tells lag (+) or lead (-).

Every solve makes new reading objects and nothing keeps them, so they are safe to hand to another
thread; they are plain (slotted, not frozen) dataclasses because a frozen one costs six times as
much to build, and the bench builds five of them per step. Treat them as read-only.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

from labpanel.engines.plants.facts.settings import RigSettings


def _plain(x: float) -> float:
    """-0.0 printed as 0.0."""
    return x + 0.0


def power_factor(p: float, q: float) -> float:
    """|P| / |S|; NaN when nothing flows (a meter shows '---')."""
    s = math.hypot(p, q)
    return abs(p) / s if s > 1e-12 else math.nan


def pf_label(pf: float, q: float) -> str:
    """'0.800 lag', '0.996 lead', '1.000', or '---' (the meter's text)."""
    if math.isnan(pf):
        return "---"
    text = f"{pf:.3f}"
    if text == "1.000":
        return text
    return f"{text} {'lag' if q > 0 else 'lead'}"


@dataclass(slots=True)
class EndReading:
    """A multifunction meter (sending end at S, receiving end at R)."""
    V: float
    I: float
    P_kW: float
    Q_kVAR: float
    PF: float
    v_phasor: complex = 0j  # for the waveform view: angle against the source inverter's voltage
    i_phasor: complex = 0j

    @classmethod
    def from_phasors(cls, v: complex, i: complex) -> "EndReading":
        s = 3.0 * v * i.conjugate()
        p, q = s.real / 1000.0, s.imag / 1000.0
        return cls(V=abs(v), I=abs(i), P_kW=p, Q_kVAR=q, PF=power_factor(p, q), v_phasor=v, i_phasor=i)

    @property
    def lagging(self) -> bool:
        return self.Q_kVAR > 0

    @property
    def reverse_power(self) -> bool:
        return self.P_kW < 0

    @property
    def pf_text(self) -> str:
        return pf_label(self.PF, self.Q_kVAR)

    def as_dict(self) -> dict:
        return {"V": _plain(self.V), "I": _plain(self.I), "P_kW": _plain(self.P_kW), "Q_kVAR": _plain(self.Q_kVAR),
                "PF": None if math.isnan(self.PF) else _plain(self.PF)}


@dataclass(slots=True)
class StatcomReading:
    """The STATCOM's display: its current, the power it supplies at its PCC, its set angle and index."""
    I: float
    P_kW: float
    Q_kVAR: float  # "Reactive power supplied by STATCOM" (G24)
    angle_deg: float
    m: float
    emf_V: float  # line-side EMF magnitude
    dc_power_kW: float  # drawn from the DC bus (negative: charging it)
    connected: bool  # breaker closed and inverter running

    def as_dict(self) -> dict:
        return {"I": _plain(self.I), "P_kW": _plain(self.P_kW), "Q_kVAR": _plain(self.Q_kVAR),
                "angle_deg": _plain(self.angle_deg), "m": _plain(self.m)}


SERIES_STATES = ("bypassed", "injecting", "open winding", "dead")


@dataclass(slots=True)
class SsscReading:
    """The SSSC's display: the injected amplitude ("Amplitude of SSSC"), its angle and power (spec 4.5)."""
    amplitude_V: float  # measured |V_se| on the line side; 0 when not injecting
    angle_deg: float  # set angle against the source voltage
    P_kW: float  # supplied into the line
    Q_kVAR: float
    angle_to_current_deg: float  # angle of V_se relative to the line current (+90 = purely capacitive)
    winding_V: float  # voltage on the open inverter-side winding (G17), else 0
    state: str  # one of SERIES_STATES: how the series path is connected
    dc_power_kW: float

    def as_dict(self) -> dict:
        return {"amplitude_V": _plain(self.amplitude_V), "angle_deg": _plain(self.angle_deg),
                "P_kW": _plain(self.P_kW), "Q_kVAR": _plain(self.Q_kVAR)}


WARNING_TEXTS = {
    "line_overvoltage": "line overvoltage: {value:.1f} V on the line, above its {limit:.0f} V (220 V L-L) rating",
    "line_overcurrent": "line overcurrent: {value:.2f} A, above the line's {limit:g} A short-circuit strength",
    "line_overload": "overload: {value:.2f} A in the line, above its {limit:g} A rating",
    "statcom_overload": "STATCOM overload: {value:.2f} A, above its {limit:g} A rating",
    "open_series_winding": "series transformer's inverter winding is open: {value:.0f} V on it and the line "
                           "current magnetizes the transformer; switch on MCB 5",
    "line_dead": "the line is not connected to the source: close MCB 1, or MCB 2 and MCB 3",
}


class RigWarning:
    """A condition the bench shows as a warning (no trip): code for programs, text for the student.

    The engine's own warnings carry a code of WARNING_TEXTS, the offending quantity (value, V or A)
    and what it exceeds (limit), and format their text only when it is read; a caller may give its
    own text instead: RigWarning("source_saturated", "the source inverter is at 100 % ...").
    """
    __slots__ = ("code", "value", "limit", "_text")

    def __init__(self, code: str, text: str | None = None, value: float = 0.0, limit: float = 0.0):
        self.code, self.value, self.limit, self._text = code, value, limit, text

    @property
    def text(self) -> str:
        if self._text is None:
            return WARNING_TEXTS[self.code].format(value=self.value, limit=self.limit)
        return self._text

    def __eq__(self, other) -> bool:
        return isinstance(other, RigWarning) and (self.code, self.text) == (other.code, other.text)

    def __hash__(self) -> int:
        return hash((self.code, self.text))

    def __repr__(self) -> str:
        return f"RigWarning({self.code!r}, {self.text!r})"


@dataclass(slots=True)
class Readings:
    """Everything one solve gives: both meters, the converters' displays, the line, the DC bus."""
    settings: RigSettings
    sending: EndReading
    receiving: EndReading
    statcom: StatcomReading
    sssc: SsscReading
    v_midpoint: float
    node_voltages: tuple[complex, ...]  # S', n1 ... n10
    max_section_current: float
    voltage_regulation_pct: float  # the lab's VR = (|V_S| - |V_R|) / |V_R| * 100 (G13)
    textbook_regulation_pct: float  # (|V_S| / |A| - |V_R|) / |V_R| * 100, A of the line alone (G13)
    dc_power_kW: float  # drawn from the DC bus by all converters (negative: charging it)
    converter_currents: dict = field(default_factory=dict)  # "source", "statcom", "sssc" -> A rms
    warnings: tuple[RigWarning, ...] = ()

    @property
    def dc_power_w(self) -> float:
        """What the DC source delivers this step, all converters together (DCSource.draw takes it)."""
        return self.dc_power_kW * 1000.0

    @property
    def dc_current_a(self) -> float:
        """The battery current this step (positive: discharging), from the DC power and the bus voltage."""
        v_dc = self.settings.v_dc
        return self.dc_power_kW * 1000.0 / v_dc if v_dc > 0 else 0.0

    @property
    def converters_dc_power_kW(self) -> float:
        """What the battery gives the STATCOM and SSSC together (spec 4.6: the UPFC's shared DC bus)."""
        return self.statcom.dc_power_kW + self.sssc.dc_power_kW

    def as_dict(self) -> dict:
        """The `labpanel facts --json` object (issue 11): exactly these keys."""
        vr = self.voltage_regulation_pct
        return {"sending": self.sending.as_dict(), "receiving": self.receiving.as_dict(),
                "statcom": self.statcom.as_dict(), "sssc": self.sssc.as_dict(),
                "voltage_regulation_pct": None if math.isnan(vr) else vr}
