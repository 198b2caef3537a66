"""The VI document: the one VI, its undo history and dirty state, and what changed in it (no Qt).

Every view of a VI (block diagram, front panel, PID tuning, compare, the fuzzy designer's export,
DAQ and FieldPoint placement) and a running simulation follow one `VIDocument`. A change goes
through it and is announced on `changed` with a `Change` that says what it touched:

    STRUCTURE   blocks, wires, labels, structural parameters, the loop frame: a model must be rebuilt
    VALUES      parameter values that a compiled model takes as they are (`Simulation.set`)
    LAYOUT      where blocks sit and wires bend on the diagram
    PANEL       the front panel: where objects sit, how a chart shows its signals (its axes, history)
    SIMULATION  the Simulation Loop's settings
    CONTROLS    a control's value moved on the panel: what the next run starts from, not saved

    document = VIDocument(vi)
    document.changed.connect(view.follow)                      # view.follow(change)
    document.edit("Wire", lambda vi: edit.connect(vi, a, b))   # one undoable step
    document.set_value("pid", "Kp", 0.3, "Tune PID Kp")        # a parameter from any view
    document.undo(); document.redo(); document.modified

Qt views adapt it with `widgets.document_signals.DocumentSignals`, which re-emits these events as
Qt signals (the model never imports Qt, as napari's evented models and orange's Scheme).
"""
from __future__ import annotations

import weakref
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable

from labpanel.engines.blocks import get_block_type
from labpanel.engines.diagram import edit
from labpanel.engines.diagram.history import History, Step
from labpanel.engines.diagram.model import VI
from labpanel.engines.events import EventEmitter

STRUCTURE, VALUES, LAYOUT, PANEL, SIMULATION, CONTROLS = "structure", "values", "layout", "panel", "simulation", \
    "controls"
OUTSIDE_CHANGE = "Change on the Front Panel"  # the undo text of a change made to the VI outside the document


@dataclass(frozen=True)
class Change:
    """What one change touched (`aspects`), the new parameter values it made, and how it came."""

    aspects: frozenset[str]
    text: str = ""
    #: (block id, parameter) -> new value: the VALUES (and CONTROLS) it changed
    values: dict[tuple[str, str], Any] = field(default_factory=dict)
    #: "edit", "record" (a change made in place, now on the history), "undo", "redo",
    #: "live" (a value set in place, its undo step to follow: views that redraw slowly may wait for it),
    #: "control" (a control's value on the panel: not a change of the VI),
    #: "restore" (a refused edit put back: nothing changed, but the model's objects are new)
    cause: str = "edit"
    #: who made it (a view that shows it already, a simulation that has it already), or None
    source: Any = None

    @property
    def structure(self) -> bool:
        return STRUCTURE in self.aspects

    def touches(self, *aspects: str) -> bool:
        return bool(self.aspects.intersection(aspects))

    def settable(self) -> dict[str, Any]:
        """The values as `Simulation.set` names them: 'block id.parameter' (a control's value by its id)."""
        return {(block if (param == "value" and CONTROLS in self.aspects) else f"{block}.{param}"): value
                for (block, param), value in self.values.items()}


