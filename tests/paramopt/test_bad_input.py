"""Bad input to paramopt, tried as a user would: every case ends in one
line naming the file or option, exit code 2, and no file left behind; output
folders are checked before any work and replaced only as a whole."""
import json

import pytest

from paramopt.cli import main
from tests.helpers import run_main, snapshot

SQUARE = {  # b = 4 straight segments, degree 2: every search here takes a fraction of a second
    "name": "square", "degree": 2, "knots": [0, 0, 0, 1, 1, 1], "p_max": 1,
    "segments": [[[0, 0], [1, 0], [2, 0]], [[2, 0], [2, 1], [2, 2]], [[2, 2], [1, 2], [0, 2]],
                 [[0, 2], [0, 1], [0, 0]]],
}
GISMO = """<?xml version="1.0"?>
<xml>
 <Geometry type="BSpline" id="0">
  <Basis type="BSplineBasis"><KnotVector degree="1">0 0 1 1</KnotVector></Basis>
  <coefs geoDim="2">0 0
1 0</coefs>
 </Geometry>
 <Geometry type="BSpline" id="1">
  <Basis type="BSplineBasis"><KnotVector degree="1">0 0 1 1</KnotVector></Basis>
  <coefs geoDim="2">1 0
1 1</coefs>
 </Geometry>
</xml>
"""


def write_json(tmp_path, data, name="geo.json"):
    path = tmp_path / name
    path.write_text(data if isinstance(data, str) else json.dumps(data))
    return path


def expect_error(tmp_path, args, *words):
    before = snapshot(tmp_path)
    code, out, err = run_main(main, args)
    assert code == 2, (code, out, err)
    lines = [ln for ln in err.splitlines() if ln.startswith("paramopt") and not ln.startswith("paramopt: warning: ")]
    assert len(lines) == 1, err  # warnings (an unknown key, ignored) may come before it, one line each
    for w in words:
        assert w in lines[0], (w, lines[0])
    assert ".tmp" not in lines[0]
    assert snapshot(tmp_path) == before  # nothing written, nothing changed
    return lines[0]


def variant(**changes):
    data = json.loads(json.dumps(SQUARE))
    for key, value in changes.items():
        if value is None:
            data.pop(key)
        else:
            data[key] = value
    return data


@pytest.mark.parametrize("data,words", [
    (variant(segments=None), ["'segments' is a required property"]),
    ([1, 2, 3], ["$:", "is not of type 'object'"]),
    (variant(knots=[0, 0, 0, "1/0", 1, 1]), ["$.knots", "1/0"]),
    (variant(knots=[0, 0, 0, "a", 1, 1]), ["$.knots"]),
    (variant(weigths={"area": -1}, weights={"area": "x"}), ["$.weights.area", "'x' is not of type 'number'"]),
    (variant(weights={"area": -1}), ["$.weights.area", "-1"]),
    (variant(degree=[2, 2]), ["$.degree lists 2 values for 4 segments"]),
    (variant(degree=0), ["$.degree"]),
    (variant(p_max=0), ["$.p_max"]),
    (variant(segments=[[[0, 0], [1, 0]], [[1, 0], "x"]]), ["$.segments[1][1]"]),
    (variant(segments=[[[0, 0], [1, 0], [2, 0]], [[2, 0], [2, 1], [2, 2]], [[2, 2], [1, 1], [0, 0]]]),
     ["3 boundary segments", "even"]),
    (variant(segments=SQUARE["segments"][::-1]), ["open at corner"]),
    ('{"segments": [[[0, 0], [NaN, 1]]]}', ["NaN is not a JSON number"]),
    ('{"segments": [[[0, 0], [1e999, 1]]]}', ["too large"]),
    ('{"segments": [[[0, 0], [1, 1]]', ["line 1, column", "not valid JSON"]),
    ("", ["not valid JSON"]),
])
def test_bad_geometry_json(tmp_path, data, words):
    path = write_json(tmp_path, data)
    expect_error(tmp_path, ["check", str(path)], str(path), *words)
    expect_error(tmp_path, ["solve", str(path), "-o", str(tmp_path / "out")], str(path), *words)


