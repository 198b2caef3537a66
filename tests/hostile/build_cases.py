"""Write the hostile VI files of `vi_cases/` (run once; the files are kept as regression cases).

    .venv/bin/python -m tests.hostile.build_cases

Each case is a VI an attacker or a careless user could hand over; `CASES` in
test_hostile_vi_files.py says what each must end in. The cases that need the file system's help
(a FIFO, a link to /dev/zero) are made by the tests themselves.
"""
from __future__ import annotations

import copy
import json
from pathlib import Path

from labpanel.engines.diagram import VI, Block, Diagram, dumps, to_json
from labpanel.engines.sim.params import SimulationParams

HERE = Path(__file__).parent / "vi_cases"


def _small(*blocks: Block, wires: tuple[tuple[str, str], ...] = ()) -> VI:
    d = Diagram(blocks=list(blocks))
    for a, b in wires:
        d.connect(a, b)
    return VI(name="hostile", diagram=d, simulation=SimulationParams(final_time=0.01, step_size=1e-3,
                                                                        solver="Runge-Kutta 4"))


def _constant_to_indicator(**const_params) -> VI:
    return _small(Block("c", "Constant", {"value": 1.0, **const_params}), Block("y", "Indicator", {}, label="y"),
                  wires=(("c.out", "y.in"),))


def _subsystem(path: str) -> VI:
    return _small(Block("sub", "Subsystem", {"path": path}))


def _fuzzy(fis_file: str) -> VI:
    return _small(Block("e", "Constant", {"value": 0.0}), Block("m", "Mux", {"inputs": 2}),
                  Block("flc", "Fuzzy Logic Controller", {"fis_file": fis_file}),
                  Block("y", "Indicator", {}, label="y"),
                  wires=(("e.out", "m.in1"), ("e.out", "m.in2"), ("m.out", "flc.in"), ("flc.out", "y.in")))


def _write(name: str, vi_or_text: VI | str) -> None:
    text = vi_or_text if isinstance(vi_or_text, str) else dumps(vi_or_text)
    (HERE / name).write_text(text, encoding="utf-8")


def main() -> None:
    HERE.mkdir(exist_ok=True)
    base = to_json(_constant_to_indicator())
    text = json.dumps(base)
    _write("overflow_position.lpvi", text.replace('"position": [0.0, 0.0]', '"position": [1' + "0" * 400 + ', 0]', 1))
    _write("digits_5000.lpvi", text.replace('"value": 1.0', '"value": ' + "7" * 5000, 1))
    _write("float_overflow_value.lpvi", text.replace('"value": 1.0', '"value": 1e999', 1))
    decimated = copy.deepcopy(base)
    decimated["simulation"]["decimation"] = 10**29
    _write("decimation_1e29.lpvi", json.dumps(decimated))
    _write("subsystem_nul_byte.lpvi", _subsystem("motor\0.lpvi"))
    _write("subsystem_name_too_long.lpvi", _subsystem("x" * 5000 + ".lpvi"))
    _write("subsystem_parent_folder.lpvi", _subsystem("../../../../../../etc/passwd"))
    _write("subsystem_absolute.lpvi", _subsystem("/etc/passwd"))
    _write("fis_dev_zero.lpvi", _fuzzy("/dev/zero"))
    _write("fis_dev_urandom.lpvi", _fuzzy("/dev/urandom"))
    _write("fis_fifo.lpvi", _fuzzy("pipe.fis"))  # the test makes pipe.fis a FIFO beside it
    _write("fis_link_to_zero.lpvi", _fuzzy("zero.fis"))  # the test makes zero.fis a link to /dev/zero
    _write("summation_5000_inputs.lpvi", _small(Block("c", "Constant", {"value": 1.0}),
                                                Block("s", "Summation", {"signs": "+" * 5000}),
                                                Block("y", "Indicator", {}, label="y"),
                                                wires=tuple(("c.out", f"s.in{k + 1}") for k in range(5000))
                                                + (("s.out", "y.in"),)))
    # Twenty files of a few hundred bytes, each using the next one twice: 2**20 blocks expanded.
    for level in range(1, 21):
        blocks = [Block("a", "Subsystem", {"path": f"twice_{level + 1}.lpvi"}),
                  Block("b", "Subsystem", {"path": f"twice_{level + 1}.lpvi"})] if level < 20 else \
            [Block("c", "Constant", {"value": 1.0})]
        _write(f"twice_{level}.lpvi", VI(name=f"twice {level}", diagram=Diagram(blocks=blocks)))
    # An embedded subsystem 'ctrl' holding an embedded subsystem also called 'ctrl': no self-inclusion.
    inner = _constant_to_indicator()
    inner.diagram.loop_bounds = None
    middle = _small(Block("ctrl", "Subsystem", {"vi": to_json(inner)}), Block("out", "Indicator", {}, label="y"),
                    wires=(("ctrl.y", "out.in"),))
    middle.diagram.loop_bounds = None
    _write("embedded_same_id_nested.lpvi", _small(Block("ctrl", "Subsystem", {"vi": to_json(middle)}),
                                                  Block("y", "Indicator", {}, label="top"),
                                                  wires=(("ctrl.y", "y.in"),)))
    # A FieldPoint output whose controller is not running (port 9 on loopback: nothing listens).
    _write("fieldpoint_output_down.lpvi", _small(Block("c", "Constant", {"value": 1.0}),
                                                 Block("fp", "FieldPoint Output", {"host": "127.0.0.1", "port": 9,
                                                                                   "point": "cFP-AO-210@2/ch0"},
                                                       label="AO"),
                                                 wires=(("c.out", "fp.value"),)))
    # A FieldPoint block that would connect to a machine elsewhere (documentation range: never reached).
    _write("fieldpoint_remote_host.lpvi", _small(Block("fp", "FieldPoint Input", {"host": "192.0.2.7", "port": 502,
                                                                                  "point": "cFP-AI-110@1/ch0"},
                                                       label="AI"),
                                                 Block("y", "Indicator", {}, label="y"),
                                                 wires=(("fp.value", "y.in"),)))


if __name__ == "__main__":
    main()
