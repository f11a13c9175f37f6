"""Pictures of a multi-patch parameterization (matplotlib, Agg canvas only, never pyplot).

:func:`save_layout_png` draws two panels side by side and the PAG beside them:

* left, the layout: each patch filled in its own colour, its iso-parameter
  lines (thick at the knots, i.e. the element boundaries, thin in between),
  the boundary segments in black with their numbers ``1..b`` (the
  ``<boundary name="segment{k}">`` of ``multipatch.xml``) and the patch
  numbers, which are the ids of ``multipatch.xml`` (``<Geometry id="j">``,
  ``j = 0..p-1``, PAG vertex ``b+1+j``), written at ``g_j(1/2, 1/2)``;
* right, the mesh quality, shaded per patch (:func:`draw_jacobian`).  By
  default the **scaled Jacobian** ``det J / (|x_u| |x_v|)``, the standard
  quality measure of meshing and IGA codes: it is ``sin`` of the angle between
  the parameter lines, 1 where they meet at right angles, 0 where the map is
  singular and negative where it folds, independent of the domain's size and
  of how the parameter speeds vary, so corner peaks of det J do not swamp the
  picture.  Its colour scale is fixed to [-1, 1] (comparable between
  pictures), diverging at 0: blue is good, pale yellow near singular, red
  folded.  ``quantity="det"`` shades det J itself on a robust range (the 1st
  to 99th percentile of the samples, the colour bar's arrows mark the values
  beyond; 0 at the centre of a diverging scale when det J < 0 anywhere).
  On top: the part where the quantity is < 0 filled again (a folded part
  lies under the rest of its patch) with the curve where it is 0 in black, and a marker at the
  sampled minimum with its value; a magenta star where the certificate proves
  det J <= 0 (its ``witness``).  The colour bar is labelled with what it shows
  and marks the minimum;
* the PAG (``pagenum.io.draw.draw_pag``, patches numbered as in the XML), when
  it is given or the solution carries one;
* a title with the certificate (status, rigorous lower bound of det J, min
  scaled Jacobian) when one is given or the solution carries one.

:func:`png_bytes` returns the same picture as PNG bytes (``Solution._repr_png_``).
"""
from __future__ import annotations

import io

import numpy as np
from matplotlib import colormaps
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.colors import Normalize, TwoSlopeNorm
from matplotlib.figure import Figure

from pagenum.io.files import atomic_output
from pagenum.io.markers import PNG_KEY, PNG_VALUE


def _colours(p):
    cmap = colormaps["tab20" if p <= 20 else "hsv"]
    return [cmap(j % 20 / 20 if p <= 20 else j / p) for j in range(p)]


def _unpack(obj, pag, certificate):
    mp = getattr(obj, "multipatch", obj)
    if pag is None:
        pag = getattr(obj, "pag", None)
    if certificate is None:
        certificate = getattr(obj, "certificate", None)
    return mp, pag, certificate


def _iso_lines(mp, j, per_element=4, samples=81):
    """``(thick, thin)`` lists of polylines of patch ``j``: the knot lines and
    ``per_element - 1`` lines inside every element, in both directions."""
    br = mp.space.breaks
    inner = np.concatenate([np.linspace(a, b, per_element + 1)[1:-1] for a, b in zip(br[:-1], br[1:])])
    t = np.linspace(0.0, 1.0, samples)
    out = []
    for values in (br, inner):
        lines = [mp.evaluate(j, [c], t)[0] for c in values]      # u = const
        lines += [mp.evaluate(j, t, [c])[:, 0] for c in values]  # v = const
        out.append(lines)
    return out


def _outline(mp, j, samples=81):
    t = np.linspace(0.0, 1.0, samples)
    return np.concatenate([mp.evaluate(j, t, [0.0])[:, 0], mp.evaluate(j, [1.0], t)[0],
                           mp.evaluate(j, t[::-1], [1.0])[:, 0], mp.evaluate(j, [0.0], t[::-1])[0]])


def _boundary_curves(mp, samples=81):
    t = np.linspace(0.0, 1.0, samples)
    curves = []
    for j, s, k in mp.boundary_sides:
        u, v = [(t, [0.0]), ([1.0], t), (t[::-1], [1.0]), ([0.0], t[::-1])][s]
        curves.append((k, mp.evaluate(j, u, v).reshape(-1, 2)))
    return curves


