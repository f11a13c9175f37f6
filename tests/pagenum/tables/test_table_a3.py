"""Table A.3 generation: the numbers in the table agree with each other and
with independent sources (T, the paper's text, the authors' rows)."""
import pytest

from pagenum.tables.table_a3 import compute, to_csv, to_markdown
from pagenum.generators.tree_gluing import count_tree


@pytest.mark.slow
def test_table_small_range(reference_catalogs):
    rows, recs = compute(range(2, 7, 2), range(1, 8), t_limit=500)
    assert len(rows) == 3 * 7
    for r in rows:
        if r["confirmed_by_T"]:
            assert r["confirmed_by_T"] == "yes"
            assert r["ours"] == count_tree(r["b"], r["p"])
        assert r["i"] == r["p"] - r["b"] // 2 + 1
        assert r["paper"] != ""  # read from the paper's text
        # the authors' rows are what the paper printed, and they add up
        assert r["authors_rows"] == r["paper"]
        assert r["authors_distinct"] + r["authors_duplicates"] == r["authors_rows"]
        assert r["authors_distinct"] + r["authors_missing"] == r["ours"]
    by = {(r["b"], r["p"]): r for r in rows}
    assert (by[(2, 6)]["ours"], by[(2, 6)]["paper"]) == (1, 5)  # the fact, computed independently
    text = to_markdown(rows, recs, "pagenum table (test)")
    assert "Duplicated pair" in text and "Missing PAG" in text and "I = [" in text
    assert to_csv(rows).splitlines()[0].startswith("b,p,i,ours,confirmed_by_T,paper")
