"""Measurement data files: CSV, LabVIEW Measurement (.lvm) and TDMS, written atomically.

Every writer takes the same arguments as a simulation result gives them: a time vector ``t``,
a ``signals`` mapping of name to a 1-D array as long as ``t``, and optional ``units`` (name to
unit string; ``t`` defaults to seconds). Every reader returns ``(t, signals, units)`` in the
same shape, so a file written here reads back to exactly the numbers that went in (text
formats print ``%.17g``, which round-trips every float64, NaN and ±Inf included).

Writes are atomic: the data goes to a temporary file in the target's folder, which is renamed
over the target only once it is complete, so a failure never leaves a half-written file.
A temporary file's name carries the writing process's id (``.NAME.tmp.PID.xxxx.csv``), so one
left behind by a killed process is recognised and removed by :func:`sweep_stale_temporaries`.
:class:`CsvWriter` streams a run to CSV block by block as it goes (constant memory, however long
the run), and on an interruption keeps what was written under a name that says so.

A truncated file is refused, not read back short: a CSV written here ends with a
``# end of data: N samples`` line, and an .lvm segment header names its ``Samples``.
A mistake the user can fix (missing folder, mismatched lengths, a file that is not what it
claims to be) raises :class:`DataFileError` with a message saying what was wrong and what to do.

No Qt here: the command line and the tests use this module in a plain Python process.
"""
from __future__ import annotations

import contextlib
import io
import os
import re
import tempfile
from collections.abc import Callable, Iterator, Mapping
from datetime import datetime
from pathlib import Path
from typing import IO

import numpy as np

__all__ = [
    "DataFileError",
    "write_csv",
    "read_csv",
    "write_lvm",
    "read_lvm",
    "write_tdms",
    "read_tdms",
    "TIME_COLUMN",
    "atomic_target",
    "write_text_atomic",
    "CsvWriter",
    "format_rows",
    "sweep_stale_temporaries",
    "partial_name",
]

TIME_COLUMN = "t"
TIME_UNIT = "s"
NUMBER_FORMAT = "%.17g"  # 17 significant digits: the shortest format that round-trips any float64

Signals = dict[str, np.ndarray]
Units = dict[str, str]


class DataFileError(OSError, ValueError):
    """A data file could not be written or read; the message says why and how to fix it.

    An OSError too, so callers that guard a save with `except OSError` keep catching it."""


# --------------------------------------------------------------------------- validation


def _as_columns(
    t: np.ndarray,
    signals: Mapping[str, np.ndarray],
    units: Mapping[str, str] | None,
    forbidden: str = "",
    unit_forbidden: str = "\n\r",
) -> tuple[np.ndarray, Signals, Units]:
    """Check and normalise writer arguments: float64 1-D columns of one length, clean names.

    ``forbidden`` holds the characters a format uses as separators in names; ``unit_forbidden``
    those it cannot hold in a unit string.
    """
    time = np.asarray(t, dtype=np.float64)
    if time.ndim != 1:
        raise DataFileError(f"t must be a 1-D array of times, got shape {time.shape}; pass one time per sample.")
    columns: Signals = {}
    for name, values in signals.items():
        if not isinstance(name, str) or not name.strip():
            raise DataFileError(f"Signal name {name!r} is empty; give every signal a name.")
        if name == TIME_COLUMN:
            raise DataFileError(f"A signal may not be named {TIME_COLUMN!r}: that is the time column. Rename it.")
        bad = [c for c in forbidden if c in name]
        if bad:
            raise DataFileError(f"Signal name {name!r} contains {bad[0]!r}, which this file format uses as a separator; rename it.")
        try:
            column = np.asarray(values, dtype=np.float64)
        except (TypeError, ValueError) as exc:
            raise DataFileError(f"Signal {name!r} is not numeric ({exc}); pass an array of numbers.") from None
        if column.ndim != 1 or column.shape[0] != time.shape[0]:
            raise DataFileError(
                f"Signal {name!r} has shape {column.shape} but t has {time.shape[0]} samples; "
                "every signal needs one value per time."
            )
        columns[name] = column
    unit_map: Units = {TIME_COLUMN: TIME_UNIT}
    for name, unit in (units or {}).items():
        if name != TIME_COLUMN and name not in columns:
            raise DataFileError(f"A unit is given for {name!r}, which is not one of the signals {sorted(columns)}.")
        unit = "" if unit is None else str(unit)
        bad = [c for c in unit_forbidden if c in unit]
        if bad:
            raise DataFileError(f"Unit {unit!r} of {name!r} contains {bad[0]!r}, which this file format cannot hold; write the unit without it.")
        unit_map[name] = unit
    for name in columns:
        unit_map.setdefault(name, "")
    return time, columns, unit_map


