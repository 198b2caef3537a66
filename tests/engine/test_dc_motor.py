"""The manual's DC motor against its exact solution."""
import numpy as np
import pytest

from labpanel.engines.diagram import load
from labpanel.engines.examples import example_path
from labpanel.engines.examples.build import LOAD_TIME, LOAD_TORQUE, VAPP
from labpanel.engines.plants.dc_motor import MANUAL
from labpanel.engines.sim import simulate

# Every test here runs under both kernels: numba's compiled one and the interpreter.
pytestmark = pytest.mark.usefixtures("both_kernels")


def test_speed_settles_at_the_analytic_steady_state():
    result = simulate(example_path("dc_motor"), final_time=0.3)
    expected = MANUAL.Kt * VAPP / (MANUAL.R * MANUAL.B + MANUAL.Kt * MANUAL.Kemf)
    assert result.signals["omega"][-1] == pytest.approx(expected, rel=1e-3)
    assert result.signals["i(t)"][-1] == pytest.approx(MANUAL.steady_current(VAPP), rel=1e-3)


def test_manual_settings_are_as_step_8_says():
    vi = load(example_path("dc_motor"))
    sim = vi.simulation
    assert (sim.solver, sim.step_size, sim.final_time) == ("Runge-Kutta 1 (Euler)", 1e-5, 0.1)
    charts = {b.label: b.params for b in vi.diagram.blocks if b.type == "Chart"}
    assert charts["i(t)"]["y_range"] == [0.0, 5.0] and charts["omega"]["y_range"] == [0.0, 150.0]
    for params in charts.values():
        assert params["history_length"] == 50000 and params["x_range"] == [0.0, 0.1]
        assert not params["autoscale_y"] and not params["autoscale_x"]
    result = simulate(vi)
    assert result.t.size == 10001 and result.t[-1] == pytest.approx(0.1)
    assert 0 < result.signals["i(t)"].max() < 5 and 0 < result.signals["omega"].max() < 150


@pytest.mark.slow
def test_rk4_matches_the_matrix_exponential():
    result = simulate(example_path("dc_motor"), solver="Runge-Kutta 4")
    exact = MANUAL.exact(result.t, VAPP)
    for k, name in enumerate(("i(t)", "omega")):
        scale = np.abs(exact[:, k]).max()
        assert np.max(np.abs(result.signals[name] - exact[:, k])) / scale < 1e-8


def test_euler_error_falls_in_proportion_to_the_step():
    errors = []
    for h in (4e-5, 2e-5, 1e-5):
        result = simulate(example_path("dc_motor"), step_size=h, final_time=0.02)
        exact = MANUAL.exact(result.t, VAPP)
        errors.append(np.max(np.abs(result.signals["omega"] - exact[:, 1])))
    ratios = [errors[0] / errors[1], errors[1] / errors[2]]
    assert ratios == pytest.approx([2.0, 2.0], rel=0.05)


def test_composed_motor_equals_the_flat_diagram_exactly():
    from tests.engine.flat_motor import flat_dc_motor

    composed = simulate(example_path("dc_motor"))
    flat = simulate(flat_dc_motor())
    assert np.array_equal(composed.t, flat.t)
    for name in ("i(t)", "omega"):
        assert np.array_equal(composed.signals[name], flat.signals[name])


@pytest.mark.slow
@pytest.mark.parametrize("solver", ["Runge-Kutta 4", "Runge-Kutta 1 (Euler)"])
def test_load_torque_step_drop_and_new_steady_state(solver):
    step = 1e-5 if "Euler" in solver else 1e-4
    result = simulate(example_path("dc_motor_load_step"), final_time=0.4, solver=solver, step_size=step)
    w = result.signals["omega"]
    before = MANUAL.steady_speed(VAPP)
    after = MANUAL.steady_speed(VAPP, LOAD_TORQUE)
    assert before - after == pytest.approx(MANUAL.R * LOAD_TORQUE / (MANUAL.R * MANUAL.B + MANUAL.Kt * MANUAL.Kemf))
    at_load = np.searchsorted(result.t, LOAD_TIME)
    assert w[at_load - 1] == pytest.approx(before, rel=2e-3)
    assert w[-1] == pytest.approx(after, rel=1e-3)
    exact = MANUAL.exact(result.t, VAPP, LOAD_TORQUE, LOAD_TIME)
    tol = 1e-7 if "4" in solver else 2e-3  # RK4 at 1e-4 s: (h·λ)⁴ error ≈ 3e-8 of the speed
    assert np.max(np.abs(w - exact[:, 1])) / before < tol


def test_step_edge_between_grid_points_is_not_stepped_over():
    """A load step at a time that is not a multiple of the step: RK4 still matches the exact solution."""
    from labpanel.engines.diagram import load as load_vi

    vi = load_vi(example_path("dc_motor_load_step"))
    edge = 0.05 + 3.7e-5  # inside the step from 0.05 to 0.0501
    vi.diagram.block("load").params["step_time"] = edge
    result = simulate(vi, solver="Runge-Kutta 4", step_size=1e-4, final_time=0.1)
    exact = MANUAL.exact(result.t, VAPP, LOAD_TORQUE, edge)
    after = result.t >= edge
    # Stepping over the edge would misplace the torque by up to a step: T/J·3.7e-5 s ≈ 0.04 rad/s.
    assert np.max(np.abs(result.signals["omega"][after] - exact[after, 1])) < 1e-6
