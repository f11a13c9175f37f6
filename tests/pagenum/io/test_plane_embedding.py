"""Crossing-free drawings for every PAG: the quad layout and the PAG drawn without
crossings, no two vertices on one point, every quad of positive signed area, the rotation at every vertex
that of the PAG.  The checks here are geometric and independent of the drawing code: a segment-intersection
test on every piece of every polyline, signed areas by the shoelace formula, the cyclic order of the edges
around each vertex by their angles, against the rotation read from the PAG's functions and mates."""
import json
from functools import lru_cache
from itertools import combinations

import numpy as np
import pytest
from scipy.spatial.distance import pdist

from pagenum import Cell, iter_pags
from pagenum.cli import main
from pagenum.io.plane_embedding import METHODS, corner_angle, cycle_edge, layout_drawing, segment_arc
from tests.helpers import slow_params

# ------------------------------------------------------------------ independent geometry


def shoelace(pts):
    x, y = pts[:, 0], pts[:, 1]
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


def _orient(a, b, c):
    return (b[..., 0] - a[..., 0]) * (c[..., 1] - a[..., 1]) - (b[..., 1] - a[..., 1]) * (c[..., 0] - a[..., 0])


def crossings(polylines, eps=1e-12):
    """Pairs of pieces (i, j) of the polylines that meet other than at a common end point of both.
    Pieces sharing an end point may only touch there: they must not run on along each other."""
    segs = np.array([[line[k], line[k + 1]] for line in polylines for k in range(len(line) - 1)])
    lo, hi = segs.min(axis=1), segs.max(axis=1)
    near = np.all((lo[:, None] <= hi[None] + eps) & (lo[None] <= hi[:, None] + eps), axis=2)
    i, j = np.nonzero(np.triu(near, 1))  # only pieces whose boxes meet can meet
    a, b, c, d = segs[i, 0], segs[i, 1], segs[j, 0], segs[j, 1]
    d1, d2, d3, d4 = _orient(c, d, a), _orient(c, d, b), _orient(a, b, c), _orient(a, b, d)
    proper = (d1 * d2 < -eps) & (d3 * d4 < -eps)

    def on(p, q, r, o):  # r on the closed segment p-q, given the orientation o of (p, q, r)
        return (np.abs(o) <= eps) & np.all((np.minimum(p, q) - eps <= r) & (r <= np.maximum(p, q) + eps), axis=1)

    def same(p, q):
        return np.all(np.abs(p - q) <= 1e-12, axis=1)

    ac, ad, bc, bd = same(a, c), same(a, d), same(b, c), same(b, d)
    a_on, b_on, c_on, d_on = on(c, d, a, d1), on(c, d, b, d2), on(a, b, c, d3), on(a, b, d, d4)
    share = ac | ad | bc | bd
    # two pieces with a common end point: fine unless they are collinear and overlap beyond that point
    overlap = (a_on & ~(ac | ad)) | (b_on & ~(bc | bd)) | (c_on & ~(ac | bc)) | (d_on & ~(ad | bd))
    bad = proper | ((a_on | b_on | c_on | d_on) & ~share) | (share & overlap)
    return list(zip(i[bad].tolist(), j[bad].tolist()))


def ccw_order(directions):
    """Indices of the direction vectors sorted counter-clockwise by angle."""
    return list(np.argsort([np.arctan2(y, x) for x, y in directions], kind="stable"))


def same_cycle(order, expected):
    k = order.index(expected[0])
    return order[k:] + order[:k] == list(expected)


def test_the_crossing_check_itself():
    square = [np.array([[0, 0], [1, 0], [1, 1]]), np.array([[1, 1], [0, 1], [0, 0]])]
    assert crossings(square) == []  # pieces meeting at common ends
    assert crossings([np.array([[0, 0], [1, 1]]), np.array([[0, 1], [1, 0]])]) == [(0, 1)]  # an X
    assert crossings([np.array([[0, 0], [2, 0]]), np.array([[1, 0], [1, 1]])]) == [(0, 1)]  # a T
    assert crossings([np.array([[0, 0], [2, 0]]), np.array([[0, 0], [1, 0]])]) == [(0, 1)]  # one along the other
    assert crossings([np.array([[0, 0], [1, 0]]), np.array([[2, 0], [3, 0]])]) == []  # collinear, apart
    assert crossings([np.array([[0, 0], [1, 0], [0, 1e-3]])]) == []  # a sharp bend
    assert same_cycle([2, 3, 0, 1], [0, 1, 2, 3]) and not same_cycle([0, 2, 1, 3], [0, 1, 2, 3])