# --------------------------------------------------------------------------- atomic writing


def _check_target(path: Path) -> None:
    if path.is_dir():
        raise DataFileError(f"Cannot write '{path}': it is a folder. Give a file name.")
    folder = path.parent
    if not folder.is_dir():
        raise DataFileError(f"Cannot write '{path}': the folder '{folder}' does not exist. Create it or choose another folder.")


@contextlib.contextmanager
def atomic_target(path: str | os.PathLike) -> Iterator[Path]:
    """Yield a temporary path beside ``path``; on success rename it over ``path``, else delete it.

    For writers outside this module (chart images): write the whole file to the yielded path.
    The temporary keeps the target's suffix, for libraries that pick a format by suffix.
    """
    target = Path(path)
    _check_target(target)
    try:
        handle, temp_name = tempfile.mkstemp(prefix=_temp_prefix(target), suffix=target.suffix, dir=target.parent)
    except OSError as exc:
        raise DataFileError(f"Cannot write '{target}': {exc.strerror}. Choose a folder you can write to.") from None
    os.close(handle)
    temp = Path(temp_name)
    try:
        yield temp
        # mkstemp makes the file private (0600); give it the mode the target has, or would get.
        os.chmod(temp, _mode_for(target))
        os.replace(temp, target)
    except OSError as exc:
        temp.unlink(missing_ok=True)
        raise DataFileError(f"Cannot write '{target}': {exc.strerror or exc}. Check the path and free disk space.") from None
    except BaseException:
        temp.unlink(missing_ok=True)
        raise


def _temp_prefix(target: Path) -> str:
    return f".{target.stem}.tmp.{os.getpid()}."


_TEMP_NAME = re.compile(r"^\..+\.tmp\.(\d+)\.[^.]+(\.[^.]*)?$")


def sweep_stale_temporaries(folder: str | os.PathLike) -> list[Path]:
    """Remove the temporary files that a killed writer left in ``folder`` (their process is gone).

    Returns the removed paths. A temporary whose process still runs is left alone (it is being
    written); one this process cannot remove is left too.
    """
    removed = []
    try:
        entries = list(Path(folder).iterdir())
    except OSError:
        return removed
    for entry in entries:
        match = _TEMP_NAME.match(entry.name)
        if not match or not entry.is_file() or _process_alive(int(match.group(1))):
            continue
        try:
            entry.unlink()
        except OSError:
            continue
        removed.append(entry)
    return removed


def _process_alive(pid: int) -> bool:
    if pid == os.getpid():
        return True
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except (PermissionError, OverflowError, OSError):
        return True  # someone else's process, or not ours to judge: leave its file alone
    return True


def _mode_for(target: Path) -> int:
    try:
        return target.stat().st_mode & 0o7777
    except OSError:
        umask = os.umask(0)
        os.umask(umask)
        return 0o666 & ~umask


def write_text_atomic(path: str | os.PathLike, text: str) -> None:
    """Write a whole text file atomically: a failed write leaves any previous file untouched."""
    _write_text_atomically(path, lambda stream: stream.write(text))


def _write_text_atomically(path: str | os.PathLike, write: Callable[[IO[str]], None]) -> None:
    with atomic_target(path) as temp:
        with open(temp, "w", encoding="utf-8", newline="\n") as stream:
            write(stream)
            stream.flush()
            os.fsync(stream.fileno())


ROWS_PER_BLOCK = 20_000


def format_rows(table: np.ndarray, separator: str = ",") -> str:
    """Rows of numbers as text lines, each number ``%.17g``, as ``np.savetxt`` prints them.

    One %-format of a whole block of rows at a time: np.savetxt formats row by row in Python,
    which costs most of a core for a continuous acquisition.
    """
    table = np.asarray(table, dtype=np.float64)
    if table.ndim != 2 or table.shape[0] == 0:
        return ""
    line = separator.join([NUMBER_FORMAT] * table.shape[1]) + "\n"
    return (line * table.shape[0]) % tuple(table.ravel().tolist())


