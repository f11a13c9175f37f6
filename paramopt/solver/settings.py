"""What a solve is asked to do: the weights of (5) and (6), the scheme, the
certificate depth, and the statuses a solve can end with.  The defaults are
decided here and nowhere else.

* :class:`Weights`: the λ of the five functionals of §3.2/§3.3 (length,
  uniformity, orthogonality, skewness, area), each finite and ``>= 0``, not
  all zero.
* :class:`Settings`: the weights of (6), the weights of the linear start
  (5), and the scheme of §3.3 (:data:`SCHEMES`): ``scheme="damped"`` (the
  default) for the damped Levenberg–Marquardt solver with a convergence test,
  or ``scheme="undamped"`` for at most ``steps`` undamped Gauss–Newton steps
  (default :data:`PAPER_STEPS`, the authors' 25), stopping early only when a
  step is below ``step_tol |x|`` (the steps left would change nothing).
  ``steps=n`` without a scheme, the spelling of earlier versions, still means
  the undamped scheme for one release (with a ``DeprecationWarning``).
  :meth:`Settings.for_boundary` takes the weights a geometry file names.
* :class:`Status`: how the Gauss–Newton iteration ended.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, fields, replace
from enum import Enum
from numbers import Real

from ..deprecation import warn_renamed
from ..errors import SettingsError

NAMES = ("length", "uniformity", "orthogonality", "skewness", "area")
"""The functionals of §3.2 and §3.3, in the order of (6)."""
ALIASES = {"l": "length", "u": "uniformity", "o": "orthogonality", "s": "skewness", "a": "area"}
LINEAR = ("length", "uniformity")
"""The quadratic functionals: the only ones the linear start (5) may use."""


def canonical_name(name: str) -> str:
    """Full functional name for ``name`` or its one-letter alias (``"a"``)."""
    full = ALIASES.get(name, name)
    if full not in NAMES:
        raise SettingsError(f"unknown functional {name!r}; the names are {', '.join(NAMES)} "
                            f"(or {', '.join(ALIASES)})")
    return full


@dataclass(frozen=True)
class Weights:
    """The weights λ of the functionals in (5) or (6), finite and ``>= 0``, not all zero."""

    length: float = 0.0
    uniformity: float = 0.0
    orthogonality: float = 0.0
    skewness: float = 0.0
    area: float = 0.0

    def __post_init__(self):
        for f in fields(self):
            v = getattr(self, f.name)
            if not isinstance(v, Real) or isinstance(v, bool) or not math.isfinite(v) or v < 0:
                raise SettingsError(f"weight {f.name} = {v!r}: a weight is a finite number >= 0")
            object.__setattr__(self, f.name, float(v))
        if not any(getattr(self, f.name) for f in fields(self)):
            raise SettingsError("all weights are zero: the objective would be 0 for every layout; give at least "
                                "one positive weight")

    @classmethod
    def of(cls, weights) -> "Weights":
        """``weights`` as :class:`Weights`: a Weights, or a mapping of names or
        aliases to numbers (missing names are 0)."""
        if isinstance(weights, Weights):
            return weights
        if not hasattr(weights, "items"):
            raise SettingsError(f"weights must be a mapping of functional names to numbers, "
                                f"not {type(weights).__name__}")
        out = {}
        for key, value in weights.items():
            name = canonical_name(str(key))
            if isinstance(value, str):
                try:
                    value = float(value)
                except ValueError:
                    raise SettingsError(f"weight {key} = {value!r} is not a number") from None
            out[name] = out.get(name, 0.0) + value if isinstance(value, Real) else value
        return cls(**out)

    def get(self, name: str, default: float = 0.0) -> float:
        return getattr(self, canonical_name(name), default)

    def items(self):
        """``(name, λ)`` of the positive weights, in the order of (6)."""
        return [(n, getattr(self, n)) for n in NAMES if getattr(self, n) > 0]

    def as_dict(self) -> dict:
        """All five weights by name (zeros included), for files."""
        return {n: getattr(self, n) for n in NAMES}

    def combine(self, terms) -> float:
        """Σ λ_f Q_f for the unweighted ``terms`` ``{name: Q_f}``: the value of (5)/(6)."""
        return float(sum(getattr(self, n) * terms[n] for n in NAMES if getattr(self, n)))

    def __str__(self):
        return ",".join(f"{n}={v:g}" for n, v in self.items())


PAPER_WEIGHTS = Weights(orthogonality=0.1, uniformity=0.1, area=2.0)
"""The weights of §4.1 (λ_o = λ_u = 0.1, λ_a = 2, the others 0)."""
START_WEIGHTS = Weights(length=1.0, uniformity=1.0)
"""The weights of the linear start (5) the authors used (λ_l = λ_u = 1)."""
PAPER_STEPS = 25
"""The number of undamped Gauss–Newton steps of the authors' code."""
SCHEMES = ("damped", "undamped")
"""The Gauss–Newton schemes for (6) (:mod:`paramopt.solver.schemes`)."""


