"""A PAG as networkx objects and back (§2.2: the PAG is a planar multigraph).

:func:`to_networkx` gives

* an :class:`networkx.MultiGraph` on the vertices ``1..b+p`` (node attribute
  ``kind`` = ``"boundary"`` or ``"patch"``).  Edge ``i`` has key ``i`` and the
  attributes ``kind`` (``"boundary"`` for the cycle edge ``k -> k+1``,
  ``"spoke"`` for ``k - I(k)``, ``"inner"`` between patches), ``darts`` (the
  two ends as ``(vertex, slot)``; slot = side S/E/N/W = 0..3 at a patch, and
  0 / 1 / 2 = to ``k+1`` / to ``I(k)`` / to ``k-1`` at boundary vertex ``k``),
  ``sides`` ``{u: slot, v: slot}``, ``tail`` (``k`` for the cycle edge
  ``k -> k+1``) and ``midpoint`` ``("e", i)``;
* a :class:`networkx.PlanarEmbedding` of the graph with every edge subdivided
  by its midpoint ``("e", i)`` (a simple graph, although PAGs may have
  multi-edges, Fig. 3).  It carries the PAG's rotation system: networkx
  stores *clockwise* neighbour orders, ours are counter-clockwise (S, E, N,
  W around a patch; ``k+1, I(k), k-1`` around boundary vertex ``k``), so
  each order is stored reversed.

:func:`from_networkx` reads the rotation back; a patch's side S becomes the
first neighbour in counter-clockwise order, so side labels may come back
turned, which the canonical code ignores.

For files (``pagenum export``, :mod:`pagenum.io.exports`),
:func:`to_scalar_graph` gives the same multigraph with str/int attributes only
(GraphML and GML hold no tuples or dicts): per edge its kind and its two darts
``u, su, v, sv``; :func:`from_scalar_graph` rebuilds the PAG from them.
"""
from __future__ import annotations

import networkx as nx

from ..errors import InvalidPAGError
from ..model.pag import BOUNDARY, PAG


def pag_edges(pag):
    """The edges of ``pag`` as pairs of darts ``(vertex, slot)``: the cycle
    edges ``k -> k+1`` first, then the patch sides in order."""
    b = pag.b
    edges = [((k, 0), (k % b + 1, 2)) for k in range(1, b + 1)]
    for j, row in enumerate(pag.nbr):
        P = b + 1 + j
        for s, v in enumerate(row):
            if v <= b:
                edges.append(((v, 1), (P, s)))
            elif (v, pag.mate[j][s]) > (P, s):
                edges.append(((P, s), (v, pag.mate[j][s])))
    return edges


def to_networkx(pag):
    """``(multigraph, embedding)`` of ``pag``, see the module docstring.
    Raises :class:`~pagenum.errors.InvalidPAGError` on a loop (no simple subdivision with one midpoint)."""
    b = pag.b
    graph = nx.MultiGraph()
    for v in range(1, b + pag.p + 1):
        graph.add_node(v, kind="boundary" if v <= b else "patch")
    ends = {}
    for i, (d, e) in enumerate(pag_edges(pag)):
        (u, su), (v, sv) = d, e
        if u == v:
            raise InvalidPAGError(f"loop at patch {u} (sides {su} and {sv}): G3 forbids loops")
        kind = "boundary" if i < b else ("spoke" if u <= b else "inner")
        attrs = {"kind": kind, "darts": (d, e), "sides": {u: su, v: sv}, "midpoint": ("e", i)}
        if kind == "boundary":
            attrs["tail"] = u
        graph.add_edge(u, v, key=i, **attrs)
        ends[d] = ends[e] = ("e", i)
    emb = nx.PlanarEmbedding()
    for v in graph.nodes:
        ccw = [ends[(v, s)] for s in range(3 if v <= b else 4)]
        _set_cw_order(emb, v, ccw[::-1])
    for i, (d, e) in enumerate(pag_edges(pag)):
        _set_cw_order(emb, ("e", i), [d[0], e[0]])
    return graph, emb


def _set_cw_order(emb, v, cw):
    emb.add_node(v)
    emb.add_half_edge(v, cw[0])
    for prev, w in zip(cw, cw[1:]):
        emb.add_half_edge(v, w, ccw=prev)  # w comes clockwise after prev