def _format_rows(stream: IO[str], table: np.ndarray, separator: str) -> None:
    for start in range(0, table.shape[0], ROWS_PER_BLOCK):
        stream.write(format_rows(table[start:start + ROWS_PER_BLOCK], separator))


def _open_for_reading(path: str | os.PathLike) -> str:
    source = Path(path)
    if source.is_dir():
        raise DataFileError(f"Cannot read '{source}': it is a folder. Give a file name.")
    try:
        return source.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise DataFileError(f"Cannot read '{source}': no such file. Check the path.") from None
    except UnicodeDecodeError:
        raise DataFileError(f"Cannot read '{source}': it is not a text file. Is it the right file?") from None
    except OSError as exc:
        raise DataFileError(f"Cannot read '{source}': {exc.strerror}.") from None


def _parse_table(text: str, separator: str, n_columns: int, source: str, first_line: int) -> np.ndarray:
    """Parse numeric rows; report the file line of the first bad row."""
    if not text.strip():
        return np.empty((0, n_columns))
    try:
        table = np.loadtxt(io.StringIO(text), delimiter=separator, dtype=np.float64, ndmin=2)
    except ValueError as exc:
        raise DataFileError(
            f"Cannot read '{source}': a data row is not {n_columns} numbers ({_first_line_of(exc, first_line)}). "
            "Was the file edited by hand?"
        ) from None
    if table.shape[1] != n_columns:
        raise DataFileError(
            f"Cannot read '{source}': the header names {n_columns} columns but the data rows have {table.shape[1]}."
        )
    return table


def _first_line_of(exc: ValueError, first_line: int) -> str:
    message = str(exc).splitlines()[0] if str(exc) else "unreadable value"
    return f"{message}; data starts at line {first_line}"


# --------------------------------------------------------------------------- CSV


CSV_END = "# end of data: "
CSV_FORBIDDEN, CSV_UNIT_FORBIDDEN = ',"\n\r', ',=\n\r'


def _csv_header(names: list[str], unit_map: Units) -> str:
    return ("# units: " + ", ".join(f"{name}={unit_map[name]}" for name in names) + "\n"
            + ",".join(names) + "\n")


def _csv_trailer(samples: int) -> str:
    return f"{CSV_END}{samples} samples\n"


def write_csv(
    path: str | os.PathLike,
    t: np.ndarray,
    signals: Mapping[str, np.ndarray],
    units: Mapping[str, str] | None = None,
) -> None:
    """Write ``t`` and ``signals`` as comma-separated text.

    Layout (UTF-8, ``\\n`` line ends)::

        # units: t=s, i(t)=A, omega=rad/s
        t,i(t),omega
        0,0,0
        1.0000000000000001e-05,0.0051282051282051282,0
        ...
        # end of data: 10001 samples

    Line 1 is a comment giving each column's unit (empty after ``=`` when unknown). Line 2 is
    the plain column names, ``t`` first and then the signals in the order given, so
    ``pandas.read_csv(path, comment="#")`` and ``numpy.loadtxt(path, delimiter=",", skiprows=2)``
    read it directly (``numpy.genfromtxt`` needs ``names=True, skip_header=1``). Each following line is one sample, numbers printed ``%.17g`` (exact
    round-trip; ``nan``, ``inf``, ``-inf`` for non-finite values). The last line, a comment, gives
    the number of samples, so a file cut short is recognised. Names may not contain commas,
    quotes or newlines.
    """
    time, columns, unit_map = _as_columns(t, signals, units, forbidden=CSV_FORBIDDEN, unit_forbidden=CSV_UNIT_FORBIDDEN)
    names = [TIME_COLUMN, *columns]
    table = np.column_stack([time, *columns.values()]) if columns else time[:, None]

    def write(stream: IO[str]) -> None:
        stream.write(_csv_header(names, unit_map))
        _format_rows(stream, table, ",")
        stream.write(_csv_trailer(table.shape[0]))

    _write_text_atomically(path, write)


