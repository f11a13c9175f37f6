"""Generator G's search counts (``SearchStats``, ``--stats``): branches entered and dead.

Independent oracle: the branches on the path of some PAG, read off the codes of
generator T (the paper's method) alone: a code fixes G's decisions (the partner
of each open dart in position order, up to the one that places the last patch),
and every non-empty prefix of them is a live branch.  So ``entered - dead`` must
be the number of distinct prefixes, whatever the oracle; a weaker oracle enters
more dead branches and no other live one."""
import pytest

from pagenum.cli import main
from pagenum.generators.canonical_growth import CanonicalGrowth, iter_codes, search_stats
from pagenum.generators.feasibility import BoundedOracle, mask_bits
from pagenum.generators.growth_rules import FullRules
from pagenum.generators.parallel_listing import iter_codes_sharded
from pagenum.generators.search_stats import SearchStats
from pagenum.generators.tree_gluing import iter_codes_tree
from pagenum.model.corner_pattern import CornerPattern

PATTERN = "NCCNCNCC"


def decisions(b, p, code):
    """G's decisions to reach ``code``, from the code alone (``proofs/generator_g.md``):
    at the smallest open position the partner's value; a value ``b + 4 * placed`` is a
    new patch; once the last patch is placed the regions close without a branch."""
    glued, placed, path = {0}, 1, []
    for pos in range(1, 4 * p):
        if placed == p:
            break
        if pos in glued:
            continue
        v = code[pos]
        path.append(v)
        if v >= b:
            glued.add(v - b)
        if v == b + 4 * placed:
            placed += 1
    return tuple(path)


def live_branches(b, p, codes):
    return len({path[:k] for path in (decisions(b, p, c) for c in codes) for k in range(1, len(path) + 1)})


CELLS = [(2, 4), (2, 6), (4, 6), (6, 6), (8, 6), (10, 6)]  # (2, 4) is empty: every branch is dead


@pytest.mark.parametrize("b,p", CELLS)
def test_live_branches_are_those_on_the_path_of_a_pag(b, p):
    st = search_stats(b, p)
    codes = list(iter_codes_tree(b, p))
    assert st["codes"] == len(codes)
    assert st["entered"] - st["dead"] == live_branches(b, p, codes)
    assert 0 <= st["dead"] <= st["entered"] and (st["dead"] < st["entered"]) == bool(codes)


@pytest.mark.parametrize("p", [5, 6])
def test_live_branches_under_a_pattern(p):
    pattern = CornerPattern.parse(PATTERN)
    valid = [c for c in iter_codes_tree(8, p) if pattern.admits_code(c)]
    st = search_stats(8, p, pattern)
    assert st["codes"] == len(valid)
    assert st["entered"] - st["dead"] == live_branches(8, p, valid)


@pytest.mark.parametrize("b,p", [(6, 6), (8, 7)])
def test_a_weaker_oracle_enters_more_dead_branches_and_the_same_live_ones(b, p):
    """``exact = 0``: the filling polynomial is not read, only the Euler bound decides."""
    weak = search_stats(b, p, rules=FullRules(b, BoundedOracle(b, mask_bits(p), 0)))
    usual = search_stats(b, p)
    assert weak["codes"] == usual["codes"]
    assert weak["dead"] > usual["dead"]
    assert weak["entered"] - weak["dead"] == usual["entered"] - usual["dead"]
    weak_codes = CanonicalGrowth(b, p, FullRules(b, BoundedOracle(b, mask_bits(p), 0))).run()
    assert weak_codes == list(iter_codes(b, p))


@pytest.mark.parametrize("pattern,ranked", [(None, False), (PATTERN, False), (PATTERN, True)])
def test_the_counts_do_not_depend_on_the_split(pattern, ranked):
    """One unsplit search, the streamed one (shards 4 deep) and 2 workers at two depths agree."""
    whole = search_stats(8, 7, pattern, ranked)
    for workers, depth in [(1, None), (2, 3), (2, 6)]:
        stats = SearchStats()
        codes = list(iter_codes_sharded(8, 7, workers, depth=depth, pattern=pattern, ranked=ranked, stats=stats))
        assert (stats.entered, stats.dead, stats.codes) == (whole["entered"], whole["dead"], whole["codes"])
        assert stats.codes == len(codes)


def test_stats_leave_the_listing_unchanged():
    stats = SearchStats()
    assert list(iter_codes(8, 7, stats=stats)) == list(iter_codes(8, 7))
    assert stats.entered > 0 and stats.codes == len(list(iter_codes_tree(8, 7)))


def _run(argv, capsys):
    code = main(argv)
    got = capsys.readouterr()
    return code, got.out, got.err


