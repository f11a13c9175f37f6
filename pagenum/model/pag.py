"""The patch adjacency graph (PAG) of §2.2 of Buchegger & Jüttler.

A PAG for ``(b, p)`` has boundary vertices ``1..b`` (the segments, in
counter-clockwise order) and inner vertices ``b+1..b+p`` (the patches).  It is
stored as the paper's five functions ``I, E, N, W, S`` plus, for every patch
side, the side of the neighbour it meets (``mate``).  The mates are what make
the planar map unique where two patches share two sides (Fig. 3).

Side indices follow the counter-clockwise order around a patch's parameter
square: ``0 = S (v=0), 1 = E (u=1), 2 = N (v=1), 3 = W (u=0)``.  The rotation
system is therefore: around patch ``P`` the darts S, E, N, W follow each other
counter-clockwise; around boundary vertex ``k`` the darts to ``k+1``, to
``I(k)`` and to ``k-1`` follow each other counter-clockwise (the domain lies to
the left when walking ``1, 2, ..., b``).
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

from ..errors import InvalidPAGError
from .canonical import canonical_code
from .corner_pattern import CornerPattern, single_patch_mask
from .darts import DartMap

SIDES = "SENW"
"""Side letters in the order of the side indices 0..3 (counter-clockwise)."""
SIDE_INDEX = {c: i for i, c in enumerate(SIDES)}
BOUNDARY = -1
"""The mate of a side that meets a boundary segment."""


@dataclass(frozen=True, eq=False)
class PAG:
    """A patch adjacency graph (§2.2), 1-based like the paper.

    Attributes
    ----------
    b, p : int
        Number of boundary segments and of patches.
    I : tuple of int
        ``I[k-1]`` is the patch (``b+1..b+p``) at boundary segment ``k``.
    nbr : tuple of 4-tuples
        ``nbr[j][s]`` is the vertex across side ``s`` (S, E, N, W) of patch
        ``b+1+j``: a boundary vertex ``1..b`` or a patch ``b+1..b+p``.
    mate : tuple of 4-tuples
        ``mate[j][s]`` is the side of that neighbour which meets side ``s``,
        or ``-1`` where the neighbour is a boundary segment.

    Equality and hashing are by the canonical code (same PAG up to renumbering
    patches and turning their side labels), see :mod:`pagenum.model.canonical`.
    """

    b: int
    p: int
    I: tuple
    nbr: tuple
    mate: tuple

    def __post_init__(self):
        object.__setattr__(self, "I", tuple(map(int, self.I)))
        object.__setattr__(self, "nbr", tuple(tuple(map(int, row)) for row in self.nbr))
        object.__setattr__(self, "mate", tuple(tuple(map(int, row)) for row in self.mate))
        self._check_consistency()

    # ------------------------------------------------------------------ build
    @classmethod
    def from_functions(cls, b, I, E, N, W, S, mates=None):
        """Build from the paper's five functions (sequences, patch ``b+1+j`` at
        index ``j``).  ``mates`` (p rows of four letters or side indices, in the
        order S, E, N, W) may be omitted where no two patches share two sides."""
        p = len(E)
        for name, f in (("N", N), ("W", W), ("S", S)):
            if len(f) != p:
                raise InvalidPAGError(f"E names {p} patches but {name} names {len(f)}: each function has one entry per patch")
        if mates is not None and len(mates) != p:
            raise InvalidPAGError(f"the functions name {p} patches but the mates {len(mates)}")
        nbr = tuple(zip(S, E, N, W))
        if mates is None:
            mate = _infer_mates(b, p, nbr)
        else:
            mate = tuple(
                tuple(BOUNDARY if m in ("B", -1) else (SIDE_INDEX[m] if isinstance(m, str) else int(m))
                      for m in row)
                for row in mates
            )
        return cls(b, p, tuple(I), nbr, mate)

    @classmethod
    def from_code(cls, b: int, code) -> "PAG":
        """The PAG of a canonical code, in canonical labelling: patch ``b+1+t``
        is the ``t``-th patch of the breadth-first order and its entry side is S."""
        code = tuple(map(int, code))
        if len(code) % 4:
            raise InvalidPAGError(f"a code has 4p entries, got {len(code)}")
        p = len(code) // 4
        if code and (min(code) < 0 or max(code) >= b + 4 * p):
            pos, c = next((pos, c) for pos, c in enumerate(code) if not 0 <= c < b + 4 * p)
            raise InvalidPAGError(f"code entry {c} at position {pos} is out of range")
        I = [0] * b
        for pos, c in enumerate(code):
            if c < b:
                I[c] = b + 1 + (pos >> 2)
        vertex = [c + 1 if c < b else b + 1 + ((c - b) >> 2) for c in code]  # dart b + 4 t + r: patch t, side r
        side = [BOUNDARY if c < b else (c - b) & 3 for c in code]
        nbr = tuple(tuple(vertex[i:i + 4]) for i in range(0, 4 * p, 4))
        mate = tuple(tuple(side[i:i + 4]) for i in range(0, 4 * p, 4))
        if 0 in I:
            raise InvalidPAGError(f"code leaves boundary segments {[k + 1 for k, v in enumerate(I) if v == 0]} unmatched")
        return cls._of_int_tuples(int(b), p, tuple(I), nbr, mate)

    @classmethod
    def _of_int_tuples(cls, b, p, I, nbr, mate) -> "PAG":
        """The PAG of fields that are tuples of ints already (no copy), checked."""
        pag = object.__new__(cls)
        for name, value in (("b", b), ("p", p), ("I", I), ("nbr", nbr), ("mate", mate)):
            object.__setattr__(pag, name, value)
        pag._check_consistency()
        return pag

    # ------------------------------------------------------- the five functions
    S = property(lambda self: _column(self.nbr, 0), doc="S(P): the vertex across side S of each patch.")
    E = property(lambda self: _column(self.nbr, 1), doc="E(P): the vertex across side E of each patch.")
    N = property(lambda self: _column(self.nbr, 2), doc="N(P): the vertex across side N of each patch.")
    W = property(lambda self: _column(self.nbr, 3), doc="W(P): the vertex across side W of each patch.")

    @property
    def mate_letters(self):
        """``mates`` as in the catalog files: p lists of letters S/E/N/W/B."""
        return [["B" if m == BOUNDARY else SIDES[m] for m in row] for row in self.mate]

    @property
    def patches(self):
        return range(self.b + 1, self.b + self.p + 1)

    # ------------------------------------------------------------ derived data
    @cached_property
    def code(self):
        """Canonical code (:func:`pagenum.model.canonical.canonical_code`)."""
        return canonical_code(self)

    def canonical_form(self) -> "PAG":
        """The same map, renumbered canonically (canonical labels)."""
        return PAG.from_code(self.b, self.code)

    def orbit_size(self) -> int:
        """Size of the orbit under rotating the boundary labels (``k -> k+1
        mod b``).  The rotations that fix the PAG form a subgroup of the cyclic
        group, generated by the smallest one ``o`` (a divisor of b), and ``o`` is
        the orbit size: so ``o`` is b divided by every prime q with which the
        rotation by ``o/q`` still fixes it."""
        b, o = self.b, self.b
        I = self.I
        shared = [I[k] == I[k - 1] for k in range(b)]  # segments k and k+1 on one patch: a rotation keeps this
        for q in _prime_factors(b):
            while o % q == 0 and shared == shared[o // q:] + shared[:o // q] and \
                    canonical_code(_Rotated(self, o // q)) == self.code:
                o //= q
        return o

    def __eq__(self, other):
        return isinstance(other, PAG) and self.b == other.b and self.code == other.code

    def __hash__(self):
        return hash((self.b, self.code))

    @cached_property
    def darts(self):
        """The dart (half-edge) form, :class:`pagenum.model.darts.DartMap`."""
        return DartMap(self)

    def layout(self):
        """The dual quad layout, :class:`pagenum.model.darts.QuadLayout`."""
        return self.darts.quad_layout()

    def layout_problem(self):
        """Why this is not a planar PAG layout, or None (:meth:`DartMap.layout_problem`)."""
        return self.darts.layout_problem()

    @property
    def has_multi_edge(self):
        """True where two patches share two or more sides (Fig. 3)."""
        for j, row in enumerate(self.nbr):
            inner = [v for v in row if v > self.b]
            if len(inner) != len(set(inner)):
                return True
        return False

    @property
    def single_patch_corners(self) -> int:
        """Bit ``k - 1`` set where ``I(k) = I(k+1)``: one patch holds both
        segments of corner ``k`` (:func:`pagenum.model.corner_pattern.single_patch_mask`)."""
        return single_patch_mask(self.I)

    def is_valid_for(self, pattern):
        """Condition (2) of §3 for a corner pattern: an N/C string, a
        :class:`~pagenum.model.corner_pattern.CornerPattern`, or b flags (True where
        the corner between segments ``k`` and ``k+1`` is non-convex)."""
        return CornerPattern.parse(pattern, self.b).admits(self.single_patch_corners)

    def relabel_boundary(self, shift):
        """The same map with boundary vertex ``k`` renamed ``k + shift`` (mod b)."""
        b = self.b
        ren = lambda v: v if v > b else (v - 1 + shift) % b + 1  # noqa: E731
        I = [0] * b
        for k in range(1, b + 1):
            I[ren(k) - 1] = self.I[k - 1]
        nbr = tuple(tuple(ren(v) for v in row) for row in self.nbr)
        return PAG(b, self.p, tuple(I), nbr, self.mate)

    def mirrored(self):
        """The mirror image, relabelled so that the boundary runs counter-clockwise
        again: boundary vertex ``k`` becomes ``b + 1 - k`` and every patch's sides
        S, E, N, W become S, W, N, E (side ``s`` -> ``-s mod 4``).  Together with
        :meth:`relabel_boundary` this gives the dihedral group D_b
        (:mod:`pagenum.theory.symmetry`)."""
        b = self.b
        ren = lambda v: v if v > b else b + 1 - v  # noqa: E731
        nbr, mate = [], []
        for row, mrow in zip(self.nbr, self.mate):
            new_n, new_m = [0] * 4, [0] * 4
            for s in range(4):
                new_n[-s % 4] = ren(row[s])
                new_m[-s % 4] = BOUNDARY if mrow[s] == BOUNDARY else -mrow[s] % 4
            nbr.append(tuple(new_n))
            mate.append(tuple(new_m))
        I = [0] * b
        for k in range(1, b + 1):
            I[ren(k) - 1] = self.I[k - 1]
        return PAG(b, self.p, tuple(I), tuple(nbr), tuple(mate))

    def to_text(self):
        """The five functions and the mates as plain text (one patch a line)."""
        lines = [f"PAG b={self.b} p={self.p}", "I: " + " ".join(map(str, self.I))]
        lines.append("patch    S    E    N    W   mates")
        for j, row in enumerate(self.nbr):
            mates = "".join(self.mate_letters[j])
            lines.append(f"{self.b + 1 + j:5d} " + " ".join(f"{v:4d}" for v in row) + f"   {mates}")
        return "\n".join(lines)

    def __repr__(self):
        return f"PAG(b={self.b}, p={self.p}, I={self.I}, nbr={self.nbr}, mate={self.mate})"

    # ------------------------------------------------------------- consistency
    def _check_consistency(self):
        b, p = self.b, self.p
        if b < 1 or p < 1:
            raise InvalidPAGError(f"need b >= 1 and p >= 1, got b={b}, p={p}")
        nbr, mate, I = self.nbr, self.mate, self.I
        if len(I) != b or len(nbr) != p or len(mate) != p:
            raise InvalidPAGError(f"I must have b={b} entries and nbr, mate p={p} rows each")
        seen_boundary = {}
        for j in range(p):
            P = b + 1 + j
            row, mrow = nbr[j], mate[j]
            if len(row) != 4 or len(mrow) != 4:
                raise InvalidPAGError(f"patch {P} needs four sides S, E, N, W")
            for s in range(4):
                v, m = row[s], mrow[s]
                if 1 <= v <= b:
                    if m == BOUNDARY and v not in seen_boundary and I[v - 1] == P:
                        seen_boundary[v] = (j, s)
                        continue
                elif b < v <= b + p and 0 <= m <= 3 and (v, m) != (P, s):
                    back = nbr[v - b - 1]
                    if back[m] == P and mate[v - b - 1][m] == s:
                        continue
                _side_problem(self, j, s, seen_boundary)
        if len(seen_boundary) != b:
            missing = [k for k in range(1, b + 1) if k not in seen_boundary]
            raise InvalidPAGError(f"boundary segments {missing} are not met by any patch side")

    def _repr_png_(self):
        """PNG bytes of the PAG beside its quad layout, for Jupyter (:func:`pagenum.io.draw.png_bytes`)."""
        from ..io.draw import png_bytes

        return png_bytes(self)


def _side_problem(pag, j, s, seen_boundary):
    """Raise the one-line error for side ``s`` of patch ``b+1+j``, which breaks the PAG's consistency."""
    b, p = pag.b, pag.p
    P = b + 1 + j
    v, m = pag.nbr[j][s], pag.mate[j][s]
    where = f"side {SIDES[s]} of patch {P}"
    if not 1 <= v <= b + p:
        raise InvalidPAGError(f"{where} names vertex {v}, outside 1..{b + p}")
    if v <= b:
        if m != BOUNDARY:
            raise InvalidPAGError(f"{where} meets boundary segment {v}: its mate must be B")
        if v in seen_boundary:
            jj, ss = seen_boundary[v]
            raise InvalidPAGError(f"boundary segment {v} is met twice (side {SIDES[ss]} of patch {b + 1 + jj} "
                                  f"and {where})")
        raise InvalidPAGError(f"{where} meets segment {v} but I({v}) = {pag.I[v - 1]}")
    if not 0 <= m <= 3:
        raise InvalidPAGError(f"{where} meets patch {v}: its mate must be a side S/E/N/W")
    if (v, m) == (P, s):
        raise InvalidPAGError(f"{where} is glued to itself")
    raise InvalidPAGError(f"{where} meets side {SIDES[m]} of patch {v}, which does not meet it back")


