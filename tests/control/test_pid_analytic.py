"""The PID block against closed-form answers: open loop on a constant error, closed loop on a
first-order plant (the exact closed-loop transfer function), and the academic-form conversion."""
import math

import numpy as np
import pytest
from scipy import signal

from labpanel.engines.blocks import get_block_type
from labpanel.engines.blocks.pid import parallel_gains
from labpanel.engines.sim import simulate
from labpanel.engines.sim.run import Simulation

from tests.control.vis import vi_of

KP, KI, KD, TF = 2.0, 3.0, 0.05, 0.01


def _open_loop(pid_params, error=1.5):
    blocks = [("e", "Constant", {"value": error}),
              ("pid", "PID", {"input_mode": "error", **pid_params}),
              ("chart", "Chart", {"traces": ["u"]})]
    return simulate(vi_of(blocks, [("e.out", "pid.error"), ("pid.output", "chart.u")], final_time=0.2, step_size=1e-4))


def test_open_loop_on_a_constant_error_is_p_plus_ramp_plus_filtered_kick():
    e = 1.5
    r = _open_loop({"Kp": KP, "Ki": KI, "Kd": KD, "Tf": TF}, e)
    t = r.t
    # u = Kp·e + Ki·e·t + Kd·e/Tf·exp(−t/Tf): the filter starts at rest, so the step in e kicks D.
    exact = KP * e + KI * e * t + KD * e / TF * np.exp(-t / TF)
    assert np.max(np.abs(r.signals["u"] - exact)) < 1e-8


def test_filter_coefficient_n_is_the_inverse_time_constant():
    by_tf = _open_loop({"Kp": KP, "Ki": KI, "Kd": KD, "Tf": TF})
    by_n = _open_loop({"Kp": KP, "Ki": KI, "Kd": KD, "filter_form": "coefficient N", "N": 1 / TF})
    np.testing.assert_array_equal(by_tf.signals["u"], by_n.signals["u"])


def test_closed_loop_on_a_first_order_plant_follows_the_exact_transfer_function():
    k, tau, sp = 2.0, 0.5, 1.0
    blocks = [("sp", "Constant", {"value": sp}),
              ("pid", "PID", {"Kp": KP, "Ki": KI, "Kd": KD, "Tf": TF, "derivative_on": "error"}),
              ("plant", "Transfer Function", {"numerator": [k], "denominator": [tau, 1.0]}),
              ("chart", "Chart", {"traces": ["y"]})]
    wires = [("sp.out", "pid.setpoint"), ("plant.out", "pid.process variable"), ("pid.output", "plant.in"),
             ("plant.out", "chart.y")]
    r = simulate(vi_of(blocks, wires, final_time=10.0, step_size=1e-4))
    # C = [Kp·s(Tf s+1) + Ki(Tf s+1) + Kd s²] / [s(Tf s+1)],  T = C·G / (1 + C·G)
    n_c = np.polyadd(np.polyadd(KP * np.array([TF, 1.0, 0.0]), KI * np.array([TF, 1.0])), [KD, 0.0, 0.0])
    d_c = np.array([TF, 1.0, 0.0])
    num = k * n_c
    den = np.polyadd(np.polymul(d_c, [tau, 1.0]), num)
    _, y_exact = signal.step(signal.lti(num, den), T=r.t)
    assert np.max(np.abs(r.signals["y"] - sp * y_exact)) < 1e-7
    assert r.signals["y"][-1] == pytest.approx(sp, abs=1e-6)  # integral action: no steady-state error


@pytest.mark.parametrize("kc,ti,td", [(0.5, 0.02, 0.001), (2.0, 1.5, 0.0), (1.2, math.inf, 0.3)])
def test_academic_form_is_kp_kc_ki_kc_over_ti_kd_kc_td(kc, ti, td):
    pid = get_block_type("PID")
    params = pid.resolved({"form": "academic", "Kc": kc, "Ti": ti, "Td": td})
    kp, ki, kd = parallel_gains(params)
    assert (kp, ki, kd) == (kc, 0.0 if math.isinf(ti) else kc / ti, kc * td)
    academic = _open_loop({"form": "academic", "Kc": kc, "Ti": ti, "Td": td})
    parallel = _open_loop({"Kp": kp, "Ki": ki, "Kd": kd})
    np.testing.assert_array_equal(academic.signals["u"], parallel.signals["u"])


def test_the_description_states_the_conversion():
    text = get_block_type("PID").description
    assert "Kp = Kc" in text and "Ki = Kc/Ti" in text and "Kd = Kc·Td" in text


def test_limits_clip_the_output_and_bad_limits_are_explained():
    r = _open_loop({"Kp": KP, "Ki": KI, "output_low": -1.0, "output_high": 3.5})
    assert r.signals["u"].max() == 3.5
    problems = get_block_type("PID").check_params({"output_low": 5.0, "output_high": 1.0})
    assert problems and problems[0][0] == "output_low" and "must be below output_high" in problems[0][1]


def test_vector_input_is_refused_with_how_to_fix():
    blocks = [("a", "Constant", {"value": 1.0}), ("mux", "Mux", {"inputs": 2}),
              ("pid", "PID", {"input_mode": "error"}), ("chart", "Chart", {"traces": ["u"]})]
    wires = [("a.out", "mux.in1"), ("a.out", "mux.in2"), ("mux.out", "pid.error"), ("pid.output", "chart.u")]
    from labpanel.engines.sim.run import InvalidModel

    with pytest.raises(InvalidModel) as info:
        Simulation(vi_of(blocks, wires))
    assert "takes a scalar signal" in str(info.value) and "Demux" in str(info.value)
