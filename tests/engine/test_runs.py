"""Runs: solvers, chunks, abort, live changes, bad settings, divergence, the memory budget, caching."""
import math
import threading
import time

import numpy as np
import pytest

from labpanel.engines.diagram import load
from labpanel.engines.examples import example_path
from labpanel.engines.examples.build import VAPP
from labpanel.engines.plants.dc_motor import MANUAL
from labpanel.engines.sim import SOLVERS, simulate
from labpanel.engines.sim.run import Diverged, Simulation, SimulationError


@pytest.mark.parametrize("solver", ["Runge-Kutta 23", "Runge-Kutta 45", "BDF", "Rosenbrock"])
def test_variable_step_solvers_follow_the_exact_solution(solver):
    result = simulate(example_path("dc_motor_load_step"), solver=solver, step_size=1e-4,
                      relative_tolerance=1e-6, absolute_tolerance=1e-8)
    exact = MANUAL.exact(result.t, VAPP, 0.01, 0.05)
    assert result.t[0] == 0 and result.t[-1] == pytest.approx(0.1)
    assert np.max(np.abs(result.signals["omega"] - exact[:, 1])) / exact[:, 1].max() < 1e-4


@pytest.mark.slow
@pytest.mark.parametrize("order,solver", [(2, "Runge-Kutta 2"), (3, "Runge-Kutta 3"), (4, "Runge-Kutta 4")])
def test_fixed_step_orders_converge_at_their_rate(order, solver):
    errors = []
    for h in (2e-4, 1e-4):
        r = simulate(example_path("dc_motor"), solver=solver, step_size=h, final_time=0.02)
        errors.append(np.max(np.abs(r.signals["omega"] - MANUAL.exact(r.t, VAPP)[:, 1])))
    assert math.log2(errors[0] / errors[1]) == pytest.approx(order, abs=0.3)


@pytest.mark.parametrize("overrides,expect", [
    ({"step_size": 0.0}, "step size must be a positive"),
    ({"step_size": -1e-5}, "step size must be a positive"),
    ({"step_size": 1.0}, "longer than the run"),
    ({"solver": "Runge-Kutta 45", "minimum_step_size": 1.0, "maximum_step_size": 0.1}, "above the maximum step size"),
    ({"relative_tolerance": 0.0}, "tolerances must be positive"),
    ({"absolute_tolerance": -1.0}, "tolerances must be positive"),
    ({"solver": "Euler-Maruyama"}, "Runge-Kutta 1 (Euler)"),
    ({"final_time": -1.0}, "must be after the initial time"),
    ({"step_size": float("nan")}, "NaN"),
    ({"finish": 1.0}, "unknown simulation setting"),
])
def test_bad_settings_are_refused_before_running(overrides, expect):
    with pytest.raises(SimulationError) as info:
        Simulation(example_path("dc_motor"), **overrides)
    assert expect in str(info.value)


def test_solver_aliases_and_names():
    assert len(SOLVERS) == 8
    sim = Simulation(example_path("dc_motor"), solver="rk4")
    assert sim.params.solver == "Runge-Kutta 4"


def test_divergence_stops_with_time_state_and_a_step_hint():
    with pytest.raises(Diverged) as info:
        simulate(example_path("dc_motor"), step_size=5e-3, final_time=5.0)
    message = str(info.value)
    assert "diverged at t =" in message and "electrical/integrator" in message
    fastest = MANUAL.time_constants()[0]
    assert f"{fastest * 1e3:.3g} ms" in message and "smaller step" in message
    assert info.value.result is not None and info.value.result.t.size > 0  # what ran is kept


def test_memory_budget_refused_before_start_with_the_decimation_that_fits():
    with pytest.raises(SimulationError) as info:
        Simulation(example_path("dc_motor"), final_time=100.0, memory_budget=100 * 2**20).run()
    message = str(info.value)
    assert "budget" in message and "decimation to 3" in message
    result = simulate(example_path("dc_motor"), final_time=100.0, memory_budget=100 * 2**20, decimation=3)
    assert result.t.size == 10_000_000 // 3 + 1


def test_decimation_records_every_nth_step():
    full = simulate(example_path("dc_motor"))
    tenth = simulate(example_path("dc_motor"), decimation=10)
    assert np.array_equal(tenth.t, full.t[::10])
    assert np.array_equal(tenth.signals["omega"], full.signals["omega"][::10])


def test_chunks_concatenate_to_the_collected_result():
    sim = Simulation(example_path("dc_motor"), final_time=2.0)
    chunks = list(sim.chunks())
    assert len(chunks) > 1
    t = np.concatenate([c.t for c in chunks])
    assert np.array_equal(t, simulate(example_path("dc_motor"), final_time=2.0).t)


def test_abort_between_chunks_of_an_endless_run():
    sim = Simulation(example_path("dc_motor"), final_time=math.inf, decimation=100)
    seen = []
    threading.Timer(0.3, sim.abort).start()
    started = time.perf_counter()
    for chunk in sim.chunks():
        seen.append(chunk.t[-1])
    assert time.perf_counter() - started < 5.0
    assert seen and seen[-1] > 0.1 and sim.aborted