def classify(before: dict[str, Any], after: dict[str, Any]) -> tuple[frozenset[str], dict[tuple[str, str], Any]]:
    """What differs between two snapshots: the aspects, and the parameter values of the VALUES aspect."""
    aspects: set[str] = set()
    values: dict[tuple[str, str], Any] = {}
    if before.get("name") != after.get("name"):
        aspects.add(STRUCTURE)
    if before["simulation"] != after["simulation"]:
        aspects.add(SIMULATION)
    if before["panel"] != after["panel"]:
        aspects.add(PANEL)
    old, new = before["diagram"], after["diagram"]
    if old.get("loop_bounds") != new.get("loop_bounds"):
        aspects.add(STRUCTURE)  # which blocks the loop holds
    old_wires, new_wires = old.get("wires", []), new.get("wires", [])
    if [_without(w, "points") for w in old_wires] != [_without(w, "points") for w in new_wires]:
        aspects.add(STRUCTURE)
    elif old_wires != new_wires:
        aspects.add(LAYOUT)
    old_blocks, new_blocks = old.get("blocks", []), new.get("blocks", [])
    if [(b["id"], b["type"], b.get("label", "")) for b in old_blocks] != \
            [(b["id"], b["type"], b.get("label", "")) for b in new_blocks]:
        aspects.add(STRUCTURE)
        return frozenset(aspects), values
    for a, b in zip(old_blocks, new_blocks):
        if a.get("position") != b.get("position"):
            aspects.add(LAYOUT)
        if a.get("params") == b.get("params"):
            continue
        kind = get_block_type(b["type"])
        pa, pb = a.get("params") or {}, b.get("params") or {}
        for name in set(pa) | set(pb):
            spec = _param(kind, name)
            default = _MISSING if spec is None else spec.default  # a parameter not written has its default
            if pa.get(name, default) == pb.get(name, default):
                continue
            if spec is None or spec.structural:
                aspects.add(STRUCTURE)
            elif kind.panel_kind == "chart":  # how the panel shows the signals, not what the model computes
                aspects.add(PANEL)
            else:
                values[(b["id"], name)] = pb.get(name, default)
                aspects.add(VALUES)
    return frozenset(aspects), values


_MISSING = object()


def _without(data: dict, key: str) -> dict:
    return {k: v for k, v in data.items() if k != key}


def _param(kind, name: str):
    if kind is None:
        return None
    try:
        return kind.param(name)
    except KeyError:
        return None


# The open document of each VI object, so that code handed a VI (the fuzzy designer's export, a tool
# window) changes it through its document.
_documents: "weakref.WeakValueDictionary[int, VIDocument]" = weakref.WeakValueDictionary()


def document_of(vi: VI) -> "VIDocument | None":
    document = _documents.get(id(vi))
    return document if document is not None and document.vi is vi else None


