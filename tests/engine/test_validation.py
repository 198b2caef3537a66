"""Every class of wiring and parameter mistake gives an Error List entry; none raises."""
import json

import pytest

from labpanel.engines.diagram import Block, load, save, validate
from labpanel.engines.examples import example_path
from labpanel.engines.sim.run import InvalidModel, simulate
from tests.engine.build import vi_of


def kinds(vi):
    return [e.kind for e in validate(vi)]


def test_examples_are_valid():
    for name in ("dc_motor", "dc_motor_load_step", "electrical_subsystem", "mechanical_subsystem"):
        assert validate(load(example_path(name))) == []


def test_unwired_input_names_block_and_port():
    vi = vi_of([("g", "Gain", {"gain": 2}), ("y", "Indicator", {}, "y")], [("g.out", "y.in")])
    [err] = validate(vi)
    assert (err.kind, err.block, err.port) == ("unwired input", "g", "in")
    assert "wire a signal" in err.fix


def test_output_wired_to_output():
    vi = vi_of([("a", "Constant", {}), ("b", "Constant", {}), ("y", "Indicator", {})],
               [("a.out", "b.out"), ("a.out", "y.in")])
    errors = validate(vi)
    assert [e.kind for e in errors] == ["output wired to output"]
    assert errors[0].block == "b" and errors[0].port == "out"


def test_two_sources_on_one_input():
    vi = vi_of([("a", "Constant", {}), ("b", "Constant", {}), ("y", "Indicator", {})],
               [("a.out", "y.in"), ("b.out", "y.in")])
    [err] = validate(vi)
    assert err.kind == "two sources on one input" and "a.out" in err.message and "b.out" in err.message


def test_unknown_block_type_lists_the_library():
    vi = vi_of([("w", "Warp Drive", {}), ("y", "Indicator", {})], [("w.out", "y.in")])
    [err] = validate(vi)
    assert err.kind == "unknown block type" and "Integrator" in err.fix


@pytest.mark.parametrize("params,expect", [
    ({"gain": "two"}, "must be a number"),
    ({"gain": float("nan")}, "NaN"),
    ({"gian": 2}, "is not a parameter"),
])
def test_parameter_of_wrong_type_or_name(params, expect):
    vi = vi_of([("c", "Constant", {}), ("g", "Gain", params), ("y", "Indicator", {})], [("c.out", "g.in"), ("g.out", "y.in")])
    [err] = validate(vi)
    assert err.kind == "bad parameter" and expect in err.message and err.block == "g"


def test_parameter_out_of_range():
    vi = vi_of([("q", "Quantizer", {"interval": 0}), ("c", "Constant", {}), ("y", "Indicator", {})],
               [("c.out", "q.in"), ("q.out", "y.in")])
    [err] = validate(vi)
    assert "greater than 0" in err.message


def test_algebraic_loop_names_its_blocks():
    vi = vi_of([("c", "Constant", {}), ("s", "Summation", {"signs": "+-"}), ("g", "Gain", {"gain": 2}),
                ("y", "Indicator", {})], [("c.out", "s.in1"), ("g.out", "s.in2"), ("s.out", "g.in"), ("s.out", "y.in")])
    [err] = validate(vi)
    assert err.kind == "algebraic loop" and set(err.blocks) == {"s", "g"}
    assert "Integrator" in err.fix


def test_feedback_through_an_integrator_is_allowed():
    vi = vi_of([("s", "Summation", {"signs": "+-"}), ("c", "Constant", {}), ("i", "Integrator", {}),
                ("y", "Indicator", {})], [("c.out", "s.in1"), ("i.out", "s.in2"), ("s.out", "i.in"), ("i.out", "y.in")])
    assert validate(vi) == []


def test_missing_subsystem_file(tmp_path):
    vi = vi_of([("sub", "Subsystem", {"path": "nowhere.lpvi"}), ("y", "Indicator", {})], [("sub.i", "y.in")])
    vi.path = tmp_path / "parent.lpvi"
    errors = validate(vi)
    assert errors[0].kind == "missing subsystem file" and "nowhere.lpvi" in errors[0].message
    assert "unwired input" not in [e.kind for e in errors]  # the indicator's missing source is that file


def test_subsystem_port_mismatch(tmp_path):
    save(load(example_path("electrical_subsystem")), tmp_path / "elec.lpvi")
    vi = vi_of([("c", "Constant", {}), ("sub", "Subsystem", {"path": "elec.lpvi"}), ("y", "Indicator", {})],
               [("c.out", "sub.omega"), ("sub.i", "y.in")])
    vi.path = tmp_path / "parent.lpvi"
    [err] = validate(vi)
    assert err.kind == "subsystem port mismatch" and "Theta dot" in err.message


def test_width_mismatch():
    vi = vi_of([("a", "Constant", {}), ("b", "Constant", {}), ("c", "Constant", {}), ("m", "Mux", {"inputs": 2}),
                ("m3", "Mux", {"inputs": 3}), ("s", "Summation", {"signs": "++"}), ("y", "Indicator", {})],
               [("a.out", "m.in1"), ("b.out", "m.in2"), ("a.out", "m3.in1"), ("b.out", "m3.in2"), ("c.out", "m3.in3"),
                ("m.out", "s.in1"), ("m3.out", "s.in2"), ("s.out", "y.in")])
    [err] = validate(vi)
    assert err.kind == "width mismatch" and "[2, 3]" in err.message


def test_running_an_invalid_vi_is_refused_with_the_list():
    vi = vi_of([("g", "Gain", {}), ("y", "Indicator", {})], [("g.out", "y.in")])
    with pytest.raises(InvalidModel) as info:
        simulate(vi)
    assert info.value.errors[0].kind == "unwired input"


def test_safe_params_put_back_the_default_of_every_wrong_parameter():
    from labpanel.engines.blocks import get_block_type

    control = get_block_type("Control")
    safe = control.safe_params({"value": "abc", "minimum": 5.0, "maximum": 1.0, "unit": 5, "bogus": 1})
    assert safe["value"] == 0.0 and safe["unit"] == "" and "bogus" not in safe
    assert safe["minimum"] <= safe["maximum"]  # the inconsistent pair no longer is
    assert get_block_type("Chart").safe_params({"traces": 7})["traces"] == ["Plot 0"]
    assert get_block_type("Gain").safe_params({"gain": 2.5})["gain"] == 2.5


def test_a_dangling_wire_is_reported_at_the_block_it_hangs_from():
    from labpanel.engines.diagram import VI, Block, Endpoint, Wire, validate

    vi = VI("dangling")
    vi.diagram.add(Block("g", "Gain", {}, (0.0, 0.0), label="Kp"))
    vi.diagram.add(Block("k", "Constant", {}, (0.0, 0.0)))
    vi.diagram.wires += [Wire(Endpoint("k", "out"), Endpoint("g", "in")),
                         Wire(Endpoint("g", "out"), Endpoint("", ""), [(50.0, 50.0)]),
                         Wire(Endpoint("k", "out"), Endpoint("gone", "in"))]
    errors = [e for e in validate(vi) if e.kind == "broken wire"]
    assert [(e.block, e.port) for e in errors] == [("g", "out"), ("k", "out")]
    assert "Kp.out ends nowhere" in errors[0].message and "Ctrl+B" in errors[0].fix
    assert "'gone' that does not exist" in errors[1].message
