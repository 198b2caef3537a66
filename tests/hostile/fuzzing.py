"""Mutation fuzzing of LabPanel's file loaders (.lpvi, .fis, CSV, LVM, TDMS).

A loader is *clean* on an input when it returns, or raises its own error type (the one the command
line and the app turn into one line) with a one-line message; a *crash* is any other exception; a
*hang* is a load that has not ended after HANG_SECONDS.

    .venv/bin/python -m tests.hostile.fuzzing --count 3000       # a fuzz run of one's own, with counts

The test suite (test_fuzz_loaders.py) runs the same mutations through hypothesis with a fixed seed
and a bounded number of examples, and replays the cases kept in fuzz_cases/.
"""
from __future__ import annotations

import argparse
import random
import signal
import sys
import tempfile
import threading
import time
from collections import Counter
from contextlib import contextmanager
from pathlib import Path

import numpy as np

HANG_SECONDS = 10.0
CASES = Path(__file__).parent / "fuzz_cases"
INTERESTING = [b"1" + b"0" * 400, b"9" * 5000, b"1e999", b"-1e999", b"NaN", b"Infinity", b"-0", b"0x10",
               b"\x00", b"\xff\xfe", b"[" * 2000, b"{" * 2000, b'"' * 3, b"\n" * 50, b"\r\n", b"pi/0",
               b"../" * 20 + b"etc/passwd", b"/dev/zero", b"2^99999", b"(" * 100, b"," * 100, b"\t" * 20,
               b"***End_of_Header***", b"# end of data: 99 samples\n", b"TDSm", b"\x00" * 64, b"\xff" * 16]


def _seed_files(folder: Path) -> dict[str, bytes]:
    """One valid file per format, made by LabPanel's own writers."""
    from labpanel.engines.datafiles import write_csv, write_lvm, write_tdms
    from labpanel.engines.examples import example_path
    from labpanel.engines.fuzzy import format_fis, speed_controller

    t = np.linspace(0, 1e-3, 21)
    signals = {"i(t)": np.sin(t * 1e3), "omega": np.cos(t * 1e3)}
    units = {"i(t)": "A", "omega": "rad/s"}
    seeds = {"lpvi": example_path("dc_motor_fuzzy").read_bytes(), "fis": format_fis(speed_controller()).encode()}
    for name, write in (("csv", write_csv), ("lvm", write_lvm), ("tdms", write_tdms)):
        path = folder / f"seed.{name}"
        write(path, t, signals, units)
        seeds[name] = path.read_bytes()
    return seeds


def mutate(data: bytes, rng: random.Random) -> bytes:
    """A few random edits: flip, insert, delete, duplicate or cut bytes, or splice in a nasty token."""
    out = bytearray(data)
    for _ in range(rng.randint(1, 6)):
        op = rng.randrange(7)
        pos = rng.randrange(len(out) + 1) if out else 0
        if op == 0 and out:
            out[min(pos, len(out) - 1)] ^= 1 << rng.randrange(8)
        elif op == 1:
            out[pos:pos] = bytes(rng.randrange(256) for _ in range(rng.randint(1, 8)))
        elif op == 2 and out:
            del out[pos:pos + rng.randint(1, 64)]
        elif op == 3 and out:
            piece = out[pos:pos + rng.randint(1, 200)]
            out[pos:pos] = piece * rng.randint(1, 4)
        elif op == 4:
            del out[pos:]  # truncation
        elif op == 5:
            out[pos:pos + rng.randint(0, 8)] = rng.choice(INTERESTING)
        else:  # replace one number-looking run of digits by a nasty token
            text = bytes(out)
            starts = [k for k in range(1, len(text)) if text[k:k + 1].isdigit() and not text[k - 1:k].isdigit()]
            if starts:
                k = rng.choice(starts)
                end = k
                while end < len(text) and text[end:end + 1].isdigit():
                    end += 1
                out[k:end] = rng.choice(INTERESTING)
    return bytes(out)


class Hang(Exception):
    pass