class Status(str, Enum):
    """How a solve ended (the value is what files show)."""

    FIXED_STEPS = "fixed_steps"    # the undamped scheme ran all its steps
    CONVERGED = "converged"        # undamped: a step below step_tol |x|, the rest would change nothing
    GTOL = "gtol"                  # damped: gradient test
    FTOL = "ftol"                  # damped: relative decrease test
    XTOL = "xtol"                  # damped: step test
    MAX_ITER = "max_iter"          # damped: the iteration limit
    STALLED = "stalled"            # damped: no decrease possible
    SINGULAR = "singular"          # a singular Gauss–Newton system
    SCREENED_OUT = "screened-out"  # search: not solved, ranked out by its linear start

    def __str__(self):
        return self.value


@dataclass(frozen=True)
class Settings:
    """Everything a solve needs besides the boundary and the PAG."""

    weights: Weights = PAPER_WEIGHTS
    start_weights: Weights = START_WEIGHTS
    scheme: str | None = None
    steps: int | None = None
    max_iter: int = 100
    max_depth: int = 8
    step_tol: float = 1e-10
    ftol: float = 1e-12
    xtol: float = 1e-10
    gtol: float = 1e-10
    mu0: float = 1e-4

    def __post_init__(self):
        object.__setattr__(self, "weights", Weights.of(self.weights))
        object.__setattr__(self, "start_weights", Weights.of(self.start_weights))
        extra = [n for n, _ in self.start_weights.items() if n not in LINEAR]
        if extra:
            raise SettingsError(f"the linear start (5) uses only {' and '.join(LINEAR)}; "
                                f"its weights name {', '.join(extra)}")
        self._check_scheme()
        for name, low in (("max_iter", 0), ("max_depth", 0)):
            v = getattr(self, name)
            if not _whole(v) or v < low:
                raise SettingsError(f"{name} = {v!r}: need a whole number >= {low}")
        for name in ("step_tol", "ftol", "xtol", "gtol", "mu0"):
            v = getattr(self, name)
            if not isinstance(v, Real) or not math.isfinite(v) or v < 0:
                raise SettingsError(f"{name} = {v!r}: need a finite number >= 0")

    @classmethod
    def for_boundary(cls, boundary, **overrides) -> "Settings":
        """The settings for a boundary: its file's ``weights`` and
        ``initial_weights`` where it names them, else the paper's §4.1 weights
        and λ_l = λ_u = 1; ``overrides`` (None values ignored) on top."""
        meta = getattr(boundary, "meta", None) or {}
        base = {}
        if meta.get("weights"):
            base["weights"] = Weights.of(meta["weights"])
        if meta.get("initial_weights"):
            base["start_weights"] = Weights.of(meta["initial_weights"])
        base.update({k: v for k, v in overrides.items() if v is not None})
        return cls(**base)

    def _check_scheme(self):
        """``scheme`` one of :data:`SCHEMES`; ``steps`` for the undamped one only (default
        :data:`PAPER_STEPS`); ``steps`` alone (earlier versions) the undamped scheme."""
        scheme, steps = self.scheme, self.steps
        if scheme is None:
            if steps is not None:
                warn_renamed("Settings(steps=n) without a scheme", 'Settings(scheme="undamped", steps=n)',
                             stacklevel=5)
            scheme = "damped" if steps is None else "undamped"
        if scheme not in SCHEMES:
            raise SettingsError(f"scheme = {str(scheme)[:40]!r}: expected one of {', '.join(SCHEMES)}")
        if scheme == "undamped" and steps is None:
            steps = PAPER_STEPS
        if steps is not None and (not _whole(steps) or steps < 0):
            raise SettingsError(f"steps = {steps!r}: the number of undamped steps is a whole number >= 0")
        if scheme == "damped" and steps is not None:
            raise SettingsError(f"steps = {steps!r}: the damped scheme runs until its convergence test "
                                "(max_iter); steps apply to scheme='undamped'")
        object.__setattr__(self, "scheme", scheme)
        object.__setattr__(self, "steps", steps)

    @property
    def damped(self) -> bool:
        return self.scheme == "damped"

    @property
    def scheme_text(self) -> str:
        """``"damped"`` or ``"undamped, N steps"``, for reports."""
        return "damped" if self.damped else f"undamped, {self.steps} steps"

    def but(self, **changes) -> Settings:
        """A copy with ``changes``; a change of the scheme alone drops or defaults ``steps``,
        and ``steps`` alone (earlier versions) selects the undamped scheme."""
        if "scheme" in changes and "steps" not in changes:
            changes["steps"] = None
        elif "steps" in changes and "scheme" not in changes:
            changes["scheme"] = None
        return replace(self, **changes)


def _whole(v) -> bool:
    return isinstance(v, int) and not isinstance(v, bool)