# ------------------------------------------------------------------------- the checks


def layout_edges(pag):
    """Layout edges read from the PAG: one per pair of glued sides ((j, s) < (q, m)) and one per segment."""
    b, out = pag.b, []
    for j in range(pag.p):
        for s in range(4):
            v = pag.nbr[j][s]
            if v <= b or (j, s) < (v - b - 1, pag.mate[j][s]):
                out.append((j, s))
    return out


def check_drawing(pag, drawing):
    """Every property of the issue, on one drawing; returns a list of what is wrong."""
    b, p, problems = pag.b, pag.p, []
    layout, xy = drawing.layout, drawing.xy
    # corners on the circle where they belong, every other layout vertex strictly inside
    angles = [corner_angle(b, c) for c in range(b)]
    if not np.allclose(xy[:b], np.column_stack([np.cos(angles), np.sin(angles)])):
        problems.append("corners off their places")
    if len(xy) > b and not np.all(np.hypot(*xy[b:].T) < 1 - 1e-9):
        problems.append("an interior layout vertex not inside the disc")
    # no two vertices on one point: layout vertices; PAG vertices (patch centres, segment midpoints)
    seg_mid = np.array([segment_arc(b, k, 3)[1] for k in range(1, b + 1)])
    for name, pts in (("layout", xy), ("PAG", np.vstack([drawing.centres, seg_mid]))):
        gaps = pdist(pts)
        if len(gaps) and gaps.min() < 1e-6:
            problems.append(f"two {name} vertices {gaps.min():.1e} apart")
    # every quad of positive signed area, and together they are the disc (no overlap, no gap)
    areas = [shoelace(drawing.outline(j)) for j in range(p)]
    if min(areas) <= 1e-6:
        problems.append(f"a quad of signed area {min(areas):.2e}")
    disc = shoelace(np.vstack([segment_arc(b, k)[1:] for k in range(1, b + 1)]))
    if abs(sum(areas) - disc) > 1e-9:
        problems.append(f"quads add up to {sum(areas)} instead of {disc}")
    # the sides end at their corners
    for j, quad in enumerate(layout.quads):
        for s in range(4):
            side = drawing.sides[j][s]
            if not (np.allclose(side[0], xy[quad[s - 1]]) and np.allclose(side[-1], xy[quad[s]])):
                problems.append(f"side {s} of patch {b + 1 + j} does not run between its corners")
            if not np.allclose(drawing.spokes[j][s][0], drawing.centres[j]):
                problems.append("an edge does not start at its patch")
    # no crossings: the layout's sides; the PAG's edges (through the side midpoints) and boundary cycle
    crossed = crossings([drawing.sides[j][s] for j, s in layout_edges(pag)])
    if crossed:
        problems.append(f"layout sides cross: {crossed[:3]}")
    pag_edges = [cycle_edge(b, k) for k in range(1, b + 1)]
    for j, s in layout_edges(pag):
        v = pag.nbr[j][s]
        if v <= b:
            if not np.allclose(drawing.spokes[j][s][-1], seg_mid[v - 1]):
                problems.append(f"the edge to segment {v} does not end at its vertex")
            pag_edges.append(drawing.spokes[j][s])
        else:
            q, m = v - b - 1, pag.mate[j][s]
            if not np.allclose(drawing.spokes[j][s][-1], drawing.spokes[q][m][-1]):
                problems.append("the two halves of an edge do not meet")
            pag_edges.append(np.vstack([drawing.spokes[j][s], drawing.spokes[q][m][::-1][1:]]))
    crossed = crossings(pag_edges)
    if crossed:
        problems.append(f"PAG edges cross: {crossed[:3]}")
    # the rotation of the PAG: S, E, N, W counter-clockwise at every patch ...
    for j in range(p):
        out = [drawing.spokes[j][s][1] - drawing.centres[j] for s in range(4)]
        if not same_cycle(ccw_order(out), [0, 1, 2, 3]):
            problems.append(f"patch {b + 1 + j}: sides not S, E, N, W counter-clockwise")
    # ... and to k+1, to I(k), to k-1 at boundary vertex k
    for k in range(1, b + 1):
        j = pag.I[k - 1] - b - 1
        s = pag.nbr[j].index(k)
        back = cycle_edge(b, k - 1 if k > 1 else b)
        out = [cycle_edge(b, k)[1] - seg_mid[k - 1], drawing.spokes[j][s][-2] - seg_mid[k - 1], back[-2] - back[-1]]
        if b > 1 and not same_cycle(ccw_order(out), [0, 1, 2]):
            problems.append(f"boundary vertex {k}: not k+1, I(k), k-1 counter-clockwise")
    # the layout's rotation: at corner i of patch j, side i+1 leaves and side i arrives next counter-clockwise
    for v in range(layout.vertices):
        ends = []  # (direction, (patch, side, end)) of every side end at v
        for j, quad in enumerate(layout.quads):
            for s in range(4):
                side = drawing.sides[j][s]
                if quad[s - 1] == v:
                    ends.append((side[1] - side[0], (j, s, "start")))
                if quad[s] == v:
                    ends.append((side[-2] - side[-1], (j, s, "end")))
        # a side end seen from both of its quads is one edge end: keep one name for it
        name = {}
        for _, (j, s, e) in ends:
            w = pag.nbr[j][s]
            twin = (w - b - 1, pag.mate[j][s], "end" if e == "start" else "start") if w > b else None
            name[(j, s, e)] = min((j, s, e), twin) if twin else (j, s, e)
        unique = {}
        for d, key in ends:
            unique.setdefault(name[key], d)
        keys = list(unique)
        order = [keys[i] for i in ccw_order(list(unique.values()))]
        for j, quad in enumerate(layout.quads):
            for i in range(4):
                if quad[i] != v:
                    continue
                leave, arrive = name[(j, (i + 1) % 4, "start")], name[(j, i, "end")]
                if order[(order.index(leave) + 1) % len(order)] != arrive:
                    problems.append(f"layout vertex {v}: patch {b + 1 + j} not between its two sides there")
    return problems


