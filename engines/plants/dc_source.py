"""The DC bus a bench's converters hang on: a protocol, and the default stiff supply.

The FACTS bench draws its converters' DC power from one of these each step; by default a stiff
300 V supply, later the microgrid's battery bank (which implements the same two methods).
"""
from __future__ import annotations

from typing import Protocol, runtime_checkable


@runtime_checkable
class DCSource(Protocol):
    def voltage(self) -> float:
        """Terminal voltage now, volts."""

    def draw(self, power_w: float, seconds: float) -> None:
        """Deliver power_w (negative: take it back, charging) for `seconds`."""


class StiffDCSupply:
    """A laboratory supply that holds its voltage whatever is drawn; it counts the energy."""

    def __init__(self, volts: float = 300.0):
        self.volts = float(volts)
        self.energy_j = 0.0  # delivered so far (negative: absorbed)

    def voltage(self) -> float:
        return self.volts

    def draw(self, power_w: float, seconds: float) -> None:
        self.energy_j += power_w * seconds
