"""The 300 V, 42 Ah lead-acid bank: 25 blocks of 12 V in series, each a Tremblay (MATLAB) model (spec 5.7).

Sign: the current i is positive when the bank discharges. The state is the extracted charge `it` (Ah),
the filtered current i* (A, time constant 30 s) and the exponential zone Exp (V per block):

    discharge (i* >= 0):  V = E0 − R·i − K·Q/(Q − it)·(it + i*) + Exp
    charge    (i* <  0):  V = E0 − R·i − k_ch·Q/(it + 0.1·Q)·i* − K·Q/(Q − it)·it + Exp
    dExp/dt = B·|i|·(A·u − Exp)   (t in hours; u = 1 while charging, 0 while discharging)

State of charge is 1 − it/42 Ah (the nameplate), while the fitted capacity Q is 44.1 Ah. Charge goes in
with a coulombic efficiency of 0.90; a full bank (it = 0) turns further charge into gas, not state.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from numba import njit

BLOCKS = 25


@dataclass(frozen=True)
class LeadAcidBlock:
    """One 12 V, 42 Ah block (spec 5.7, fitted to a C10 curve)."""

    e0: float = 12.6381  # V
    r: float = 0.006  # Ω
    k: float = 0.00386  # V/Ah, polarisation (discharge)
    k_charge: float = 0.0698  # V/Ah, polarisation resistance while charging
    a: float = 0.2533  # V, exponential zone amplitude
    b: float = 1.4286  # 1/Ah, exponential zone inverse time constant
    q: float = 44.1  # Ah, fitted maximum capacity
    nominal_ah: float = 42.0  # Ah, nameplate: SOC = 1 − it/nominal_ah
    filter_tau_s: float = 30.0  # s, i* = i filtered
    coulombic_efficiency: float = 0.90


@dataclass(frozen=True)
class BankRatings:
    """The bank (spec 5.7) and the charger's set points per block (spec 5.6)."""

    blocks: int = BLOCKS
    low_voltage_disconnect: float = 10.5 * BLOCKS  # V: 262.5 V
    reconnect_voltage: float = 12.0 * BLOCKS  # V: loads come back once the bank recovers to 300 V
    absorption_voltage: float = 14.4 * BLOCKS  # V: 360 V
    float_voltage: float = 13.65 * BLOCKS  # V: 341.25 V
    max_charge_current: float = 10.5  # A = 0.25 C


BLOCK = LeadAcidBlock()
BANK = BankRatings()


@njit(cache=True)
def block_voltage(i, it, i_star, exp_zone, e0, r, k, k_charge, q):
    """Terminal voltage (V) of one block at current i (A, + discharge) in the state (it, i*, Exp)."""
    it = min(max(it, 0.0), 0.999 * q)
    if i_star >= 0.0:
        return e0 - r * i - k * q / (q - it) * (it + i_star) + exp_zone
    return e0 - r * i - k_charge * q / (it + 0.1 * q) * i_star - k * q / (q - it) * it + exp_zone


@njit(cache=True)
def block_step(i, it, i_star, exp_zone, dt, a, b, q, tau, eta_c):
    """Advance the block's state by dt seconds at current i; returns (it, i*, Exp)."""
    hours = dt / 3600.0
    if i >= 0.0:
        it = it + i * hours
        u = 0.0
    else:
        it = it + eta_c * i * hours
        u = 1.0
    if it < 0.0:
        it = 0.0  # full: the rest of the charge gasses
    if it > 0.999 * q:
        it = 0.999 * q
    # exact update of the first-order filters over dt (stable at any step)
    i_star = i + (i_star - i) * math.exp(-dt / tau)
    rate = b * abs(i) * hours
    exp_zone = a * u + (exp_zone - a * u) * math.exp(-rate)
    return it, i_star, exp_zone


@dataclass
class BankState:
    """The bank's state: extracted charge (Ah), filtered current (A), exponential zone (V per block)."""

    it: float
    i_star: float = 0.0
    exp_zone: float = 0.0

    @classmethod
    def at_soc(cls, soc: float, block: LeadAcidBlock = BLOCK) -> "BankState":
        """A bank at rest at state of charge `soc` (0..1), as left by a C10 discharge from full.

        The exponential zone is A after a full charge and decays with the charge taken out since:
        A·exp(−B·it). So a full bank rests at 322.3 V and one at 20 % at 302.3 V (spec 6.8).
        """
        if not math.isfinite(soc) or not 0.0 <= soc <= 1.0:
            raise ValueError(f"state of charge {soc:g} is outside 0 to 1 (0 to 100 %); give a fraction such as 0.5")
        it = (1.0 - soc) * block.nominal_ah
        return cls(it=it, i_star=0.0, exp_zone=block.a * math.exp(-block.b * it))

    def soc(self, block: LeadAcidBlock = BLOCK) -> float:
        return 1.0 - self.it / block.nominal_ah


class LeadAcidBank:
    """The 25-block bank: terminal voltage, state of charge and time stepping (not thread-safe by itself)."""

    def __init__(self, soc: float = 1.0, block: LeadAcidBlock = BLOCK, ratings: BankRatings = BANK) -> None:
        self.block = block
        self.ratings = ratings
        self.state = BankState.at_soc(soc, block)

    @property
    def soc(self) -> float:
        return self.state.soc(self.block)

    def voltage(self, current: float = 0.0) -> float:
        """Bank terminal voltage (V) at `current` (A, + discharge) in the present state."""
        b, s = self.block, self.state
        return self.ratings.blocks * block_voltage(current, s.it, s.i_star, s.exp_zone, b.e0, b.r, b.k, b.k_charge, b.q)

    def open_circuit_voltage(self) -> float:
        """What the bank's meter reads with no current flowing, in the present (polarised) state."""
        return self.voltage(0.0)

    def step(self, current: float, dt: float) -> None:
        """Advance by dt seconds carrying `current` (A, + discharge)."""
        b, s = self.block, self.state
        s.it, s.i_star, s.exp_zone = block_step(current, s.it, s.i_star, s.exp_zone, dt, b.a, b.b, b.q,
                                                b.filter_tau_s, b.coulombic_efficiency)

    def settle(self, current: float) -> None:
        """Put the filters where a long run at `current` leaves them (i* = i, Exp at its end value), keeping it."""
        s, b = self.state, self.block
        s.i_star = current
        s.exp_zone = b.a if current < 0.0 else s.exp_zone

    def current_for_power(self, power_w: float) -> float:
        """The current (A, + discharge) at which the bank delivers `power_w` (W) from its present state.

        V = E − R_bank·i and P = V·i give i = (E − √(E² − 4·R·P)) / (2R); a charge is a negative power.
        """
        e = self.voltage(0.0)
        r = self.ratings.blocks * self.block.r
        disc = e * e - 4.0 * r * power_w
        if disc < 0.0:
            return e / (2.0 * r)  # beyond the bank's maximum power: the most it can give
        return (e - math.sqrt(disc)) / (2.0 * r)
