"""What the student has set at one instant: the inputs of one network solve (spec 4.3-4.8, 4.9).

The bench (hardware) turns switches, kit keys, breaker handles and protection latches into one
`RigSettings`; the engine solves it. `settings_for_mode` builds the settings of the procedures'
end states (the `labpanel facts --mode` presets).
"""
from __future__ import annotations

import cmath
import math
from dataclasses import dataclass, field, replace

from labpanel.engines.plants.facts.params import SQRT6, RigParams

LOAD_KINDS = ("RL", "RC")
MODES = ("none", "statcom", "sssc", "upfc")
FAULT_PLACES = ("R", "M")


@dataclass(frozen=True)
class RigSettings:
    """One operating point of a rig.

    `closed` is the set of MCB numbers whose contacts are closed (rig 1: 1-5, rig 2: 1-2; spec 4.8).
    The `*_running` flags say that a converter is switching: its power switch is on, its protection
    has not latched and the kit's mode selects it; a converter that is not running is an open
    circuit (its gates are off). Angles are degrees against the source inverter's voltage (G23).
    """
    load_pct: float = 100.0
    load_kind: str = "RL"  # "RL" (inductive) or "RC" (capacitive)
    m_src: float = 110.0 * SQRT6 / 300.0  # source inverter modulation index, 0-1
    m_st: float = 0.0  # STATCOM modulation index, 0-1
    delta_st_deg: float = 0.0  # STATCOM angle
    m_se: float = 0.80  # SSSC modulation index (fixed by the FPGA program, G16)
    theta_se_deg: float = 90.0  # SSSC angle (90 after RESET, G16)
    v_dc: float = 300.0  # the DC bus this step (battery terminal voltage)
    closed: frozenset[int] = field(default_factory=lambda: frozenset({1}))
    source_running: bool = True
    statcom_running: bool = False
    sssc_running: bool = False
    fault: str | None = None  # None, "R" or "M": a bolted three-phase fault there

    def replace(self, **changes) -> "RigSettings":
        if "closed" in changes:
            changes["closed"] = frozenset(changes["closed"])
        return replace(self, **changes)

    def is_closed(self, mcb: int | None) -> bool:
        return mcb is not None and mcb in self.closed


def source_emf(settings: RigSettings) -> float:
    """The source inverter's output magnitude, m * V_dc / sqrt 6 (G3)."""
    return settings.m_src * settings.v_dc / SQRT6 if settings.source_running else 0.0


def statcom_emf(params: RigParams, settings: RigSettings) -> complex:
    """The STATCOM's EMF referred to the line side, n_st * m * V_dc / sqrt 6 at its angle (spec 4.4)."""
    magnitude = params.statcom.ratio * settings.m_st * settings.v_dc / SQRT6
    return _polar(magnitude, settings.delta_st_deg)


def sssc_injection(params: RigParams, settings: RigSettings) -> complex:
    """The series voltage on the line side, (m_se * V_dc / sqrt 6) / n_se at theta_se (spec 4.5)."""
    if params.sssc is None:
        return 0j
    magnitude = settings.m_se * settings.v_dc / SQRT6 / params.sssc.ratio
    return _polar(magnitude, settings.theta_se_deg)


def _polar(magnitude: float, degrees: float) -> complex:
    return cmath.rect(magnitude, degrees * DEG)


DEG = math.pi / 180.0


def settings_for_mode(params: RigParams, mode: str, **values) -> RigSettings:
    """The breakers and running converters at the end of a procedure (the CLI's --mode).

    none: MCB 1 only. statcom: MCB 1 and the STATCOM's breaker, STATCOM running. sssc (rig 1): the SSSC
    sequence done, MCB 1 off, MCB 2, 3, 5 on, SSSC running. upfc (rig 1): both. Other keyword
    arguments set (or override) the RigSettings fields (load_pct, m_st, delta_st_deg, closed, ...).
    """
    if mode not in MODES:
        raise ValueError(f"unknown mode '{mode}'; use one of {', '.join(MODES)}")
    b = params.breakers
    if mode in ("sssc", "upfc") and not params.has_sssc:
        raise ValueError(f"rig {params.rig} has no SSSC; modes sssc and upfc are rig 1's")
    closed = {b.bypass}
    statcom = mode in ("statcom", "upfc")
    sssc = mode in ("sssc", "upfc")
    if statcom:
        closed.add(b.statcom)
    if sssc:
        closed.discard(b.bypass)
        closed.update({b.series_source_side, b.series_line_side, b.sssc})
    fields = {"closed": frozenset(closed), "statcom_running": statcom, "sssc_running": sssc,
              "m_st": params.default_m_st if statcom else 0.0}
    fields.update(values)
    fields["closed"] = frozenset(fields["closed"])
    return RigSettings(**fields)
