"""What is counted under other readings of the definition of §2.2.

The toolkit counts *plane maps* with the boundary labels fixed (README, "What
is counted").  Other readings of the paper's definition count:

* *abstract graphs*: PAGs with the same underlying multigraph (vertices
  ``1..b`` labelled, patches not, edge multiplicities kept) are one;
  with ``labelled=False`` the boundary labels are forgotten too;
* PAGs *without multi-edges* between two patches (Fig. 3 of the paper shows
  one with);
* PAGs *without a pinched patch*: no patch has two of its four corners at
  the same interior layout vertex.

:func:`abstract_classes` groups PAGs by their multigraph (a Weisfeiler–Lehman
hash of networkx, then an exact isomorphism test inside each bucket);
:func:`variant_counts` gives every count of one cell.
"""
from __future__ import annotations

from collections import Counter, defaultdict

import networkx as nx

from ..generators.canonical_growth import iter_pags


def abstract_graph(pag, labelled: bool = True) -> nx.Graph:
    """The PAG's multigraph as a simple :class:`networkx.Graph` with the
    multiplicity as edge attribute ``m``; node attribute ``label``: ``k`` for
    boundary vertex ``k`` (``"boundary"`` if not ``labelled``), ``"patch"``."""
    b = pag.b
    g = nx.Graph()
    for v in range(1, b + pag.p + 1):
        g.add_node(v, label=("patch" if v > b else (str(v) if labelled else "boundary")))
    mult = Counter()
    for k in range(1, b + 1):
        mult[frozenset((k, k % b + 1))] += 1   # for b = 2 the cycle 1-2-1 is two edges
    for j, row in enumerate(pag.nbr):
        P = b + 1 + j
        for s, v in enumerate(row):
            if v <= b:
                mult[frozenset((v, P))] += 1
            elif (v, pag.mate[j][s]) > (P, s):
                mult[frozenset((P, v))] += 1
    for uv, m in mult.items():
        u, v = tuple(uv)   # G3: no loops
        g.add_edge(u, v, m=str(m))
    return g


def pinched_at_interior(pag) -> bool:
    """True if some patch has two corners at one interior layout vertex."""
    layout = pag.layout()
    return any(len(set(q)) < 4 and any(q.count(v) > 1 for v in q if v >= pag.b) for q in layout.quads)


def pinched_at_corner(pag) -> bool:
    """True if some patch has two corners at one domain corner (never seen; reported)."""
    layout = pag.layout()
    return any(any(q.count(v) > 1 for v in q if v < pag.b) for q in layout.quads)


def abstract_classes(pags, labelled: bool = True) -> list:
    """The classes of ``pags`` (a list) with isomorphic multigraphs, as lists of
    indices into ``pags``, each class in increasing order, in the order of
    their first member."""
    buckets = defaultdict(list)
    graphs = []
    for idx, pag in enumerate(pags):
        g = abstract_graph(pag, labelled)
        graphs.append(g)
        buckets[nx.weisfeiler_lehman_graph_hash(g, node_attr="label", edge_attr="m", iterations=4)].append(idx)
    same = lambda a, c: a["label"] == c["label"]  # noqa: E731
    mult = lambda a, c: a["m"] == c["m"]  # noqa: E731
    classes = []
    for members in buckets.values():
        reps = []
        for idx in members:
            for rep in reps:
                if nx.is_isomorphic(graphs[rep[0]], graphs[idx], node_match=same, edge_match=mult):
                    rep.append(idx)
                    break
            else:
                reps.append([idx])
        classes.extend(reps)
    return sorted(classes)


def variant_counts(b: int, p: int, pags=None) -> dict:
    """All counts of the cell ``(b, p)`` (module docstring)."""
    pags = list(iter_pags(b, p)) if pags is None else list(pags)
    multi = [g.has_multi_edge for g in pags]
    pinched = [pinched_at_interior(g) for g in pags]
    classes = abstract_classes(pags)
    return {
        "b": b, "p": p, "plane": len(pags),
        "plane_no_multi_edge": sum(1 for m in multi if not m),
        "plane_no_pinch": sum(1 for q in pinched if not q),
        "plane_neither": sum(1 for m, q in zip(multi, pinched) if not m and not q),
        "abstract": len(classes),
        "abstract_no_multi_edge": sum(1 for c in classes if not multi[c[0]]),
        "corner_pinches": sum(1 for g in pags if pinched_at_corner(g)),
    }
