"""Which FieldPoint controllers a VI may connect to: loopback always, any other host once allowed.

A FieldPoint block's host and port come from the VI file, so a VI from someone else could make
LabPanel connect to, and write to, any machine. Before a run connects, `refused_hosts(vi, hosts)`
names those that are neither loopback nor allowed for this VI; the user allows them with
`labpanel run --allow-host HOST` or in the app's dialog, and the choice is remembered per VI
(by the VI file's path) in `allowed_hosts.json` in LabPanel's configuration folder
($LABPANEL_CONFIG_DIR, else $XDG_CONFIG_HOME/labpanel, else ~/.config/labpanel).
"""
from __future__ import annotations

import ipaddress
import json
import os
import threading
from pathlib import Path
from typing import Any, Iterable

STORE_NAME = "allowed_hosts.json"
_lock = threading.Lock()
_unsaved: dict[int, set[str]] = {}  # VIs without a file: remembered while LabPanel runs


def config_folder() -> Path:
    explicit = os.environ.get("LABPANEL_CONFIG_DIR")
    if explicit:
        return Path(explicit)
    base = os.environ.get("XDG_CONFIG_HOME") or str(Path.home() / ".config")
    return Path(base) / "labpanel"


def is_loopback(host: str) -> bool:
    text = str(host).strip().lower()
    if text == "localhost":
        return True
    try:
        return ipaddress.ip_address(text.strip("[]")).is_loopback
    except ValueError:
        return False


def _key(vi: Any) -> str | None:
    path = getattr(vi, "path", None)
    return str(Path(path).resolve()) if path is not None and not getattr(vi, "embedded", False) else None


def _read_store() -> dict[str, list[str]]:
    try:
        data = json.loads((config_folder() / STORE_NAME).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return {}
    if not isinstance(data, dict):
        return {}
    return {k: [h for h in v if isinstance(h, str)] for k, v in data.items() if isinstance(v, list)}


def allowed_hosts(vi: Any) -> set[str]:
    """The non-loopback hosts the user allowed for this VI."""
    key = _key(vi)
    with _lock:
        if key is None:
            return set(_unsaved.get(id(vi), set()))
        return set(_read_store().get(key, []))


def allow_hosts(vi: Any, hosts: Iterable[str]) -> None:
    """Allow these hosts for this VI from now on (kept in the configuration folder)."""
    from labpanel.engines.datafiles import DataFileError, write_text_atomic
    from labpanel.hardware.errors import FieldPointError

    wanted = {h.strip() for h in hosts if h.strip() and not is_loopback(h)}
    if not wanted:
        return
    key = _key(vi)
    with _lock:
        if key is None:
            _unsaved.setdefault(id(vi), set()).update(wanted)
            return
        store = _read_store()
        store[key] = sorted(set(store.get(key, [])) | wanted)
        folder = config_folder()
        try:
            folder.mkdir(parents=True, exist_ok=True)
            write_text_atomic(folder / STORE_NAME, json.dumps(store, indent=1) + "\n")
        except (OSError, DataFileError) as exc:
            raise FieldPointError(f"cannot remember the allowed hosts in {folder} ({exc}); check that folder") from None


def refused_hosts(vi: Any, hosts: Iterable[str]) -> list[str]:
    """The hosts among `hosts` this VI may not connect to yet (not loopback, not allowed)."""
    allowed = allowed_hosts(vi)
    return sorted({h for h in hosts if not is_loopback(h) and h.strip() not in allowed})


def refusal_message(block_name: str, host: str, port: int) -> str:
    return (f"{block_name}: the VI asks to connect to the FieldPoint controller at {host}:{port}, which is not this "
            f"computer; LabPanel connects to other machines only when you allow it: run with --allow-host {host} "
            "(or allow it when the app asks); the choice is remembered for this VI")
