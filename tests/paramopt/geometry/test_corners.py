"""paramopt.geometry.corners and paramopt.paper.valid_counts: corner classes (§2.1) and valid PAGs (condition (2))."""
import json

import numpy as np
import pytest

from pagenum.generators.canonical_growth import iter_pags
from pagenum.io.gismo_xml import read_gismo_catalog
from paramopt.errors import BoundaryError
from paramopt.geometry.boundary import Boundary, from_control_points
from paramopt.geometry.corners import (
    ANGLE_TOL,
    classify_corners,
    corner_flags,
    describe,
    disagreements,
    nonconvex_from_geometry,
    nonconvex_from_groups,
)
from paramopt.paper.valid_counts import count_valid_in_catalog, valid_counts, valid_pags

# shared/geometries/README.md: where corner_groups disagree with the geometry
# (1-based corner k between segments k and k+1): {corner: (interior angle, group flag)}
README_DISAGREEMENTS = {
    "jet": {1: (225, False), 5: (225, False)},  # two reflex corners (segments 0/1 and 4/5) unconstrained
    "muffin": {6: (None, False)},  # last/first corner non-convex but unconstrained
    "car": {1: (90, True), 2: (90, True), 3: (90, True), 4: (90, True)},  # four convex corners constrained
}
PAPER_COUNTS = {"hexagon": (6, 34), "tunnel": (6, 34), "yacht": (6, 34), "jet": (7, 100),
                "muffin": (8, 14), "puzzle_piece_1": (6, 8)}


def load(shared_dir, name):
    return Boundary.from_file(shared_dir / "geometries" / f"{name}.json")


def test_corner_classes_match_the_readme(shared_dir):
    for path in sorted((shared_dir / "geometries").glob("*.json")):
        B = Boundary.from_file(path)
        found = {c.k: (c, g) for c, g in disagreements(B)}
        expected = README_DISAGREEMENTS.get(B.name, {})
        assert set(found) == set(expected), (B.name, describe(B))
        for k, (angle, group_flag) in expected.items():
            c, g = found[k]
            assert g == group_flag and c.nonconvex != group_flag
            if angle is not None:
                assert np.isclose(c.degrees, angle, atol=1e-9)
            else:
                assert 180 < c.degrees < 360


def test_angles_and_g1_joints(shared_dir):
    hexagon = classify_corners(load(shared_dir, "hexagon"))
    assert np.allclose([c.degrees for c in hexagon], [135, 135, 90, 135, 135, 90])
    assert not any(c.nonconvex for c in hexagon)
    hammer = classify_corners(load(shared_dir, "hammer"))
    assert [c.k for c in hammer if c.g1] == [1, 3, 7, 11]
    assert [c.k for c in hammer if c.nonconvex] == [1, 3, 4, 7, 10, 11]
    assert np.isclose(hammer[3].degrees, 270)
    # data rounded to a few digits: corner 8 of the flow passage is 180.00015 deg, still G1 within ANGLE_TOL
    flow = classify_corners(load(shared_dir, "flow_passage"))
    assert flow[7].g1 and flow[7].nonconvex and abs(flow[7].degrees - 180) > 1e-4


def test_tolerance_on_synthetic_corners():
    def loop(eps):  # an L-ish hexagon; corner 1 turns left by eps (slightly convex)
        c, s = np.cos(eps), np.sin(eps)
        pts = [[0, 0], [2, 0], [2 + 2 * c, 2 * s], [2 + 2 * c, 3], [0, 3], [0, 1.5]]
        return from_control_points([np.array([pts[k], pts[(k + 1) % 6]], float) for k in range(6)])
    assert nonconvex_from_geometry(loop(0.0)) == (True, False, False, False, True, False)  # straight joints: G1
    assert nonconvex_from_geometry(loop(ANGLE_TOL / 2))[0]
    assert not nonconvex_from_geometry(loop(1e-3))[0]
    assert nonconvex_from_geometry(loop(1e-3), tol=1e-2)[0]
    assert nonconvex_from_geometry(loop(-1e-3))[0]  # reflex
    assert np.isclose(classify_corners(loop(-0.1))[0].degrees, 180 + np.degrees(0.1))


def test_groups():
    assert nonconvex_from_groups([3, 1, 1, 3]) == (True, True, False, False, False, True, True, False)
    assert nonconvex_from_groups([6], 6) == (True,) * 5 + (False,)
    with pytest.raises(BoundaryError, match="add up to b = 8"):
        nonconvex_from_groups([3, 3], 8)
    B = from_control_points([np.array([[0, 0], [1, 0]]), np.array([[1, 0], [1, 1]]),
                              np.array([[1, 1], [0, 1]]), np.array([[0, 1], [0, 0]])])
    with pytest.raises(BoundaryError, match="no corner_groups"):
        corner_flags(B)


@pytest.mark.slow
def test_paper_counts_from_the_authors_rows(shared_dir, reference_catalogs):
    for name, (p_max, paper) in PAPER_COUNTS.items():
        B = load(shared_dir, name)
        data = json.loads((shared_dir / "geometries" / f"{name}.json").read_text())
        assert (p_max, paper) == (data["p_max"], data["paper_result"]["valid_pags"])
        cat = reference_catalogs / f"Top{B.b}.xml"
        assert sum(count_valid_in_catalog(corner_flags(B), p_max, cat).values()) == paper, name


@pytest.mark.slow
def test_ours_distinct_at_most_the_authors_rows(shared_dir, reference_catalogs):
    for name in PAPER_COUNTS:
        v = valid_counts(load(shared_dir, name))
        assert v.paper == v.totals["authors_groups"]
        for p in v.ours_groups:
            assert v.ours_groups[p] <= v.authors_groups[p]
            assert v.ours_geometry[p] <= v.authors_geometry[p]
    jet = valid_counts(load(shared_dir, "jet"))
    assert jet.totals["ours_geometry"] < jet.totals["ours_groups"]  # the two reflex corners forbid more


def test_best_pags_of_the_paper_are_valid(shared_dir, reference_catalogs):
    for name in ("jet", "muffin", "puzzle_piece_1"):
        B = load(shared_dir, name)
        labels = {v.label for v in valid_pags(corner_flags(B), B.p_max, reference_catalogs / f"Top{B.b}.xml")}
        assert B.meta["paper_result"]["best_pag"] in labels, name


def test_valid_pags_by_hand():
    flags = (True, False, False, False)  # corner 1 non-convex: I(1) != I(2)
    ours = valid_pags(flags, 3)
    assert all(v.pag.I[0] != v.pag.I[1] for v in ours)
    everything = [g for p in (1, 2, 3) for g in iter_pags(4, p)]
    assert len(ours) == sum(g.I[0] != g.I[1] for g in everything) < len(everything)
    assert sum(count_valid_in_catalog(flags, 3).values()) == len(ours)


def test_hammer_ours(shared_dir):
    v = valid_counts(load(shared_dir, "hammer"), authors=False)
    assert v.authors_groups is None and v.totals["ours_groups"] == v.paper == 38


def test_gismo_mapping_catalog(reference_catalogs):
    cat = read_gismo_catalog(reference_catalogs / "Top4.xml")
    flags = (False,) * 4
    assert count_valid_in_catalog(flags, 5, cat) == {p: len(cat.get((4, p), [])) for p in range(1, 6)}