def from_networkx(multigraph, embedding, b):
    """The PAG of ``(multigraph, embedding)`` as made by :func:`to_networkx`
    (nodes ``1..b+p``, boundary vertices ``1..b``).  Raises ``InvalidPAGError`` if
    the rotation at a boundary vertex is not ``k+1, I(k), k-1``
    counter-clockwise (e.g. a mirrored embedding)."""
    n = multigraph.number_of_nodes()
    if set(multigraph.nodes) != set(range(1, n + 1)) or not 1 <= b < n:
        raise InvalidPAGError(f"need nodes 1..b+p with 1 <= b < b+p, got b={b} and {n} nodes")
    p = n - b
    ccw = {v: list(embedding.neighbors_cw_order(v))[::-1] for v in multigraph.nodes}

    def across(v, mid):
        ends = list(embedding[mid])
        if len(ends) != 2 or v not in ends:
            raise InvalidPAGError(f"midpoint {mid} must join {v} to exactly one other vertex")
        return ends[1] if ends[0] == v else ends[0]

    nbr, mate = [], []
    I = [0] * b
    for P in range(b + 1, n + 1):
        if len(ccw[P]) != 4:
            raise InvalidPAGError(f"patch {P} has {len(ccw[P])} sides, not 4")
        row_n, row_m = [], []
        for s, mid in enumerate(ccw[P]):
            w = across(P, mid)
            row_n.append(w)
            row_m.append(BOUNDARY if w <= b else ccw[w].index(mid))
            if w <= b:
                I[w - 1] = P
        nbr.append(tuple(row_n))
        mate.append(tuple(row_m))
    tails = {}
    for u, v, data in multigraph.edges(data=True):
        if data.get("kind") == "boundary" or (u <= b and v <= b):
            tail = data.get("tail")
            if tail is None:
                if b < 3:
                    raise InvalidPAGError("for b < 3 boundary edges need a 'tail' attribute")
                tail = u if v == u % b + 1 else v
            tails[tail] = data.get("midpoint")
    for k in range(1, b + 1):
        out, back = tails.get(k), tails.get((k - 2) % b + 1)
        rot = ccw[k]
        if len(rot) != 3 or out not in rot:
            raise InvalidPAGError(f"boundary vertex {k} needs three neighbours, one the edge {k} -> {k % b + 1}")
        i = rot.index(out)
        if rot[(i + 2) % 3] != back or across(k, rot[(i + 1) % 3]) <= b:
            raise InvalidPAGError(f"rotation at boundary vertex {k} is not ({k % b + 1}, I({k}), {(k - 2) % b + 1}) "
                           "counter-clockwise: mirrored embedding?")
    return PAG(b, p, tuple(I), tuple(nbr), tuple(mate))


# ------------------------------------------------ exports: scalar attributes only
GRAPH_FORMAT = "pagenum-pag"
"""The ``format`` graph attribute of :func:`to_scalar_graph`'s graphs."""
EDGE_KINDS = ("boundary", "spoke", "inner")


def to_scalar_graph(pag, ident=None):
    """``pag`` as a :class:`networkx.MultiGraph` whose attributes are all str or
    int, so that ``nx.write_graphml`` and ``nx.write_gml`` can write it and read
    it back (:func:`from_scalar_graph`).

    * graph: ``format`` (``"pagenum-pag"``), ``b``, ``p``, ``code`` (the
      canonical code as comma-separated integers) and, where given, ``pagid``
      (the PAG's id in its catalog);
    * node ``v`` (``1..b+p``): ``kind`` = ``"boundary"`` or ``"patch"``;
    * edge ``i`` (key ``i``, in the order of :func:`pag_edges`): ``kind``
      (``"boundary"``, ``"spoke"``, ``"inner"``) and its two darts as
      ``u, su, v, sv``: vertex and slot (side S/E/N/W = 0..3 at a patch;
      0 / 1 / 2 = to ``k+1`` / to ``I(k)`` / to ``k-1`` at boundary vertex
      ``k``).  A boundary edge runs from ``u`` to ``v = u+1`` (so ``u`` is its
      tail).  The darts are the PAG's rotation system (§2.2), so the plane map
      is rebuilt from the edges alone."""
    b = pag.b
    graph = nx.MultiGraph(format=GRAPH_FORMAT, b=b, p=pag.p, code=",".join(map(str, pag.code)))
    if ident is not None:
        graph.graph["pagid"] = int(ident)
    for v in range(1, b + pag.p + 1):
        graph.add_node(v, kind="boundary" if v <= b else "patch")
    for i, ((u, su), (v, sv)) in enumerate(pag_edges(pag)):
        if u == v:
            raise InvalidPAGError(f"loop at patch {u} (sides {su} and {sv}): G3 forbids loops")
        kind = EDGE_KINDS[0] if i < b else EDGE_KINDS[1 if u <= b else 2]
        graph.add_edge(u, v, key=i, kind=kind, u=u, su=su, v=v, sv=sv)
    return graph


