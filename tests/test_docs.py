"""The examples of the documentation (docs/**/*.md and README.md) are real: every ``pycon`` block passes as a
doctest, every ``python`` block runs, and every command line of a ``bash`` block parses with the command-line
parser of its program (a renamed option or command fails here). The README's commands also run as a script.

A fenced block may be preceded by a marker line ``<!-- docs-test: FLAGS -->`` with FLAGS separated by ``;``:
``slow`` (only in the slow set), ``needs-shared`` (skipped without ../shared), ``skip REASON``,
``setup: COMMAND`` (a paramopt or pagenum command run first, in the same folder) or ``shared: PATH`` (a file of
../shared copied into the folder first). Every ``bash`` block says whether it runs: ``run`` (executed as a script
in an empty folder, in the slow set; the minutes-long commands of :data:`LONG` left out) or ``parse-only: WHY``.
"""
import doctest
import json
import os
import pathlib
import re
import shlex
import subprocess
import sys
import tomllib

import pytest

from tests.helpers import run_main

ROOT = pathlib.Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"
GENERATED = ("proofs", "reference/api", "_build")  # written by docs/conf.py on every build
FENCE = re.compile(r"^```(\w+)[^\n]*\n(.*?)^```\s*$", re.DOTALL | re.MULTILINE)
MARKER = re.compile(r"<!--\s*docs-test:\s*(.*?)\s*-->\s*$")
LONG = {("pagenum", "table")}  # shown in the README's commands, minutes long: parsed, not run


def pages():
    found = [ROOT / "README.md"]
    for path in sorted(DOCS.rglob("*.md")):
        rel = path.relative_to(DOCS).as_posix()
        if not rel.startswith(GENERATED):
            found.append(path)
    return found


def blocks(lang):
    """(id, code, flags, path, line) of every fenced block of the language."""
    out = []
    for path in pages():
        text = path.read_text(encoding="utf-8")
        for m in FENCE.finditer(text):
            if m.group(1) != lang:
                continue
            line = text.count("\n", 0, m.start()) + 1
            before = text[:m.start()].rstrip("\n").rsplit("\n", 1)[-1]
            marker = MARKER.search(before)
            flags = [f.strip() for f in marker.group(1).split(";")] if marker else []
            out.append((f"{path.relative_to(ROOT)}:{line}", m.group(2), flags, path, line))
    return out


def params(lang):
    result = []
    for ident, code, flags, path, line in blocks(lang):
        marks = [pytest.mark.slow] if "slow" in flags else []
        result.append(pytest.param(code, flags, path, line, id=ident, marks=marks))
    return result


def prepare(flags, tmp_path, monkeypatch):
    """Skip or set up as the block's marker says; run the block in an empty folder."""
    from pagenum.shared import shared_dir

    for flag in flags:
        if flag.startswith("skip"):
            pytest.skip(flag[4:].strip() or "marked skip in the docs")
        if flag == "needs-shared" and shared_dir() is None:
            pytest.skip("needs ../shared (or $PAG_SHARED)")
    monkeypatch.chdir(tmp_path)
    for flag in flags:
        if flag.startswith("shared:"):
            source = shared_dir() / flag[len("shared:"):].strip()
            (tmp_path / source.name).write_bytes(source.read_bytes())
    for flag in flags:
        if flag.startswith("setup:"):
            argv = shlex.split(flag[len("setup:"):])
            code, _out, err = run_main(main_of(argv[0]), ["-q", *argv[1:]])
            assert code == 0, f"setup {argv}: {err}"


def main_of(program):
    if program == "pagenum":
        from pagenum.cli import main
    elif program == "paramopt":
        from paramopt.cli import main
    else:
        raise AssertionError(f"setup: {program} is neither pagenum nor paramopt")
    return main


@pytest.mark.parametrize("code, flags, path, line", params("pycon"))
def test_pycon_block_passes_as_doctest(code, flags, path, line, tmp_path, monkeypatch):
    prepare(flags, tmp_path, monkeypatch)
    test = doctest.DocTestParser().get_doctest(code, {"__name__": "__docs__"}, path.name, str(path), line)
    report = []
    runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    result = runner.run(test, out=report.append)
    assert result.attempted and not result.failed, "".join(report)


