"""The examples ship inside the package: equal to ../shared/geometries, listed, solvable by name
from any folder."""
import json
import subprocess
import sys

from paramopt import examples
from paramopt.cli import main
from tests.helpers import run_main


def test_packaged_examples_equal_the_shared_geometries(shared_dir):
    shared = sorted(p.stem for p in (shared_dir / "geometries").glob("*.json"))
    assert set(shared) <= set(examples.names())
    for name in shared:
        ours = json.loads(examples.path(name).read_text(encoding="utf-8"))
        theirs = json.loads((shared_dir / "geometries" / f"{name}.json").read_text(encoding="utf-8"))
        assert ours == theirs, name


def test_paramopt_examples_lists_them():
    code, out, err = run_main(main, ["examples", "--json"])
    assert code == 0, err
    rows = json.loads(out)
    assert [r["name"] for r in rows] == examples.names()
    hexagon = next(r for r in rows if r["name"] == "hexagon")
    assert hexagon["b"] == 6 and hexagon["p_max"] == 6
    code, out, _ = run_main(main, ["examples"])
    assert code == 0 and all(name in out for name in examples.names())


def test_example_by_name_from_another_folder_without_shared(tmp_path):
    # no PAG_SHARED and a working folder far from the checkout: the packaged copy is used
    out = subprocess.run([sys.executable, "-m", "paramopt", "check", "hexagon"], capture_output=True, text=True,
                         cwd=tmp_path, env={"PATH": "", "PAG_SHARED": str(tmp_path / "nowhere")})
    assert out.returncode == 0, out.stderr
    assert "b = 6 segments" in out.stdout and "degree 2, 5 control points per side" in out.stdout