def _int(value, what, err):
    if isinstance(value, bool):
        raise err(f"{what} is {value!r}, not a whole number")
    try:
        out = int(value)
    except (TypeError, ValueError):
        raise err(f"{what} is {value!r}, not a whole number") from None
    if out != value and str(out) != str(value).strip():
        raise err(f"{what} is {value!r}, not a whole number")
    return out


def checked_pag(b, p, I, nbr, mate, err):
    """The PAG of the functions read from a file, checked (G1-G3 and a
    planar layout); a failure is ``err(message)`` (the readers' error)."""
    try:
        pag = PAG(b, p, tuple(I), tuple(map(tuple, nbr)), tuple(map(tuple, mate)))
    except InvalidPAGError as exc:
        raise err(str(exc)) from None
    problem = pag.layout_problem()
    if problem:
        raise err(f"not a planar PAG layout: {problem}")
    return pag


def from_scalar_graph(graph, where="graph"):
    """The PAG of a graph made by :func:`to_scalar_graph` (or read back from
    its GraphML/GML file: node ids may come back as strings).  Checks that
    the edges' darts cover every slot once, that they make a planar PAG
    layout, and that the ``code`` attribute, where present, is its code; a
    failure is a :class:`~pagenum.errors.InvalidPAGError` naming ``where``."""
    def err(msg):
        return InvalidPAGError(f"{where}: {msg}")

    attrs = graph.graph
    if attrs.get("format", GRAPH_FORMAT) != GRAPH_FORMAT:
        raise err(f"graph format {attrs.get('format')!r}, expected {GRAPH_FORMAT!r}")
    if "b" not in attrs or "p" not in attrs:
        raise err("the graph has no attributes b and p (not written by pagenum export)")
    b, p = _int(attrs["b"], "b", err), _int(attrs["p"], "p", err)
    if b < 1 or p < 1:
        raise err(f"need b >= 1 and p >= 1, got b={b}, p={p}")
    n = b + p
    nodes = sorted(_int(v, f"node {v!r}", err) for v in graph.nodes)
    if nodes != list(range(1, n + 1)):
        raise err(f"nodes must be 1..{n} (b + p), got {len(nodes)} nodes")
    I, nbr, mate = [0] * b, [[0] * 4 for _ in range(p)], [[None] * 4 for _ in range(p)]
    seen = set()
    for x, y, data in graph.edges(data=True):
        u, su, v, sv = (_int(data.get(k), f"edge {x}-{y}: {k}", err) for k in ("u", "su", "v", "sv"))
        if sorted((u, v)) != sorted((_int(x, "node", err), _int(y, "node", err))):
            raise err(f"edge {x}-{y} says it joins {u} and {v}")
        for w, s in ((u, su), (v, sv)):
            if not 1 <= w <= n or not 0 <= s < (3 if w <= b else 4) or (w, s) in seen:
                raise err(f"edge {x}-{y}: dart ({w}, {s}) is out of range or given twice")
            seen.add((w, s))
        if v <= b < u:
            u, su, v, sv = v, sv, u, su
        if u <= b and v <= b:
            if (su, sv) != (0, 2) or v != u % b + 1:
                raise err(f"boundary edge {u}-{v} must run from slot 0 of k to slot 2 of k+1")
        elif u <= b:
            if su != 1:
                raise err(f"edge {u}-{v} joins boundary vertex {u} to a patch by slot {su}, not 1")
            I[u - 1] = v
            nbr[v - b - 1][sv], mate[v - b - 1][sv] = u, BOUNDARY
        else:
            nbr[u - b - 1][su], mate[u - b - 1][su] = v, sv
            nbr[v - b - 1][sv], mate[v - b - 1][sv] = u, su
    if len(seen) != 3 * b + 4 * p:
        raise err(f"the edges cover {len(seen)} of the {3 * b + 4 * p} darts (3 per boundary vertex, 4 per patch)")
    pag = checked_pag(b, p, I, nbr, mate, err)
    code = ",".join(map(str, pag.code))
    if "code" in attrs and str(attrs["code"]) != code:
        raise err("its code attribute does not match its edges")
    return pag