def test_value_changed_mid_run_acts_from_then_on_without_recompiling():
    sim = Simulation(example_path("dc_motor"), final_time=0.3)
    key = sim.model.key
    ts, ws = [], []
    for chunk in sim.chunks():
        if not ts:
            sim.set("Vapp", 3.0)  # between the first chunk and the second, as a knob turned mid-run
            changed_at = chunk.t[-1]
        ts.append(chunk.t)
        ws.append(chunk.signals["omega"])
    t, w = np.concatenate(ts), np.concatenate(ws)
    assert sim.model.key == key and len(ts) > 1
    before = t <= changed_at
    reference = simulate(example_path("dc_motor"), final_time=0.3)
    assert np.array_equal(w[before], reference.signals["omega"][before])
    assert w[-1] == pytest.approx(MANUAL.steady_speed(3.0), rel=1e-3)


def test_structural_change_recompiles_and_value_change_does_not():
    from labpanel.engines.diagram import analyse
    from labpanel.engines.sim.compiler import compile_model

    vi = load(example_path("dc_motor_load_step"))
    first = compile_model(analyse(vi)).key
    vi.diagram.block("load").params["final_value"] = 0.02
    assert compile_model(analyse(vi)).key == first
    vi.simulation = vi.simulation.with_changes(step_size=2e-5)
    assert compile_model(analyse(vi)).key == first
    sub_vi = load(example_path("electrical_subsystem"))
    sub_vi.diagram.block("sum").params["signs"] = "++-"
    from labpanel.engines.diagram import validate

    assert compile_model(analyse(sub_vi)).key != compile_model(analyse(load(example_path("electrical_subsystem")))).key


def test_set_names_that_do_not_exist_list_what_can_be_set():
    with pytest.raises(SimulationError, match="settable values are: B, J, Kemf"):
        simulate(example_path("dc_motor"), values={"Voltage": 1.0})
    with pytest.raises(SimulationError, match="has no parameter"):
        simulate(example_path("dc_motor"), values={"electrical/Vapp.volts": 1.0})
    r = simulate(example_path("dc_motor"), values={"electrical/Vapp.value": 3.0}, final_time=0.3)
    assert r.signals["omega"][-1] == pytest.approx(MANUAL.steady_speed(3.0), rel=1e-3)


def test_real_time_pacing_keeps_to_the_wall_clock():
    started = time.perf_counter()
    simulate(example_path("dc_motor"), final_time=0.3, synchronize_to_timing_source=True, speed_factor=1.0)
    assert 0.25 < time.perf_counter() - started < 3.0


def test_replace_params_keeps_the_kernel_or_refuses():
    sim = Simulation(example_path("dc_motor"), final_time=0.3)
    with pytest.raises(SimulationError, match="alters the model's structure"):
        sim.replace_params("electrical/sum", {"signs": "+-+"})
    with pytest.raises(SimulationError, match="no block"):
        sim.replace_params("nowhere", {"value": 1.0})
    with pytest.raises(SimulationError, match="NaN"):
        sim.replace_params("electrical/Vapp", {"value": float("nan")})
    sim.replace_params("electrical/Vapp", {"value": 3.0})
    result = sim.run()
    assert result.signals["omega"][-1] == pytest.approx(MANUAL.steady_speed(3.0), rel=1e-3)


@pytest.mark.parametrize("solver", ["Runge-Kutta 4", "Runge-Kutta 23", "Runge-Kutta 45", "BDF", "Rosenbrock"])
def test_limited_integrator_holds_its_limit_with_every_solver(solver):
    from tests.engine.build import probe, vi_of

    blocks = [("u", "Step", {"step_time": 1.0, "initial_value": 1.0, "final_value": -1.0}),
              ("i", "Integrator", {"limited": True, "upper_limit": 0.5, "lower_limit": -5.0})]
    pb, pw = probe("i.out")
    r = simulate(vi_of(blocks + pb, [("u.out", "i.in")] + pw, final_time=1.5, solver=solver, step_size=1e-3))
    k = int(np.searchsorted(r.t, 1.2 - 1e-9))
    # Held at 0.5 until the input turns at t = 1, then falling at 1/s: no wind-up above the limit.
    assert r.signals["y"][k] == pytest.approx(0.3, abs=1e-9)


def test_variable_step_results_do_not_depend_on_decimation():
    full = simulate(example_path("dc_motor_fuzzy"), solver="Runge-Kutta 45", final_time=0.03)
    tenth = simulate(example_path("dc_motor_fuzzy"), solver="Runge-Kutta 45", final_time=0.03, decimation=10)
    np.testing.assert_allclose(tenth.t, full.t[::10], rtol=0, atol=1e-15)
    assert tenth.t[-1] == pytest.approx(0.03)
    np.testing.assert_allclose(tenth.signals["omega"], full.signals["omega"][::10], rtol=0, atol=1e-9)


def test_division_by_zero_is_reported_as_divergence_not_a_crash():
    with pytest.raises(Diverged, match="NaN or Inf"):
        simulate(example_path("dc_motor"), values={"L": 0.0})


def test_a_step_beyond_the_stable_step_is_warned_about_even_when_the_run_ends():
    sim = Simulation(example_path("dc_motor"), step_size=5e-3)
    [warning] = sim.warnings
    bound = 2.0 * MANUAL.time_constants()[0]
    assert f"about {bound:.3g} s" in warning and f"choose a step of {bound / 2:.2g} s or less" in warning
    assert sim.run().warnings == [warning]
    assert Simulation(example_path("dc_motor")).warnings == []  # the manual's 1e-5 s is fine
    assert Simulation(example_path("dc_motor"), step_size=5e-3, solver="Runge-Kutta 45").warnings == []
