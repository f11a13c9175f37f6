"""plantri's ``planar_code``: a PAG as an embedded multigraph (§2.2), written and read.

The format (plantri-guide.txt, Appendix A): a file starts with the 15
characters ``>>planar_code<<``, then the graphs follow one after another with
nothing between them.  A graph is its number of vertices ``n``, then for each
vertex ``v = 1..n`` its neighbours in *clockwise* order followed by a 0.
Entries are single bytes; a graph with ``n >= 256`` is written in the 2-byte
form of the tools that read planar_code beyond 255 vertices (plantri itself
stops at 255): a 0 byte, then every entry (``n`` included) as an unsigned
16-bit number, and the file's header is ``>>planar_code le<<`` (little-endian;
``be`` for big-endian, which the reader accepts too).

What is written (:func:`sections`): the PAG itself, not a subdivision, in the
PAG's own numbering: boundary vertices ``1..b``, patches ``b+1..b+p``, so ``b``
is the number of degree-3 vertices when the file is read.  Its rotation
system is the PAG's: counter-clockwise ``S, E, N, W`` around a patch and
``k+1, I(k), k-1`` around boundary vertex ``k``; planar_code is clockwise, so
a patch is written ``S, W, N, E`` and boundary vertex ``k`` as
``I(k), k+1, k-1`` (each where the convention below leaves the start free).
Loops cannot occur (G3 forbids them; a loop is refused).  Multi-edges can:
two patches may share two sides (Fig. 3), and for ``b = 2`` the boundary
cycle is a double edge ``1 - 2``.  A PAG never joins two vertices by more than
two edges (a third one would bound a face of two edges).

Parallel edges: a list of neighbours does not say which occurrence of ``w`` at
``v`` is which edge.  plantri's convention: for every vertex ``v > 1`` whose
least-numbered neighbour is ``w``, the first ``w`` in the section of ``v`` and
the first ``v`` in the section of ``w`` are the same edge.  That does not
pair every double edge of a PAG, so we write a stronger rule, which contains
plantri's: for *every* two vertices joined by several edges, the first ``w``
at ``v`` and the first ``v`` at ``w`` are one edge (then planarity pairs the
others in reversed order).  The sections' starts are chosen so: a 2-SAT
problem (which of its two edges each double edge names first), always
solvable for a PAG, because a patch with two double edges forbids at most one
of the four choices for them and each double edge has two ends, so the
constraints form paths and cycles.  A section then may start elsewhere than
at S, and side labels read back turned, which the canonical code ignores.  The reader (:func:`read_planar_code`)
pairs parallel edges by this rule and checks the result is a planar PAG.
"""
from __future__ import annotations

import os
import struct
import tempfile

from ..errors import InvalidPAGError
from ..model.pag import BOUNDARY
from .claims import user_name
from .files import atomic_output, naming
from .graphs import checked_pag

HEADER = b">>planar_code<<"
HEADER_LE = b">>planar_code le<<"
HEADER_BE = b">>planar_code be<<"


class PlanarCodeError(InvalidPAGError):
    """A planar_code file or graph that is damaged or is not a PAG; names the file and the byte."""


# ------------------------------------------------------------------- writing
def _clockwise(darts, start):
    out, d = [], start
    while True:
        out.append(d)
        d = darts.cw[d]
        if d == start:
            return out


def _natural_start(pag, v):
    """Dart at which the section of ``v`` starts when it is free: the spoke at a
    boundary vertex, side S at a patch."""
    return 3 * (v - 1) + 1 if v <= pag.b else 3 * pag.b + 4 * (v - pag.b - 1)


def _arc(rot, heads, d):
    """Positions a section of ``rot`` may start at for its first dart to
    ``heads[d]`` to be ``d``: after the previous dart to that vertex, up to ``d``."""
    i, k = rot.index(d), len(rot)
    arc = {i}
    j = (i - 1) % k
    while heads[rot[j]] != heads[d]:
        arc.add(j)
        j = (j - 1) % k
    return arc


def _two_sat(n, forbidden):
    """Values ``x_0..x_{n-1}`` in {0, 1}, each 0 where possible in turn, with no
    ``((i, a), (j, c))`` of ``forbidden`` having ``x_i = a`` and ``x_j = c``
    (assign and propagate, which is exact for 2-SAT)."""
    implies = {}
    for (i, a), (j, c) in forbidden:
        implies.setdefault((i, a), []).append((j, 1 - c))
        implies.setdefault((j, c), []).append((i, 1 - a))
    value = {}

    def propagate(lit):
        trial, stack = {}, [lit]
        while stack:
            i, a = stack.pop()
            have = value.get(i, trial.get(i))
            if have is None:
                trial[i] = a
                stack.extend(implies.get((i, a), ()))
            elif have != a:
                return None
        return trial

    for i in range(n):
        if i not in value:
            trial = propagate((i, 0)) or propagate((i, 1))
            if trial is None:
                raise InvalidPAGError("no choice of section starts meets the planar_code convention")
            value.update(trial)
    return [value[i] for i in range(n)]


