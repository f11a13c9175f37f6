"""The README's scripts run as written (issue 10: the L-shape in ten lines, certified, opens in pygismo),
and the SVG command it shows gives a certified layout."""
import json
import pathlib
import re
import runpy

import pytest

from paramopt.cli import main
from tests.helpers import run_main

README = pathlib.Path(__file__).resolve().parents[1] / "README.md"


def block(name, lang):
    text = README.read_text(encoding="utf-8")
    m = re.search(rf"<!-- readme-script: {name} -->\n```{lang}\n(.*?)```", text, re.S)
    assert m, f"README has no {lang} block marked {name}"
    return m.group(1)


def test_l_shape_script(tmp_path, monkeypatch, capsys):
    pytest.importorskip("pygismo")
    code = block("l-shape", "python")
    assert len(code.strip().splitlines()) <= 10
    script = tmp_path / "l_shape.py"
    script.write_text(code)
    monkeypatch.chdir(tmp_path)
    runpy.run_path(str(script), run_name="__main__")
    out = capsys.readouterr().out.split()
    assert "certified-regular" in out and (tmp_path / "L.xml").is_file()
    assert int(out[-1]) == int(re.match(r"\(6\|(\d+)\|", out[0]).group(1))  # pygismo sees every patch


@pytest.mark.slow
def test_l_shape_svg_through_the_cli(tmp_path):
    gs = pytest.importorskip("pygismo")
    text = README.read_text(encoding="utf-8")
    svg = re.search(r"cat > L.svg <<'SVG'\n(.*?)SVG\n", text, re.S).group(1)
    (tmp_path / "L.svg").write_text(svg)
    code, out, err = run_main(main, ["-q", "solve", str(tmp_path / "L.svg"), "--p-max", "4",
                                     "-o", str(tmp_path / "L-out")])
    assert code == 0, err
    res = json.loads((tmp_path / "L-out" / "result.json").read_text())
    assert res["best"]["regularity"]["certified_regular"] and res["spline_space"]["degree"] == 2
    mp = gs.core.gsMultiPatch()
    assert gs.io.gsFileData(str(tmp_path / "L-out" / "multipatch.xml")).getAnyFirst(mp)
    assert mp.nPatches() == res["best"]["p"]
