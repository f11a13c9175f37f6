"""Our files in the real clients: pygismo (G+Smo), splinepy, meshio.

No mocks: each test skips (with the import error) only if its library
cannot be imported.
"""
import os

import numpy as np
import pytest

from pagenum import iter_pags
from pagenum.io.gismo_xml import read_gismo_catalog
from paramopt.geometry.boundary import Boundary, from_control_points
from paramopt.geometry.spline import SplineSpace, side_indices
from paramopt.io.gismo_multipatch import (
    TO_GISMO,
    coefs_to_net,
    read_multipatch_xml,
    write_multipatch_xml,
)
from paramopt.io.vtk import write_vtu
from paramopt.solver.solve import solve


def _import(name):
    try:
        return __import__(name)
    except ImportError as e:  # pragma: no cover - depends on the environment
        pytest.skip(f"{name} cannot be imported: {e}")


def quad_domain(space):
    corners = np.array([[0.0, 0.0], [1.0, 0.0], [1.2, 1.0], [0.0, 0.8]])
    t = np.linspace(0.0, 1.0, space.n + 1)[:, None]
    return [(1 - t) * corners[k] + t * corners[(k + 1) % 4] for k in range(4)]


@pytest.fixture(scope="module", params=["b4p1", "b4p5", "hexagon"])
def case(request, tmp_path_factory):
    """(solution, path of its multipatch.xml)."""
    if request.param == "hexagon":
        shared = request.getfixturevalue("shared_dir")
        catalogs = request.getfixturevalue("reference_catalogs")
        g = Boundary.from_file(shared / "geometries" / "hexagon.json")
        pag = read_gismo_catalog(catalogs / "Top6.xml")[(6, 6)][15]
        s = solve(g, pag, weights=g.meta["weights"])
    else:
        p = int(request.param[3:])
        space = SplineSpace.uniform(2, 4)
        s = solve(from_control_points(quad_domain(space), degree=space.degree, knots=space.knots), next(iter(iter_pags(4, p))))
    path = tmp_path_factory.mktemp(request.param) / "multipatch.xml"
    write_multipatch_xml(path, s)
    return s, path


def _params(seed=0, m=25):
    rng = np.random.default_rng(seed)
    uv = rng.random((m, 2))
    uv[:4] = [[0, 0], [1, 0], [0, 1], [1, 1]]
    return uv


def _ours(mp, j, uv):
    return np.array([mp.evaluate(j, [u], [v])[0, 0] for u, v in uv])


def _gismo_multipatch(gs, path):
    fd = gs.io.gsFileData(str(path))
    mp = gs.core.gsMultiPatch()
    assert fd.getAnyFirst(mp), f"pygismo found no gsMultiPatch in {path}"
    return mp


def _interface_rows(path):
    import xml.etree.ElementTree as ET

    node = ET.parse(path).getroot().find("MultiPatch/interfaces")
    vals = [int(x) for x in (node.text.split() if node is not None else [])]
    return {tuple(vals[i:i + 8]) for i in range(0, len(vals), 8)}


def test_pygismo_loads_and_evaluates(case):
    gs = _import("pygismo")
    s, path = case
    ours = s.multipatch
    mp = _gismo_multipatch(gs, path)
    assert mp.nPatches() == ours.n_patches
    assert len(mp.interfaces()) == len(ours.interfaces)
    assert len(mp.boundaries()) == len(ours.boundary_sides)
    assert {(b.patchIndex(), b.side().index()) for b in mp.boundaries()} == \
        {(j, TO_GISMO[side]) for j, side, _ in ours.boundary_sides}
    assert {(i.first().patchIndex(), i.first().side().index(), i.second().patchIndex(),
             i.second().side().index()) for i in mp.interfaces()} == \
        {(a, TO_GISMO[sa], q, TO_GISMO[sq]) for a, sa, q, sq, _ in ours.interfaces}
    uv = _params()
    scale = float(np.abs(ours.nets).max())
    for k in range(ours.n_patches):
        got = np.asarray(mp.patch(k).eval(uv.T.copy())).T      # pygismo: points as columns
        assert got.shape == (len(uv), 2)
        assert np.allclose(got, _ours(ours, k, uv), rtol=0, atol=1e-13 * scale)
        assert np.allclose(coefs_to_net(mp.patch(k).coefs(), ours.space.n + 1), ours.nets[k], rtol=0, atol=0)


