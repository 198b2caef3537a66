"""labpanel.engines.datafiles: CSV, .lvm and TDMS round-trip exactly, refuse bad input clearly, write atomically."""
from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from labpanel.engines import datafiles
from labpanel.engines.datafiles import DataFileError, read_csv, read_lvm, read_tdms, write_csv, write_lvm, write_tdms

FORMATS = {
    "csv": (write_csv, read_csv),
    "lvm": (write_lvm, read_lvm),
    "tdms": (write_tdms, read_tdms),
}


def motor_like_run() -> tuple[np.ndarray, dict[str, np.ndarray], dict[str, str]]:
    """Times like a 1e-5 s Euler run, awkward floats, and NaN/Inf where a diverging run puts them."""
    t = np.cumsum(np.full(2001, 1e-5)) - 1e-5
    current = 4.2 * (1 - np.exp(-t / 1.05e-3)) + 1e-300
    omega = 150.0 * np.sin(t * 77.7) / 3.0
    omega[[5, 6, 7]] = [np.nan, np.inf, -np.inf]
    return t, {"i(t)": current, "omega": omega}, {"i(t)": "A", "omega": "rad/s"}


def assert_same(expected: dict[str, np.ndarray], got: dict[str, np.ndarray]) -> None:
    assert list(got) == list(expected)
    for name in expected:
        np.testing.assert_array_equal(got[name], expected[name], err_msg=name)
        assert got[name].dtype == np.float64


@pytest.mark.parametrize("fmt", FORMATS)
def test_round_trip_is_exact_including_nan_and_inf(tmp_path: Path, fmt: str) -> None:
    write, read = FORMATS[fmt]
    t, signals, units = motor_like_run()
    path = tmp_path / f"run.{fmt}"
    write(path, t, signals, units)
    t_back, signals_back, units_back = read(path)
    np.testing.assert_array_equal(t_back, t)
    assert_same(signals, signals_back)
    assert units_back == {"t": "s", **units}


@pytest.mark.parametrize("fmt", FORMATS)
def test_round_trip_without_units_and_with_no_samples(tmp_path: Path, fmt: str) -> None:
    write, read = FORMATS[fmt]
    path = tmp_path / f"empty.{fmt}"
    write(path, np.empty(0), {"x": np.empty(0)})
    t, signals, units = read(path)
    assert t.shape == (0,) and signals["x"].shape == (0,)
    assert units == {"t": "s", "x": ""}


@settings(max_examples=25, deadline=None)
@given(values=arrays(np.float64, st.integers(1, 40), elements=st.floats(allow_nan=True, allow_infinity=True, width=64)))
def test_text_formats_print_every_float_exactly(tmp_path_factory: pytest.TempPathFactory, values: np.ndarray) -> None:
    folder = tmp_path_factory.mktemp("any")
    t = np.arange(values.size, dtype=np.float64) * 0.1
    for fmt in ("csv", "lvm"):
        write, read = FORMATS[fmt]
        write(folder / f"v.{fmt}", t, {"y": values})
        np.testing.assert_array_equal(read(folder / f"v.{fmt}")[1]["y"], values)


def test_csv_layout_is_units_comment_then_plain_names(tmp_path: Path) -> None:
    path = tmp_path / "run.csv"
    write_csv(path, [0.0, 0.5], {"i(t)": [1.0, 2.0], "omega": [3.0, 4.0]}, {"i(t)": "A", "omega": "rad/s"})
    lines = path.read_text().splitlines()
    assert lines[0] == "# units: t=s, i(t)=A, omega=rad/s"
    assert lines[1] == "t,i(t),omega"
    assert lines[2:] == ["0,1,3", "0.5,2,4", "# end of data: 2 samples"]
    # numpy reads it directly, as the docstring promises (the end line is a comment to it)
    np.testing.assert_array_equal(np.loadtxt(path, delimiter=",", skiprows=2), [[0, 1, 3], [0.5, 2, 4]])