def sections(pag):
    """The planar_code sections of ``pag``: for each vertex ``1..b+p`` its
    neighbours clockwise (see the module docstring)."""
    darts, n = pag.darts, pag.b + pag.p
    heads = [darts.head(d) for d in range(darts.n_darts)]
    rot = {v: _clockwise(darts, _natural_start(pag, v)) for v in range(1, n + 1)}
    pairs = {}  # (v, w), v < w, joined by several edges -> their darts at v, clockwise from v's start
    for v in range(1, n + 1):
        for d in rot[v]:
            w = heads[d]
            if w == v:
                raise InvalidPAGError(f"loop at vertex {v}: G3 forbids loops, planar_code cannot say which ends pair")
            if v < w:
                pairs.setdefault((v, w), []).append(d)
    pairs = {key: ds for key, ds in pairs.items() if len(ds) > 1}
    index = {key: i for i, key in enumerate(sorted(pairs))}
    at = {v: [] for v in range(1, n + 1)}  # vertex -> [(pair index, (its dart if x=0, if x=1))]
    for (v, w), ds in pairs.items():
        if len(ds) > 2:
            raise InvalidPAGError(f"vertices {v} and {w} are joined by {len(ds)} edges; a PAG has at most two")
        at[v].append((index[(v, w)], tuple(ds)))
        at[w].append((index[(v, w)], tuple(darts.twin[d] for d in ds)))
    forbidden = []
    for v, items in at.items():
        if len(items) > 2:
            raise InvalidPAGError(f"vertex {v} has parallel edges to {len(items)} vertices; a PAG vertex has at most two")
        if len(items) == 2:
            (i, di), (j, dj) = items
            forbidden += [((i, a), (j, c)) for a in (0, 1) for c in (0, 1)
                          if not _arc(rot[v], heads, di[a]) & _arc(rot[v], heads, dj[c])]
    choice = _two_sat(len(index), forbidden)
    out = []
    for v in range(1, n + 1):
        allowed = set(range(len(rot[v])))
        for i, ds in at[v]:
            allowed &= _arc(rot[v], heads, ds[choice[i]])
        s = min(allowed)
        out.append([heads[d] for d in rot[v][s:] + rot[v][:s]])
    return out


def encode(secs):
    """The bytes of one graph (without the file header): 1-byte entries, or the
    2-byte little-endian form where there are 256 vertices or more."""
    n = len(secs)
    entries = [n] + [x for sec in secs for x in (*sec, 0)]
    if n < 256:
        return bytes(entries)
    if n > 0xFFFF:
        raise InvalidPAGError(f"{n} vertices: planar_code holds at most 65535")
    return b"\0" + struct.pack(f"<{len(entries)}H", *entries)


def write_planar_code(path, pags):
    """Write ``pags`` (an iterable, streamed) to ``path`` as one planar_code
    file, atomically; returns how many.  The header is ``>>planar_code<<``, or
    ``>>planar_code le<<`` where some PAG has 256 vertices or more."""
    count, wide = 0, False
    directory = os.path.dirname(os.path.abspath(os.fspath(path)))
    with naming(user_name(path)), tempfile.TemporaryFile("w+b", dir=directory) as body:
        for pag in pags:
            data = encode(sections(pag))
            wide |= data[0] == 0
            body.write(data)
            count += 1
        body.seek(0)
        with atomic_output(path, "wb", mark_beside=True) as out:  # the format has no room for a marker
            out.write(HEADER_LE if wide else HEADER)
            while chunk := body.read(1 << 20):
                out.write(chunk)
    return count


# ------------------------------------------------------------------- reading
def decode(data, where="<planar_code>"):
    """The graphs of planar_code bytes ``data`` (header included), each a list
    of sections (neighbours clockwise, vertices from 1).  Raises
    :class:`PlanarCodeError` naming ``where`` and the byte offset."""
    for header, order in ((HEADER, None), (HEADER_LE, "<"), (HEADER_BE, ">")):
        if data.startswith(header):
            break
    else:
        raise PlanarCodeError(f"{where}: not a planar_code file (it does not start with >>planar_code<<)")
    pos, graphs = len(header), []
    while pos < len(data):
        start, g = pos, len(graphs) + 1
        size = 1
        if data[pos] == 0:
            if order is None:
                raise PlanarCodeError(f"{where}: byte {pos}: graph {g} has 2-byte entries, which need the header "
                                      ">>planar_code le<< or >>planar_code be<<")
            size, pos = 2, pos + 1

        def entry(what):
            nonlocal pos
            if pos + size > len(data):
                raise PlanarCodeError(f"{where}: byte {start}: graph {g} ends inside {what} (the file is truncated)")
            value = data[pos] if size == 1 else struct.unpack_from(order + "H", data, pos)[0]
            pos += size
            return value

        n = entry("its vertex count")
        if n == 0:
            raise PlanarCodeError(f"{where}: byte {start}: graph {g} has 0 vertices")
        secs = []
        for v in range(1, n + 1):
            sec = []
            while (x := entry(f"the section of vertex {v}")) != 0:
                if x > n:
                    raise PlanarCodeError(f"{where}: byte {pos - size}: graph {g}, vertex {v}: neighbour {x} "
                                          f"outside 1..{n}")
                sec.append(x)
            secs.append(sec)
        graphs.append(secs)
    return graphs