def test_cli_stats_line_and_unchanged_output(tmp_path, capsys):
    plain = _run(["-q", "count", "8", "7", "--method", "G"], capsys)
    counted = _run(["-q", "count", "8", "7", "--method", "G", "--stats", "--workers", "2"], capsys)
    assert counted[:2] == plain[:2] == (0, plain[1])
    st = search_stats(8, 7)
    line = counted[2].strip().splitlines()[-1]
    assert f"{st['entered']:,} branches entered, {st['dead']:,} dead" in line and f"{st['codes']:,} PAGs" in line
    share = f"({100 * st['dead'] / st['entered']:.1f} %)"
    assert share in line and line.endswith(" s")
    a, b = tmp_path / "a.jsonl", tmp_path / "b.jsonl"
    for extra in ([], ["--pattern", PATTERN]):
        assert _run(["-q", "catalog", "8", "7", "--p-min", "5", "-o", str(a), "--force"] + extra, capsys)[0] == 0
        code, out, err = _run(["-q", "catalog", "8", "7", "--p-min", "5", "-o", str(b), "--force", "--stats"]
                              + extra, capsys)
        assert code == 0 and a.read_bytes() == b.read_bytes() and "branches entered" in err
        want = sum(search_stats(8, q, extra[1] if extra else None, bool(extra))["dead"] for q in (5, 6, 7))
        assert f", {want:,} dead" in err
    code, out, err = _run(["-q", "count", "8", "7", "--pattern", PATTERN, "--method", "G", "--stats"], capsys)
    assert code == 0 and "under NCCNCNCC" in err


def test_cli_stats_needs_generator_g(capsys):
    for method in ("formula", "T"):
        code, out, err = _run(["-q", "count", "8", "7", "--method", method, "--stats"], capsys)
        assert code == 2 and out == "" and "--method G" in err and len(err.strip().splitlines()) == 1


@pytest.mark.parametrize("b,p,small", [(6, 6, 0), (8, 7, 0), (8, 7, 4), (8, 7, None), (12, 8, None)])
def test_the_masks_are_sound_and_hopeless_regions_have_none(b, p, small):
    """Every region shape G met: its mask holds every q with a completion (the filling
    polynomial to q = p - 1, exact, computed here beyond the oracle's EXACT), and a
    region of spokes only, or with two boundary edges in a gap, has mask 0 and no completion;
    with ``small``, a region of at most that many open darts has exactly the bits q <= p - 1
    of its completions; ``None``: G's default layers (``rules_for``), where moreover a region
    of at most ``MID`` open darts has exactly the bits q <= ``MID_DEPTH`` and one of more than
    ``LARGE`` the bits q <= ``BEYOND``.  Every region met has the shape of its darts and gaps."""
    from pagenum.generators.canonical_growth import rules_for
    from pagenum.generators.feasibility import BEYOND, LARGE, MID, MID_DEPTH, SMALL, hopeless
    from pagenum.generators.filling import filling_polynomial
    from pagenum.generators.growth_rules import region_table
    from pagenum.generators.regions import patch_classes

    if small is None:
        rules, small, layers = rules_for(b, p), SMALL, True
    else:
        rules, layers = FullRules(b, BoundedOracle(b, mask_bits(p), small=small, depth=p - 1)), False
    list(CanonicalGrowth(b, p, rules).run())
    regions = list(region_table(rules.oracle.key).items())
    assert len(regions) > 100
    for (items, sh), reg in regions:
        assert sh is reg.shape and reg.mask == sh.mask and patch_classes(items, b)[0] == sh.key[0]
    seen = hopeless_seen = large_seen = 0
    for sh in list(rules.book.shapes.values()):
        labels, capped, _ = sh.key
        if layers and len(labels) > LARGE:
            exact = filling_polynomial(labels, capped, BEYOND)
            assert all(bool(sh.mask >> q & 1) == bool(c) for q, c in enumerate(exact))
            large_seen += 1
        if len(labels) > 8:
            continue
        exact = filling_polynomial(labels, capped, p - 1)
        assert all(sh.mask >> q & 1 for q, c in enumerate(exact) if c)
        upto = p - 1 if len(labels) <= small else MID_DEPTH if layers and len(labels) <= MID else -1
        assert all(bool(sh.mask >> q & 1) == bool(c) for q, c in enumerate(exact[:upto + 1]))
        if hopeless(labels, capped):
            hopeless_seen += 1
            assert sh.mask == 0 and not any(exact)
        seen += 1
    assert seen > 50 and hopeless_seen > 0 and (large_seen > 20 or not layers)


@pytest.mark.parametrize("b,p", [(6, 6), (8, 7), pytest.param(10, 7, marks=pytest.mark.slow),
                                 pytest.param(10, 8, marks=pytest.mark.slow)])
def test_no_dead_branch_on_these_full_cells(b, p):
    """Measured, not proven: with its default layers G enters no dead branch on these cells (nor on
    (12, 9), (14, 10), (16, 10): ``bench/cold_listing.py``): every branch entered is on the path of
    one of generator T's codes (the independent count of live branches).  Each layer counts: without the regions of
    at most ``MID`` open darts exact to ``MID_DEPTH``, or with the regions past ``LARGE`` left to the
    Euler bound (``BEYOND = -1``), it enters dead ones on each of these cells, and more with neither
    (the oracle before them).  A regression check of the oracle's sharpness."""
    from pagenum.generators.feasibility import BEYOND, EXACT, LARGE, MID, MID_DEPTH, SMALL

    def dead(mid=MID, beyond=BEYOND):
        oracle = BoundedOracle(b, mask_bits(p), EXACT, small=SMALL, depth=p - 1, large=LARGE, mid=mid,
                               mid_depth=MID_DEPTH, beyond=beyond)
        return search_stats(b, p, rules=FullRules(b, oracle))["dead"]

    st = search_stats(b, p)
    assert st["dead"] == 0 == dead() and st["entered"] == live_branches(b, p, iter_codes_tree(b, p))
    assert dead(0, -1) > max(dead(0), dead(beyond=-1)) and dead(0) > 0 and dead(beyond=-1) > 0
