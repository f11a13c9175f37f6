"""The sampled parameterization as a VTK unstructured grid (``.vtu``, meshio).

Every patch is sampled on a ``samples x samples`` grid of parameters
``u_a = v_a = a / (samples - 1)`` (:meth:`MultiPatch.sample
<paramopt.geometry.multipatch.MultiPatch.sample>`); the points are the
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

from pagenum.io.files import atomic_output
from pagenum.io.markers import XML_COMMENT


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
    grid = multipatch.sample(samples)
    p, per = multipatch.n_patches, samples * samples
    uu, vv = (g.ravel() for g in np.meshgrid(grid.t, grid.t, indexing="ij"))
    points = grid.xy.reshape(-1, 2)
    points = np.column_stack([points, np.zeros(len(points))])
    cells = np.concatenate([quad_cells(samples, j * per) for j in range(p)])
    cell_patch = np.repeat(np.arange(p), (samples - 1) ** 2)
    return meshio.Mesh(
        points,
        [("quad", cells)],
        point_data={"det_J": grid.det.ravel(), "scaled_jacobian": grid.scaled.ravel(),
                    "patch": np.repeat(np.arange(p), per).astype(np.int32), "u": np.tile(uu, p),
                    "v": np.tile(vv, p)},
        cell_data={"patch": [cell_patch.astype(np.int32)]},
    )


def write_vtu(path, multipatch, samples=21, binary=True):
    """Write the sampled ``multipatch`` (or a Solution) to ``path`` (.vtu),
    atomically: meshio writes into a private temporary directory, the bytes
    are then copied into :func:`pagenum.io.files.atomic_output`."""
    mesh = vtu_mesh(multipatch, samples)
    import meshio

    with atomic_output(path, "wb") as out, tempfile.TemporaryDirectory(prefix="paramopt-vtu-") as tmp:
        name = os.path.join(tmp, "mesh.vtu")
        meshio.write(name, mesh, file_format="vtu", binary=binary)
        with open(name, "rb") as fh:
            first = fh.readline()  # the XML declaration, then the marker (pagenum.io.markers)
            out.write(first + XML_COMMENT.encode("ascii") + b"\n" if first.startswith(b"<?xml") else first)
            shutil.copyfileobj(fh, out)
    return mesh
