"""``pagenum export``: GraphML and GML read back by networkx itself, planar_code and the
layout JSON (against its shipped schema and against layout_positions), the outputs
checked before the work, bad input refused with one line and nothing left behind."""
import json
import math
import subprocess
import sys
from importlib import resources

import networkx as nx
import numpy as np
import pytest
from jsonschema import Draft7Validator

from pagenum.cli import main
from pagenum.errors import InvalidPAGError
from pagenum.io.catalog import pag_from_record, read_catalog
from pagenum.io.draw import layout_positions
from pagenum.io.exports import pag_file_name, read_graph_file
from pagenum.io.graphs import from_scalar_graph, to_scalar_graph
from pagenum.io.planar_code import read_planar_code

CATALOGS = {"b2": (2, 6, 8), "b4": (4, 1, 7), "b6": (6, 2, 6)}


@pytest.fixture(scope="module")
def catalogs(tmp_path_factory):
    """Small catalogs (b, p_min..p_max); for b = 2 the boundary cycle is a double edge."""
    folder = tmp_path_factory.mktemp("catalogs")
    out = {}
    for name, (b, lo, hi) in CATALOGS.items():
        path = folder / f"{name}.jsonl"
        assert main(["-q", "catalog", str(b), str(hi), "--p-min", str(lo), "-o", str(path)]) == 0
        out[name] = path
    return out


def _records(path):
    return read_catalog(path)


@pytest.mark.parametrize("fmt", ["graphml", "gml"])
@pytest.mark.parametrize("name", sorted(CATALOGS))
def test_graph_files_read_back_by_networkx(tmp_path, catalogs, name, fmt, capsys):
    out = tmp_path / "out"
    assert main(["-q", "export", str(catalogs[name]), fmt, "-o", str(out)]) == 0
    records = _records(catalogs[name])
    files = sorted(out.iterdir())
    assert files[0].name == ".pagtoolkit"  # the folder's marker (pagenum.io.markers), then one file per PAG
    assert len(files) - 1 == len(records) > 0
    for rec in records:
        pag = pag_from_record(rec)
        path = out / pag_file_name(pag, rec["id"], "." + fmt)
        graph = nx.read_graphml(path) if fmt == "graphml" else nx.read_gml(path)
        b, p = rec["b"], rec["p"]
        # what networkx itself read: the cell, the id, the code, degrees 3 and 4, the edges of S/E/N/W
        assert (graph.graph["b"], graph.graph["p"], graph.graph["pagid"]) == (b, p, rec["id"])
        assert graph.graph["code"] == ",".join(map(str, rec["code"]))
        assert graph.number_of_edges() == (3 * b + 4 * p) // 2
        assert sorted(d for _, d in graph.degree()) == [3] * b + [4] * p
        functions = [rec["S"], rec["E"], rec["N"], rec["W"]]
        for _, _, e in graph.edges(data=True):
            for (v, s), (w, _) in (((e["u"], e["su"]), (e["v"], e["sv"])), ((e["v"], e["sv"]), (e["u"], e["su"]))):
                if v > b:
                    assert functions[s][v - b - 1] == w
                elif e["kind"] == "boundary":
                    assert w == (v % b + 1 if s == 0 else (v - 2) % b + 1)
        assert from_scalar_graph(graph, str(path)).code == tuple(rec["code"])
        assert read_graph_file(path).code == tuple(rec["code"])
    assert f"wrote {len(records)} PAGs" in capsys.readouterr().out


def test_scalar_graph_has_only_scalar_attributes():
    from pagenum.theory.lemma1 import lemma1

    graph = to_scalar_graph(lemma1(6), 1)
    values = list(graph.graph.values()) + [v for _, d in graph.nodes(data=True) for v in d.values()] + \
        [v for _, _, d in graph.edges(data=True) for v in d.values()]
    assert values and all(type(v) in (str, int) for v in values)