# ----------------------------------------------------------------------------- the cells

CELLS = [(b, p) for b in (2, 4, 6, 8) for p in range(1, 7)]


@pytest.mark.parametrize("b,p", slow_params(CELLS, [(8, 6)]), ids=[f"{b}-{p}" for b, p in CELLS])
def test_every_pag_of_the_small_cells(b, p):
    for n, pag in enumerate(iter_pags(b, p), 1):
        assert check_drawing(pag, layout_drawing(pag)) == [], f"({b}|{p}|{n})"


PAGS_4_8 = list(iter_pags(4, 8))


@lru_cache(maxsize=None)
def drawing_4_8(n, method=None):
    """The drawing of (4|8|n), once."""
    return layout_drawing(PAGS_4_8[n - 1], method)


@pytest.mark.parametrize("n", range(1, len(PAGS_4_8) + 1))
def test_every_pag_of_4_8(n):
    drawing = drawing_4_8(n)
    assert check_drawing(PAGS_4_8[n - 1], drawing) == [], f"(4|8|{n}) by {drawing.method}"


@pytest.mark.slow
def test_the_old_drawing_of_4_8_collapses_and_the_check_says_so():
    """The check can fail: Tutte's embedding of the layout graph alone (the drawing before) puts interior
    vertices on one point in 28 of the 66 layouts of (4, 8); none of those is drawn so now."""
    bad = [n for n, pag in enumerate(PAGS_4_8, 1) if check_drawing(pag, drawing_4_8(n, "tutte"))]
    assert len(bad) == 28
    assert all(drawing_4_8(n).method != "tutte" for n in bad)
    methods = {drawing_4_8(n).method for n in range(1, 67)}
    assert {"tutte", "stars", "subdivided", "subdivided stars"} <= methods <= set(METHODS)