@pytest.mark.parametrize("code, flags, path, line", params("python"))
def test_python_block_runs(code, flags, path, line, tmp_path, monkeypatch):
    prepare(flags, tmp_path, monkeypatch)
    exec(compile(code, f"{path}:{line}", "exec"), {"__name__": "__main__"})  # noqa: S102  (the docs' own code; an exception fails)


# --- command lines -------------------------------------------------------------------------------------------

def command_lines(code):
    """The command lines of a bash block: continuations joined, heredoc bodies left out."""
    lines, heredoc, pending = [], None, ""
    for raw in code.splitlines():
        if heredoc is not None:
            if raw.strip() == heredoc:
                heredoc = None
            continue
        if raw.rstrip().endswith("\\"):
            pending += raw.rstrip()[:-1] + " "
            continue
        line, pending = pending + raw, ""
        m = re.search(r"<<-?\s*'?\"?(\w+)", line)
        if m:
            heredoc = m.group(1)
        if line.strip():
            lines.append(line)
    return lines


def commands(line):
    """The simple commands of one line, as argument lists (redirections and env assignments removed)."""
    lex = shlex.shlex(line, posix=True, punctuation_chars=";&|<>")
    lex.whitespace_split = True
    lex.commenters = "#"
    out, cmd, skip_next = [], [], False
    for tok in lex:
        if skip_next:
            skip_next = False
        elif tok in ("&&", "||", ";", "|", "&"):
            out.append(cmd)
            cmd = []
        elif tok in (">", ">>", "<", "2>", "<<", "<<-"):
            skip_next = True
        elif not cmd and re.fullmatch(r"[A-Za-z_]\w*=\S*", tok):
            continue
        else:
            cmd.append(tok)
    out.append(cmd)
    return [c for c in out if c]


def pyproject():
    return tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))


def check_pip(args):
    extras = pyproject()["project"]["optional-dependencies"]
    for arg in args:
        m = re.fullmatch(r"\.\[([\w,]+)\]", arg)
        if m:
            unknown = set(m.group(1).split(",")) - set(extras)
            assert not unknown, f"pip install {arg}: no extra {unknown} in pyproject.toml"


def check_pytest(args):
    markers = {m.split(":")[0] for m in pyproject()["tool"]["pytest"]["ini_options"]["markers"]}
    if "-m" in args:
        words = set(re.findall(r"\w+", args[args.index("-m") + 1])) - {"not", "and", "or"}
        assert words <= markers, f"pytest -m: unknown markers {words - markers}"
    for arg in args:
        if arg.startswith("tests"):
            assert (ROOT / arg.split("::")[0]).exists(), f"pytest {arg}: no such test file"


def check_sphinx(args):
    assert "-b" in args and args[args.index("-b") + 1] == "html"
    rest = [a for a in args if not a.startswith("-") and a != "html"]
    assert rest and (ROOT / rest[0] / "conf.py").is_file(), f"sphinx: {rest[:1]} is not the docs folder"


def check_cli(program, argv):
    if program == "pagenum":
        from pagenum.cli import build_parser
    else:
        from paramopt.cli import build_parser
    try:
        build_parser().parse_args(argv)
    except SystemExit as exc:
        raise AssertionError(f"{program} {shlex.join(argv)}: the parser refuses it (exit {exc.code})") from None


OTHER = {"cat", "printf", "dask", "cd", "ls"}  # shell and dask commands shown as they are


def check_command(cmd):
    program, args = pathlib.PurePosixPath(cmd[0]).name, cmd[1:]
    if program in ("python", "python3") and args[:1] == ["-m"]:
        program, args = args[1], args[2:]
    if program in ("pagenum", "paramopt"):
        check_cli(program, args)
    elif program == "pip":
        check_pip(args)
    elif program == "pytest":
        check_pytest(args)
    elif program == "sphinx":
        check_sphinx(args)
    elif program == "venv":
        assert args, "python -m venv needs a folder"
    else:
        assert program in OTHER, f"{shlex.join(cmd)}: a command the docs test does not know"


def bash_params():
    out = []
    for ident, code, flags, path, line in blocks("bash"):
        out.append(pytest.param(code, id=ident))
    return out


