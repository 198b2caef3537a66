"""Right-angle wire routing for the block diagram, in LabVIEW's manner (plain Python, no Qt).

`route_nets(obstacles, nets)` routes every net (one output fanning out to one or more inputs) on a
sparse orthogonal grid: the edges of the blocks (with a margin), the port stubs, and evenly spaced
tracks in the free channels between them. A* with a bend penalty finds each connection; a wire
never enters a block's rectangle (or its label), never runs along another net's wire, never bends
or ends where another net passes (which would look connected) and crosses others only at right
angles. A net's later branches may run along its own earlier ones: where a branch leaves the trunk
is a junction, returned so the scene can draw LabVIEW's dot there, and only there.
"""
from __future__ import annotations

import heapq
from bisect import bisect_left, bisect_right
from dataclasses import dataclass, field

from labpanel.engines.diagram.edit import tidy_polyline

Rect = tuple[float, float, float, float]  # x0, y0, x1, y1
Point = tuple[float, float]

MARGIN = 10.0  # clearance kept round every block where there is room
STUB = 8.0  # a wire leaves an output (and enters an input) straight for at least this long
TRACK = 8.0  # spacing of parallel wires in one channel
MAX_TRACKS = 9  # tracks inserted in one gap between two grid lines
OUTSIDE = 90.0  # how far round the diagram a wire may go
BEND = 24.0
OTHER_EDGE = 60.0  # per pixel run along another net's wire (the same track): all but forbidden
OWN_EDGE = 0.05  # per pixel run along this net's own wire: sharing the trunk is cheap
CROSSING = 14.0
NEAR = 4.0  # per pixel run within a block's clearance
CLOSE = 7.0  # px: two nets' parallel wires nearer than this look like one
BESIDE = 30.0  # per pixel run beside another net's wire, nearer than CLOSE
END_ON = 400.0  # a wire ending just short of another net's wire on the same line: they read as one
END_GAP = 24.0  # px
TOUCH = 5000.0  # bending or ending on another net's wire, or passing its corner: reads as connected
_DIRS = ((1, 0), (-1, 0), (0, -1), (0, 1))  # E W N S


@dataclass
class Net:
    """One output port (its point) and the input points it feeds; `key` names the net to the caller."""

    key: object
    source: Point
    targets: list[Point]


@dataclass
class Routes:
    paths: dict[tuple[object, int], list[Point]] = field(default_factory=dict)  # (net key, target index) -> polyline
    junctions: list[Point] = field(default_factory=list)