def test_interfaces_equal_gismos_own_topology(case, tmp_path):
    """G+Smo's computeTopology on the same patches finds the same interfaces
    with the same direction maps and orientations, and the same boundary."""
    gs = _import("pygismo")
    s, path = case
    loaded = _gismo_multipatch(gs, path)
    fresh = gs.core.gsMultiPatch()
    for k in range(loaded.nPatches()):
        fresh.addPatch(loaded.patch(k))
    fresh.computeTopology(1e-9, False, False)
    fd = gs.io.gsFileData()
    fd.add(fresh)
    fd.save(str(tmp_path / "gismo"))  # G+Smo adds ".xml"
    theirs = tmp_path / "gismo.xml"
    assert _interface_rows(theirs) == _interface_rows(path)
    back = read_multipatch_xml(theirs)  # our reader on G+Smo's file (one <boundary>, its precision)
    ours = s.multipatch
    assert back.interfaces == sorted(ours.interfaces)
    assert {(j, side) for j, side, _ in back.boundary_sides} == {(j, side) for j, side, _ in ours.boundary_sides}
    assert np.allclose(back.nets, ours.nets, rtol=1e-14, atol=1e-14 * float(np.abs(ours.nets).max()))


def _barrier_nets(case, patchwise):
    """Our multipatch and the control nets gsBarrierPatch2 makes of it (``patchwise`` or global).

    pygismo's objects own the memory of what they return: ``coefs()`` is a view into the result's
    patch, and the barrier may keep a reference to its input.  So the input stays bound to a name
    while the barrier works, and the nets are copied before the result is freed
    (a view read after that returned freed memory: under valgrind always, in CI once)."""
    gs = _import("pygismo")
    s, path = case
    ours = s.multipatch
    given = _gismo_multipatch(gs, path)
    barrier = gs.modelling.gsBarrierPatch2(given, patchwise)
    barrier.compute()
    result = barrier.result()
    nets = [np.array(coefs_to_net(result.patch(k).coefs(), ours.space.n + 1), copy=True)
            for k in range(result.nPatches())]
    return ours, nets


def _side_kept(ours, nets, j, side):
    n = ours.space.n
    return np.allclose(nets[j][side_indices(n, side)], ours.nets[j][side_indices(n, side)], rtol=0,
                       atol=1e-12 * float(np.abs(ours.nets).max()))


def test_pygismo_barrier_patchwise_keeps_boundary(case):
    """gsBarrierPatch2 accepts our multipatch; patch-wise it keeps all sides."""
    ours, nets = _barrier_nets(case, True)
    assert len(nets) == ours.n_patches
    for k in range(ours.n_patches):
        for side in range(4):
            assert _side_kept(ours, nets, k, side)


def test_gismo_dof_mapper_glues_our_interfaces(case):
    """G+Smo's own conforming DoF mapper, built from the interfaces of our
    file (direction maps and orientations), gives the two copies of every
    interface control point one global index, paired as we pair them (the
    second side reversed), and glues nothing else: the global size is the
    number of distinct control points of the multipatch.

    The mapper is asked directly rather than through gsBarrierPatch2's global
    mode: that iteration diverges on every layout with an inner vertex (the
    5-patch square, the hexagon), from our topology and from the one G+Smo
    computes itself alike, and then returns uninitialised memory in some runs."""
    gs = _import("pygismo")
    ours, path = case[0].multipatch, case[1]
    mp = _gismo_multipatch(gs, path)
    mapper = gs.assembler.createMapper(gs.core.gsMultiBasis(mp), mp, 1, True, True)
    n = ours.space.n
    local = coefs_to_net(np.repeat(np.arange((n + 1) ** 2), 2).reshape(-1, 2), n + 1)[..., 0].astype(int)
    glob = [np.array([[mapper.index(int(local[i, j]), k, 0) for j in range(n + 1)] for i in range(n + 1)])
            for k in range(ours.n_patches)]
    for a, sa, q, sq, _ in ours.interfaces:
        assert np.array_equal(glob[a][side_indices(n, sa)], glob[q][side_indices(n, sq)][::-1])
    distinct = {tuple(x) for net in ours.nets for x in np.round(net.reshape(-1, 2) / float(np.abs(ours.nets).max()), 9)}
    assert mapper.freeSize() == len({int(g) for net in glob for g in net.ravel()}) == len(distinct)


