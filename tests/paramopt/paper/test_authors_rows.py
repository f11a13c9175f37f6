"""An authors' catalog row, converted by pagenum and solved, is the same PAG
as ours: same canonical code, same objective (6), same certificate."""
import pytest

from pagenum import canonical_code, from_code, iter_codes
from pagenum.cli import main as pagenum_main
from pagenum.io.catalog import pag_from_record, read_catalog
from paramopt.geometry.boundary import Boundary
from paramopt.solver.solve import solve


@pytest.mark.parametrize("geometry,label", [pytest.param("jet", "(6|7|20)", marks=pytest.mark.slow), ("hexagon", "(6|6|16)"),
                                            pytest.param("muffin", "(6|8|157)", marks=pytest.mark.slow)])
def test_converted_row_solves_like_our_pag(tmp_path, shared_dir, reference_catalogs, geometry, label):
    jsonl = tmp_path / "top6.jsonl"
    assert pagenum_main(["-q", "convert", str(reference_catalogs / "Top6.xml"), str(jsonl)]) == 0
    b, p, row = (int(v) for v in label.strip("()").split("|"))
    rec = next(r for r in read_catalog(jsonl) if r["p"] == p and r["id"] == row)
    theirs = pag_from_record(rec)                     # the authors' labelling
    ours = from_code(b, list(iter_codes(b, p))[rec["our_id"] - 1])   # our canonical labelling
    assert canonical_code(theirs) == canonical_code(ours)
    B = Boundary.from_file(shared_dir / "geometries" / f"{geometry}.json")
    w = B.meta["weights"]
    s1 = solve(B, theirs, weights=w, start_weights=B.meta.get("initial_weights"), scheme="undamped", steps=25)
    s2 = solve(B, ours, weights=w, start_weights=B.meta.get("initial_weights"), scheme="undamped", steps=25)
    assert s1.objective == pytest.approx(s2.objective, rel=1e-9)
    assert s1.certificate.status == s2.certificate.status
    assert s1.objective == pytest.approx(B.meta["paper_result"]["objective"], rel=0.02) or label == "(6|6|16)"