def _axis(values: list[float], hard: list[float], lo: float, hi: float) -> list[float]:
    """Grid coordinates: the hard ones, plus tracks spread through every wide gap between them."""
    coords = sorted({round(v, 2) for v in hard + [lo, hi] if lo <= v <= hi})
    out: list[float] = []
    for a, b in zip(coords, coords[1:]):
        out.append(a)
        n = min(MAX_TRACKS, int((b - a) // TRACK) - 1)
        if n > 0:
            step = (b - a) / (n + 1)
            out.extend(round(a + step * k, 2) for k in range(1, n + 1))
    out.append(coords[-1])
    return out


class _Grid:
    def __init__(self, obstacles: list[Rect], points: list[Point], extra_x: list[float], extra_y: list[float]):
        grown = [(x0 - MARGIN, y0 - MARGIN, x1 + MARGIN, y1 + MARGIN) for x0, y0, x1, y1 in obstacles]
        solid = [(x0 - 3, y0 - 3, x1 + 3, y1 + 3) for x0, y0, x1, y1 in obstacles]
        xs = [v for r in grown + solid for v in (r[0], r[2])] + [p[0] for p in points] + extra_x
        ys = [v for r in grown + solid for v in (r[1], r[3])] + [p[1] for p in points] + extra_y
        lo_x, hi_x = min(xs) - OUTSIDE, max(xs) + OUTSIDE
        lo_y, hi_y = min(ys) - OUTSIDE, max(ys) + OUTSIDE
        self.xs = _axis(xs, xs, lo_x, hi_x)
        self.ys = _axis(ys, ys, lo_y, hi_y)
        self.nx, self.ny = len(self.xs), len(self.ys)
        # The grid edges from node (i, j) east (h) or south (v) that run through a block (blocked) or
        # within the clearance round one (near: allowed where a tight layout leaves no other way, at a cost).
        self.blocked_h, self.blocked_v = self._inside(solid)
        self.near_h, self.near_v = self._inside(grown)
        # Lines closer than CLOSE px: wires of two nets on them would read as one.
        self.close_x = [[k for k in (i - 1, i + 1) if 0 <= k < self.nx and abs(self.xs[k] - self.xs[i]) < CLOSE]
                        for i in range(self.nx)]
        self.close_y = [[k for k in (j - 1, j + 1) if 0 <= k < self.ny and abs(self.ys[k] - self.ys[j]) < CLOSE]
                        for j in range(self.ny)]

    def _inside(self, rects: list[Rect]) -> tuple[set[tuple[int, int]], set[tuple[int, int]]]:
        h: set[tuple[int, int]] = set()
        v: set[tuple[int, int]] = set()
        for x0, y0, x1, y1 in rects:
            i0, i1 = bisect_left(self.xs, x0), bisect_right(self.xs, x1) - 1
            j0, j1 = bisect_left(self.ys, y0), bisect_right(self.ys, y1) - 1
            for j in range(max(j0, 0), min(j1, self.ny - 1) + 1):
                if y0 < self.ys[j] < y1:
                    for i in range(max(i0, 0), min(i1, self.nx - 1)):
                        h.add((i, j))
            for i in range(max(i0, 0), min(i1, self.nx - 1) + 1):
                if x0 < self.xs[i] < x1:
                    for j in range(max(j0, 0), min(j1, self.ny - 1)):
                        v.add((i, j))
        return h, v

    def near(self, i: int, j: int, d: int) -> bool:
        if d == 0:
            return (i, j) in self.near_h
        if d == 1:
            return (i - 1, j) in self.near_h
        if d == 2:
            return (i, j - 1) in self.near_v
        return (i, j) in self.near_v

    def index(self, p: Point) -> tuple[int, int]:
        return self.xs.index(round(p[0], 2)), self.ys.index(round(p[1], 2))

    def free(self, i: int, j: int, d: int) -> bool:
        if d == 0:
            return i + 1 < self.nx and (i, j) not in self.blocked_h
        if d == 1:
            return i > 0 and (i - 1, j) not in self.blocked_h
        if d == 2:
            return j > 0 and (i, j - 1) not in self.blocked_v
        return j + 1 < self.ny and (i, j) not in self.blocked_v


def _edge(a: tuple[int, int], b: tuple[int, int]) -> tuple[tuple[int, int], tuple[int, int]]:
    return (a, b) if a <= b else (b, a)


class _Occupancy:
    """Which net uses each grid edge and node, and how (h: horizontal, v: vertical)."""

    def __init__(self) -> None:
        self.edges: dict[tuple, set] = {}
        self.nodes: dict[tuple[int, int], dict[object, set[str]]] = {}
        self.reserved: dict[tuple[int, int], object] = {}  # port stubs: their net's alone

    def add_path(self, key, nodes: list[tuple[int, int]]) -> None:
        for a, b in zip(nodes, nodes[1:]):
            self.edges.setdefault(_edge(a, b), set()).add(key)
            kind = "h" if a[1] == b[1] else "v"
            self.nodes.setdefault(a, {}).setdefault(key, set()).add(kind)
            self.nodes.setdefault(b, {}).setdefault(key, set()).add(kind)


def _astar(grid: _Grid, occ: _Occupancy, key, start: tuple[int, int],
           goal: tuple[int, int]) -> list[tuple[int, int]] | None:
    """The cheapest path from `start` (leaving east) to `goal` (entering east); the net's own earlier
    wires are nearly free to run along, so its branches share a trunk."""
    xs, ys = grid.xs, grid.ys
    gx, gy = xs[goal[0]], ys[goal[1]]

    def h(i: int, j: int) -> float:
        return abs(xs[i] - gx) + abs(ys[j] - gy)

    def others(node):
        users = occ.nodes.get(node)
        if not users:
            return None
        return [kinds for net, kinds in users.items() if net != key]

    best: dict[tuple[int, int, int], float] = {}
    came: dict[tuple[int, int, int], tuple[int, int, int] | None] = {}
    s = (start[0], start[1], 0)
    best[s] = 0.0
    came[s] = None
    heap = [(h(*start), 0.0, s)]
    while heap:
        _f, g, state = heapq.heappop(heap)
        if g > best.get(state, float("inf")):
            continue
        i, j, d = state
        if (i, j) == goal and d == 0:
            path = []
            cur: tuple[int, int, int] | None = state
            while cur is not None:
                path.append((cur[0], cur[1]))
                cur = came[cur]
            path.reverse()
            return path
        here = others((i, j))
        for nd, (di, dj) in enumerate(_DIRS):
            if (d, nd) in ((0, 1), (1, 0), (2, 3), (3, 2)):
                continue  # no turning back
            if not grid.free(i, j, nd):
                continue
            ni, nj = i + di, j + dj
            node = (ni, nj)
            length = abs(xs[ni] - xs[i]) + abs(ys[nj] - ys[j])
            users = occ.edges.get(_edge((i, j), node))
            cost = length * OWN_EDGE if users and key in users else length
            if users and users - {key}:
                cost += OTHER_EDGE * length
            if grid.near(i, j, nd):
                cost += NEAR * length
            if occ.edges:
                cost += _beside(grid, occ, key, i, j, ni, nj, length)
            if nd != d:
                cost += BEND
                if here or (i, j) in occ.reserved and occ.reserved[(i, j)] != key:
                    cost += TOUCH
            if node in occ.reserved and occ.reserved[node] != key:
                cost += TOUCH
            there = others(node)
            if there:
                kind = "h" if dj == 0 else "v"
                for kinds in there:
                    if len(kinds) > 1 or node == goal:
                        cost += TOUCH  # another net's corner or junction
                    elif kind not in kinds:
                        cost += CROSSING
            if node == goal and nd != 0:
                cost += BEND  # the last bend before the input
            ng = g + cost
            ns = (ni, nj, nd)
            if ng < best.get(ns, float("inf")):
                best[ns] = ng
                came[ns] = state
                heapq.heappush(heap, (ng + h(ni, nj), ng, ns))
    return None


def _others(occ: _Occupancy, key, a: tuple[int, int], b: tuple[int, int]) -> bool:
    users = occ.edges.get(_edge(a, b))
    return bool(users and (len(users) > 1 or key not in users))


def _beside(grid: _Grid, occ: _Occupancy, key, i: int, j: int, ni: int, nj: int, length: float) -> float:
    """The cost of running right beside, or end-on (a short gap along the same line), another net's wire."""
    cost = 0.0
    horizontal = j == nj
    if horizontal:
        for k in grid.close_y[j]:
            if _others(occ, key, (i, k), (ni, k)):
                cost += BESIDE * length
        lo, hi, coords, n = min(i, ni), max(i, ni), grid.xs, grid.nx
    else:
        for k in grid.close_x[i]:
            if _others(occ, key, (k, j), (k, nj)):
                cost += BESIDE * length
        lo, hi, coords, n = min(j, nj), max(j, nj), grid.ys, grid.ny

    def node(m: int) -> tuple[int, int]:
        return (m, j) if horizontal else (i, m)

    m = hi + 1
    while m + 1 < n and coords[m] - coords[hi] < END_GAP:
        if _others(occ, key, node(m), node(m + 1)):
            cost += END_ON
            break
        m += 1
    m = lo - 1
    while m - 1 >= 0 and coords[lo] - coords[m] < END_GAP:
        if _others(occ, key, node(m - 1), node(m)):
            cost += END_ON
            break
        m -= 1
    return cost


def route_nets(obstacles: list[Rect], nets: list[Net]) -> Routes:
    """Route every net; a connection the grid cannot carry is left out of `paths` (draw it plainly)."""
    routes = Routes()
    if not nets:
        return routes

    def stub(p: Point, side: int) -> Point:
        """Where the wire from an output (side 1) or into an input (side -1) clears its own block."""
        x = p[0] + side * STUB
        for x0, y0, x1, y1 in obstacles:
            if y0 - 3 < p[1] < y1 + 3 and x0 - 1 <= p[0] <= x1 + 1:
                x = max(x, x1 + STUB) if side > 0 else min(x, x0 - STUB)  # past an overhanging label
        return round(x, 2), p[1]

    out_stub = {net.key: stub(net.source, 1) for net in nets}
    in_stubs = {net.key: [stub(t, -1) for t in net.targets] for net in nets}
    stubs = list(out_stub.values()) + [p for ps in in_stubs.values() for p in ps]
    points = [p for net in nets for p in [net.source, *net.targets]]
    grid = _Grid(obstacles, stubs, [], [p[1] for p in points])
    occ = _Occupancy()
    for net in nets:
        occ.reserved[grid.index(out_stub[net.key])] = net.key
        for t in in_stubs[net.key]:
            occ.reserved.setdefault(grid.index(t), net.key)

    def span(net: Net) -> float:
        return max(abs(t[0] - net.source[0]) + abs(t[1] - net.source[1]) for t in net.targets)

    for net in sorted(nets, key=span):
        start = grid.index(out_stub[net.key])
        tree_edges: dict[tuple, int] = {}
        goals: list[tuple[int, int]] = []
        order = sorted(range(len(net.targets)), key=lambda k: (net.targets[k][0], net.targets[k][1]))
        for k in order:
            target = net.targets[k]
            goal = grid.index(in_stubs[net.key][k])
            path = _astar(grid, occ, net.key, start, goal)
            if path is None:
                continue
            occ.add_path(net.key, path)
            goals.append(goal)
            for a, b in zip(path, path[1:]):
                tree_edges[_edge(a, b)] = 1
            pts = [net.source] + [(grid.xs[i], grid.ys[j]) for i, j in path] + [target]
            routes.paths[(net.key, k)] = tidy_polyline(pts)
        degree: dict[tuple[int, int], int] = {}
        for a, b in tree_edges:
            degree[a] = degree.get(a, 0) + 1
            degree[b] = degree.get(b, 0) + 1
        for node in [start] + goals:  # the stubs into the ports
            degree[node] = degree.get(node, 0) + 1
        for node, n in degree.items():
            if n >= 3:
                routes.junctions.append((grid.xs[node[0]], grid.ys[node[1]]))
    return routes
