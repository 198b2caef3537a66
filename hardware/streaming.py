"""Stream an acquisition to disk as it is read: TDMS (npTDMS) or CSV, flushed after every block.

Each block is complete on disk (one TDMS segment, or whole CSV rows) before the read returns,
so an abort or a crash loses nothing already read. TDMS channels carry `wf_increment` and
`unit_string` so LabVIEW and npTDMS show them as waveforms in volts.
"""
from __future__ import annotations

import csv
from pathlib import Path
from typing import Protocol

import numpy as np
from nptdms import ChannelObject, GroupObject, RootObject, TdmsWriter

GROUP = "Acquisition"


class BlockStream(Protocol):
    def write_block(self, block: np.ndarray, first_index: int) -> None: ...
    def close(self) -> None: ...


def _safe_name(name: str) -> str:
    return name.replace("/", "_")


class TdmsStream:
    """One TDMS segment per block, in group "Acquisition", one channel per task channel."""

    def __init__(self, path: Path, channel_names: list[str], unit: str, rate: float | None) -> None:
        self._file = open(path, "wb")
        self._writer = TdmsWriter(self._file)
        self._names = [_safe_name(n) for n in channel_names]
        self._physical = channel_names
        self._unit = unit
        self._rate = rate
        self._first = True

    def write_block(self, block: np.ndarray, first_index: int) -> None:
        objects: list = []
        if self._first:  # properties once, in the first segment
            objects += [RootObject({"name": "LabPanel acquisition"}), GroupObject(GROUP, {"sample_rate": self._rate or 0.0})]
        for row, name in enumerate(self._names):
            properties = None
            if self._first:
                properties = {"unit_string": self._unit, "NI_ChannelName": self._physical[row]}
                if self._rate:
                    properties.update({"wf_increment": 1.0 / self._rate, "wf_start_offset": 0.0, "wf_samples": block.shape[1]})
            objects.append(ChannelObject(GROUP, name, np.ascontiguousarray(block[row], dtype=np.float64), properties))
        self._writer.write_segment(objects)
        self._file.flush()
        self._first = False

    def close(self) -> None:
        self._writer.close()
        self._file.close()


class CsvStream:
    """Header rows name each signal and its unit (as the app's CSV files do), then one row per sample."""

    def __init__(self, path: Path, channel_names: list[str], unit: str, rate: float | None) -> None:
        self._file = open(path, "w", newline="", encoding="utf-8")
        self._csv = csv.writer(self._file)
        self._rate = rate
        self._csv.writerow(["t", *channel_names])
        self._csv.writerow(["s" if rate else "sample", *([unit] * len(channel_names))])
        self._file.flush()

    def write_block(self, block: np.ndarray, first_index: int) -> None:
        # One %-format of the whole block (a number at a time cost most of a core at 2 x 200 kS/s).
        index = np.arange(first_index, first_index + block.shape[1])
        t = index / self._rate if self._rate else index
        table = np.column_stack([t, np.asarray(block, dtype=np.float64).T])
        line = ",".join(["%.9g"] + ["%.7g"] * block.shape[0]) + "\r\n"  # csv.writer's line end, as the header
        self._file.write((line * table.shape[0]) % tuple(table.ravel().tolist()))
        self._file.flush()

    def close(self) -> None:
        self._file.close()


def open_stream(path: Path, channel_names: list[str], unit: str, rate: float | None) -> BlockStream:
    """A stream for `path`, chosen by its suffix (.tdms or .csv)."""
    kind = TdmsStream if path.suffix.lower() == ".tdms" else CsvStream
    return kind(path, channel_names, unit, rate)