@pytest.mark.parametrize("b,p", slow_params([(4, 7), (2, 8)], [(2, 8)]))
def test_cells_with_doubled_layout_edges_and_pinched_quads(b, p):
    for n, pag in enumerate(iter_pags(b, p), 1):
        assert check_drawing(pag, layout_drawing(pag)) == [], f"({b}|{p}|{n})"


@pytest.mark.parametrize("seed", range(3))
def test_random_pags_of_a_larger_cell(seed):
    pag = Cell(12, 10).random_element(seed)
    assert check_drawing(pag, layout_drawing(pag)) == []


@pytest.mark.slow
@pytest.mark.parametrize("b,p", [(2, 10), (4, 9), (6, 8)])
def test_every_pag_of_larger_cells(b, p):
    for n, pag in enumerate(iter_pags(b, p), 1):
        assert check_drawing(pag, layout_drawing(pag)) == [], f"({b}|{p}|{n})"


@pytest.mark.slow
@pytest.mark.parametrize("b,p", [(12, 10), (10, 14), (20, 12), (6, 16)])
def test_random_pags_of_large_cells(b, p):
    for seed in range(10):
        pag = Cell(b, p).random_element(seed)
        assert check_drawing(pag, layout_drawing(pag)) == [], (b, p, seed)


def test_same_pag_same_drawing():
    pag = PAGS_4_8[4]  # a pinched layout: the relaxed drawing
    one, two = layout_drawing(pag), layout_drawing(pag)
    assert one.method == "subdivided stars"
    assert one.xy.tobytes() == two.xy.tobytes() and one.centres.tobytes() == two.centres.tobytes()


# --------------------------------------------------------------------- command line and export


@pytest.fixture(scope="module")
def catalog_4_8(tmp_path_factory):
    path = tmp_path_factory.mktemp("c48") / "c48.jsonl"
    assert main(["-q", "catalog", "4", "8", "--p-min", "8", "-o", str(path)]) == 0
    return path


@pytest.mark.slow
def test_show_png_of_a_pag_that_is_not_3_connected(tmp_path, catalog_4_8):
    catalog, n = catalog_4_8, 5  # a quad of (4|8|5) touches itself: Tutte's drawing collapses there
    assert check_drawing(PAGS_4_8[n - 1], drawing_4_8(n, "tutte"))
    png = tmp_path / "pag.png"
    assert main(["-q", "show", str(catalog), str(n), "--p", "8", "--png", str(png)]) == 0
    from matplotlib.image import imread

    pixels = imread(png)
    assert pixels.shape[0] > 100 and len(np.unique(pixels.reshape(-1, pixels.shape[-1]), axis=0)) > 20


@pytest.mark.slow
def test_layout_json_has_no_quad_without_area(tmp_path, catalog_4_8):
    catalog = catalog_4_8
    out = tmp_path / "layouts.json"
    assert main(["-q", "export", str(catalog), "layout-json", "-o", str(out)]) == 0
    doc = json.loads(out.read_text())
    assert len(doc["pags"]) == 66
    for obj in doc["pags"]:
        b, pts = obj["b"], np.array(obj["vertices"])
        for patch in obj["patches"]:
            outline = []
            for s, side in enumerate(patch["sides"]):
                side = np.array(side)
                assert np.allclose(side[0], patch["corners"][s - 1]) and np.allclose(side[-1], patch["corners"][s])
                k = obj[["S", "E", "N", "W"][s]][patch["patch"] - b - 1]
                if k <= b:  # the segment's arc, from corner k-2 to corner k-1
                    assert len(side) == 2 and np.allclose(side, pts[[(k - 2) % b, (k - 1) % b]])
                    side = segment_arc(b, k)
                outline.extend(side[1:])
            assert shoelace(np.array(outline)) > 1e-4, (obj["id"], patch["patch"])
    # the schema takes the sides, says no to a side of one point, and still takes a file without sides
    from importlib import resources

    from jsonschema import Draft7Validator

    schema = json.loads(resources.files("pagenum").joinpath("schemas", "layout.schema.json").read_text())
    validator = Draft7Validator(schema)
    assert not list(validator.iter_errors(doc))
    doc["pags"] = doc["pags"][:2]
    doc["pags"][0]["patches"][0]["sides"][0] = doc["pags"][0]["patches"][0]["sides"][0][:1]
    assert list(validator.iter_errors(doc))
    for obj in doc["pags"]:
        for patch in obj["patches"]:
            del patch["sides"]
    assert not list(validator.iter_errors(doc))


