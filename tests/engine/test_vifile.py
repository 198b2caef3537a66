"""VI files: exact round trip, clear refusals, and never a crash on a mangled file."""
import json
import math
import os

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from labpanel.engines.diagram import VIFormatError, dumps, from_json, load, loads, save, validate
from labpanel.engines.examples import FOLDER, example_path
from labpanel.engines.examples.build import texts


def test_committed_examples_are_what_the_builder_makes():
    for name, text in texts().items():
        assert (FOLDER / f"{name}.lpvi").read_text(encoding="utf-8") == text, f"run python -m labpanel.engines.examples.build"


@pytest.mark.parametrize("name", ["dc_motor", "electrical_subsystem", "mechanical_subsystem", "dc_motor_load_step"])
def test_round_trip_is_exact(name, tmp_path):
    text = example_path(name).read_text(encoding="utf-8")
    vi = loads(text)
    assert dumps(vi) == text
    save(vi, tmp_path / "copy.lpvi")
    again = load(tmp_path / "copy.lpvi")
    assert again == vi and (tmp_path / "copy.lpvi").read_text(encoding="utf-8") == text


def test_inf_final_time_round_trips():
    vi = loads(example_path("dc_motor").read_text())
    vi.simulation = vi.simulation.with_changes(final_time=math.inf)
    assert '"final_time": "Inf"' in dumps(vi)
    assert math.isinf(loads(dumps(vi)).simulation.final_time)


@pytest.mark.parametrize("text,expect", [
    ('{"format": "labpanel-vi", "version": 1, "diagram": {"blocks": [', "cut short"),
    ("{not json", "malformed"),
    ('{"format": "something-else", "version": 1}', "not a LabPanel VI"),
    ('{"format": "labpanel-vi", "version": 99}', "newer LabPanel"),
    ('{"format": "labpanel-vi", "version": "one"}', "whole version number"),
    ('{"format": "labpanel-vi", "version": 1, "diagram": {"blocks": [{"id": 3, "type": "Gain"}]}}', "diagram.blocks[0].id"),
    ('{"format": "labpanel-vi", "version": 1, "simulation": {"final_tme": 1}}', "final_tme"),
    ('{"format": "labpanel-vi", "version": 1, "simulation": {"step_size": "big"}}', "simulation.step_size"),
    ("[]", "JSON object"),
])
def test_bad_files_are_refused_clearly(text, expect):
    with pytest.raises(VIFormatError) as info:
        loads(text, source="bad.lpvi")
    assert expect in str(info.value) and "bad.lpvi" in str(info.value)


def test_saved_files_keep_an_ordinary_mode(tmp_path):
    path = tmp_path / "motor.lpvi"
    save(load(example_path("dc_motor")), path)
    umask = os.umask(0)
    os.umask(umask)
    assert path.stat().st_mode & 0o777 == 0o666 & ~umask
    path.chmod(0o640)
    save(load(example_path("dc_motor")), path)
    assert path.stat().st_mode & 0o777 == 0o640


def test_missing_file(tmp_path):
    with pytest.raises(VIFormatError, match="no such file"):
        load(tmp_path / "absent.lpvi")


def test_failed_save_keeps_the_old_file(tmp_path, monkeypatch):
    path = tmp_path / "motor.lpvi"
    vi = load(example_path("dc_motor"))
    save(vi, path)
    before = path.read_text()
    vi.name = "changed"
    import labpanel.engines.datafiles as datafiles

    def broken_replace(src, dst):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(datafiles.os, "replace", broken_replace)
    with pytest.raises(datafiles.DataFileError, match="No space left"):
        save(vi, path)
    assert path.read_text() == before
    assert [p.name for p in tmp_path.iterdir()] == ["motor.lpvi"]


def _mutations():
    leaf = st.one_of(st.none(), st.booleans(), st.integers(-5, 5), st.floats(allow_nan=True), st.text(max_size=5))
    value = st.recursive(leaf, lambda inner: st.one_of(st.lists(inner, max_size=3),
                                                       st.dictionaries(st.text(max_size=4), inner, max_size=3)),
                         max_leaves=6)
    return st.lists(st.tuples(st.integers(0, 10_000), st.sampled_from(["set", "delete", "retype"]), value),
                    min_size=1, max_size=4)


def _paths(node, prefix=()):
    yield prefix
    if isinstance(node, dict):
        for k, v in node.items():
            yield from _paths(v, prefix + (k,))
    elif isinstance(node, list):
        for k, v in enumerate(node):
            yield from _paths(v, prefix + (k,))


@pytest.mark.slow
@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(_mutations())
def test_mutated_files_load_or_fail_clearly(mutations):
    data = json.loads(example_path("dc_motor_load_step").read_text())
    for index, action, value in mutations:
        paths = [p for p in _paths(data) if p]
        path = paths[index % len(paths)]
        parent = data
        for key in path[:-1]:
            parent = parent[key]
        last = path[-1]
        if action == "delete" and isinstance(parent, dict):
            del parent[last]
        elif action == "retype":
            parent[last] = [parent[last]]
        else:
            parent[last] = value
    try:
        text = json.dumps(data)
    except (TypeError, ValueError):
        return
    try:
        vi = loads(text)
    except VIFormatError as exc:
        assert str(exc)
        return
    vi.path = example_path("dc_motor")  # subsystems resolve beside the examples
    errors = validate(vi)  # a loaded VI always validates without raising
    for error in errors:
        assert error.message and error.fix
