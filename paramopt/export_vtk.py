"""The sampled parameterization as a VTK unstructured grid (``.vtu``, meshio).

Every patch is sampled on a ``samples x samples`` grid of parameters
``u_a = v_a = a / (samples - 1)`` (:func:`sample_patch`); the points are the
images ``g_j(u_a, v_b)``, and each patch contributes ``(samples - 1)^2``
quadrilaterals, counter-clockwise in the parameter square (so positive area
where det J > 0).  Patches are not merged: points on an interface appear once
per patch, which keeps every field single valued per patch.

Point data: ``det_J`` (det of the Jacobian), ``scaled_jacobian`` (det J /
(|g_u| |g_v|), 0 where a tangent vanishes; the definition of
:mod:`paramopt.regularity`), ``patch``, ``u`` and ``v``.  Cell data:
``patch`` (0-based patch index ``j``, PAG vertex ``b+1+j``).  Points are
written in 3D (z = 0), as VTK expects.

Point ``j * samples^2 + a * samples + b`` is patch ``j`` at ``(u_a, v_b)``.
"""
from __future__ import annotations

import os
import shutil
import tempfile

import numpy as np

from pagenum.catalog import atomic_output


def sample_patch(space, C, samples):
    """``(xy, det, scaled)`` of one patch on the ``samples x samples`` grid:
    arrays ``(samples, samples, 2)`` and ``(samples, samples)``, index
    ``[a, b]`` for ``(u_a, v_b)``."""
    t = np.linspace(0.0, 1.0, samples)
    xy = space.evaluate_patch(C, t, t)
    gu = space.evaluate_patch(C, t, t, du=1)
    gv = space.evaluate_patch(C, t, t, dv=1)
    det = gu[..., 0] * gv[..., 1] - gu[..., 1] * gv[..., 0]
    nrm = np.linalg.norm(gu, axis=-1) * np.linalg.norm(gv, axis=-1)
    scaled = np.divide(det, nrm, out=np.zeros_like(det), where=nrm > 0)
    return xy, det, scaled


def quad_cells(samples, offset=0):
    """Quad connectivity of one ``samples x samples`` grid (row-major in
    ``(a, b)``), counter-clockwise in ``(u, v)``."""
    a, b = np.meshgrid(np.arange(samples - 1), np.arange(samples - 1), indexing="ij")
    a, b = a.ravel(), b.ravel()
    k = lambda i, j: offset + i * samples + j  # noqa: E731
    return np.stack([k(a, b), k(a + 1, b), k(a + 1, b + 1), k(a, b + 1)], axis=1)


def vtu_mesh(multipatch, samples=21):
    """The :class:`meshio.Mesh` that :func:`write_vtu` writes."""
    import meshio

    multipatch = getattr(multipatch, "multipatch", multipatch)
    samples = int(samples)
    if samples < 2:
        raise ValueError(f"samples = {samples}: need at least 2 per direction")
    t = np.linspace(0.0, 1.0, samples)
    uu, vv = (g.ravel() for g in np.meshgrid(t, t, indexing="ij"))
    pts, det, sj, pid, us, vs, cells = [], [], [], [], [], [], []
    for j, C in enumerate(np.asarray(multipatch.nets, dtype=float)):
        xy, d, s = sample_patch(multipatch.space, C, samples)
        pts.append(xy.reshape(-1, 2))
        det.append(d.ravel())
        sj.append(s.ravel())
        pid.append(np.full(samples * samples, j))
        us.append(uu)
        vs.append(vv)
        cells.append(quad_cells(samples, j * samples * samples))
    points = np.concatenate(pts)
    points = np.column_stack([points, np.zeros(len(points))])
    cell_patch = np.repeat(np.arange(len(cells)), (samples - 1) ** 2)
    return meshio.Mesh(
        points,
        [("quad", np.concatenate(cells))],
        point_data={"det_J": np.concatenate(det), "scaled_jacobian": np.concatenate(sj),
                    "patch": np.concatenate(pid).astype(np.int32), "u": np.concatenate(us),
                    "v": np.concatenate(vs)},
        cell_data={"patch": [cell_patch.astype(np.int32)]},
    )


def write_vtu(path, multipatch, samples=21, binary=True):
    """Write the sampled ``multipatch`` (or a Solution) to ``path`` (.vtu),
    atomically: meshio writes into a private temporary directory, the bytes
    are then copied into :func:`pagenum.catalog.atomic_output`."""
    mesh = vtu_mesh(multipatch, samples)
    import meshio

    with atomic_output(path, "wb") as out, tempfile.TemporaryDirectory(prefix="paramopt-vtu-") as tmp:
        name = os.path.join(tmp, "mesh.vtu")
        meshio.write(name, mesh, file_format="vtu", binary=binary)
        with open(name, "rb") as fh:
            shutil.copyfileobj(fh, out)
    return mesh