class CsvWriter:
    """A CSV (in :func:`write_csv`'s layout) written block by block while a run goes on.

        with CsvWriter("motor.csv", ["i(t)", "omega"], {"i(t)": "A"}) as out:
            for chunk in sim.chunks():
                out.append(chunk.t, chunk.values)
            out.commit()                 # now motor.csv is the complete result

    Rows go to a temporary file beside the target; memory stays constant however long the run.
    Only :meth:`commit` replaces the target, so a failed or stopped run never overwrites an old
    result: :meth:`keep_as` gives what was written a name of its own instead (a partial result),
    and leaving the ``with`` block any other way deletes the temporary file.
    """

    def __init__(self, path: str | os.PathLike, names: list[str], units: Mapping[str, str] | None = None) -> None:
        self.target = Path(path)
        empty = np.zeros(0)
        _, columns, unit_map = _as_columns(empty, {n: empty for n in names}, units, forbidden=CSV_FORBIDDEN,
                                           unit_forbidden=CSV_UNIT_FORBIDDEN)
        self.names = list(columns)
        _check_target(self.target)
        try:
            handle, temp_name = tempfile.mkstemp(prefix=_temp_prefix(self.target), suffix=self.target.suffix,
                                                 dir=self.target.parent)
        except OSError as exc:
            raise DataFileError(f"Cannot write '{self.target}': {exc.strerror}. Choose a folder you can write to.") from None
        self.temp = Path(temp_name)
        self._stream = os.fdopen(handle, "w", encoding="utf-8", newline="\n")
        self.samples = 0
        self.last_time: float | None = None
        self._done = False
        self._write(_csv_header([TIME_COLUMN, *self.names], unit_map))

    def _write(self, text: str) -> None:
        try:
            self._stream.write(text)
        except OSError as exc:
            self.discard()
            raise DataFileError(f"Cannot write '{self.target}': {exc.strerror or exc}. Free disk space or choose "
                                "another folder.") from None

    def append(self, t: np.ndarray, values: np.ndarray) -> None:
        """Append rows: ``t`` (n,) and ``values`` (n, one column per name)."""
        time = np.asarray(t, dtype=np.float64)
        block = np.asarray(values, dtype=np.float64).reshape(time.shape[0], len(self.names))
        for start in range(0, time.shape[0], ROWS_PER_BLOCK):
            rows = slice(start, start + ROWS_PER_BLOCK)
            self._write(format_rows(np.column_stack([time[rows], block[rows]])))
        self.samples += time.shape[0]
        if time.shape[0]:
            self.last_time = float(time[-1])

    def flush(self) -> None:
        """Put what was appended so far on disk (the rows are all there if the process dies next)."""
        self._stream.flush()

    def _finish(self) -> None:
        self._write(_csv_trailer(self.samples))
        self._stream.flush()
        os.fsync(self._stream.fileno())
        self._stream.close()
        os.chmod(self.temp, _mode_for(self.target))

    def commit(self) -> Path:
        """The run is complete: the file becomes the target (replacing an older one)."""
        return self._move(self.target)

    def keep_as(self, path: str | os.PathLike) -> Path:
        """Keep what was written as ``path`` (a free name beside it if that exists), not the target."""
        return self._move(_free_name(Path(path)))

    def _move(self, destination: Path) -> Path:
        if self._done:
            raise DataFileError(f"'{self.target}' was already finished; write a new file")
        try:
            self._finish()
            os.replace(self.temp, destination)
        except OSError as exc:
            self.discard()
            raise DataFileError(f"Cannot write '{destination}': {exc.strerror or exc}. Check the path and free "
                                "disk space.") from None
        self._done = True
        return destination

    def discard(self) -> None:
        """Delete the temporary file; the target stays as it was."""
        self._done = True
        with contextlib.suppress(OSError):
            self._stream.close()
        self.temp.unlink(missing_ok=True)

    def __enter__(self) -> "CsvWriter":
        return self

    def __exit__(self, *exc: object) -> None:
        if not self._done:
            self.discard()


def partial_name(path: str | os.PathLike, why: str) -> Path:
    """Where a partial result of ``path`` goes: ``motor.csv`` -> ``motor.interrupted.csv``."""
    target = Path(path)
    return target.with_name(f"{target.stem}.{why}{target.suffix}")


