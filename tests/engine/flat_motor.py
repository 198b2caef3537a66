"""The DC motor as one flat diagram of the same blocks as the two subsystems."""
from labpanel.engines.diagram import VI, load
from labpanel.engines.examples import example_path


def flat_dc_motor() -> VI:
    motor = load(example_path("dc_motor"))
    flat = VI("flat motor", "", simulation=motor.simulation)
    d = flat.diagram
    for prefix, name in (("electrical", "electrical_subsystem"), ("mechanical", "mechanical_subsystem")):
        sub = load(example_path(name))
        for block in sub.diagram.blocks:
            block.id = f"{prefix}_{block.id}"
            d.add(block)
        for wire in sub.diagram.wires:
            d.connect(f"{prefix}_{wire.source.block}.{wire.source.port}", f"{prefix}_{wire.target.block}.{wire.target.port}")
    # The subsystem terminals become wires: i feeds the mechanical side, theta dot the electrical.
    d.blocks = [b for b in d.blocks if b.id not in ("electrical_Theta_dot", "mechanical_i", "electrical_i",
                                                     "mechanical_Theta_dot")]
    kept = []
    for w in d.wires:
        s, t = w.source.block, w.target.block
        if s == "electrical_Theta_dot":
            kept.append((f"mechanical_integrator.out", f"{t}.{w.target.port}"))
        elif s == "mechanical_i":
            kept.append((f"electrical_integrator.out", f"{t}.{w.target.port}"))
        elif t in ("electrical_i", "mechanical_Theta_dot"):
            continue
        else:
            kept.append((f"{s}.{w.source.port}", f"{t}.{w.target.port}"))
    d.wires = []
    for src, dst in kept:
        d.connect(src, dst)
    for block in motor.diagram.blocks:
        if block.type == "Chart":
            d.add(block)
    d.connect("electrical_integrator.out", "i_chart.i(t)")
    d.connect("mechanical_integrator.out", "omega_chart.omega")
    return flat
