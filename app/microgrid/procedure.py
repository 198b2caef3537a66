"""The manual's two "For Battery Charging" procedures as steps with a check each.

Rig 1 (Exp. F, "Power quality improvement ... using FACTS") has four steps, rig 2 (Exp. S,
"Reactive power compensation ... using STATCOM") five: rig 2 splits the patching in two and asks
for the panels in series to give 10-20 % more than the bank's rating. Each check reads the
window's readings (``BenchBinding.read``); a step is done when its check and every earlier one
pass, so the list shows the student where they are.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

MPP_TOLERANCE = 0.02  # within 2 % of the array's maximum power counts as "at the maximum power point"


@dataclass(frozen=True)
class Step:
    number: int
    text: str  # the manual's words
    hint: str  # how to do it in LabPanel
    check: Callable[[dict], bool]


@dataclass(frozen=True)
class Procedure:
    title: str
    steps: tuple[Step, ...]

    def progress(self, readings: dict) -> list[bool]:
        done, so_far = [], True
        for step in self.steps:
            so_far = so_far and bool(step.check(readings))
            done.append(so_far)
        return done


def rating_checked(r: dict) -> bool:
    return r["rating_checked"]


def array_to_charger(r: dict) -> bool:
    """The array on the charger's input the right way round, the charger's output through the ammeter."""
    return r["panels_in_series"] > 0 and r["at_charger"] and r["output_patched"] and not r["blocking"]


def series_for_bank(r: dict) -> bool:
    """10-20 % above the 300 V bank: 4 panels of 90 V = 360 V (spec G1)."""
    return 1.10 <= r["patched_rated_V"] / r["bank_rated_V"] <= 1.20 and not r["blocking"]


def charger_ready(r: dict) -> bool:
    """On, protection reset (the bench latches it at switch-on), the rail read, the MCB closed."""
    return r["power"] and not r["protection"] and r["rail_checked"] and r["mcb"] == "on"


def at_mpp(r: dict) -> bool:
    return (r["pwm"] and r["mpp_W"] > 0 and r["pv_P"] >= (1 - MPP_TOLERANCE) * r["mpp_W"]
            and r["ammeter_A"] > 0)


RATING = Step(1, "Check the voltage rating of series connected battery bank.",
              "Press “Rating plate” on the battery bank: 25 × 12 V, 42 Ah = 300 V, 42 Ah.", rating_checked)
SWITCH_ON = ("Switch on the {device}, reset the protection circuit on it and check the DC rail voltage. "
             "Switch on the MCB on the battery charger.")
SWITCH_ON_HINT = ("Charger power ON, press Reset, read the DC rail voltage (the array's open-circuit "
                  "voltage before the MCB closes), then click the Charger MCB to ON.")
PWM = "Switch on the {pwm} and increase the duty ratio of PWM signal to obtain maximum power point."
PWM_HINT = ("PWM generator ON, then hold ▲ Duty: the green point climbs the P-V curve to the star (the "
            "maximum power point) and the charging current rises; past it the power falls again.")

RIG_1 = Procedure("Battery charging, rig 1 (Exp. F, FACTS)", (
    RATING,
    Step(2, "Connect the output of the solar-wind wiring panel to the hybrid power controller. Connect the "
            "output terminals of the hybrid power controller to the battery bank through an ammeter.",
         "On the wiring panel, link the panels in series (+ of one to - of the next) and patch the string's "
         "ends to the charger input posts. The charger's output reaches the bank through the ammeter.",
         array_to_charger),
    Step(3, SWITCH_ON.format(device="hybrid power controller"), SWITCH_ON_HINT, charger_ready),
    Step(4, PWM.format(pwm="dsPIC based PWM generator"), PWM_HINT, at_mpp),
))

RIG_2 = Procedure("Battery charging, rig 2 (Exp. S, STATCOM)", (
    RATING,
    Step(2, "From the solar-wind wiring panel, connect the required number of solar panels in series so that "
            "the total output voltage is 10 – 20% more than the voltage rating of battery bank. The voltage "
            "rating of each solar panel is 90 volts.",
         "300 V + 10-20 % = 330-360 V: four panels of 90 V in series (360 V). Three give 270 V, five 450 V.",
         series_for_bank),
    Step(3, "Now connect the output terminals of solar cell wiring panel to the input terminals of the battery "
            "charger. Connect the output terminals of battery charger to the battery bank through an ammeter.",
         "Patch the string's + end to the charger input + post and its - end to the - post.",
         array_to_charger),
    Step(4, SWITCH_ON.format(device="battery charger"), SWITCH_ON_HINT, charger_ready),
    Step(5, PWM.format(pwm="DSPIC based PWM generator"), PWM_HINT, at_mpp),
))

PROCEDURES = (RIG_1, RIG_2)