def _free_name(path: Path) -> Path:
    """``path``, or ``stem-2.suffix``, ``stem-3.suffix``... the first that does not exist."""
    candidate, n = path, 1
    while candidate.exists():
        n += 1
        candidate = path.with_name(f"{path.stem}-{n}{path.suffix}")
    return candidate


def read_csv(path: str | os.PathLike) -> tuple[np.ndarray, Signals, Units]:
    """Read a CSV written by :func:`write_csv` (or any CSV whose first column is time).

    Comment lines starting with ``#`` before the header are skipped; a ``# units:`` comment
    supplies units. Returns ``(t, signals, units)``. A file cut short (its last line unfinished,
    or fewer rows than its ``# end of data`` line, or, for a file with LabPanel's ``# units:``
    line, no end line at all) raises DataFileError saying so.
    """
    text = _open_for_reading(path)
    lines = text.split("\n")
    units: Units = {}
    index = 0
    labpanel_file = bool(lines) and lines[0].startswith("# units:")
    while index < len(lines) and (lines[index].startswith("#") or not lines[index].strip()):
        comment = lines[index].lstrip("#").strip()
        if comment.lower().startswith("units:"):
            for item in comment[len("units:"):].split(","):
                name, equals, unit = item.strip().rpartition("=")
                if equals:
                    units[name] = unit
        index += 1
    if index >= len(lines):
        raise DataFileError(f"Cannot read '{path}': there is no header row of column names. Is it a CSV data file?")
    names = [name.strip().strip('"') for name in lines[index].rstrip("\r").split(",")]
    if len(names) < 1 or not names[0]:
        raise DataFileError(f"Cannot read '{path}': the header row is empty. The first row must name the columns.")
    if len(set(names)) != len(names):
        raise DataFileError(f"Cannot read '{path}': column names repeat in the header {names}; each must be unique.")
    body = lines[index + 1:]
    declared = _csv_declared_samples(body, str(path))
    if text and not text.endswith("\n"):
        raise DataFileError(f"Cannot read '{path}': the file is cut short in the middle of line {len(lines)} (its last "
                            "line is unfinished); it was not completely written. Run or export it again.")
    if declared is None and labpanel_file:
        raise DataFileError(f"Cannot read '{path}': the file is cut short (it has no '{CSV_END.strip()}' line, which "
                            "LabPanel writes last); it was not completely written. Run or export it again.")
    table = _parse_table("\n".join(line for line in body if not line.startswith("#")), ",", len(names), str(path),
                         index + 2)
    if declared is not None and declared != table.shape[0]:
        raise DataFileError(f"Cannot read '{path}': it says it holds {declared} samples but has {table.shape[0]}; the "
                            "file was cut short or edited. Run or export it again.")
    t = table[:, 0].copy()
    signals = {name: table[:, k].copy() for k, name in enumerate(names[1:], start=1)}
    units = {name: units.get(name, TIME_UNIT if k == 0 else "") for k, name in enumerate(names)}
    if names[0] != TIME_COLUMN:
        units[TIME_COLUMN] = units.pop(names[0])
    return t, signals, units


def _csv_declared_samples(body: list[str], source: str) -> int | None:
    """The count of the ``# end of data: N samples`` line, when the file has one."""
    for line in reversed(body):
        if not line.strip():
            continue
        if not line.startswith(CSV_END):
            return None
        words = line[len(CSV_END):].split()
        if not words or not words[0].isdigit():
            raise DataFileError(f"Cannot read '{source}': its '{CSV_END.strip()}' line gives no number of samples; "
                                "was the file edited by hand?")
        return int(words[0])
    return None


# --------------------------------------------------------------------------- LabVIEW Measurement (.lvm)

LVM_END_OF_HEADER = "***End_of_Header***"


