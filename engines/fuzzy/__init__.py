"""Fuzzy inference: Mamdani and Sugeno systems with MATLAB's semantics, `.fis` files, a compiled form.

    from labpanel.engines.fuzzy import read_fis
    fis = read_fis("tipper.fis")
    fis.evaluate([2, 1])            # -> array([7.0169...]); .clipped / .no_rule_fired say what happened
    fis.evaluate(batch)             # (N, n_inputs) -> (N, n_outputs)

Inside a numba kernel use ``engines.fuzzy.compiled`` (``pack``, ``work_size``, ``evaluate_packed``).
"""
from labpanel.engines.fuzzy import compiled as _compiled  # noqa: F401 - gives FIS.evaluate its one-point path
from labpanel.engines.fuzzy.builtin import automf, fuzzy_pid, load_builtin, speed_controller
from labpanel.engines.fuzzy.errors import FISError, FISWarning
from labpanel.engines.fuzzy.fisfile import format_fis, parse_fis_text, read_fis, write_fis
from labpanel.engines.fuzzy.mf import (
    MF_PARAMS, dsigmf, evaluate_mf, gauss2mf, gaussmf, gbellmf, pimf, psigmf, sigmf, smf, trapmf, trimf, zmf,
)
from labpanel.engines.fuzzy.model import FIS, EvalResult, Inference, MembershipFunction, OutputInference, Rule, Variable, defuzz

__all__ = [
    "FIS", "Variable", "MembershipFunction", "Rule", "FISError", "EvalResult", "Inference", "OutputInference", "FISWarning",
    "read_fis", "write_fis", "parse_fis_text", "format_fis",
    "trimf", "trapmf", "gaussmf", "gauss2mf", "gbellmf", "sigmf", "dsigmf", "psigmf", "pimf", "smf", "zmf",
    "evaluate_mf", "MF_PARAMS", "defuzz",
    "automf", "speed_controller", "fuzzy_pid", "load_builtin",
]