def _prime_factors(n):
    out, q = [], 2
    while q * q <= n:
        if n % q == 0:
            out.append(q)
            while n % q == 0:
                n //= q
        q += 1
    return out + ([n] if n > 1 else [])


class _Rotated:
    """The attributes :func:`canonical_code` reads of ``pag`` with boundary
    vertex ``k`` renamed ``k + shift`` (mod b), without building a checked PAG."""

    __slots__ = ("b", "p", "I", "nbr", "mate")

    def __init__(self, pag, shift):
        b = pag.b
        self.b, self.p, self.mate = b, pag.p, pag.mate
        self.I = pag.I[-shift:] + pag.I[:-shift] if shift % b else pag.I
        self.nbr = tuple(tuple(v if v > b else (v - 1 + shift) % b + 1 for v in row) for row in pag.nbr)


def _column(rows, s):
    return tuple(row[s] for row in rows)


def _infer_mates(b, p, nbr):
    """Mates from the five functions alone, where they are unambiguous."""
    mate = []
    for j in range(p):
        P = b + 1 + j
        row = []
        for s, v in enumerate(nbr[j]):
            if v <= b:
                row.append(BOUNDARY)
                continue
            back = [m for m, w in enumerate(nbr[v - b - 1]) if w == P]
            if len(back) != 1:
                raise InvalidPAGError(
                    f"patches {P} and {v} share {len(back)} sides: the five functions alone do not say "
                    "which side meets which; pass mates"
                )
            row.append(back[0])
        mate.append(tuple(row))
    return tuple(mate)