def write_lvm(
    path: str | os.PathLike,
    t: np.ndarray,
    signals: Mapping[str, np.ndarray],
    units: Mapping[str, str] | None = None,
) -> None:
    """Write a LabVIEW Measurement File (LVM 2.0 text, tab separated, one X column).

    A file header (``LabVIEW Measurement``, ``Writer_Version 2``, ``Separator Tab``,
    ``X_Columns One``, date and time, ``***End_of_Header***``) is followed by one segment:
    its channel header (``Channels``, ``Samples``, ``Y_Unit_Label``, ``X_Dimension``, ``X0``,
    ``Delta_X``, ``***End_of_Header***``), the column-name row ``X_Value <names...> Comment``
    and then one row per sample: ``t`` and each channel, printed ``%.17g`` so the numbers
    read back exactly (LabVIEW itself prints 6 decimals; it reads these fine).
    """
    time, columns, unit_map = _as_columns(t, signals, units, forbidden="\t\n\r", unit_forbidden="\t\n\r")
    if not columns:
        raise DataFileError("An .lvm file needs at least one signal besides t; pass some signals.")
    names = list(columns)
    n = time.shape[0]
    x0 = time[0] if n else 0.0
    delta_x = (time[1] - time[0]) if n > 1 else 1.0
    now = datetime.now()
    date, clock = now.strftime("%Y/%m/%d"), now.strftime("%H:%M:%S.%f")

    def per_channel(value: str) -> str:
        return "\t".join([value] * len(names))

    header = [
        "LabVIEW Measurement\t",
        "Writer_Version\t2",
        "Reader_Version\t2",
        "Separator\tTab",
        "Decimal_Separator\t.",
        "Multi_Headings\tNo",
        "X_Columns\tOne",
        "Time_Pref\tRelative",
        "Operator\tLabPanel",
        f"Date\t{date}",
        f"Time\t{clock}",
        f"{LVM_END_OF_HEADER}\t",
        "",
        f"Channels\t{len(names)}",
        "Samples\t" + per_channel(str(n)),
        "Date\t" + per_channel(date),
        "Time\t" + per_channel(clock),
        "Y_Unit_Label\t" + "\t".join(unit_map[name] for name in names),
        "X_Dimension\t" + per_channel("Time"),
        "X_Unit_Label\t" + per_channel(unit_map[TIME_COLUMN]),
        "X0\t" + per_channel(NUMBER_FORMAT % x0),
        "Delta_X\t" + per_channel(NUMBER_FORMAT % delta_x),
        f"{LVM_END_OF_HEADER}\t",
        "X_Value\t" + "\t".join(names) + "\tComment",
    ]
    table = np.column_stack([time, *columns.values()])

    def write(stream: IO[str]) -> None:
        stream.write("\n".join(header) + "\n")
        _format_rows(stream, table, "\t")

    _write_text_atomically(path, write)