@pytest.mark.parametrize("code", bash_params())
def test_shell_commands_are_real(code):
    lines = command_lines(code)
    assert lines
    for line in lines:
        for cmd in commands(line):
            check_command(cmd)


def test_every_shell_block_runs_or_says_why():
    """No example goes untried by accident: a bash block is run by the test below or says why it is only parsed."""
    silent = [ident for ident, _code, flags, _path, _line in blocks("bash")
              if "run" not in flags and not any(f.startswith("parse-only:") and f[11:].strip() for f in flags)]
    assert not silent, f"mark these with <!-- docs-test: run --> or <!-- docs-test: parse-only: WHY -->: {silent}"


def runnable_shell_params():
    return [pytest.param(code, flags, id=ident, marks=[pytest.mark.slow])
            for ident, code, flags, _path, _line in blocks("bash") if "run" in flags]


def run_script(code, folder):
    """The block's command lines (those of :data:`LONG` left out) as one bash script in ``folder``, with this
    interpreter's commands first on the PATH; ``(returncode, stdout, stderr)``."""
    kept = [line for line in command_lines(code) if not any(tuple(cmd[:2]) in LONG for cmd in commands(line))]
    env = dict(os.environ, PATH=f"{pathlib.Path(sys.executable).parent}{os.pathsep}{os.environ.get('PATH', '')}")
    run = subprocess.run(["bash", "-e", "-o", "pipefail", "-c", "\n".join(kept)], cwd=folder, env=env, check=False,
                         capture_output=True, text=True, timeout=900)
    return run.returncode, run.stdout, run.stderr


@pytest.mark.parametrize("code, flags", runnable_shell_params())
def test_shell_block_runs(code, flags, tmp_path, monkeypatch):
    prepare(flags, tmp_path, monkeypatch)
    returncode, _out, err = run_script(code, tmp_path)
    assert returncode == 0, err[-3000:]
    assert "Traceback" not in err


def test_the_shell_parser_sees_every_command():
    """The helpers above find the commands of a line (a check of the check)."""
    assert commands("a=1 pagenum count 8 6 --json > x.txt && paramopt check L.csv  # comment") == [
        ["pagenum", "count", "8", "6", "--json"], ["paramopt", "check", "L.csv"]]
    assert command_lines("cat > f <<'X'\n<svg>\nX\npagenum verify \\\n  f\n") == ["cat > f <<'X'", "pagenum verify    f"]
    with pytest.raises(AssertionError, match="refuses"):
        check_command(["pagenum", "count", "8", "6", "--no-such-option"])
    with pytest.raises(AssertionError, match="does not know"):
        check_command(["rm", "-rf", "tables"])


# --- the README --------------------------------------------------------------------------------------------

README = ROOT / "README.md"


def readme_bash_blocks():
    return [code for _, code, _, path, _ in blocks("bash") if path == README]


def test_readme_is_a_short_start():
    text = README.read_text(encoding="utf-8")
    assert len(text.splitlines()) <= 250
    first = readme_bash_blocks()[0].strip().splitlines()
    assert len(first) == 2 and "pagenum table" in first[0]
    assert first[1] == '.venv/bin/python -m pytest -q -m "not slow"'
    assert not re.search(r"\bissues? \d+", text, re.IGNORECASE), "no issue numbers in the README"
    for target in re.findall(r"\]\(([^)#]+)", text):
        if not target.startswith("http"):
            assert (ROOT / target).exists(), f"README links to a missing file {target}"


def test_ci_runs_exactly_the_readme_test_command():
    """.ci/run installs from scratch and runs the README's test command as it is written (then the slow set)."""
    command = readme_bash_blocks()[0].strip().splitlines()[1]
    ci = (ROOT / ".ci" / "run").read_text(encoding="utf-8").splitlines()
    assert command in ci, f".ci/run does not run the README's test command {command!r}"
    assert "-m slow" in "\n".join(ci[ci.index(command):]) and "pip install" in "\n".join(ci[:ci.index(command)])


