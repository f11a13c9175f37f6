"""The commands count, random and the tables through pagenum's command line: exit codes and output."""
import pytest

from pagenum.cli import main
from tests.helpers import run_main


def run(argv, capsys=None):
    return run_main(main, argv)


@pytest.mark.parametrize("method", ["formula", "G", "T"])
def test_count_methods_agree(method, capsys):
    code, out, _ = run(["-q", "count", "8", "6", "--method", method], capsys)
    assert code == 0 and out.splitlines()[-1] == "84"


def test_count_formula_beyond_any_listing(capsys):
    code, out, _ = run(["count", "40", "30"], capsys)
    assert code == 0 and out.splitlines()[-1] == "12497285939503429869420"
    code, _, err = run(["count", "40", "30", "--method", "G"], capsys)
    assert code == 2 and "too large to list" in err


@pytest.mark.parametrize("argv", [["count", "7", "3"], ["count", "4", "0"], ["random", "5", "2"],
                                  ["random", "4", "2"], ["random", "8", "6", "--count", "0"],
                                  ["counts", "--b-max", "1"], ["symmetry", "--p-max", "x"]])
def test_bad_input_exits_2(argv, capsys):
    code, _, err = run(argv, capsys)
    assert code == 2 and err.startswith("pagenum") and "error:" in err and len(err.strip().splitlines()) == 1


def test_random_is_reproducible_and_in_the_cell(capsys):
    code, out1, _ = run(["random", "8", "6", "--seed", "3", "--count", "2"], capsys)
    _, out2, _ = run(["random", "8", "6", "--seed", "3", "--count", "2"], capsys)
    assert code == 0 and out1 == out2 and out1.count("PAG b=8 p=6") == 2
    _, out3, _ = run(["random", "8", "6", "--seed", "4", "--count", "2"], capsys)
    assert out3 != out1


def test_random_on_a_huge_cell_announces_its_time_first(monkeypatch, capsys):
    """The sampler's tables cost what the counting formula costs: above the limit, the estimate and --yes;
    nothing is computed before the refusal (the tables would take minutes), and an absurd --count is refused."""
    import time

    from pagenum.cli.listing import FORMULA_LIMIT
    from pagenum.theory.counting import estimated_seconds

    assert estimated_seconds(400, 240) > FORMULA_LIMIT
    t0 = time.perf_counter()
    code, _, err = run(["random", "400", "240"], capsys)
    assert code == 2 and "add --yes" in err and "about" in err and len(err.strip().splitlines()) == 1
    assert time.perf_counter() - t0 < 5
    code, _, err = run(["random", "8", "6", "--count", "99999999999999999999"], capsys)
    assert code == 2 and "1..1000000" in err


def test_table_commands_write_files(tmp_path, capsys):
    code, out, _ = run(["counts", "--b-max", "10", "--p-max", "6", "--out-dir", str(tmp_path)], capsys)
    assert code == 0 and (tmp_path / "counts_large.md").is_file() and "wrote" in out
    code, _, _ = run(["-q", "symmetry", "--b-max", "6", "--p-max", "5", "--out-dir", str(tmp_path)], capsys)
    assert code == 0 and (tmp_path / "table_a3_symmetry.csv").is_file()


def test_table_commands_refuse_a_foreign_file(tmp_path, capsys):
    (tmp_path / "counts_large.md").write_text("my notes\n")
    code, _, err = run(["counts", "--b-max", "6", "--p-max", "4", "--out-dir", str(tmp_path)], capsys)
    assert code == 2 and "--force" in err and (tmp_path / "counts_large.md").read_text() == "my notes\n"
    assert not (tmp_path / "counts_large.csv").exists()
