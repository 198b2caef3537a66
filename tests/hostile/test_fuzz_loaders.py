"""Every file loader (.lpvi, .fis, CSV, LVM, TDMS) on mutated files: it reads them or refuses them in
one line of its own error type; nothing else escapes, nothing hangs (tests.hostile.fuzzing says how).

Hypothesis picks the mutations with the suite's fixed seed (tests/conftest.py derandomizes), a
bounded number per loader; the cases kept in fuzz_cases/ (found by `python -m tests.hostile.fuzzing`,
and the truncations of each format) are replayed every time.
"""
from __future__ import annotations

import random
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from tests.hostile.fuzzing import CASES, _seed_files, classify, mutate

SUFFIXES = ("lpvi", "fis", "csv", "lvm", "tdms")


@pytest.fixture(scope="module")
def seeds(tmp_path_factory) -> dict[str, bytes]:
    return _seed_files(tmp_path_factory.mktemp("seeds"))


@pytest.mark.parametrize("suffix", SUFFIXES)
@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(mutation=st.integers(min_value=0, max_value=2**32 - 1))
def test_a_mutated_file_is_read_or_refused_in_one_line(seeds, tmp_path, suffix, mutation):
    data = mutate(seeds[suffix], random.Random(mutation))
    verdict, detail = classify(suffix, data, tmp_path)
    assert verdict == "clean", detail


@pytest.mark.parametrize("suffix", SUFFIXES)
def test_every_truncation_of_a_valid_file_is_read_whole_or_refused(seeds, tmp_path, suffix):
    """Cut at 40 places: a data file cut short is refused, never read back short."""
    from tests.hostile.fuzzing import loaders

    data = seeds[suffix]
    load, _ = loaders()[suffix]
    for cut in sorted({int(len(data) * k / 40) for k in range(40)}):
        verdict, detail = classify(suffix, data[:cut], tmp_path)
        assert verdict == "clean", f"cut at {cut}: {detail}"
        if suffix in ("csv", "lvm") and cut < len(data):
            assert detail, f"a {suffix} file cut at byte {cut} of {len(data)} was read as if whole"


@pytest.mark.parametrize("case", sorted(p for p in CASES.glob("*/*") if p.is_file()), ids=lambda p: p.name)
def test_kept_fuzz_cases(tmp_path, case: Path):
    verdict, detail = classify(case.parent.name, case.read_bytes(), tmp_path)
    assert verdict == "clean", detail