@pytest.mark.parametrize("change,words", [
    (lambda t: t.replace("0 0\n1 0</coefs>", "</coefs>"), ["line 5, <coefs>", "'#text' is a required property"]),
    (lambda t: t.replace('<KnotVector degree="1">0 0 1 1', "<KnotVector>0 0 1 1", 1), ["<KnotVector>", "degree"]),
    (lambda t: t.replace("1 0\n1 1", "1 0\n1 x"), ["line 10, <coefs>", "text"]),
    (lambda t: t.replace("1 0\n1 1", "1 0\n1 1e999"), ["not finite"]),
    (lambda t: t[: len(t) // 2], ["not well-formed XML"]),
    (lambda t: t.replace('type="BSpline" id="1"', 'type="Nurbs" id="1"'), ["Nurbs curve needs", "<weights>"]),
])
def test_bad_gismo_xml(tmp_path, change, words):
    path = write_json(tmp_path, change(GISMO), "geo.xml")
    expect_error(tmp_path, ["check", str(path)], str(path), *words)


@pytest.mark.parametrize("opts,words", [
    (["--p-max", "0"], ["--p-max", "0"]),
    (["--screen", "0"], ["--screen"]),
    (["--screen", "-2"], ["--screen"]),
    (["--steps", "-1"], ["--steps"]),
    (["--scheme", "fast"], ["--scheme", "invalid choice"]),
    (["--knots", "0,0,0,1.5,1,1,1"], ["--knots", "knot 4 (1.5) is outside [0, 1]"]),
    (["--knots", "0,0,0,1e-320,1,1,1"], ["--knots", "within 1e-12 of an end"]),
    (["--scheme", "damped", "--steps", "3"], ["steps", "scheme='undamped'"]),
    (["--workers", "0"], ["--workers"]),
    (["--weights", "area=nan"], ["--weights", "area"]),
    (["--weights", "area=inf"], ["--weights", "area"]),
    (["--weights", "area=-1"], ["--weights", "area"]),
    (["--weights", "volume=1"], ["--weights", "unknown functional 'volume'"]),
    (["--weights", "area"], ["--weights", "name=value"]),
    (["--weights", "area=1,o=0.1,a=2"], ["--weights", "area is given twice (1 and 2)"]),
    (["--corners", "1=N,2=C,1=C"], ["--corners", "corner 1 is given twice"]),
    (["--weights", "length=0,uniformity=0,orthogonality=0,skewness=0,area=0"], ["--weights", "all weights are zero"]),
    (["--corners", "both"], ["--corners"]),
])
def test_nonsense_options(tmp_path, opts, words):
    geo = write_json(tmp_path, SQUARE)
    expect_error(tmp_path, ["solve", str(geo), *opts, "-o", str(tmp_path / "out")], *words)


@pytest.mark.parametrize("opts, said", [([], "; damped"), (["--scheme", "undamped"], "; undamped, 25 steps"),
                                        (["--steps", "3"], "; undamped, 3 steps"),
                                        (["--scheme", "undamped", "--steps", "4"], "; undamped, 4 steps")])
def test_the_scheme_is_chosen_explicitly(tmp_path, opts, said):
    geo = write_json(tmp_path, SQUARE)
    code, out, err = run_main(main, ["solve", str(geo), *opts, "--no-times", "-o", str(tmp_path / "out")])
    assert code == 0, err
    assert out.splitlines()[0].endswith(said), out.splitlines()[0]


def test_partial_weights_keep_the_geometrys_others(tmp_path):
    geo = write_json(tmp_path, variant(weights={"orthogonality": 0.5, "area": 2}))
    code, out, err = run_main(main, ["solve", str(geo), "--weights", "a=3", "-o", str(tmp_path / "out")])
    assert code == 0, err
    assert "weights of (6): orthogonality=0.5,area=3" in out
    result = json.loads((tmp_path / "out" / "result.json").read_text())
    assert result["objective"]["weights"] == {"length": 0.0, "uniformity": 0.0, "orthogonality": 0.5, "skewness": 0.0,
                                         "area": 3.0}


def test_output_folder_is_a_transaction(tmp_path, monkeypatch):
    geo = write_json(tmp_path, SQUARE)
    out = tmp_path / "out"
    out.mkdir()
    (out / "mine.txt").write_text("keep me")
    expect_error(tmp_path, ["solve", str(geo), "-o", str(out)], str(out), "not empty", "--force")
    # -o is checked before any work: the search never runs
    import paramopt.layout_search.search as search_module

    monkeypatch.setattr(search_module, "search", lambda *a, **k: pytest.fail("the search ran"))
    expect_error(tmp_path, ["solve", str(geo), "-o", str(out)], "not empty")
    expect_error(tmp_path, ["solve", str(geo), "-o", str(geo)], "is a file")
    expect_error(tmp_path, ["solve", str(geo), "-o", str(tmp_path), "--force"], "the input", "lies inside it")
    # --force replaces only what the tools wrote: the user's file stays
    expect_error(tmp_path, ["solve", str(geo), "-o", str(out), "--force"], "not written by pagtoolkit", "mine.txt")
    assert (out / "mine.txt").read_text() == "keep me"
    monkeypatch.undo()
    (out / "mine.txt").unlink()  # an empty folder may be used
    for extra in ([], ["--force"]):  # a new output, then our own output replaced
        code, _, err = run_main(main, ["solve", str(geo), "-o", str(out), "-q", *extra])
        assert code == 0, err
        assert sorted(p.name for p in out.iterdir()) == [".pagtoolkit", "layout.png", "multipatch.vtu",
                                                         "multipatch.xml", "result.json"]
    assert [p.name for p in tmp_path.iterdir() if p.name.startswith(".")] == []  # no temporary folder left


def test_output_into_current_folder_is_refused(tmp_path, monkeypatch):
    geo = write_json(tmp_path, SQUARE)
    monkeypatch.chdir(tmp_path)
    expect_error(tmp_path, ["solve", str(geo), "-o", "."], "-o .", "current folder")
    expect_error(tmp_path, ["solve", str(geo), "-o", "..", "--force"], "current folder")


def test_a_failed_run_leaves_no_folder(tmp_path, monkeypatch):
    geo = write_json(tmp_path, SQUARE)
    import paramopt.io.vtk as vtk

    def broken(*a, **k):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(vtk, "write_vtu", broken)
    code, _, err = run_main(main, ["solve", str(geo), "-q", "-o", str(tmp_path / "new" / "out")])
    assert code == 2 and "out: no space left on the device" in err
    assert not (tmp_path / "new").exists()


def test_the_search_bar_has_a_total(tmp_path):
    geo = write_json(tmp_path, SQUARE)
    code, out, err = run_main(main, ["solve", str(geo), "-o", str(tmp_path / "out")])
    assert code == 0 and "/1 " in err


def test_no_valid_pag_below_p_max_is_refused_before_any_listing(tmp_path):
    """Every corner of the ship made non-convex: no PAG with p <= 12 is valid (the least p is counted
    without listing); refused at once with that number, one line, exit 2, no folder (listing the empty
    cells took 85 s).  The number lies within Corollary 6's bounds (proofs/fewest_patches.md)."""
    import re
    import time

    from pagenum.theory.fewest import fewest_bounds

    from paramopt.cli import main
    from tests.helpers import run_main

    out = tmp_path / "all_n"
    start = time.perf_counter()
    code, stdout, err = run_main(main, ["solve", "ship", "--p-max", "12", "--corners", "N" * 20, "-q", "-o", str(out)])
    assert code == 2 and time.perf_counter() - start < 15
    assert len(err.strip().splitlines()) == 1 and not out.exists()
    need = int(re.search(r"needs at least (\d+) patches", err).group(1))
    bounds = fewest_bounds((True,) * 20)
    assert 12 < need and bounds.lower <= need <= bounds.upper


def test_a_huge_geometry_file_is_refused_before_it_is_read(tmp_path):
    """9 MiB of comment in an SVG (its parse time grows faster than its size): refused at the limit."""
    from paramopt.geometry.limits import MAX_GEOMETRY_BYTES

    path = tmp_path / "big.svg"
    path.write_text('<svg xmlns="http://www.w3.org/2000/svg"><!--' + "x" * (MAX_GEOMETRY_BYTES + 1)
                    + '--><path d="M 0 0 L 1 0 L 1 1 Z"/></svg>')
    expect_error(tmp_path, ["check", str(path)], str(path), f"up to {MAX_GEOMETRY_BYTES >> 20} MiB")


def test_a_fitted_segment_takes_a_bounded_number_of_points(tmp_path):
    from paramopt.geometry.limits import MAX_POINTS

    n = MAX_POINTS + 1
    rows = [f"a,{10 * k / n:.7f},0" for k in range(n)] + ["b,10,0", "b,10,5", "b,10,10", "b,5,10", "b,0,10",
                                                           "b,0,5"]
    path = tmp_path / "many.csv"
    path.write_text("segment,x,y\n" + "\n".join(rows) + "\n")
    expect_error(tmp_path, ["check", str(path)], str(path), f"{n:,} points", f"at most {MAX_POINTS:,}")
