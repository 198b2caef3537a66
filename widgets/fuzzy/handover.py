"""Hand a fuzzy system over to a Fuzzy Logic Controller or Fuzzy PID block (no Qt here).

The FIS is embedded in the block as the text of a `.fis` file (``fis_source = 'embedded'``), so the
VI carries it when saved. For a running :class:`engines.sim.Simulation` the FIS parameters are
structural (the kernel is generated for one shape of FIS), but the packed FIS sits in the parameter
array: when the new system packs to the same length and needs the same scratch memory and the same
number of inputs and outputs, the generated code is identical and the new FIS is repacked in place
from the next chunk on, without recompiling. Otherwise the run has to be stopped and the model
recompiled; :func:`hand_over` says which happened.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from labpanel.engines.blocks import block_types, get_block_type
from labpanel.engines.blocks.fuzzy_controller import EMBEDDED
from labpanel.engines.fuzzy import FIS, format_fis

# The block types the designer exports to: those that run a FIS (each says what FIS it can run).
FUZZY_BLOCK_TYPES = tuple(kind.name for kind in block_types() if kind.takes_fis)


class HandOverError(Exception):
    """The system cannot go to that block; the message says why and what to do."""


@dataclass(frozen=True)
class HandOver:
    block_id: str
    #: "vi" (no simulation given), "in place" (repacked into the running model) or
    #: "recompiled" (structure changed: the old run was aborted and a new Simulation compiled).
    mode: str
    simulation: Any = None
    message: str = ""


def fuzzy_blocks(vi) -> list[tuple[str, str, str]]:
    """(block id, block type, label) of every Fuzzy Logic Controller / Fuzzy PID block of a VI."""
    return [(b.id, b.type, b.name) for b in vi.diagram.blocks if b.type in FUZZY_BLOCK_TYPES]


def check_fits(block_type: str, fis: FIS) -> None:
    kind = get_block_type(block_type)
    if kind is None or not kind.takes_fis:
        raise HandOverError(f"a {block_type} block takes no FIS; choose a Fuzzy Logic Controller or Fuzzy PID block")
    problem = kind.fis_problem(fis)
    if problem:
        raise HandOverError(problem)


def fis_params(fis: FIS) -> dict[str, str]:
    """The block parameters that embed ``fis``."""
    return {"fis_source": EMBEDDED, "fis_text": format_fis(fis)}


def attach_to_vi(vi, block_id: str, fis: FIS) -> None:
    """Embed ``fis`` in the VI's block ``block_id`` (the VI is changed; save it to keep it)."""
    block = vi.diagram.block(block_id)
    if block is None:
        names = ", ".join(b for b, _, _ in fuzzy_blocks(vi)) or "none"
        raise HandOverError(f"the VI '{vi.name}' has no block '{block_id}'; its fuzzy blocks are: {names}")
    check_fits(block.type, fis)
    _check_width(vi, block_id, fis)
    block.params.update(fis_params(fis))


def _check_width(vi, block_id: str, fis: FIS) -> None:
    """A Fuzzy Logic Controller's input must have one element per FIS input."""
    from labpanel.engines.diagram import analyse

    try:
        node = analyse(vi).nodes.get(block_id)
    except Exception:  # an otherwise broken VI: its own error list says why
        return
    if node is not None and node.in_widths and node.in_widths[0] is not None:
        problem = node.kind.fis_problem(fis, node.in_widths[0])
        if problem:
            raise HandOverError(f"block '{block_id}' {problem}")


def same_structure(old: FIS, new: FIS) -> bool:
    """Whether a kernel generated for ``old`` runs ``new`` unchanged (same packed length and scratch)."""
    from labpanel.engines.fuzzy.compiled import pack, work_size

    return (old.n_inputs == new.n_inputs and old.n_outputs == new.n_outputs
            and len(pack(old)) == len(pack(new)) and work_size(old) == work_size(new))


def hand_over(fis: FIS, vi, block_id: str, simulation=None) -> HandOver:
    """Attach ``fis`` to block ``block_id`` of ``vi`` and, if given, to its running ``simulation``."""
    attach_to_vi(vi, block_id, fis)
    if simulation is None:
        return HandOver(block_id, "vi", None, f"'{fis.name}' is now embedded in block '{block_id}'")
    from labpanel.engines.blocks.fuzzy_controller import load_block_fis

    node = simulation.analysis.nodes.get(block_id)
    if node is None:
        raise HandOverError(f"the running model has no block '{block_id}'")
    old = load_block_fis(node.params)
    if same_structure(old, fis):
        from labpanel.engines.sim.run import SimulationError

        try:
            simulation.replace_params(block_id, fis_params(fis))
        except SimulationError as exc:
            raise HandOverError(f"block '{block_id}': {exc}") from None
        return HandOver(block_id, "in place", simulation,
                        f"'{fis.name}' replaced the FIS of '{block_id}' in the running model (same structure, "
                        "no recompile); it takes effect from the next chunk")
    from labpanel.engines.sim.run import Simulation

    import dataclasses

    simulation.abort()
    settings = {f.name: getattr(simulation.params, f.name) for f in dataclasses.fields(simulation.params)}
    fresh = Simulation(vi, memory_budget=simulation.memory_budget, **settings)
    return HandOver(block_id, "recompiled", fresh,
                    f"'{fis.name}' has a different structure from the running FIS of '{block_id}': the run was "
                    "stopped and the model recompiled; run it again")
