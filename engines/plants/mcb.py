"""Miniature circuit breaker: thermal bimetal + magnetic release, trip-free handle (rigs/SPEC.md 7.1).

The bimetal's temperature rise θ (1 = trip) follows dθ/dt = ((I / 1.30 In)² − θ) / τ with τ = 40 s,
and cools with the same τ when the current stops, so a hot re-close trips sooner. The magnetic
release trips when the current stays above its threshold (C curve: 7.5 In rms; √2 higher on DC,
where there is no peak above the mean) for 10 ms. For constant current both are solved in closed
form, so a step of any length gives the exact trip instant. This meets IEC 60898-1: no trip at
1.13 In, a trip within 1 h at 1.45 In, 1-60 s at 2.55 In, none below 0.1 s at the curve's lower
magnetic limit and a trip below 0.1 s at its upper one.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

# The instantaneous release of each curve, in multiples of In: the middle of the IEC 60898-1 band
# (B 3-5, C 5-10, D 10-20 In), as a real breaker's tolerance is centred.
MAGNETIC_MULTIPLE = {"B": 4.0, "C": 7.5, "D": 15.0}
# The band itself: below the lower limit no trip within 0.1 s, at the upper limit a trip within 0.1 s.
MAGNETIC_BAND = {"B": (3.0, 5.0), "C": (5.0, 10.0), "D": (10.0, 20.0)}

ON, OFF, TRIPPED = "ON", "OFF", "TRIPPED"


@dataclass(frozen=True)
class MCBRating:
    """A breaker's rating and model constants (spec 7.1: AC MCB 1-5 are C3, the charger's DC C10)."""
    rating_a: float = 3.0
    curve: str = "C"
    dc: bool = False
    poles: int = 3
    tau_s: float = 40.0  # bimetal heating and cooling time constant
    thermal_multiple: float = 1.30  # the steady current that just reaches θ = 1, in In
    magnetic_delay_s: float = 0.010

    def __post_init__(self):
        if self.curve not in MAGNETIC_MULTIPLE:
            raise ValueError(f"unknown MCB curve '{self.curve}'; use B, C or D")
        if not self.rating_a > 0:
            raise ValueError(f"an MCB rating must be above 0 A (got {self.rating_a:g} A)")

    @property
    def magnetic_threshold_a(self) -> float:
        """The current above which the magnetic release acts (DC: √2 higher than AC rms)."""
        return MAGNETIC_MULTIPLE[self.curve] * self.rating_a * (math.sqrt(2.0) if self.dc else 1.0)

    def theta_steady(self, current_a: float) -> float:
        """The bimetal's final θ at a constant current."""
        return (current_a / (self.thermal_multiple * self.rating_a)) ** 2

    def thermal_time(self, current_a: float, theta: float = 0.0) -> float:
        """Seconds from θ to the thermal trip at a constant current (inf if it never gets there)."""
        if theta >= 1.0:
            return 0.0
        final = self.theta_steady(current_a)
        if final <= 1.0:
            return math.inf
        return self.tau_s * math.log((final - theta) / (final - 1.0))

    def trip_time(self, current_a: float, theta: float = 0.0) -> float:
        """Seconds to a trip at a constant current from θ (0 = cold); inf when it never trips."""
        thermal = self.thermal_time(current_a, theta)
        if current_a > self.magnetic_threshold_a:
            return min(thermal, self.magnetic_delay_s)
        return thermal


def trip_time_from_cold(rating: MCBRating, current_a: float) -> float | None:
    """The trip time of `labpanel mcb`: seconds, or None when the current never trips the breaker."""
    t = rating.trip_time(current_a)
    return None if math.isinf(t) else t


class MCB:
    """One breaker with its handle and its slow state (bimetal θ, magnetic timer). Not thread-safe.

    The handle is ON, OFF or TRIPPED (drawn between ON and OFF). A trip moves it to TRIPPED and opens
    all poles; it is trip-free: `switch_on` from TRIPPED does nothing, the student must push it to OFF
    first (`switch_off`), then ON; closing onto a fault simply trips it again. `advance(current, dt)`
    moves time on with the current that flowed (0 when open) and says when it tripped.
    """

    def __init__(self, rating: MCBRating | None = None, name: str = "MCB"):
        self.rating = rating or MCBRating()
        self.name = name
        self.handle = OFF
        self.theta = 0.0
        self.magnetic_s = 0.0  # how long the current has been above the magnetic threshold
        self.trip_cause: str | None = None  # "thermal" or "magnetic" after a trip

    @property
    def closed(self) -> bool:
        return self.handle == ON

    def switch_on(self) -> bool:
        """Push the handle to ON; False (nothing happens) when it sits at TRIPPED."""
        if self.handle == TRIPPED:
            return False
        self.handle = ON
        return True

    def switch_off(self) -> None:
        """Push the handle to OFF (also the first half of resetting a tripped breaker)."""
        self.handle = OFF
        self.magnetic_s = 0.0

    def time_to_trip(self, current_a: float) -> float:
        """Seconds until this current trips it from its present state (inf: never, or open)."""
        if not self.closed:
            return math.inf
        thermal = self.rating.thermal_time(current_a, self.theta)
        if current_a > self.rating.magnetic_threshold_a:
            return min(thermal, max(0.0, self.rating.magnetic_delay_s - self.magnetic_s))
        return thermal

    def advance(self, current_a: float, dt: float) -> float | None:
        """Let `current_a` flow for `dt` seconds; returns the time within dt of a trip, else None.

        On a trip the state stops at the trip instant (the contacts open, so no more current); the
        rest of the interval the bimetal cools (call it again with 0 A for the remainder).
        """
        current_a = current_a if self.closed else 0.0
        t_trip = self.time_to_trip(current_a)
        run = min(dt, t_trip)
        final = self.rating.theta_steady(current_a)
        self.theta = final + (self.theta - final) * math.exp(-run / self.rating.tau_s)
        if current_a > self.rating.magnetic_threshold_a:
            self.magnetic_s += run
        else:
            self.magnetic_s = 0.0
        if t_trip <= dt:
            self.trip_cause = "thermal" if self.theta >= 1.0 - 1e-9 else "magnetic"
            self.handle = TRIPPED
            self.magnetic_s = 0.0
            return t_trip
        return None

    def cool(self, dt: float) -> None:
        """No current for dt seconds (open, or nothing flowing)."""
        self.theta *= math.exp(-dt / self.rating.tau_s)
        self.magnetic_s = 0.0
