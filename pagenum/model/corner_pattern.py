"""Corner patterns and condition (2) of §3: the one implementation.

Corner ``k`` (1-based) lies between segments ``k`` and ``k + 1`` (corner ``b``
between ``b`` and ``1``).  A *corner pattern* says for every corner whether it
is non-convex (``N``) or convex (``C``); character ``k`` of its string is
corner ``k``.  Condition (2): a PAG is *valid* for the pattern when
``I(k) != I(k + 1)`` at every non-convex corner ``k``, i.e. no single patch
holds both segments of a non-convex corner.

Both sides are bit masks (bit ``k - 1`` for corner ``k``): the pattern's
non-convex corners, and a PAG's *single-patch corners* (where ``I(k) =
I(k+1)``); the PAG is valid iff the two masks are disjoint.  The single-patch
mask is read off the five functions (:func:`single_patch_mask`) or off a
canonical code without building the PAG (:func:`code_mask`).
"""
from __future__ import annotations

from dataclasses import dataclass

from ..errors import PatternError
from .canonical import segment_owners


def single_patch_mask(I) -> int:
    """Bit ``k - 1`` set where ``I(k) = I(k+1)``: the corners held by one patch."""
    b = len(I)
    return sum(1 << k for k in range(b) if I[k] == I[(k + 1) % b])


def code_mask(b: int, code) -> int:
    """:func:`single_patch_mask` of the PAG with canonical code ``code``."""
    return single_patch_mask(segment_owners(b, code))


@dataclass(frozen=True)
class CornerPattern:
    """Non-convex (True) / convex (False) per corner, corner 1 first."""

    flags: tuple

    def __post_init__(self):
        object.__setattr__(self, "flags", tuple(bool(f) for f in self.flags))

    @classmethod
    def parse(cls, spec, b=None) -> "CornerPattern":
        """A pattern from a string of ``N``/``C`` (either case), a sequence of
        flags, or a pattern; ``b``: the number of corners it must have."""
        if isinstance(spec, CornerPattern):
            pattern = spec
        elif isinstance(spec, str):
            letters = spec.strip().upper()
            if not letters or set(letters) - {"N", "C"}:
                raise PatternError(f"corner pattern {spec!r}: write one letter per corner, N (non-convex) "
                                   "or C (convex), corner 1 (between segments 1 and 2) first")
            pattern = cls(tuple(ch == "N" for ch in letters))
        else:
            try:
                pattern = cls(tuple(spec))
            except TypeError:
                raise PatternError(f"a corner pattern is a string of N/C or a sequence of flags, "
                                   f"not {type(spec).__name__}") from None
        if b is not None and len(pattern.flags) != b:
            raise PatternError(f"corner pattern {pattern} has {len(pattern.flags)} corners; "
                               f"b = {b} segments have {b}")
        return pattern

    @classmethod
    def convex(cls, b: int) -> "CornerPattern":
        """All corners convex: every PAG is valid."""
        return cls((False,) * b)

    @property
    def b(self) -> int:
        return len(self.flags)

    @property
    def mask(self) -> int:
        """Bit ``k - 1`` set where corner ``k`` is non-convex."""
        return sum(1 << k for k, f in enumerate(self.flags) if f)

    def admits(self, single_mask: int) -> bool:
        """Condition (2) for a PAG with single-patch mask ``single_mask``."""
        return not single_mask & self.mask

    def admits_code(self, code) -> bool:
        """Condition (2) for the PAG with canonical code ``code``."""
        return self.admits(code_mask(self.b, code))

    def __str__(self):
        return "".join("N" if f else "C" for f in self.flags)

    def __len__(self):
        return len(self.flags)
