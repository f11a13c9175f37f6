"""The result of one solve: a layout's certified multi-patch parameterization (§3)."""
from __future__ import annotations

from dataclasses import dataclass, field

from ..geometry.multipatch import MultiPatch
from .settings import Settings, Status


@dataclass
class Solution:
    """What :func:`paramopt.solve` returns for one PAG (and what a search keeps per candidate).

    ``terms``: the unweighted functionals at the result; ``objective``: (6)
    with ``settings.weights``; ``start_objective``: (6) at the linear start
    (5); ``certificate``: :class:`paramopt.regularity.Certificate` (None for a
    candidate a search screened out, whose multipatch is its linear start);
    ``status``: how the iteration ended; ``history[k]``: (6) after ``k`` steps.
    """

    pag: object
    multipatch: MultiPatch
    terms: dict
    objective: float
    start_objective: float
    settings: Settings
    certificate: object
    status: Status
    iterations: int
    history: list = field(default_factory=list)
    time_s: float = 0.0

    @property
    def weights(self):
        return self.settings.weights

    @property
    def regular(self) -> bool:
        """Certified regular (det J > 0 proven on every patch)."""
        return self.certificate is not None and self.certificate.regular

    @property
    def regularity(self) -> str:
        """The certificate's status, or ``screened-out``."""
        return str(Status.SCREENED_OUT) if self.certificate is None else str(self.certificate.status)

    def _repr_png_(self):
        """PNG bytes of the layout picture, for Jupyter (:func:`paramopt.pictures.plot.png_bytes`)."""
        from ..pictures.plot import png_bytes

        return png_bytes(self)