def test_planar_code_export(tmp_path, catalogs):
    for name, path in catalogs.items():
        out = tmp_path / f"{name}.plc"
        assert main(["-q", "export", str(path), "planar_code", "-o", str(out)]) == 0
        assert out.read_bytes().startswith(b">>planar_code<<")
        assert [pag.code for pag in read_planar_code(out)] == [tuple(r["code"]) for r in _records(path)]


def _layout_schema():
    return json.loads(resources.files("pagenum").joinpath("schemas", "layout.schema.json").read_text())


def test_layout_json_validates_and_is_deterministic(tmp_path, catalogs):
    path = catalogs["b6"]
    one, two = tmp_path / "1.json", tmp_path / "2.json"
    assert main(["-q", "export", str(path), "layout-json", "-o", str(one)]) == 0
    assert main(["-q", "export", str(path), "layout-json", "-o", str(two)]) == 0
    assert one.read_bytes() == two.read_bytes()
    doc = json.loads(one.read_text())
    validator = Draft7Validator(_layout_schema())
    assert not list(validator.iter_errors(doc))
    records = _records(path)
    assert [(o["p"], o["id"], o["code"]) for o in doc["pags"]] == [(r["p"], r["id"], r["code"]) for r in records]
    for obj, rec in zip(doc["pags"], records):
        pag = pag_from_record(rec)
        layout, xy = layout_positions(pag)
        assert np.allclose(obj["vertices"], xy, atol=1e-11, rtol=0)
        b = obj["b"]
        for c, (x, y) in enumerate(obj["boundary"]):  # corner c on the unit circle at 2 pi (c + 1/2) / b
            angle = 2 * math.pi * (c + 0.5) / b
            assert (x, y) == pytest.approx((math.cos(angle), math.sin(angle)))
        for k, seg in enumerate(obj["segments"], 1):
            assert (seg["from"], seg["to"], seg["patch"]) == ((k - 2) % b, (k - 1) % b, rec["I"][k - 1])
        for j, patch in enumerate(obj["patches"]):
            assert patch["patch"] == b + 1 + j
            assert patch["corners"] == [obj["vertices"][v] for v in patch["vertices"]]
            assert patch["vertices"] == list(layout.quads[j])
        assert all(len(repr(x).split(".")[-1]) <= 12 for pt in obj["vertices"] for x in pt)
    # the schema can say no
    bad = json.loads(one.read_text())
    bad["pags"][0]["patches"][0]["corners"].pop()
    assert list(validator.iter_errors(bad))


def test_selection_of_one_pag(tmp_path, catalogs):
    out = tmp_path / "one.json"
    assert main(["-q", "export", str(catalogs["b6"]), "layout-json", "-o", str(out), "--p", "5", "--id", "4"]) == 0
    (obj,) = json.loads(out.read_text())["pags"]
    assert (obj["p"], obj["id"]) == (5, 4)


def test_authors_xml_catalog(tmp_path, reference_catalogs):
    from pagenum.io.gismo_xml import read_gismo_catalog

    src = reference_catalogs / "Top4.xml"
    out = tmp_path / "top4.plc"
    assert main(["-q", "export", str(src), "planar_code", "-o", str(out)]) == 0
    catalog = read_gismo_catalog(src)
    rows = [pag for _, pags in sorted(catalog.items()) for pag in pags]
    assert [pag.code for pag in read_planar_code(out)] == [pag.code for pag in rows]
    folder = tmp_path / "g"
    assert main(["-q", "export", str(src), "gml", "-o", str(folder), "--p", "6", "--id", "2"]) == 0
    (path,) = (f for f in folder.iterdir() if f.name != ".pagtoolkit")
    assert path.name == "pag-4-6-000002.gml"
    assert read_graph_file(path) == catalog[(4, 6)][1]


