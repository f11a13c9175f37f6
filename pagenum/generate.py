"""Generator G: every PAG of a cell ``(b, p)`` exactly once, in catalog order.

Orderly generation along the canonical code (:mod:`pagenum.canonical`).  The
map is built in exactly the order in which the canonical breadth-first search
reads it: patch ``t``'s darts ``r = 0..3`` for ``t = 0, 1, ...``.  At each open
dart ``x`` the choice is its partner, in increasing code value:

* an open boundary spoke or an open dart of a patch already placed, which must
  point into the same *region* (face of the partial map) as ``x`` -- gluing
  them splits the region in two; or
* a new patch, which gets the next breadth-first number and enters by its
  dart 0.

Every partial map is connected (patches are only created from patch darts,
patch 0 hangs at segment 1), so its faces are discs bounded by one closed walk
and planarity is kept by construction.  A region is the cyclic list of the open
darts on its walk together with, between two of them, the number of edge
traversals and of boundary edges.  A region that closes is a face: it must have
degree >= 3 (no loop, no biangle) and at most one boundary edge.

Because each decision writes the next position of the code and the options
are tried in increasing value, the PAGs come out sorted by code, each once,
with no table of codes seen (plantri-style canonical construction).  Pruning:
parity of the open darts of a region, regions with boundary spokes but no
patch dart (nothing could ever take those spokes), and the Euler bound
``q >= max(n/2 + 3 - c, beta - 1 - n/2)`` on the patches ``q`` a region with
``n`` open darts, ``c`` edge traversals and ``beta`` boundary edges still needs
(every face has degree >= 3 and at most one boundary edge).
"""
from __future__ import annotations

from .canonical import from_code

_B = 1 << 8  # a gap counts edge traversals in its low byte and boundary edges above


def _lower_bound(n, g):
    """Patches a region still needs: ``n`` open darts, summed gap ``g``."""
    c, beta = g & 0xFF, g >> 8
    half = n >> 1
    lb = half + 3 - c
    lb2 = beta - 1 - half
    if lb2 > lb:
        lb = lb2
    return lb if lb > 0 else 0


def _initial_regions(b):
    """The single region after patch 0 is hung at segment 1."""
    # walk: spoke edge 1-P0, P0 darts 3,2,1, spoke edge and boundary edge 1->2,
    # spoke 2, boundary edge, ..., spoke b, boundary edge b->1
    items = (b + 3, b + 2, b + 1) + tuple(range(1, b))
    gaps = (0, 0, 2 + _B) + (1 + _B,) * (b - 2) + ((2 + _B),)
    if b == 1:
        items, gaps = (b + 3, b + 2, b + 1), (0, 0, 3 + _B)
    return items, gaps


def iter_codes(b: int, p: int, prefix=None):
    """Yield the canonical codes of all PAGs of ``(b, p)`` in increasing order.

    ``prefix``: only the codes whose decision sequence starts with it (a tuple
    of partner values, see :func:`iter_prefixes`); used for sharding.
    """
    if b < 2 or b % 2 or p < 1:
        return
    n_pos = 4 * p
    code = [-1] * n_pos
    code[0] = 0
    items, gaps = _initial_regions(b)
    regions = [(items, gaps, _lower_bound(len(items), sum(gaps)))]
    state = {"np": 1, "lbsum": regions[0][2]}
    prefix = tuple(prefix or ())

    def rec(pos, depth):
        npatch = state["np"]
        limit = 4 * npatch
        while pos < limit and code[pos] >= 0:
            pos += 1
        if pos == limit:
            if npatch == p and not regions:
                yield tuple(code)
            return
        x = b + pos
        t = pos >> 2
        for ri, reg in enumerate(regions):
            if x in reg[0]:
                break
        items, gaps, lb = reg
        i = items.index(x)
        it = items[i:] + items[:i]
        gp = gaps[i:] + gaps[:i]
        n = len(it)
        spare = p - npatch
        lbrest = state["lbsum"] - lb
        options = sorted((it[j], j) for j in range(1, n))
        if depth < len(prefix):
            want = prefix[depth]
            options = [o for o in options if o[0] == want]
        for y, j in options:
            if y >= b and (y - b) >> 2 == t:
                continue  # a loop
            n1 = j - 1
            if n1 & 1:
                continue  # odd regions never close
            n2 = n - 1 - j
            new = []
            if n1 == 0:
                g = gp[0] + 1
                if (g & 0xFF) < 3 or (g >> 8) > 1:
                    continue
            else:
                it1 = it[1:j]
                if max(it1) < b:
                    continue  # only spokes left there
                gp1 = gp[1:j - 1] + (gp[j - 1] + 1 + gp[0],)
                new.append((it1, gp1, _lower_bound(n1, sum(gp1))))
            if n2 == 0:
                g = gp[j] + 1
                if (g & 0xFF) < 3 or (g >> 8) > 1:
                    continue
            else:
                it2 = it[j + 1:]
                if max(it2) < b:
                    continue
                gp2 = gp[j + 1:n - 1] + (gp[n - 1] + 1 + gp[j],)
                new.append((it2, gp2, _lower_bound(n2, sum(gp2))))
            lbnew = lbrest + sum(r[2] for r in new)
            if lbnew > spare:
                continue
            code[pos] = y
            if y >= b:
                code[y - b] = x
            saved = regions[:]
            regions[ri:ri + 1] = new
            state["lbsum"] = lbnew
            yield from rec(pos + 1, depth + 1)
            regions[:] = saved
            state["lbsum"] = lbrest + lb
            code[pos] = -1
            if y >= b:
                code[y - b] = -1
        if spare > 0 and (depth >= len(prefix) or prefix[depth] == b + 4 * npatch):
            v0 = b + 4 * npatch
            nit = (v0 + 3, v0 + 2, v0 + 1) + it[1:]
            ngp = (0, 0, gp[0] + 1) + gp[1:n - 1] + (gp[n - 1] + 1,)
            nlb = _lower_bound(n + 2, sum(ngp))
            if lbrest + nlb <= spare - 1:
                code[pos] = v0
                code[4 * npatch] = x
                regions[ri] = (nit, ngp, nlb)
                state["np"] = npatch + 1
                state["lbsum"] = lbrest + nlb
                yield from rec(pos + 1, depth + 1)
                state["np"] = npatch
                state["lbsum"] = lbrest + lb
                regions[ri] = reg
                code[pos] = -1
                code[4 * npatch] = -1

    yield from rec(1, 0)


def iter_pags(b: int, p: int):
    """Yield the PAGs of ``(b, p)`` (canonical labelling) in catalog order."""
    for code in iter_codes(b, p):
        yield from_code(b, code)


def count(b: int, p: int) -> int:
    """Number of PAGs of ``(b, p)`` by generator G."""
    return sum(1 for _ in iter_codes(b, p))