def pair_darts(secs, where="<graph>"):
    """``twin[(v, i)] = (w, j)``: the edge leaving ``v`` as entry ``i`` of its
    section arrives at ``w`` as entry ``j``.  Parallel edges are paired by the
    rule of the module docstring (the first of each side, then reversed)."""
    twin = {}
    occurrences = {}
    for v, sec in enumerate(secs, 1):
        for i, w in enumerate(sec):
            if w == v:
                raise PlanarCodeError(f"{where}: vertex {v} has a loop; a PAG has none (G3)")
            occurrences.setdefault((v, w), []).append(i)
    for (v, w), mine in occurrences.items():
        theirs = occurrences.get((w, v), [])
        if len(theirs) != len(mine):
            raise PlanarCodeError(f"{where}: vertex {v} lists {w} {len(mine)} times, but {w} lists {v} "
                                  f"{len(theirs)} times")
        k = len(mine)
        for t, i in enumerate(mine):
            twin[(v, i)] = (w, theirs[(k - t) % k])
    return twin


def pag_from_sections(secs, where="<graph>"):
    """The PAG of one decoded graph: boundary vertices ``1..b`` (degree 3),
    patches after them (degree 4), rotations as in the module docstring."""
    def err(msg):
        return PlanarCodeError(f"{where}: {msg}")

    deg = [len(s) for s in secs]
    b = sum(1 for d in deg if d == 3)
    bad = [v for v, d in enumerate(deg, 1) if d != (3 if v <= b else 4)]
    if bad:
        raise err(f"vertex {bad[0]} has degree {deg[bad[0] - 1]}: a PAG numbers its b boundary vertices "
                  "(degree 3) 1..b and its patches (degree 4) after them")
    p = len(secs) - b
    if b < 2 or p < 1:
        raise err(f"{b} boundary vertices and {p} patches: a PAG needs b >= 2 and p >= 1")
    twin = pair_darts(secs, where)
    slot, I = {}, [0] * b
    for k in range(1, b + 1):
        sec = secs[k - 1]
        spokes = [i for i, w in enumerate(sec) if w > b]
        if len(spokes) != 1:
            raise err(f"boundary vertex {k} has {len(spokes)} patch neighbours, not 1 (G2)")
        i = spokes[0]
        I[k - 1] = sec[i]
        # clockwise from the spoke: to k+1, then to k-1 (counter-clockwise k+1, I(k), k-1)
        slot[(k, (i + 1) % 3)], slot[(k, i)], slot[(k, (i + 2) % 3)] = 0, 1, 2
    for k in range(1, b + 1):
        out = next(i for i in range(3) if slot[(k, i)] == 0)
        w, j = twin[(k, out)]
        if w != k % b + 1 or slot[(w, j)] != 2:
            raise err(f"the rotation at boundary vertex {k} is not ({k % b + 1}, I({k}), {(k - 2) % b + 1}) "
                      "counter-clockwise: the boundary is not numbered 1..b counter-clockwise (or mirrored)")
    for v in range(b + 1, b + p + 1):
        for i in range(4):
            slot[(v, i)] = -i % 4  # clockwise S, W, N, E
    nbr = [[0] * 4 for _ in range(p)]
    mate = [[0] * 4 for _ in range(p)]
    for v in range(b + 1, b + p + 1):
        for i, w in enumerate(secs[v - 1]):
            s = slot[(v, i)]
            nbr[v - b - 1][s] = w
            mate[v - b - 1][s] = BOUNDARY if w <= b else slot[twin[(v, i)]]
    return checked_pag(b, p, I, nbr, mate, err)


def read_planar_code(path):
    """The PAGs of a planar_code file, in file order (see the module docstring)."""
    try:
        with open(path, "rb") as fh:
            data = fh.read()
    except OSError as exc:
        raise PlanarCodeError(f"{path}: cannot read: {exc.strerror or exc}") from None
    return [pag_from_sections(secs, f"{path}, graph {g}") for g, secs in enumerate(decode(data, str(path)), 1)]
