"""The FACTS benches' physics (rigs/SPEC.md sections 4, 6, 7): rig parameters, the network solve,
the meters, the converter protections, the rig's slow states and the observation tables. No Qt.

    from labpanel.engines.plants.facts import RigParams, settings_for_mode, solve
    params = RigParams.rig2()
    r = solve(params, settings_for_mode(params, "statcom", load_pct=100, delta_st_deg=-6))
    r.sending.PF, r.receiving.V       # 1.000, 90.6
"""
from labpanel.engines.plants.facts.params import (BASE_I, BASE_V_LN, BASE_Z, SQRT6, BreakerMap, LineParams,
                                                  LoadParams, RigParams, SourceParams, SsscParams, StatcomParams,
                                                  for_rig)
from labpanel.engines.plants.facts.settings import (FAULT_PLACES, LOAD_KINDS, MODES, RigSettings, settings_for_mode,
                                                    source_emf, sssc_injection, statcom_emf)
from labpanel.engines.plants.facts.readings import (EndReading, Readings, RigWarning, SsscReading, StatcomReading,
                                                    pf_label, power_factor)
from labpanel.engines.plants.facts.network import (FactsNetwork, line_abcd, line_admittance_matrix, network_for,
                                                   solve)

__all__ = [
    "BASE_I", "BASE_V_LN", "BASE_Z", "SQRT6", "BreakerMap", "LineParams", "LoadParams", "RigParams", "SourceParams",
    "SsscParams", "StatcomParams", "for_rig", "FAULT_PLACES", "LOAD_KINDS", "MODES", "RigSettings",
    "settings_for_mode", "source_emf", "sssc_injection", "statcom_emf", "EndReading", "Readings", "RigWarning",
    "SsscReading", "StatcomReading", "pf_label", "power_factor", "FactsNetwork", "line_abcd",
    "line_admittance_matrix", "network_for", "solve",
]

from labpanel.engines.plants.facts.protection import ConverterLimits, ConverterProtection  # noqa: E402
from labpanel.engines.plants.facts.rig import (DISPLAY_TAU_S, STEP_S, DisplayFilter, FactsRig, StepResult,  # noqa: E402
                                               TripEvent)

__all__ += ["ConverterLimits", "ConverterProtection", "DISPLAY_TAU_S", "STEP_S", "DisplayFilter", "FactsRig",
            "StepResult", "TripEvent"]
from labpanel.engines.plants.facts.procedure import (ProcedureResult, SourceLimit, best_statcom_angle,  # noqa: E402
                                                     procedure_readings, reactive_only_angle, sending_voltage_index,
                                                     sssc_crossing_angle, voltage_control_point)

__all__ += ["ProcedureResult", "SourceLimit", "best_statcom_angle", "procedure_readings", "reactive_only_angle",
            "sending_voltage_index", "sssc_crossing_angle", "voltage_control_point"]
from labpanel.engines.plants.facts.tables import (QUANTITIES, EndValues, LoadingTable, ObservationSheet,  # noqa: E402
                                                  RegulationRow, observation_sheets)

__all__ += ["QUANTITIES", "EndValues", "LoadingTable", "ObservationSheet", "RegulationRow", "observation_sheets"]
