"""The PID on the manual's motor (dc_motor_pid): steady state, anti-windup, bumpless gain changes."""
import numpy as np
import pytest

from labpanel.engines.analysis import step_metrics
from labpanel.engines.examples import example_path
from labpanel.engines.examples.build import LOAD_TORQUE, PID_KP, PID_KI, SETPOINT
from labpanel.engines.plants.dc_motor import MANUAL
from labpanel.engines.sim.run import Simulation


def _run(values=None, **sim):
    return Simulation(example_path("dc_motor_pid"), values=values or {}, **sim).run()


def test_integral_action_removes_the_steady_state_error_that_p_alone_leaves():
    with_i = _run()
    p_only = _run({"pid.Ki": 0.0})
    # P alone: V = Kp·(sp − ω) and ω = (Kt·V − R·T)/(R·B + Kt·Kemf) at rest, so
    # ω = (a·Kp·sp − b·T)/(1 + a·Kp) with a = Kt/D, b = R/D.
    d = MANUAL.R * MANUAL.B + MANUAL.Kt * MANUAL.Kemf
    a, b = MANUAL.Kt / d, MANUAL.R / d
    expected = (a * PID_KP * SETPOINT - b * LOAD_TORQUE) / (1 + a * PID_KP)
    assert p_only.signals["omega"][-1] == pytest.approx(expected, rel=1e-4)
    assert SETPOINT - expected > 5.0  # P alone leaves a large error...
    assert abs(with_i.signals["omega"][-1] - SETPOINT) < 0.02  # ...which the integral removes


WINDUP = {"pid.Kp": 0.05, "pid.Ki": 60.0, "pid.output_high": 6.0, "pid.output_low": -6.0, "Setpoint": 120.0,
          "pid.Kb": 200.0, "load.final_value": 0.0}


def _windup_run(mode):
    r = _run(dict(WINDUP, **{"pid.anti_windup": mode}), final_time=0.3)
    return r, step_metrics(r.t, r.signals["omega"], 120.0)


def test_anti_windup_shortens_the_recovery_after_saturation():
    # A 120 rad/s step needs 5.1 V of a 6 V supply: the output sits at the rail for a while.
    free, free_m = _windup_run("none")
    assert free.signals["Vapp"].max() == 6.0
    for mode in ("clamping", "back-calculation"):
        r, m = _windup_run(mode)
        last_saturated = r.t[np.flatnonzero(r.signals["Vapp"] >= 6.0)[-1]]
        free_last = free.t[np.flatnonzero(free.signals["Vapp"] >= 6.0)[-1]]
        assert last_saturated < 0.5 * free_last, mode  # leaves the rail much sooner
        assert m.settling_time < 0.6 * free_m.settling_time, mode
        assert m.overshoot_percent < 0.6 * free_m.overshoot_percent, mode


def test_changing_ki_during_a_run_does_not_bump_the_output():
    sim = Simulation(example_path("dc_motor_pid"))
    ts, vs, changed_at = [], [], None
    for chunk in sim.chunks():
        ts.append(chunk.t)
        vs.append(chunk.signals)
        if changed_at is None:
            changed_at = chunk.t[-1]
            sim.set("pid.Ki", 2 * PID_KI)
    t = np.concatenate(ts)
    v = np.concatenate([c["Vapp"] for c in vs])
    w = np.concatenate([c["omega"] for c in vs])
    assert changed_at < 0.04, "the first chunk covered the run; nothing was changed mid-run"
    k = int(np.searchsorted(t, changed_at, side="right"))  # first sample with the new Ki
    jump = v[k] - v[k - 1]
    neighbours = np.abs(np.diff(v[k - 20:k + 20]))
    assert abs(jump) <= 3 * np.delete(neighbours, 19).max() + 1e-12
    # Integrating e instead of Ki·e, the output would have jumped by ΔKi·∫e = (Ki'/Ki − 1)·I.
    integral_term = v[k - 1] - PID_KP * (SETPOINT - w[k - 1])
    assert abs(jump) < 0.01 * abs(integral_term)
    unchanged = _run()
    assert abs(unchanged.signals["omega"][k + 2000] - w[k + 2000]) > 1e-3  # the new Ki did take effect