def test_splinepy_loads_and_evaluates(case):
    splinepy = _import("splinepy")
    s, path = case
    ours = s.multipatch
    loaded = splinepy.io.gismo.load(str(path), load_options=False)
    assert len(loaded.patches) == ours.n_patches
    uv = _params(1)
    for k, patch in enumerate(loaded.patches):
        assert patch.para_dim == 2 and patch.dim == 2
        assert list(patch.degrees) == [ours.space.degree] * 2
        assert np.allclose(patch.evaluate(uv), _ours(ours, k, uv), rtol=0, atol=1e-13 * float(np.abs(ours.nets).max()))
    faces = np.asarray(loaded.interfaces)  # face f of patch j: G+Smo side f + 1
    for a, sa, q, sq, _ in ours.interfaces:
        assert faces[a, TO_GISMO[sa] - 1] == 4 * q + TO_GISMO[sq] - 1
        assert faces[q, TO_GISMO[sq] - 1] == 4 * a + TO_GISMO[sa] - 1
    for j, side, k in ours.boundary_sides:  # one named <boundary> per segment: splinepy id -(k+1)
        assert faces[j, TO_GISMO[side] - 1] == -(k + 1)


def test_meshio_reads_the_vtu(case, tmp_path):
    meshio = _import("meshio")
    s, _ = case
    path = tmp_path / "mp.vtu"
    write_vtu(path, s, samples=7)
    m = meshio.read(path)
    p = s.multipatch.n_patches
    assert m.points.shape == (p * 49, 3) and m.cells[0].type == "quad"
    assert set(m.point_data) >= {"det_J", "scaled_jacobian"} and "patch" in m.cell_data
    if s.regular:
        assert m.point_data["det_J"].min() > 0
    assert os.path.getsize(path) > 0


@pytest.fixture(scope="module")
def plate(tmp_path_factory):
    """(solution, path of its multipatch.xml): the NURBS plate with a hole, its best layout with p <= 4."""
    from paramopt.layout_search.options import Execution
    from paramopt.layout_search.search import search

    best = search("plate_with_hole", p_max=4, execution=Execution(workers=1)).best
    path = tmp_path_factory.mktemp("plate") / "multipatch.xml"
    write_multipatch_xml(path, best.solution)
    return best.solution, path


def _hole_params(mp, t):
    """``[(patch, (2, len(t)) parameters)]`` of the sides on the hole (segments 5 and 6)."""
    side_uv = {0: (t, 0 * t), 1: (1 + 0 * t, t), 2: (t, 1 + 0 * t), 3: (0 * t, t)}
    return [(j, np.array(side_uv[side])) for j, side, k in mp.boundary_sides if k in (4, 5)]


def test_pygismo_evaluates_the_exact_circle(plate):
    gs = _import("pygismo")
    s, path = plate
    ours = s.multipatch
    mp = _gismo_multipatch(gs, path)
    assert mp.nPatches() == ours.n_patches
    uv = _params(2)
    for k in range(ours.n_patches):
        got = np.asarray(mp.patch(k).eval(uv.T.copy())).T
        assert np.allclose(got, _ours(ours, k, uv), rtol=0, atol=1e-13 * float(np.abs(ours.nets).max()))
    for j, uvs in _hole_params(ours, np.linspace(0.0, 1.0, 201)):
        pts = np.asarray(mp.patch(j).eval(uvs))
        assert np.abs(np.hypot(*pts) - 1.0).max() <= 1e-12


def test_splinepy_evaluates_the_exact_circle(plate):
    splinepy = _import("splinepy")
    s, path = plate
    ours = s.multipatch
    loaded = splinepy.io.gismo.load(str(path), load_options=False)
    uv = _params(3)
    for k, patch in enumerate(loaded.patches):
        assert patch.is_rational
        assert np.allclose(patch.evaluate(uv), _ours(ours, k, uv), rtol=0, atol=1e-13 * float(np.abs(ours.nets).max()))
        assert np.allclose(np.asarray(patch.weights).ravel(), net_weights_rows(ours.weights[k]), rtol=0, atol=0)
    for j, uvs in _hole_params(ours, np.linspace(0.0, 1.0, 201)):
        pts = loaded.patches[j].evaluate(uvs.T)
        assert np.abs(np.hypot(*pts.T) - 1.0).max() <= 1e-12


def net_weights_rows(w):
    """Weights ``(N, N)`` in the coefficient order of the file (u fastest)."""
    return np.asarray(w).T.ravel()


def test_our_reader_gets_the_nurbs_back_exactly(plate):
    s, path = plate
    back = read_multipatch_xml(path)
    assert back.rational and np.array_equal(back.weights, s.multipatch.weights)
    assert np.array_equal(back.nets, s.multipatch.nets)
    assert back.certify().status == s.certificate.status