@contextmanager
def time_limit(seconds: float):
    """Raise Hang in the main thread after `seconds` (SIGALRM; elsewhere no limit)."""
    if threading.current_thread() is not threading.main_thread() or not hasattr(signal, "setitimer"):
        yield
        return

    def expire(signum, frame):
        raise Hang(f"no end after {seconds:g} s")

    previous = signal.signal(signal.SIGALRM, expire)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)


def loaders():
    """suffix -> (load(path), the loader's own error types)."""
    from labpanel.engines.datafiles import DataFileError, read_csv, read_lvm, read_tdms
    from labpanel.engines.diagram import VIFormatError, analyse, load
    from labpanel.engines.fuzzy import FISError, read_fis

    def load_vi(path):
        analyse(load(path))  # the app and `labpanel run` analyse what they load

    return {"lpvi": (load_vi, (VIFormatError,)), "fis": (read_fis, (FISError,)), "csv": (read_csv, (DataFileError,)),
            "lvm": (read_lvm, (DataFileError,)), "tdms": (read_tdms, (DataFileError,))}


def classify(suffix: str, data: bytes, folder: Path) -> tuple[str, str]:
    """('clean' | 'crash' | 'hang', detail) for loading `data` as a file of that suffix."""
    import warnings

    load, own = loaders()[suffix]
    path = folder / f"case.{suffix}"
    path.write_bytes(data)
    try:
        with time_limit(HANG_SECONDS), warnings.catch_warnings():
            warnings.simplefilter("ignore")
            load(path)
    except Hang as exc:
        return "hang", str(exc)
    except own as exc:
        message = str(exc)
        if "\n" in message or not message.strip():
            return "crash", f"{type(exc).__name__} with a message that is not one line: {message[:200]!r}"
        return "clean", message
    except RecursionError as exc:
        return "crash", f"RecursionError: {exc}"
    except Exception as exc:  # noqa: BLE001 - what a fuzzer is for
        return "crash", f"{type(exc).__name__}: {str(exc)[:200]}"
    return "clean", ""


def _kind_of(message: str) -> str:
    """A refusal's kind: its message without the file name, numbers and quoted parts."""
    import re

    text = message.split(": ", 1)[-1]
    return re.sub(r"'[^']*'|\d+", "#", text)[:60]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--count", type=int, default=1000, help="mutated files per loader")
    parser.add_argument("--seed", type=int, default=17)
    parser.add_argument("--keep", action="store_true", help="save crashes and hangs into fuzz_cases/")
    parser.add_argument("--keep-distinct", type=int, default=0, metavar="N",
                        help="also save the first input of each of N distinct refusals per loader (regression cases)")
    args = parser.parse_args(argv)
    rng = random.Random(args.seed)
    totals: dict[str, Counter] = {}
    kinds: dict[str, set[str]] = {}
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        seeds = _seed_files(folder)
        for suffix, seed in seeds.items():
            counts = totals.setdefault(suffix, Counter())
            started = time.perf_counter()
            for n in range(args.count):
                data = mutate(seed, rng)
                verdict, detail = classify(suffix, data, folder)
                counts["tried"] += 1
                counts[verdict] += 1
                if verdict == "clean" and detail and len(kinds.setdefault(suffix, set())) < args.keep_distinct:
                    kind = _kind_of(detail)
                    if kind not in kinds[suffix]:
                        kinds[suffix].add(kind)
                        (CASES / suffix).mkdir(parents=True, exist_ok=True)
                        (CASES / suffix / f"refused_{args.seed}_{n}.{suffix}").write_bytes(data)
                if verdict != "clean":
                    print(f"{suffix} #{n}: {verdict}: {detail}", flush=True)
                    if args.keep:
                        (CASES / suffix).mkdir(parents=True, exist_ok=True)
                        (CASES / suffix / f"{verdict}_{args.seed}_{n}.{suffix}").write_bytes(data)
            print(f"{suffix:5} tried {counts['tried']:6}  clean {counts['clean']:6}  crash {counts['crash']:4}  "
                  f"hang {counts['hang']:3}  ({time.perf_counter() - started:.0f} s)", flush=True)
    all_counts = sum(totals.values(), Counter())
    print(f"all   tried {all_counts['tried']:6}  clean {all_counts['clean']:6}  crash {all_counts['crash']:4}  "
          f"hang {all_counts['hang']:3}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