def read_lvm(path: str | os.PathLike) -> tuple[np.ndarray, Signals, Units]:
    """Read a single-segment LabVIEW Measurement File, as :func:`write_lvm` or LabVIEW writes it.

    Handles ``X_Columns`` One (an X column before the channels) and No (times rebuilt from
    ``X0`` and ``Delta_X``), tab/comma/semicolon/space separators and a comma decimal separator.
    Files with one X column per channel (``X_Columns Multi``) or several segments are refused.
    """
    text = _open_for_reading(path)
    lines = text.replace("\r\n", "\n").split("\n")
    if not lines or not lines[0].startswith("LabVIEW Measurement"):
        raise DataFileError(f"Cannot read '{path}': it does not start with 'LabVIEW Measurement'. Is it an .lvm file?")
    separators = {"Tab": "\t", "Comma": ",", "Semicolon": ";", "Space": " "}
    file_header, index = _lvm_header(lines, 0, "\t", str(path))
    separator = separators.get(file_header.get("Separator", ["Tab"])[0])
    if separator is None:
        raise DataFileError(f"Cannot read '{path}': unknown Separator {file_header['Separator'][0]!r}.")
    if separator != "\t":  # the header was split on tabs; re-read it with the declared separator
        file_header, index = _lvm_header(lines, 0, separator, str(path))
    decimal = file_header.get("Decimal_Separator", ["."])[0]
    x_columns = file_header.get("X_Columns", ["One"])[0]
    if x_columns not in ("One", "No"):
        raise DataFileError(f"Cannot read '{path}': X_Columns {x_columns!r} is not supported (only One or No). Save with one X column.")
    channel_header, index = _lvm_header(lines, index, separator, str(path))
    try:
        n_channels = int(channel_header["Channels"][0])
    except (KeyError, IndexError, ValueError):
        raise DataFileError(f"Cannot read '{path}': the segment header has no valid 'Channels' count.") from None
    while index < len(lines) and not lines[index].strip():
        index += 1
    names: list[str] = []
    if index < len(lines) and not _is_number(lines[index].split(separator)[0], decimal):
        # The column-name row: "X_Value" (when there is an X column), the channel names, "Comment".
        fields = lines[index].split(separator)
        if fields[0] == "X_Value":
            fields = fields[1:]
        names = [name for name in fields if name and name != "Comment"]
        index += 1
    if len(names) != n_channels:
        names = [f"Untitled {k}" if k else "Untitled" for k in range(n_channels)]
    data_lines = lines[index:]
    if any(line.startswith(LVM_END_OF_HEADER) or line.startswith("Channels") for line in data_lines):
        raise DataFileError(f"Cannot read '{path}': it has several segments; this reader takes one. Export one segment.")
    data = "\n".join(line.rstrip(separator) for line in data_lines)
    if decimal == "," and separator != ",":
        data = data.replace(",", ".")
    n_columns = n_channels + (1 if x_columns == "One" else 0)
    if text.rstrip("\r\n") and not text.endswith("\n") and data.strip():
        raise DataFileError(f"Cannot read '{path}': the file is cut short in the middle of its last line; it was not "
                            "completely written. Export it again.")
    table = _parse_table(data, separator, n_columns, str(path), index + 1)
    declared = _lvm_declared_samples(channel_header, str(path))
    if declared is not None and declared != table.shape[0]:
        raise DataFileError(f"Cannot read '{path}': its header says {declared} samples but it holds {table.shape[0]}; "
                            "the file was cut short or edited. Export it again.")
    if x_columns == "One":
        t, values = table[:, 0].copy(), table[:, 1:]
    else:
        x0 = float(channel_header.get("X0", ["0"])[0].replace(decimal, "."))
        delta = float(channel_header.get("Delta_X", ["1"])[0].replace(decimal, "."))
        t, values = x0 + delta * np.arange(table.shape[0]), table
    y_units = channel_header.get("Y_Unit_Label", [])
    x_unit = (channel_header.get("X_Unit_Label") or [TIME_UNIT])[0] or TIME_UNIT
    signals = {name: values[:, k].copy() for k, name in enumerate(names)}
    units = {TIME_COLUMN: x_unit, **{name: (y_units[k] if k < len(y_units) else "") for k, name in enumerate(names)}}
    return t, signals, units


def _lvm_header(lines: list[str], start: int, separator: str, source: str) -> tuple[dict[str, list[str]], int]:
    """Read tag/value rows up to the next End_of_Header; return the tags and the next line index."""
    tags: dict[str, list[str]] = {}
    for index in range(start, len(lines)):
        fields = lines[index].split(separator)
        if fields[0] == LVM_END_OF_HEADER:
            return tags, index + 1
        if fields[0]:
            tags[fields[0]] = fields[1:]
    raise DataFileError(f"Cannot read '{source}': the header never ends (no '{LVM_END_OF_HEADER}'). The file is cut short.")


def _lvm_declared_samples(channel_header: dict[str, list[str]], source: str) -> int | None:
    """The segment's sample count (LabVIEW writes one per channel; all equal), or None if not given."""
    counts = [field.strip() for field in channel_header.get("Samples", []) if field.strip()]
    if not counts:
        return None
    if not all(c.isdigit() for c in counts) or len(set(counts)) != 1:
        raise DataFileError(f"Cannot read '{source}': the 'Samples' row of its header is not one whole number per "
                            "channel; was the file edited by hand?")
    return int(counts[0])


def _is_number(text: str, decimal: str) -> bool:
    try:
        float(text.replace(decimal, "."))
    except ValueError:
        return False
    return True


# --------------------------------------------------------------------------- TDMS


