"""State-Space: x' = A x + B u, y = C x + D u, with vector input and output."""
from labpanel.engines.blocks.base import BlockType, Param, WidthError, register


def _dims(params):
    a, b, c = params["A"], params["B"], params["C"]
    n = len(a)
    m = len(b[0]) if b else 0
    p = len(c)
    return n, m, p


@register
class StateSpace(BlockType):
    name = "State-Space"
    category = "Continuous Linear Systems"
    description = "A continuous linear state-space model x' = Ax + Bu, y = Cx + Du."
    params = (
        Param("A", "matrix", [[-1.0]], structural=True, description="n×n state matrix"),
        Param("B", "matrix", [[1.0]], structural=True, description="n×m input matrix"),
        Param("C", "matrix", [[1.0]], structural=True, description="p×n output matrix"),
        Param("D", "matrix", [[0.0]], structural=True, description="p×m feedthrough matrix"),
        Param("initial_state", "vector", [0.0], structural=True, description="x at the initial time (n entries)"),
    )

    def check_consistency(self, params):
        a, b, c, d, x0 = (params[k] for k in ("A", "B", "C", "D", "initial_state"))
        n = len(a)
        problems = []
        if n == 0 or any(len(row) != n for row in a):
            problems.append(("A", f"must be square (n×n); it has {n} rows"))
        elif len(b) != n or not b[0]:
            problems.append(("B", f"needs {n} rows (one per state) and at least one column"))
        elif any(len(row) != n for row in c) or not c:
            problems.append(("C", f"needs {n} columns (one per state)"))
        elif len(d) != len(c) or any(len(row) != len(b[0]) for row in d):
            problems.append(("D", f"must be {len(c)}×{len(b[0])} (outputs × inputs)"))
        elif len(x0) != n:
            problems.append(("initial_state", f"needs {n} entries, one per state"))
        return problems

    def has_feedthrough(self, params):
        return any(v != 0 for row in params["D"] for v in row)

    def inputs(self, params):
        return ["u"]

    def outputs(self, params):
        return ["y"]

    def output_widths(self, params, in_widths):
        n, m, p = _dims(params)
        if in_widths[0] != m:
            raise WidthError(f"input u has width {in_widths[0]} but B has {m} columns; wire a {m}-wide signal (Mux)")
        return [p]

    def default_output_widths(self, params):
        return [_dims(params)[2]]

    def n_states(self, params, in_widths):
        return len(params["A"])

    def initial_states(self, params, in_widths):
        return [float(v) for v in params["initial_state"]]

    def pack(self, params, in_widths):
        return [float(v) for key in ("A", "B", "C", "D") for row in params[key] for v in row]

    def emit_outputs(self, e, params):
        n, m, p = _dims(params)
        c0, d0 = n * n + n * m, n * n + n * m + p * n
        for i in range(p):
            terms = [f"{e.p(c0 + i * n + j)} * {e.x(j)}" for j in range(n)]
            if self.has_feedthrough(params):  # without D, the outputs never read the input
                terms += [f"{e.p(d0 + i * m + j)} * {e.u(0, j)}" for j in range(m)]
            e.line(f"{e.y(0, i)} = {' + '.join(terms)}")

    def emit_derivatives(self, e, params):
        n, m, p = _dims(params)
        for i in range(n):
            terms = [f"{e.p(i * n + j)} * {e.x(j)}" for j in range(n)]
            terms += [f"{e.p(n * n + i * m + j)} * {e.u(0, j)}" for j in range(m)]
            e.line(f"{e.dx(i)} = {' + '.join(terms)}")

    def icon_text(self, params):
        return "x' = Ax+Bu\ny = Cx+Du"
