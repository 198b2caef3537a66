"""The hybrid microgrid and battery charging (spec `rigs/SPEC.md` section 5), Qt-free.

One idea per module:

- `pv`: the 90-V panel (single-diode De Soto model), strings in series and in parallel, mismatch.
- `wind`: turbine Cp(λ, β), PMSG, diode rectifier, boost converter; the chain's steady MPP.
- `charger`: the buck-boost battery charger (duty in 1 % steps, stages, protections); steady points.
- `battery`: the 25-block Tremblay lead-acid bank.
- `kernel`: the compiled time-stepped loop of all of them with the DC bus (loads, inverters).
- `model`: `MicrogridModel`, the readable face of the kernel (what the bench and the CLI drive).
- `observations`: the battery-charging observation table (spec G26).
"""
from labpanel.engines.plants.microgrid.battery import BANK, BLOCK, BankRatings, BankState, LeadAcidBank, LeadAcidBlock
from labpanel.engines.plants.microgrid.charger import CHARGER, ChargerParams, ChargerPoint, Stage, Trip, steady_point
from labpanel.engines.plants.microgrid.model import (LOOP_STEP_S, SPEED_FACTORS, MicrogridModel, MicrogridReadings)
from labpanel.engines.plants.microgrid.pv import (DATASHEET, PANEL, DeSotoParams, OperatingPoint, PanelConditions,
                                                  PanelDatasheet, PanelInString, PVArray, cell_temperature)
from labpanel.engines.plants.microgrid.wind import WIND, WindChainParams, WindPoint, power_coefficient, wind_mpp

__all__ = [
    "BANK", "BLOCK", "BankRatings", "BankState", "LeadAcidBank", "LeadAcidBlock",
    "CHARGER", "ChargerParams", "ChargerPoint", "Stage", "Trip", "steady_point",
    "LOOP_STEP_S", "SPEED_FACTORS", "MicrogridModel", "MicrogridReadings",
    "DATASHEET", "PANEL", "DeSotoParams", "OperatingPoint", "PanelConditions", "PanelDatasheet", "PanelInString",
    "PVArray", "cell_temperature",
    "WIND", "WindChainParams", "WindPoint", "power_coefficient", "wind_mpp",
]