def test_lvm_header_has_labview_tags(tmp_path: Path) -> None:
    path = tmp_path / "run.lvm"
    write_lvm(path, [0.0, 1e-5, 2e-5], {"i(t)": [0.0, 1.0, 2.0]}, {"i(t)": "A"})
    lines = path.read_text().splitlines()
    assert lines[0].split("\t")[0] == "LabVIEW Measurement"
    tags = {line.split("\t")[0]: line.split("\t")[1:] for line in lines if "\t" in line}
    assert tags["Writer_Version"] == ["2"] and tags["Separator"] == ["Tab"] and tags["X_Columns"] == ["One"]
    assert tags["Channels"] == ["1"] and tags["Samples"] == ["3"]
    assert tags["X0"] == ["0"] and float(tags["Delta_X"][0]) == 1e-5
    assert tags["Y_Unit_Label"] == ["A"]
    assert sum(line.startswith("***End_of_Header***") for line in lines) == 2
    assert tags["X_Value"] == ["i(t)", "Comment"]


def test_lvm_reader_takes_a_labview_style_file_without_x_column(tmp_path: Path) -> None:
    # As LabVIEW writes with "X value columns: Empty time column", comma decimal separator.
    text = (
        "LabVIEW Measurement\t\nWriter_Version\t2\nReader_Version\t2\nSeparator\tTab\nDecimal_Separator\t,\n"
        "Multi_Headings\tNo\nX_Columns\tNo\nTime_Pref\tRelative\n***End_of_Header***\t\n\n"
        "Channels\t2\t\nSamples\t3\t3\t\nY_Unit_Label\tV\tA\t\nX_Dimension\tTime\tTime\t\n"
        "X0\t1,0000000000000000E+0\t1,0000000000000000E+0\t\nDelta_X\t0,500000\t0,500000\t\n***End_of_Header***\t\n"
        "Voltage\tCurrent\tComment\n1,000000\t0,100000\n2,000000\t0,200000\n3,000000\t0,300000\n"
    )
    path = tmp_path / "labview.lvm"
    path.write_text(text.replace("\n", "\r\n"))
    t, signals, units = read_lvm(path)
    np.testing.assert_allclose(t, [1.0, 1.5, 2.0])
    np.testing.assert_allclose(signals["Voltage"], [1, 2, 3])
    np.testing.assert_allclose(signals["Current"], [0.1, 0.2, 0.3])
    assert units == {"t": "s", "Voltage": "V", "Current": "A"}


def test_tdms_channels_carry_waveform_properties(tmp_path: Path) -> None:
    from nptdms import TdmsFile

    path = tmp_path / "run.tdms"
    t = np.arange(10) * 1e-5 + 0.25
    write_tdms(path, t, {"omega": np.arange(10.0)}, {"omega": "rad/s"}, group="Motor")
    channel = TdmsFile.read(path)["Motor"]["omega"]
    assert channel.properties["unit_string"] == "rad/s"
    assert channel.properties["wf_start_offset"] == 0.25
    assert channel.properties["wf_increment"] == pytest.approx(1e-5)
    np.testing.assert_allclose(channel.time_track(), t)
    with pytest.raises(DataFileError, match="no group 'Other'"):
        read_tdms(path, group="Other")


@pytest.mark.parametrize("fmt", FORMATS)
def test_missing_folder_is_a_clear_error(tmp_path: Path, fmt: str) -> None:
    write, _ = FORMATS[fmt]
    with pytest.raises(DataFileError, match="folder .* does not exist. Create it"):
        write(tmp_path / "no" / "such" / f"run.{fmt}", [0.0], {"x": [1.0]})


@pytest.mark.parametrize("fmt", FORMATS)
def test_writing_onto_a_folder_is_a_clear_error(tmp_path: Path, fmt: str) -> None:
    write, _ = FORMATS[fmt]
    with pytest.raises(DataFileError, match="it is a folder"):
        write(tmp_path, [0.0], {"x": [1.0]})


@pytest.mark.parametrize("fmt", FORMATS)
def test_missing_file_is_a_clear_error(tmp_path: Path, fmt: str) -> None:
    _, read = FORMATS[fmt]
    with pytest.raises(DataFileError, match="no such file. Check the path"):
        read(tmp_path / f"absent.{fmt}")