@pytest.mark.slow
def test_layout_json_of_a_relaxed_drawing_is_the_same_bytes_twice(tmp_path, catalog_4_8):
    """In this process and in a fresh one."""
    import subprocess
    import sys

    n = next(n for n in range(1, 67) if drawing_4_8(n).method == "subdivided stars")
    args = ["export", str(catalog_4_8), "layout-json", "--p", "8", "--id", str(n), "-o"]
    assert main(["-q", *args, str(tmp_path / "0.json")]) == 0
    done = subprocess.run([sys.executable, "-m", "pagenum", "-q", *args, str(tmp_path / "1.json")],
                          capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert (tmp_path / "0.json").read_bytes() == (tmp_path / "1.json").read_bytes()


# ------------------------------------------------------------- where equal weights collapse

DEEP = (0, 6, 10, 1, 3, 13, 14, 18, 4, 21, 15, 7, 8, 12, 22, 19, 9, 17, 23, 11, 16, 20, 26, 30, 24, 34, 38, 42, 25,
        45, 46, 35, 27, 33, 49, 39, 28, 37, 48, 43, 29, 41, 47, 31, 32, 44, 40, 36)
"""A PAG of (2, 12) (Cell(2, 12).random_element(5) when this was written) whose layout nests so deep that
Tutte's embedding with equal weights shrinks a triangle below rounding."""


def test_grid_start_where_equal_weights_collapse():
    from pagenum import from_code
    from pagenum.io.disc_maps import grid_start, mean_value_weights, triangles, tutte
    from pagenum.io.plane_embedding import START_SHARE, triangulation
    from pagenum.io.relax import areas

    pag = from_code(2, DEEP)
    tr = triangulation(pag, "subdivided stars")
    tri, free = triangles(tr.t), [v for v in range(tr.t.n) if v not in tr.fixed]
    share = np.pi / len(tri)
    assert areas(tutte(tr.t, tr.fixed), tri).min() < START_SHARE * share  # equal weights: lost
    grid = grid_start(tr.t)
    assert np.array_equal(grid, np.round(grid)) and areas(grid, tri).min() >= 0.5  # on the integer grid
    weights = mean_value_weights(tr.t, grid, free)
    assert min(w for ws in weights.values() for w in ws.values()) > 0
    # the weights reproduce the grid drawing when its own boundary is kept (they are its mean-value weights)
    assert np.allclose(tutte(tr.t, {v: grid[v] for v in tr.fixed}, weights), grid)
    start = tutte(tr.t, tr.fixed, weights)
    assert areas(start, tri).min() > 1e-9 * share  # the boundary on the circle: nothing lost
    drawing = layout_drawing(pag)
    assert drawing.method == "subdivided stars" and check_drawing(pag, drawing) == []


@pytest.mark.slow
def test_double_edges_of_the_pag_are_two_curves():
    """Where two patches share two sides (Fig. 3), their two edges pass through two different side midpoints,
    far apart (and, by check_drawing, meet only at their ends)."""
    seen = 0
    for b, p in [(2, 8), (4, 9)]:
        for pag in iter_pags(b, p):
            if not pag.has_multi_edge:
                continue
            drawing = layout_drawing(pag)
            for j, row in enumerate(pag.nbr):
                for s, t in combinations(range(4), 2):
                    if row[s] == row[t] > b:
                        seen += 1
                        assert np.hypot(*(drawing.mids[j][s] - drawing.mids[j][t])) > 1e-2
    assert seen > 0
