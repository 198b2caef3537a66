"""The protection circuits of the source, STATCOM and SSSC inverters (rigs/SPEC.md 7.2).

Instantaneous overcurrent above 5 A rms held for one cycle (20 ms), overload above 1.2 x 2.5 A for
120 s, DC undervoltage below 262.5 V and overvoltage above 400 V. A trip stops the inverter (it stops
switching: an open circuit) and lights its protection lamp; the latch holds until its reset
button, and nothing else, clears it ("Check whether any protection circuit is activated, and
reset it"). Resetting while the cause persists trips it again at the next step. The overcurrent and
overload timers count while their current is exceeded and start again from zero when it is not.

The overload time is 120 s, not the spec's 60 s: with 60 s a bolted fault at the load (4.17 A, below
the 5 A overcurrent) would trip the source inverter before MCB 1, whose C3 bimetal needs 83 s
there, and spec 7.3 (and selectivity: the breaker nearest the fault clears it) wants MCB 1 first.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

OVERCURRENT, OVERLOAD, DC_UNDERVOLTAGE, DC_OVERVOLTAGE = ("overcurrent", "overload", "DC undervoltage",
                                                          "DC overvoltage")


@dataclass(frozen=True)
class ConverterLimits:
    overcurrent_a: float = 5.0
    overcurrent_s: float = 0.020
    overload_a: float = 1.2 * 2.5
    overload_s: float = 120.0  # > MCB 1's 83 s at a load-end fault (selectivity)
    dc_min_v: float = 262.5
    dc_max_v: float = 400.0


class ConverterProtection:
    """The latch and timers of one inverter's protection circuit. Not thread-safe.

    Call `advance(current, v_dc, dt)` while the inverter is powered and running; it returns the time
    within dt at which it tripped, or None.
    """

    def __init__(self, name: str, limits: ConverterLimits | None = None):
        self.name = name
        self.limits = limits or ConverterLimits()
        self.tripped = False
        self.cause: str | None = None
        self._overcurrent_s = 0.0
        self._overload_s = 0.0

    @property
    def lamp(self) -> bool:
        """The 'protection' lamp: lit while latched."""
        return self.tripped

    def reset(self) -> None:
        """The reset button: the only way to clear the latch."""
        self.tripped = False
        self.cause = None
        self._overcurrent_s = self._overload_s = 0.0

    def trip(self, cause: str) -> None:
        self.tripped = True
        self.cause = cause

    def time_to_trip(self, current_a: float, v_dc: float) -> float:
        """Seconds until a trip at this current and DC voltage (0: at once; inf: never)."""
        if self.tripped:
            return math.inf
        lim = self.limits
        if v_dc < lim.dc_min_v or v_dc > lim.dc_max_v:
            return 0.0
        t = math.inf
        if current_a > lim.overcurrent_a:
            t = max(0.0, lim.overcurrent_s - self._overcurrent_s)
        if current_a > lim.overload_a:
            t = min(t, max(0.0, lim.overload_s - self._overload_s))
        return t

    def _cause(self, current_a: float, v_dc: float) -> str:
        lim = self.limits
        if v_dc < lim.dc_min_v:
            return DC_UNDERVOLTAGE
        if v_dc > lim.dc_max_v:
            return DC_OVERVOLTAGE
        if current_a > lim.overcurrent_a and self._overcurrent_s >= lim.overcurrent_s - 1e-12:
            return OVERCURRENT
        return OVERLOAD

    def advance(self, current_a: float, v_dc: float, dt: float) -> float | None:
        if self.tripped:
            return None
        t = self.time_to_trip(current_a, v_dc)
        run = min(t, dt)
        lim = self.limits
        self._overcurrent_s = self._overcurrent_s + run if current_a > lim.overcurrent_a else 0.0
        self._overload_s = self._overload_s + run if current_a > lim.overload_a else 0.0
        if t <= dt:
            self.trip(self._cause(current_a, v_dc))
            return t
        return None