@pytest.mark.parametrize(
    ("signals", "units", "message"),
    [
        ({"x": [1.0, 2.0]}, None, "has shape \\(2,\\) but t has 3 samples"),
        ({"t": [1.0, 2.0, 3.0]}, None, "may not be named 't'"),
        ({"": [1.0, 2.0, 3.0]}, None, "is empty"),
        ({"a,b": [1.0, 2.0, 3.0]}, None, "contains ','"),
        ({"x": ["a", "b", "c"]}, None, "not numeric"),
        ({"x": [1.0, 2.0, 3.0]}, {"y": "V"}, "not one of the signals"),
        ({"x": [1.0, 2.0, 3.0]}, {"x": "V,A"}, "contains ','"),
    ],
)
def test_bad_arguments_are_refused_before_any_file_appears(
    tmp_path: Path, signals: dict, units: dict | None, message: str
) -> None:
    path = tmp_path / "run.csv"
    with pytest.raises(DataFileError, match=message):
        write_csv(path, [0.0, 1.0, 2.0], signals, units)
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("fmt", FORMATS)
def test_failed_write_leaves_old_file_intact_and_no_temporary(tmp_path: Path, fmt: str, monkeypatch) -> None:
    write, read = FORMATS[fmt]
    path = tmp_path / f"run.{fmt}"
    write(path, [0.0, 1.0], {"x": [5.0, 6.0]})
    before = path.read_bytes()

    def disk_full(*args, **kwargs):
        raise OSError(28, "No space left on device")

    # Fail in the middle of the write, after the temporary file has been opened.
    monkeypatch.setattr(datafiles, "format_rows", disk_full)
    monkeypatch.setattr(datafiles.os, "replace", disk_full)
    with pytest.raises(DataFileError, match="No space left on device"):
        write(path, np.arange(1000.0), {"x": np.arange(1000.0)})
    assert path.read_bytes() == before
    assert [p.name for p in tmp_path.iterdir()] == [path.name]


def test_failed_first_write_leaves_no_file(tmp_path: Path, monkeypatch) -> None:
    monkeypatch.setattr(datafiles, "format_rows", lambda *a, **k: (_ for _ in ()).throw(KeyboardInterrupt()))
    with pytest.raises(KeyboardInterrupt):
        write_csv(tmp_path / "run.csv", np.arange(10.0), {"x": np.arange(10.0)})
    assert list(tmp_path.iterdir()) == []


def test_unwritable_folder_is_a_clear_error(tmp_path: Path) -> None:
    if os.geteuid() == 0:
        pytest.skip("root can write anywhere")
    locked = tmp_path / "locked"
    locked.mkdir()
    locked.chmod(0o500)
    try:
        with pytest.raises(DataFileError, match="Permission denied. Choose a folder you can write to"):
            write_csv(locked / "run.csv", [0.0], {"x": [1.0]})
    finally:
        locked.chmod(0o700)


def test_corrupt_files_give_messages_not_tracebacks(tmp_path: Path) -> None:
    bad_csv = tmp_path / "bad.csv"
    bad_csv.write_text("t,x\n0,1\n1,oops\n")
    with pytest.raises(DataFileError, match="a data row is not 2 numbers"):
        read_csv(bad_csv)
    short_csv = tmp_path / "short.csv"
    short_csv.write_text("t,x,y\n0,1\n")
    with pytest.raises(DataFileError, match="header names 3 columns but the data rows have 2"):
        read_csv(short_csv)
    not_lvm = tmp_path / "notes.lvm"
    not_lvm.write_text("hello\n")
    with pytest.raises(DataFileError, match="does not start with 'LabVIEW Measurement'"):
        read_lvm(not_lvm)
    cut_lvm = tmp_path / "cut.lvm"
    cut_lvm.write_text("LabVIEW Measurement\t\nWriter_Version\t2\n")
    with pytest.raises(DataFileError, match="header never ends"):
        read_lvm(cut_lvm)
    not_tdms = tmp_path / "x.tdms"
    not_tdms.write_bytes(b"\x00\x01garbage" * 10)
    with pytest.raises(DataFileError, match="not a valid TDMS file"):
        read_tdms(not_tdms)
    binary_csv = tmp_path / "bin.csv"
    binary_csv.write_bytes(b"\xff\xfe\x00\x81")
    with pytest.raises(DataFileError, match="not a text file"):
        read_csv(binary_csv)


def test_non_uniform_times_survive_every_format(tmp_path: Path) -> None:
    t = np.array([0.0, 0.1, 0.15, 0.7, 3.0])
    for fmt, (write, read) in FORMATS.items():
        write(tmp_path / f"n.{fmt}", t, {"y": t**2})
        np.testing.assert_array_equal(read(tmp_path / f"n.{fmt}")[0], t, err_msg=fmt)