def test_bad_format_is_an_argparse_error(tmp_path, catalogs):
    out = subprocess.run([sys.executable, "-m", "pagenum", "-q", "export", str(catalogs["b4"]), "pajek", "-o", "x"],
                         capture_output=True, text=True, cwd=tmp_path)
    assert out.returncode == 2 and "invalid choice: 'pajek'" in out.stderr and out.stderr.count("\n") == 1
    assert not list(tmp_path.iterdir())


def test_bad_input_is_one_line_and_leaves_nothing(tmp_path, catalogs, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)

    def run(*args):
        code = main(["-q", "export", *args])
        err = capsys.readouterr().err
        assert err.count("\n") == (1 if code else 0)
        return code, err

    src = str(catalogs["b4"])
    damaged = tmp_path / "damaged.jsonl"
    damaged.write_bytes(catalogs["b4"].read_bytes()[:-50])
    for fmt, target in (("graphml", "g"), ("planar_code", "x.plc"), ("layout-json", "x.json")):
        code, err = run(str(damaged), fmt, "-o", target)
        assert code == 2 and "truncated" in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["damaged.jsonl"]
    (tmp_path / "x.plc").write_bytes(b"keep")
    code, err = run(src, "planar_code", "-o", "x.plc")
    assert code == 2 and "not written by pagtoolkit" in err and (tmp_path / "x.plc").read_bytes() == b"keep"
    code, err = run(src, "planar_code", "-o", "x.plc", "--force")  # --force replaces only what the tools wrote
    assert code == 2 and "not written by pagtoolkit" in err and (tmp_path / "x.plc").read_bytes() == b"keep"
    (tmp_path / "x.plc").unlink()
    assert run(src, "planar_code", "-o", "x.plc")[0] == 0
    assert run(src, "planar_code", "-o", "x.plc", "--force")[0] == 0  # its own file (the sidecar's digest)
    assert (tmp_path / "x.plc").read_bytes().startswith(b">>planar_code<<")
    (tmp_path / "g").mkdir()
    (tmp_path / "g" / "mine.txt").write_text("keep")
    code, err = run(src, "gml", "-o", "g")
    assert code == 2 and "not empty" in err and (tmp_path / "g" / "mine.txt").exists()
    code, err = run(src, "gml", "-o", "g3", "--id", "1")
    assert code == 2 and "say which with --p" in err
    code, err = run(src, "gml", "-o", "g3", "--p", "9")
    assert code == 2 and "no cell p = 9" in err
    code, err = run(src, "gml", "-o", "g3", "--p", "7", "--id", "19")
    assert code == 2 and "no PAG with id 19" in err
    code, err = run(src, "gml", "-o", src)
    assert code == 2 and "is a file" in err
    assert sorted(p.name for p in tmp_path.iterdir()) == [".x.plc.pagtoolkit", "damaged.jsonl", "g", "x.plc"]


def test_damaged_graph_files_are_refused(tmp_path, catalogs):
    folder = tmp_path / "g"
    assert main(["-q", "export", str(catalogs["b4"]), "graphml", "-o", str(folder), "--p", "7", "--id", "1"]) == 0
    (path,) = (f for f in folder.iterdir() if f.name != ".pagtoolkit")
    text = path.read_text()
    cut = tmp_path / "cut.graphml"
    cut.write_text(text[: len(text) // 2])
    with pytest.raises(InvalidPAGError, match="not a readable graphml file") as info:
        read_graph_file(cut)
    assert "\n" not in str(info.value)
    graph = nx.read_graphml(path, force_multigraph=True)
    graph.graph["code"] = "0,1,2"
    with pytest.raises(InvalidPAGError, match="code attribute does not match"):
        from_scalar_graph(graph)
    graph = nx.read_graphml(path, force_multigraph=True)
    u, v, k = next(iter(graph.edges(keys=True)))
    graph.remove_edge(u, v, k)
    with pytest.raises(InvalidPAGError, match="darts"):
        from_scalar_graph(graph)
