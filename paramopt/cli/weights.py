"""``--weights`` of ``paramopt solve``: the weights of the functionals in (6), given as
``length=1,area=5`` on top of the geometry's (or the paper's)."""
from __future__ import annotations

from ..errors import UsageError, conflict

WEIGHTS_HELP = ("weights of (6), e.g. area=2,orthogonality=0.1 (names length, uniformity, orthogonality, "
                "skewness, area, or l, u, o, s, a): the names given replace the geometry's values, the "
                "others keep them (the paper's weights where the geometry names none); the weights used "
                "are printed")


def add_weights(c):
    """``--weights NAME=VALUE,...`` on the sub-parser ``c``."""
    c.add_argument("--weights", default=None, help=WEIGHTS_HELP)


def parse_weights(text) -> dict:
    """``length=1,area=5`` -> ``{name: value}`` (full names or one-letter
    aliases), each value checked; :func:`merged_weights` combines them with
    the geometry's."""
    from ..errors import SettingsError
    from ..solver.settings import NAMES, Weights, canonical_name

    given = []
    for part in filter(None, (t.strip() for t in text.split(","))):
        if "=" not in part:
            raise UsageError(f"--weights {part!r}: write name=value, names {', '.join(NAMES)}")
        name, value = (x.strip() for x in part.split("=", 1))
        try:
            full = canonical_name(name)
            Weights.of({full: value, "area" if full != "area" else "length": 1.0})  # checks the value alone
        except SettingsError as exc:
            raise UsageError(f"--weights {part!r}: {exc}") from None
        given.append((full, float(value)))
    twice = conflict(given)
    if twice:
        raise UsageError(f"--weights {text[:60]!r}: {twice[0]} is given twice ({twice[1]:g} and {twice[2]:g}); "
                         "keep one")
    out = dict(given)
    if not out:
        raise UsageError("--weights is empty: write name=value, e.g. --weights area=2,orthogonality=0.1")
    return out


def merged_weights(base, given):
    """The weights of (6): ``base`` (the geometry's, else the paper's) with the
    names in ``given`` replaced; names not given keep their value."""
    from ..errors import SettingsError
    from ..solver.settings import Weights

    try:
        return Weights.of({**base.as_dict(), **given})
    except SettingsError as exc:
        raise UsageError(f"--weights: {exc}") from None
