"""The three large examples (b = 14, 16, 20): built by bench/make_large_examples.py (the files are what it builds),
shipped and listed, valid boundaries with the documented corners, and solvable with few patches."""
import json
import subprocess
import sys
from pathlib import Path

import pytest
from jsonschema import Draft7Validator

from pagenum.generators.canonical_growth import iter_codes
from pagenum.io.jsonio import schema
from pagenum.model.corner_pattern import CornerPattern
from pagenum.theory.fewest import fewest_patches
from paramopt import examples
from paramopt.geometry.boundary import Boundary
from paramopt.geometry.corners import classify_corners

ROOT = Path(__file__).resolve().parents[2]
LARGE = {"blade_passage": (14, "CNNNCCCCNNNCCC", 6), "gear_tooth": (16, "CNNCCNNNNCCNNCCC", 7),
         "ship": (20, "NNNCCNNCCNNCCNCNCCNC", 9)}


@pytest.mark.slow
def test_the_script_reproduces_the_files():
    out = subprocess.run([sys.executable, str(ROOT / "bench" / "make_large_examples.py"), "--check"],
                         capture_output=True, text=True)
    assert out.returncode == 0, out.stdout + out.stderr


@pytest.mark.parametrize("name", sorted(LARGE))
def test_large_example_is_a_valid_boundary_with_its_corners(name):
    b, pattern, _ = LARGE[name]
    assert name in examples.names()
    data = json.loads(examples.path(name).read_text(encoding="utf-8"))
    assert not list(Draft7Validator(schema("paramopt", "geometry")).iter_errors(data))
    B = Boundary.from_file(str(examples.path(name)))  # validated: closed, no self-intersection, b even
    assert B.b == b and b % 2 == 0 and B.area > 0
    corners = classify_corners(B)
    assert "".join("N" if c.nonconvex else "C" for c in corners) == pattern
    # non-convex corners are either tangent joints (interior angle pi) or reflex corners, never below pi
    assert all(c.degrees > 179.99 for c in corners if c.nonconvex)
    assert B.p_max >= LARGE[name][2] + 1


@pytest.mark.parametrize("name", sorted(LARGE))
def test_large_example_has_a_valid_pag_with_few_patches(name):
    b, pattern, p_min = LARGE[name]
    p, witness = fewest_patches(CornerPattern.parse(pattern).flags)
    assert p == p_min and witness.is_valid_for(pattern) and witness.p == p
    if b <= 16:  # independently: generator G's cell below has no valid PAG, p_min's has one
        P = CornerPattern.parse(pattern)
        assert not any(P.admits_code(c) for c in iter_codes(b, p_min - 1))
