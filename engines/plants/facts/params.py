"""Rig parameters of the two FACTS benches (rigs/SPEC.md sections 4.1-4.8), with a preset for each rig.

Everything is per phase of the star equivalent, line side, in ohms, henries, farads and volts; the
bases are 220 V L-L (127.0 V L-N) and 2.5 A, the line's nameplate (spec section 0).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

FREQUENCY_HZ = 50.0
OMEGA = 2.0 * math.pi * FREQUENCY_HZ
BASE_V_LN = 220.0 / math.sqrt(3.0)
BASE_I = 2.5
BASE_Z = BASE_V_LN / BASE_I  # 50.81 ohm: the 100 % load's |Z| (G10)
SQRT6 = math.sqrt(6.0)  # space-vector PWM: V_LN = m * V_dc / sqrt(6) (G3)



@dataclass(frozen=True)
class LineParams:
    """The artificial line: identical pi sections, half the section's C at each end (spec 4.1, G4)."""
    sections: int = 10
    r_ohm: float = 0.42  # per section
    l_h: float = 8.0e-3  # per section (2.513 ohm at 50 Hz)
    c_f: float = 1.25e-6  # per section, split 0.625 uF at each end
    rating_a: float = 2.5  # nameplate current
    short_circuit_strength_a: float = 5.0  # above it the iron cores are over-stressed: "line overcurrent"
    rating_v_ln: float = BASE_V_LN  # 220 V L-L: above it "line overvoltage" (warning only)

    @property
    def z_section(self) -> complex:
        return complex(self.r_ohm, OMEGA * self.l_h)

    @property
    def y_half_shunt(self) -> complex:
        return complex(0.0, OMEGA * self.c_f / 2.0)

    @property
    def midpoint(self) -> int:
        return self.sections // 2


@dataclass(frozen=True)
class LoadParams:
    """Star, constant impedance: 100 % = |Z| of BASE_Z at PF 0.8, x % = admittance * x/100 (spec 4.2, G10)."""
    z_full_ohm: float = BASE_Z
    power_factor: float = 0.8
    max_pct: float = 150.0

    def admittance(self, load_pct: float, kind: str) -> complex:
        """Per-phase admittance of the load bank at load_pct of kind 'RL' (lagging) or 'RC' (leading)."""
        if load_pct <= 0.0:
            return 0j
        sin_phi = math.sqrt(1.0 - self.power_factor ** 2)
        sign = 1.0 if kind == "RL" else -1.0
        z = complex(self.power_factor, sign * sin_phi) * self.z_full_ohm
        return (load_pct / 100.0) / z


@dataclass(frozen=True)
class SourceParams:
    """The source inverter (IPM): magnitude only, angle 0 = the reference of every angle (spec 4.3, G23)."""
    z_filter_ohm: complex = 0j  # stiff by default; 0.2 + j0.63 ohm (2 mH) for realism
    efficiency: float = 0.95


@dataclass(frozen=True)
class StatcomParams:
    """The STATCOM inverter behind its coupling transformer and tie reactor (spec 4.4, G5, G8)."""
    pcc: str = "R"  # "R" (rig 1) or "M" (rig 2)
    z_coupling_ohm: complex = complex(0.3, OMEGA * 20e-3)  # 20 mH: 0.124 pu, inside the manual's 0.1-0.15
    ratio: float = 1.0  # line-side / inverter-side voltage of the coupling transformer
    efficiency: float = 0.95
    rating_a: float = 2.5


@dataclass(frozen=True)
class SsscParams:
    """The SSSC's series transformer between S and S' and its inverter (spec 4.5, G16, G17)."""
    z_leakage_ohm: complex = complex(0.2, OMEGA * 3.2e-3)  # line side
    x_magnetizing_ohm: float = OMEGA * 0.6  # 188.5 ohm line side: in series when the inverter side is open
    ratio: float = 2.0  # inverter : line
    m_fixed: float = 0.80  # the FPGA program's amplitude (G16): 49.0 V on the line side at 300 V
    theta_after_reset_deg: float = 90.0
    efficiency: float = 0.95


@dataclass(frozen=True)
class BreakerMap:
    """Which MCB number switches what (spec 4.8, G21); None where the rig has no such breaker."""
    bypass: int = 1  # S -> S' directly (rig 2: its only source breaker)
    series_source_side: int | None = 2  # series transformer line winding, source side
    series_line_side: int | None = 3  # series transformer line winding, line side
    statcom: int = 4
    sssc: int | None = 5  # SSSC inverter -> series transformer inverter winding

    @property
    def numbers(self) -> tuple[int, ...]:
        found = {self.bypass, self.statcom, self.series_source_side, self.series_line_side, self.sssc}
        return tuple(sorted(n for n in found if n is not None))


@dataclass(frozen=True)
class RigParams:
    """One bench: rig 1 (FPGA kit, MCB 1-5, STATCOM at R, SSSC) or rig 2 (DSP kit, MCB 1-2, STATCOM at M).

    Use `RigParams.rig1()` / `RigParams.rig2()` (or `for_rig(n)`); every field can be changed with
    `dataclasses.replace` for an instructor's exploration (e.g. the STATCOM bus M or R).
    """
    rig: int = 1
    line: LineParams = field(default_factory=LineParams)
    load: LoadParams = field(default_factory=LoadParams)
    source: SourceParams = field(default_factory=SourceParams)
    statcom: StatcomParams = field(default_factory=StatcomParams)
    sssc: SsscParams | None = field(default_factory=SsscParams)
    breakers: BreakerMap = field(default_factory=BreakerMap)
    receiving_meter_at_load: bool = False  # rig 1: line side of the STATCOM/load node; rig 2: at the load
    default_m_st: float = 0.95  # the procedure's STATCOM modulation index (step 5 / step 15)
    fault_ohm: float = 1e-6  # a bolted fault

    @classmethod
    def rig1(cls) -> "RigParams":
        return cls()

    @classmethod
    def rig2(cls) -> "RigParams":
        return cls(rig=2, statcom=StatcomParams(pcc="M", ratio=127.0 / 110.0), sssc=None,
                   breakers=BreakerMap(bypass=1, series_source_side=None, series_line_side=None, statcom=2,
                                       sssc=None),
                   receiving_meter_at_load=True, default_m_st=0.80)

    @property
    def has_sssc(self) -> bool:
        return self.sssc is not None

    @property
    def statcom_node(self) -> int:
        return self.line.midpoint if self.statcom.pcc == "M" else self.line.sections


def for_rig(rig: int) -> RigParams:
    """The preset of rig 1 or rig 2."""
    if rig == 1:
        return RigParams.rig1()
    if rig == 2:
        return RigParams.rig2()
    raise ValueError(f"there is no rig {rig}; the FACTS benches are rig 1 (FPGA kit) and rig 2 (DSP kit)")