class VIDocument:
    """One VI with its undo history and dirty state; `changed` announces every change (a `Change`),
    `modified_changed(bool)` the dirty state, `history_changed()` a move of the undo history."""

    def __init__(self, vi: VI):
        self.vi = vi
        self.history = History()
        self.base_state = edit.snapshot(vi)  # the VI as opened: what undoing everything returns to
        self.changed = EventEmitter()
        self.modified_changed = EventEmitter()
        self.history_changed = EventEmitter()
        self._unrecorded = False  # a value changed in place (a slide being dragged), not on the history yet
        self._modified = False
        _documents[id(vi)] = self

    # -- state -----------------------------------------------------------------------------------------
    @property
    def modified(self) -> bool:
        """Whether the VI differs from its file (or, never saved, from how it was opened)."""
        return self._unrecorded or not self.history.is_clean()

    def expected_state(self) -> dict[str, Any]:
        """The VI as the history believes it is: after the last step done, or as opened."""
        index = self.history.index()
        if index == 0:
            return self.history.command(0).before if self.history.count() else self.base_state
        return self.history.command(index - 1).after

    # -- changing ----------------------------------------------------------------------------------------
    def edit(self, text: str, change: Callable[[VI], object], merge: str | None = None, source: Any = None) -> bool:
        """Do `change` (a model operation of `engines.diagram.edit`) as one undoable step; False when it
        changed nothing. One that raises (an `edit.EditError` says why) changes nothing and re-raises.
        Consecutive edits with one `merge` key are one undo step."""
        before = edit.snapshot(self.vi)
        self.record(OUTSIDE_CHANGE, current=before)  # a change made elsewhere first, as its own step
        try:
            change(self.vi)
        except Exception:
            edit.restore(self.vi, before)
            self._announce(Change(frozenset(), text, cause="restore", source=source))
            raise
        after = edit.snapshot(self.vi)
        if after == before:
            return False
        self._push(Step(text, before, after, merge), source, "edit")
        return True

    def record(self, text: str, merge: str | None = None, current: dict[str, Any] | None = None,
               source: Any = None) -> bool:
        """Put a change already made to the VI in place (a chart gesture, a tuned gain) on the history, so
        the dirty marker shows it and undo can take it back. `current`: a snapshot taken just now."""
        before = self.expected_state()
        after = current if current is not None else edit.snapshot(self.vi)
        self._unrecorded = False
        if after == before:
            self._update_modified()
            return False
        self._push(Step(text, before, after, merge), source, "record")
        return True

    def set_value(self, block_id: str, param: str, value: Any, text: str = "", merge: str | None = None,
                  record: bool = True, source: Any = None) -> bool:
        """Set one parameter of one block. `record=False` (a slide being dragged) announces it at once and
        leaves the undo step to a later `record`; the VI is marked modified meanwhile."""
        block = self.vi.diagram.block(block_id)
        if block is None or block.params.get(param, _MISSING) == value:
            return False
        block.params[param] = value
        if record:
            return self.record(text or f"Set {block.name} {param}", merge, source=source)
        self._unrecorded = True
        spec = _param(get_block_type(block.type), param)
        aspect = STRUCTURE if spec is None or spec.structural else VALUES
        self._announce(Change(frozenset({aspect}), text, {(block_id, param): value}, "live", source))
        self._update_modified()
        return True

    def set_control(self, block_id: str, value: float, source: Any = None) -> None:
        """A control's value moved on the front panel: a running simulation and the tuning take it; the
        VI itself keeps its saved value (as LabVIEW, where a control's value is not an edit)."""
        self._announce(Change(frozenset({CONTROLS}), "", {(block_id, "value"): value}, "control", source))

    def undo(self) -> bool:
        """Take back the last step; a change made outside first goes on the history as its own step."""
        self.record(OUTSIDE_CHANGE)
        step = self.history.undo()
        if step is None:
            return False
        self._restore(step.after, step.before, step.text, "undo")
        return True

    def redo(self) -> bool:
        """Do the next step again; a change made outside ends the redo history instead, as any edit does."""
        if self.record(OUTSIDE_CHANGE):
            return False
        step = self.history.redo()
        if step is None:
            return False
        self._restore(step.before, step.after, step.text, "redo")
        return True

    def mark_saved(self) -> None:
        """The VI was written to its file: this state is the clean one."""
        self._unrecorded = False
        self.history.set_clean()
        self.history_changed.emit()
        self._update_modified()

    def mark_unsaved(self) -> None:
        """The VI differs from its file though the history does not say how (a change not recorded yet)."""
        self._unrecorded = True
        self._update_modified()

    def clear_history(self) -> None:
        """Forget every step (the VI as opened stays what undoing everything would return to)."""
        self.history.clear()
        self.history_changed.emit()
        self._update_modified()

    def relocate(self, old_folder: Path, new_folder: Path) -> None:
        """The VI was saved into another folder and its file paths re-pointed: so is every state the
        history can return to, or an undo would bring back paths from the old folder."""
        edit.relocate_snapshot(self.base_state, old_folder, new_folder)
        for step in self.history.steps():
            edit.relocate_snapshot(step.before, old_folder, new_folder)
            edit.relocate_snapshot(step.after, old_folder, new_folder)

    # -- inside ------------------------------------------------------------------------------------------
    def _push(self, step: Step, source: Any, cause: str) -> None:
        aspects, values = classify(step.before, step.after)
        self.history.push(step)
        edit.restore(self.vi, step.after)  # the VI is exactly the state its history holds (as undo gives it)
        self._announce(Change(aspects, step.text, values, cause, source))
        self.history_changed.emit()
        self._update_modified()

    def _restore(self, current: dict[str, Any], state: dict[str, Any], text: str, cause: str) -> None:
        edit.restore(self.vi, state)
        aspects, values = classify(current, state)
        self._announce(Change(aspects, text, values, cause))
        self.history_changed.emit()
        self._update_modified()

    def _announce(self, change: Change) -> None:
        self.changed.emit(change)

    def _update_modified(self) -> None:
        modified = self.modified
        if modified != self._modified:
            self._modified = modified
            self.modified_changed.emit(modified)