@pytest.mark.slow
def test_readme_commands_run(tmp_path):
    """The five commands, as a shell script in an empty folder (the minutes-long `pagenum table` left out)."""
    code = readme_bash_blocks()[1]
    assert len(command_lines(code)) >= 6
    returncode, out, err = run_script(code, tmp_path)
    assert returncode == 0, err[-3000:]
    assert "\n84\n" in f"\n{out}"
    assert (tmp_path / "out" / "L" / "result.json").is_file() and (tmp_path / "c86.jsonl").is_file()
    assert "(6|2|1)" in out and "certified-regular" in out


# --- the L-shape of "Your own domain" (what it promises: certified, and G+Smo opens the file) ----------------

OWN_DOMAIN = DOCS / "guide" / "own-domain.md"


def test_l_shape_script(tmp_path, monkeypatch, capsys):
    pytest.importorskip("pygismo")
    (code,) = [code for _, code, _, path, _ in blocks("python") if path == OWN_DOMAIN and "L = polygon(" in code]
    assert len(code.strip().splitlines()) <= 10
    monkeypatch.chdir(tmp_path)
    exec(compile(code, str(OWN_DOMAIN), "exec"), {"__name__": "__main__"})  # noqa: S102  (the docs' own code)
    out = capsys.readouterr().out.split()
    assert "certified-regular" in out and (tmp_path / "L.xml").is_file()
    assert int(out[-1]) == int(re.match(r"\(6\|(\d+)\|", out[0]).group(1))  # pygismo sees every patch


@pytest.mark.slow
def test_l_shape_svg_through_the_cli(tmp_path):
    gs = pytest.importorskip("pygismo")
    from paramopt.cli import main

    svg = re.search(r"cat > L.svg <<'SVG'\n(.*?)SVG\n", OWN_DOMAIN.read_text(encoding="utf-8"), re.DOTALL).group(1)
    (tmp_path / "L.svg").write_text(svg)
    code, _out, err = run_main(main, ["-q", "solve", str(tmp_path / "L.svg"), "--p-max", "4",
                                     "-o", str(tmp_path / "L-out")])
    assert code == 0, err
    res = json.loads((tmp_path / "L-out" / "result.json").read_text())
    assert res["best"]["regularity"]["certified_regular"] and res["spline_space"]["degree"] == 2
    mp = gs.core.gsMultiPatch()
    assert gs.io.gsFileData(str(tmp_path / "L-out" / "multipatch.xml")).getAnyFirst(mp)
    assert mp.nPatches() == res["best"]["p"]


# --- names ---------------------------------------------------------------------------------------------------

NAME = re.compile(r"\b((?:pagenum|paramopt)(?:\.[A-Za-z_]\w*)+)")


def resolves(dotted, old_names=False):
    """Import the longest module prefix of the dotted name, then look the rest up as attributes; a name
    that is only an old spelling (a DeprecationWarning) resolves only with ``old_names``."""
    import importlib
    import warnings

    parts = dotted.split(".")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", DeprecationWarning)
        for k in range(len(parts), 0, -1):
            try:
                obj = importlib.import_module(".".join(parts[:k]))
            except ImportError:
                continue
            moved = obj.__name__ != ".".join(parts[:k])  # an old path that is now the new module (warned once)
            for attr in parts[k:]:
                if not hasattr(obj, attr):
                    return False
                obj = getattr(obj, attr)
            return old_names or not (moved or any(issubclass(w.category, DeprecationWarning) for w in caught))
    return False


def test_every_module_and_name_the_docs_mention_exists():
    """`pagenum.generators.canonical_growth.count_filling` and the like: a renamed module or function fails here, so the
    guide cannot keep an old name (file names such as `paramopt/schemas/...` are paths, not names)."""
    missing = set()
    for path in pages():
        prose = FENCE.sub("", path.read_text(encoding="utf-8"))  # the fenced blocks are run or parsed above
        for code in re.findall(r"`([^`]+)`", prose):
            for dotted in NAME.findall(code):
                if dotted.endswith((".py", ".md", ".json")) or "/" in code.split(dotted)[0][-1:]:
                    continue
                if not resolves(dotted, old_names=path.name == "deprecations.md"):
                    missing.add(f"{path.relative_to(ROOT)}: {dotted}")
    assert not missing, "\n".join(sorted(missing))
