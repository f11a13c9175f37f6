"""The data model of a PAG (§2.2): the five functions, the canonical code, the
dart form with its faces and quad layout, and condition (2) of §3."""
from .canonical import canonical_code
from .corner_pattern import CornerPattern, code_mask, single_patch_mask
from .darts import DartMap, QuadLayout, quad_layout
from .pag import BOUNDARY, PAG, SIDES

__all__ = ["BOUNDARY", "PAG", "SIDES", "CornerPattern", "DartMap", "QuadLayout", "canonical_code",
           "code_mask", "quad_layout", "single_patch_mask"]
