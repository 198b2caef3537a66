"""Before a run, the app asks the student to allow what a VI reaches beyond itself (engines.userfiles,
hardware.fieldpoint.hosts): files outside the VI's folder, FieldPoint controllers on other machines.

`confirm_outside_access(parent, vi)` asks once per run attempt; Yes allows them for this VI (the
files for this session, the hosts remembered for the VI's file); No leaves them refused, and the
Error List (files) or a status line (hosts) says so. Returns whether the run may go on.
"""
from __future__ import annotations

from PySide6.QtWidgets import QMessageBox, QWidget

from labpanel.engines.diagram import VI

MAX_LISTED = 6


def _listed(items: list[str]) -> str:
    shown = "\n".join(f"    {item}" for item in items[:MAX_LISTED])
    more = f"\n    ... and {len(items) - MAX_LISTED} more" if len(items) > MAX_LISTED else ""
    return shown + more


def confirm_outside_access(parent: QWidget, vi: VI, ask=None) -> bool:
    from labpanel.engines.diagram.flatten import refused_files
    from labpanel.hardware.fieldpoint.hosts import allow_hosts, refused_hosts

    ask = ask or QMessageBox.question
    files = refused_files(vi)
    if files:
        answer = ask(parent, "Allow files outside the VI's folder?",
                     f"This VI uses files outside its folder ({vi.folder}):\n{_listed([str(f) for f in files])}\n\n"
                     "A VI from someone else could read any file this way. Allow LabPanel to read these files "
                     "for this VI?")
        if answer == QMessageBox.StandardButton.Yes:
            vi.allowed_paths = tuple(dict.fromkeys((*vi.allowed_paths, *files)))
    hosts = refused_hosts(vi, [str(b.params.get("host", "127.0.0.1")) for b in vi.diagram.blocks
                               if b.type.startswith("FieldPoint")])
    if hosts:
        answer = ask(parent, "Connect to another computer?",
                     f"This VI's FieldPoint blocks connect to controllers on other computers:\n{_listed(hosts)}\n\n"
                     "It will read from and write to them. Allow it for this VI? (LabPanel remembers the choice.)")
        if answer != QMessageBox.StandardButton.Yes:
            return False
        allow_hosts(vi, hosts)
    return True