def write_tdms(
    path: str | os.PathLike,
    t: np.ndarray,
    signals: Mapping[str, np.ndarray],
    units: Mapping[str, str] | None = None,
    group: str = "LabPanel",
) -> None:
    """Write a TDMS file with npTDMS: one group, a ``t`` channel, one channel per signal.

    Each signal channel carries the waveform properties LabVIEW and DIAdem use to draw it
    against time (``wf_start_offset`` = t[0], ``wf_increment`` = t[1] - t[0], ``wf_samples``)
    and ``unit_string``. The explicit ``t`` channel keeps non-uniform times exact.
    """
    from nptdms import ChannelObject, GroupObject, RootObject, TdmsWriter

    time, columns, unit_map = _as_columns(t, signals, units)
    if not group or "/" in group:
        raise DataFileError(f"TDMS group name {group!r} must be non-empty and without '/'.")
    n = time.shape[0]
    waveform = {
        "wf_start_offset": float(time[0]) if n else 0.0,
        "wf_increment": float(time[1] - time[0]) if n > 1 else 1.0,
        "wf_samples": n,
    }
    objects = [
        RootObject(properties={"name": Path(path).stem, "author": "LabPanel"}),
        GroupObject(group),
        ChannelObject(group, TIME_COLUMN, time, properties={"unit_string": unit_map[TIME_COLUMN]}),
    ]
    for name, column in columns.items():
        objects.append(ChannelObject(group, name, column, properties={**waveform, "unit_string": unit_map[name]}))
    with atomic_target(path) as temp:
        with TdmsWriter(str(temp)) as writer:
            writer.write_segment(objects)


def _printable(text: str, limit: int = 100) -> str:
    """A library's message about a damaged file, as one short line: it may quote the file's bytes."""
    kept = "".join(c if c.isprintable() else " " for c in text)
    kept = " ".join(kept.split())
    return kept if len(kept) <= limit else kept[:limit] + "..."


@contextlib.contextmanager
def _quiet_nptdms() -> Iterator[None]:
    """npTDMS logs each oddity of a damaged file (with kilobytes of its bytes); the error we raise says it."""
    import logging

    names = ["nptdms"] + [n for n in logging.Logger.manager.loggerDict if n.startswith("nptdms.")]
    loggers = [logging.getLogger(n) for n in names]
    levels = [logger.level for logger in loggers]
    for logger in loggers:
        logger.setLevel(logging.CRITICAL)
    try:
        yield
    finally:
        for logger, level in zip(loggers, levels):
            logger.setLevel(level)


def read_tdms(path: str | os.PathLike, group: str | None = None) -> tuple[np.ndarray, Signals, Units]:
    """Read one group of a TDMS file (the first unless ``group`` names one).

    Times come from a ``t`` channel when present, else from the first channel's
    ``wf_start_offset``/``wf_increment``. Units come from ``unit_string``.
    """
    from nptdms import TdmsFile

    source = Path(path)
    if not source.is_file():
        raise DataFileError(f"Cannot read '{source}': no such file. Check the path.")
    try:
        with _quiet_nptdms():
            tdms = TdmsFile.read(str(source))
    except Exception as exc:  # npTDMS raises assorted types for a corrupt file; all mean "not TDMS"
        raise DataFileError(f"Cannot read '{source}': not a valid TDMS file ({_printable(str(exc))}).") from None
    groups = tdms.groups()
    if not groups:
        raise DataFileError(f"Cannot read '{source}': the TDMS file has no groups of channels.")
    if group is None:
        chosen = groups[0]
    else:
        matches = [g for g in groups if g.name == group]
        if not matches:
            raise DataFileError(f"Cannot read '{source}': no group {group!r}; it has {[g.name for g in groups]}.")
        chosen = matches[0]
    channels = {channel.name: channel for channel in chosen.channels()}
    units: Units = {TIME_COLUMN: TIME_UNIT}
    if TIME_COLUMN in channels:
        time_channel = channels.pop(TIME_COLUMN)
        t = np.asarray(time_channel[:], dtype=np.float64)
        units[TIME_COLUMN] = str(time_channel.properties.get("unit_string", TIME_UNIT))
    elif channels:
        first = next(iter(channels.values()))
        t = first.time_track() if "wf_increment" in first.properties else np.arange(len(first), dtype=np.float64)
    else:
        t = np.empty(0)
    signals: Signals = {}
    for name, channel in channels.items():
        values = np.asarray(channel[:], dtype=np.float64)
        if values.shape[0] != t.shape[0]:
            raise DataFileError(f"Cannot read '{source}': channel {name!r} has {values.shape[0]} samples but t has {t.shape[0]}.")
        signals[name] = values
        units[name] = str(channel.properties.get("unit_string", ""))
    return t, signals, units
