"""A plain (non-editable) install works from any folder: the wheel carries the examples and the
schemas, so `paramopt solve hexagon -o out` runs in an empty folder far from the checkout."""
import json
import os
import pathlib
import subprocess
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[1]


@pytest.mark.slow
def test_non_editable_install_solves_an_example_from_an_empty_folder(tmp_path):
    target = tmp_path / "site"
    build = subprocess.run([sys.executable, "-m", "pip", "install", "-q", "--no-deps",
                            "--target", str(target), str(ROOT)], capture_output=True, text=True)
    if build.returncode != 0:
        pytest.fail(f"pip install . failed: {build.stderr[-800:]}")
    work = tmp_path / "empty"
    work.mkdir()
    env = {"PATH": os.environ.get("PATH", ""), "PYTHONPATH": str(target), "PAG_SHARED": str(tmp_path / "none")}
    where = subprocess.run([sys.executable, "-c", "import paramopt, pagenum; print(paramopt.__file__)"],
                           cwd=work, env=env, capture_output=True, text=True, check=True)
    assert where.stdout.startswith(str(target)), where.stdout  # the installed copy, not the checkout
    out = subprocess.run([sys.executable, "-m", "paramopt", "-q", "solve", "hexagon", "--no-times", "-o", "out"],
                         cwd=work, env=env, capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    res = json.loads((work / "out" / "result.json").read_text())
    assert res["input"]["format"] == "example" and res["best"]["regularity"]["certified_regular"]
    assert sorted(p.name for p in (work / "out").iterdir()) == [".pagtoolkit", "layout.png", "multipatch.vtu",
                                                               "multipatch.xml", "result.json"]
    for drawing in ("fillet_bracket_mm", "cam_points"):  # the SVG and CSV examples are package data too
        out = subprocess.run([sys.executable, "-m", "paramopt", "check", drawing], cwd=work, env=env,
                             capture_output=True, text=True)
        assert out.returncode == 0 and "control points" in out.stdout, out.stderr
    nurbs = subprocess.run([sys.executable, "-m", "paramopt", "-q", "solve", "plate_with_hole", "--no-times", "-o",
                            "plate"], cwd=work, env=env, capture_output=True, text=True)  # the .xml example ships too
    assert nurbs.returncode == 0, nurbs.stderr
    assert "TensorNurbs2" in (work / "plate" / "multipatch.xml").read_text()