def draw_layout(mp, ax):
    """Patches in colours with iso-parameter lines, the boundary with its
    segment numbers ``1..b``, and each patch's id in ``multipatch.xml``
    (``j = 0..p-1``) at ``g_j(1/2, 1/2)``."""
    from matplotlib.patches import Polygon

    colours = _colours(mp.n_patches)
    for j in range(mp.n_patches):
        outline = _outline(mp, j)
        ax.add_patch(Polygon(outline, closed=True, facecolor=colours[j], edgecolor="none", alpha=0.55))
        thick, thin = _iso_lines(mp, j)
        for line in thin:
            ax.plot(*line.T, color="0.35", lw=0.35)
        for line in thick:
            ax.plot(*line.T, color="0.15", lw=0.8)
        centre = mp.evaluate(j, [0.5], [0.5])[0, 0]
        ax.text(*centre, str(j), ha="center", va="center", fontsize=9, weight="bold",
                bbox=dict(boxstyle="round,pad=0.15", facecolor="white", edgecolor=colours[j], alpha=0.8))
    _draw_boundary(mp, ax, labels=True)
    _frame(ax)


def _draw_boundary(mp, ax, labels=False):
    for k, pts in _boundary_curves(mp):
        ax.plot(*pts.T, color="black", lw=2.0)
        if labels:
            mid = pts[len(pts) // 2]
            ax.annotate(str(k + 1), mid, xytext=(0, 0), textcoords="offset points", fontsize=7,
                        color="tab:blue", ha="center", va="center",
                        bbox=dict(boxstyle="circle,pad=0.15", facecolor="white", edgecolor="tab:blue", lw=0.6))


QUANTITIES = {
    "scaled": ("scaled Jacobian  det J / (|x_u| |x_v|)", "scaled Jacobian: 1 orthogonal, 0 singular, < 0 folded"),
    "det": ("det J", "det J (colours: 1st to 99th percentile)"),
}
"""What :func:`draw_jacobian` can shade: ``(colour bar label, panel title)``."""


def jacobian_scale(values, quantity="scaled"):
    """``(norm, cmap, extend)``: the colour scale of the sampled ``values``.

    The scaled Jacobian lies in [-1, 1]: that fixed range, diverging at 0.
    det J: the 1st to 99th percentile (``extend`` says which ends clip); where
    det J < 0 somewhere, the scale diverges at 0 and reaches down to the 1st
    percentile or, if fewer than 1 % of the samples are negative, to the
    minimum, so every negative sample is red."""
    if quantity == "scaled":
        return Normalize(-1.0, 1.0), colormaps["RdYlBu"], "neither"
    if quantity != "det":
        raise ValueError(f"quantity {quantity!r}: expected one of {sorted(QUANTITIES)}")
    values = np.asarray(values, dtype=float)
    vmin, vmax = float(values.min()), float(values.max())
    lo, hi = (float(x) for x in np.percentile(values, [1, 99]))
    if vmin < 0:
        lo = lo if lo < 0 else vmin
        hi = hi if hi > 0 else max(vmax, abs(lo) * 1e-3)
        norm, cmap = TwoSlopeNorm(0.0, lo, hi), colormaps["RdYlBu"]
    else:
        norm, cmap = Normalize(lo, hi if hi > lo else lo + 1.0), colormaps["viridis"]
    extend = {(False, False): "neither", (True, False): "min", (False, True): "max", (True, True): "both"}
    return norm, cmap, extend[(vmin < norm.vmin, vmax > norm.vmax)]


def draw_jacobian(mp, ax, samples=61, quantity="scaled", certificate=None, cax=None):
    """Shade the scaled Jacobian (or ``quantity="det"``: det J) of every patch
    on one colour scale (:func:`jacobian_scale`); on top the zero curve, the
    negative part (filled again on top, where a fold hides it under
    the rest of the patch), the sampled minimum and the certificate's witness of
    det J <= 0.  With ``cax`` the labelled colour bar goes there (the minimum
    marked on it).  Returns the mappable."""
    sampled = mp.sample(samples)
    values = sampled.scaled if quantity == "scaled" else sampled.det
    norm, cmap, extend = jacobian_scale(values, quantity)
    mappable = None
    for j in range(mp.n_patches):
        xy = sampled.xy[j]
        mappable = ax.pcolormesh(xy[..., 0], xy[..., 1], values[j], shading="gouraud", cmap=cmap, norm=norm,
                                 rasterized=True)
        for line in _iso_lines(mp, j)[0]:
            ax.plot(*line.T, color="white", lw=0.5, alpha=0.8)
        ax.plot(*_outline(mp, j).T, color="black", lw=0.6)
    for xy, d in zip(sampled.xy, values):  # folds on top: a folded part lies under another part
        if d.min() < 0:
            ax.contourf(xy[..., 0], xy[..., 1], d, levels=np.linspace(float(d.min()), 0.0, 6), cmap=cmap,
                        norm=norm, zorder=3)
            ax.contour(xy[..., 0], xy[..., 1], d, levels=[0.0], colors="black", linewidths=1.2, zorder=4)
    j, a, b = np.unravel_index(np.argmin(values), values.shape)
    low = float(values[j, a, b])
    ax.plot(*sampled.xy[j, a, b], "o", ms=8, mfc="none", mec="black", mew=1.5, zorder=5)
    ax.annotate(f"min {low:.3g}", sampled.xy[j, a, b], xytext=(7, 7), textcoords="offset points", fontsize=8,
                zorder=6, bbox=dict(boxstyle="round,pad=0.2", facecolor="white", edgecolor="black", alpha=0.85))
    witness = getattr(certificate, "witness", None)
    if witness is not None:
        at = mp.evaluate(int(witness[0]), [float(witness[1])], [float(witness[2])])[0, 0]
        ax.plot(*at, "*", color="magenta", ms=15, mec="black", zorder=7)
        ax.annotate("det J <= 0 proven", at, xytext=(8, -12), textcoords="offset points", fontsize=8,
                    color="magenta", zorder=7)
    _draw_boundary(mp, ax)
    _frame(ax)
    if cax is not None:
        bar = ax.figure.colorbar(mappable, cax=cax, extend=extend)
        bar.set_label(QUANTITIES[quantity][0])
        mark = min(max(low, norm.vmin), norm.vmax)
        cax.axhline(mark, color="black", lw=2)
        cax.annotate("min", (0, mark), xycoords=("axes fraction", "data"), xytext=(-3, 0),
                     textcoords="offset points", ha="right", va="center", fontsize=8)
    return mappable


def _frame(ax):
    ax.use_sticky_edges = False  # pcolormesh pins the limits to its data otherwise
    ax.set_aspect("equal")
    ax.autoscale_view()
    ax.margins(0.04)
    ax.set_xticks([])
    ax.set_yticks([])


def _title(mp, certificate, title):
    parts = [title] if title else []
    parts.append(f"{mp.n_patches} {'NURBS ' if getattr(mp, 'rational', False) else ''}patches, degree "
                 f"{mp.space.degree}, {mp.space.n + 1}^2 control points each")
    if certificate is not None:
        parts.append(f"{certificate.status}: det J >= {certificate.min_det_lower_bound:.4g}, "
                     f"min det J {certificate.min_det:.4g}, min scaled Jacobian "
                     f"{certificate.min_scaled_jacobian:.4f}")
    return "\n".join(parts)


def layout_figure(solution_or_multipatch, pag=None, certificate=None, title=None, quantity="scaled"):
    """The :class:`~matplotlib.figure.Figure` of :func:`save_layout_png` (an
    Agg canvas of its own: no pyplot, nothing global)."""
    mp, pag, certificate = _unpack(solution_or_multipatch, pag, certificate)
    fig = Figure(figsize=(16, 6.4))
    FigureCanvasAgg(fig)
    left = fig.add_axes([0.005, 0.04, 0.34, 0.78])
    right = fig.add_axes([0.355, 0.04, 0.34, 0.78])
    bar = fig.add_axes([0.717, 0.10, 0.009, 0.62])
    draw_layout(mp, left)
    left.set_title("patches (ids as in multipatch.xml), segments 1..b", fontsize=10)
    draw_jacobian(mp, right, quantity=quantity, certificate=certificate, cax=bar)
    right.set_title(QUANTITIES[quantity][1], fontsize=10)
    if pag is not None:
        from pagenum.io.draw import draw_pag

        inset = fig.add_axes([0.775, 0.04, 0.225, 0.74])
        draw_pag(pag, inset, patch_label=str)
        inset.set_title(f"PAG (b = {pag.b}, p = {pag.p})\npatch j = PAG vertex b+1+j", fontsize=9)
    fig.suptitle(_title(mp, certificate, title), fontsize=10)
    return fig


def save_layout_png(path, solution_or_multipatch, pag=None, certificate=None, title=None, dpi=110,
                    quantity="scaled"):
    """Write the picture of a Solution or MultiPatch to ``path`` as PNG, atomically."""
    fig = layout_figure(solution_or_multipatch, pag, certificate, title, quantity)
    with atomic_output(path, "wb") as fh:
        fig.savefig(fh, format="png", dpi=dpi, metadata={PNG_KEY: PNG_VALUE})


def png_bytes(solution_or_multipatch, pag=None, certificate=None, title=None, dpi=72, quantity="scaled"):
    """The picture of :func:`layout_figure` as PNG bytes (``Solution._repr_png_`` in Jupyter)."""
    fig = layout_figure(solution_or_multipatch, pag, certificate, title, quantity)
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi)
    fig.clear()
    return buf.getvalue()
