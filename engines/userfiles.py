"""Files that a VI names (subsystems, .fis files): which it may read, and reading them safely.

A VI opened from a classmate must not make LabPanel read arbitrary files. The paths inside a VI
resolve inside *its* folder (subfolders included) and the built-in examples' folder; anything
else, `../` and absolute paths and symbolic links that lead out included, is refused until the
user allows that file or folder (`--allow-path` on the command line, a confirmation in the app).

Reading is bounded too: only regular files (never a device such as /dev/zero, a FIFO, or a link
to one), of at most a stated size, so no file can make a load read forever or block.
"""
from __future__ import annotations

import os
import stat
from pathlib import Path
from typing import Iterable

MAX_VI_BYTES = 32 << 20  # a 20,000-block VI is about 6 MB
MAX_FIS_BYTES = 4 << 20  # MATLAB's largest shipped .fis files are a few kB


class UnreadableFile(OSError):
    """The file cannot be read as asked; the message says why and what to do."""


def read_bounded(path: str | os.PathLike[str], limit: int, what: str) -> bytes:
    """The bytes of a regular file of at most `limit` bytes; UnreadableFile otherwise (never blocks)."""
    path = Path(path)
    try:
        info = os.stat(path)
    except FileNotFoundError:
        raise UnreadableFile(f"{path}: no such file; check the path") from None
    except ValueError:  # an embedded NUL byte
        raise UnreadableFile(f"the {what} path holds a NUL character; give a plain file name") from None
    except OSError as exc:
        raise UnreadableFile(f"{path}: cannot be read ({exc.strerror or exc}); check the path") from None
    if stat.S_ISDIR(info.st_mode):
        raise UnreadableFile(f"{path} is a folder; give a {what}")
    if not stat.S_ISREG(info.st_mode):
        raise UnreadableFile(f"{path} is not a regular file (a device, a pipe or a socket); give a {what}")
    if info.st_size > limit:
        raise UnreadableFile(f"{path} is {info.st_size / 2**20:.1f} MiB, more than the {limit >> 20} MiB a {what} may "
                             "have; is it the right file?")
    # O_NONBLOCK: should the file have been swapped for a FIFO since the stat, opening does not wait.
    flags = os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_NOCTTY", 0)
    try:
        fd = os.open(path, flags)
    except OSError as exc:
        raise UnreadableFile(f"{path}: cannot be read ({exc.strerror or exc}); check the file's permissions") from None
    with os.fdopen(fd, "rb") as stream:
        if not stat.S_ISREG(os.fstat(stream.fileno()).st_mode):
            raise UnreadableFile(f"{path} is not a regular file; give a {what}")
        data = stream.read(limit + 1)
    if len(data) > limit:
        raise UnreadableFile(f"{path} is larger than the {limit >> 20} MiB a {what} may have; is it the right file?")
    return data


def examples_folder() -> Path:
    from labpanel.engines import examples

    return Path(examples.__file__).resolve().parent


def resolve_inside(folder: Path, name: str) -> Path | None:
    """`name` (relative to `folder`, or absolute) as a real path; None when it cannot be a path."""
    if not isinstance(name, str) or not name or "\0" in name:
        return None
    try:
        return (Path(folder) / name).resolve()
    except (OSError, RuntimeError, ValueError):  # a link loop, a name too long for the system
        return None


def is_inside(path: Path, roots: Iterable[Path]) -> bool:
    """Whether the real path `path` is one of `roots` or inside one of them (a root may be a file)."""
    for root in roots:
        try:
            real_root = Path(root).resolve()
        except (OSError, RuntimeError, ValueError):
            continue
        if path == real_root or path.is_relative_to(real_root):
            return True
    return False


def shown_name(name: str, limit: int = 80) -> str:
    """A file name as a message quotes it: cut to `limit` characters (a hostile one may be huge)."""
    return repr(name) if len(name) <= limit else repr(name[:limit]) + f"... ({len(name):,} characters)"


def outside_message(what: str, name: str, folder: Path) -> str:
    """The Error List's text for a file outside the allowed folders: what, then '; ' and the fix."""
    return (f"the {what} {shown_name(name)} is outside the VI's folder {folder} and the built-in examples, so it is not "
            f"read (a VI may only use files beside it); move the file into the VI's folder, or allow it: "
            f"labpanel run --allow-path PATH, or confirm when the app asks")
