"""The layout rules of the code base, checked on the source: pagenum never imports
paramopt; no import circles (imports inside functions included); no private name
imported from another module; no module over 400 lines; the oracles and the
reference are not used by the production code."""
import ast
import pathlib
import re
import sys

import networkx as nx
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[1]
PACKAGES = ("pagenum", "paramopt")


def modules():
    out = {}
    for pkg in PACKAGES:
        for path in (ROOT / pkg).rglob("*.py"):
            rel = path.relative_to(ROOT).with_suffix("")
            parts = list(rel.parts)
            if parts[-1] == "__init__":
                parts = parts[:-1]
            out[".".join(parts)] = path
    return out


MODULES = modules()


def imports(name, path):
    """``(imported module, imported names, line)`` of every import in a module."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for a in node.names:
                yield a.name, [], node.lineno
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                up = package.split(".")
                up = up[:len(up) - node.level + 1]
                base = ".".join(up + ([base] if base else []))
            names = [a.name for a in node.names]
            # "from pkg import submodule" imports the submodule
            subs = [f"{base}.{n}" for n in names if f"{base}.{n}" in MODULES]
            yield base, [n for n in names if f"{base}.{n}" not in MODULES], node.lineno
            for s in subs:
                yield s, [], node.lineno


def graph():
    g = nx.DiGraph()
    for name, path in MODULES.items():
        g.add_node(name)
        for target, _, _ in imports(name, path):
            while target and target not in MODULES:
                target = target.rpartition(".")[0]
            if target and target != name and not name.startswith(target + "."):
                g.add_edge(name, target)
    return g


def test_pagenum_never_imports_paramopt():
    bad = [(m, t) for m, t in graph().edges if m.startswith("pagenum") and t.startswith("paramopt")]
    assert not bad


def test_no_import_circles():
    g = graph()
    # a package's __init__ importing its own submodules is how a package exposes its API: leave those out
    g.remove_edges_from([(m, t) for m, t in list(g.edges) if t.startswith(m + ".")])
    cycles = list(nx.simple_cycles(g))
    assert not cycles, cycles[:5]


def test_no_private_name_imported_from_another_module():
    bad = []
    for name, path in MODULES.items():
        for target, names, line in imports(name, path):
            if target.split(".")[0] in PACKAGES:
                bad += [f"{path.relative_to(ROOT)}:{line} imports {n} from {target}" for n in names
                        if n.startswith("_") and n != "__future__"]
    assert not bad


@pytest.mark.parametrize("name", sorted(MODULES))
def test_module_size(name):
    assert len(MODULES[name].read_text(encoding="utf-8").splitlines()) <= 400


def test_production_code_does_not_use_the_oracles():
    bad = [(m, t) for m, t in graph().edges
           if (t.startswith("pagenum.oracles") and not m.startswith("pagenum.oracles"))
           or (t.startswith("paramopt.reference") and not m.startswith("paramopt.reference"))]
    assert not bad


def _moved_module_shim(path):
    """Whether a module is only the deprecated old name of a moved one (:mod:`pagenum.deprecation`)."""
    body = ast.parse(path.read_text(encoding="utf-8")).body
    if body and isinstance(body[0], ast.Expr) and isinstance(body[0].value, ast.Constant):
        body = body[1:]
    return (len(body) == 2 and isinstance(body[0], ast.ImportFrom) and body[0].module == "deprecation"
            and isinstance(body[1], (ast.Assign, ast.Expr)) and ast.unparse(body[1].value).startswith("moved_module("))


def registered_commands(path):
    """The command names a CLI module registers (``sub.add_parser("solve", ...)``)."""
    return {n.args[0].value for n in ast.walk(ast.parse(path.read_text(encoding="utf-8")))
            if isinstance(n, ast.Call) and getattr(n.func, "attr", None) == "add_parser" and n.args
            and isinstance(n.args[0], ast.Constant)}


@pytest.mark.parametrize("package", PACKAGES)
def test_no_two_modules_of_a_package_share_a_name(package):
    """A module's name says what it is, once in the package tree (a traceback's ``fewest.py`` must not leave
    open which); the deprecated old names of moved modules do not count, nor a command-line module named for
    the command it registers (``paramopt/cli/solve.py``: the ``solve`` command, which runs
    ``paramopt/solver/solve.py``)."""
    by_name = {}
    for name, path in MODULES.items():
        if name.startswith(package + ".") and path.name not in ("__init__.py", "__main__.py"):
            by_name.setdefault(path.name, []).append(name)
    shared = {k: [m for m in v if not _moved_module_shim(MODULES[m]) and MODULES[m].stem
                  not in registered_commands(MODULES[m])] for k, v in by_name.items() if len(v) > 1}
    assert not {k: v for k, v in shared.items() if len(v) > 1}


def test_moved_module_shims_point_at_a_module():
    shims = {name: path for name, path in MODULES.items() if _moved_module_shim(path)}
    assert "pagenum.generators.g" in shims  # the check sees the shims
    for name, path in shims.items():
        target = ast.parse(path.read_text(encoding="utf-8")).body[-1].value.args[1].value
        assert target in MODULES and not _moved_module_shim(MODULES[target]), (name, target)


ISSUE_NUMBER = re.compile(r"\bissues?\s*#?\s*\d+|#\d{2,}\b", re.IGNORECASE)
ISSUE_NUMBER_PENDING: set = set()  # files let off the rule for now (none)
"""Files allowed to keep an issue number for now."""
WRITTEN_BY_HAND = ("pagenum", "paramopt", "bench", "proofs", "tests", "docs", "README.md")
GENERATED = ("docs/proofs/", "docs/reference/api/", "docs/_build/")
"""Under docs/, copied from proofs/ or written by the Sphinx build (git-ignored)."""


def prose_files():
    """The tracked .py, .md and .rst files of :data:`WRITTEN_BY_HAND` (every such file when
    there is no git checkout), less the generated ones and this file, which defines the pattern."""
    import subprocess

    try:
        listed = subprocess.run(["git", "ls-files", "-z", "--", *WRITTEN_BY_HAND], cwd=ROOT, capture_output=True,
                                check=True).stdout.decode().split("\0")
    except (OSError, subprocess.CalledProcessError):
        listed = [p.relative_to(ROOT).as_posix() for top in WRITTEN_BY_HAND for p in
                  ([ROOT / top] if (ROOT / top).is_file() else (ROOT / top).rglob("*"))]
    this = pathlib.Path(__file__).resolve().relative_to(ROOT).as_posix()
    return sorted(ROOT / rel for rel in listed if rel.endswith((".py", ".md", ".rst")) and rel != this
                  and not rel.startswith(GENERATED) and (ROOT / rel).is_file())


def issue_numbers(paths):
    """``file:line`` of every line that names an issue by its number."""
    return [f"{path.relative_to(ROOT).as_posix()}:{k}" for path in paths
            for k, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1) if ISSUE_NUMBER.search(line)]


def test_no_issue_numbers():
    """Code, docstrings, proofs, docs and the README say what a thing is, not which issue brought it:
    "issue 12" tells a newcomer nothing."""
    files = prose_files()
    assert {"README.md", "bench/common.py", "proofs/README.md", "docs/index.md", "pagenum/__init__.py",
            "paramopt/__init__.py", "tests/conftest.py"} <= {p.relative_to(ROOT).as_posix() for p in files}
    assert not [where for where in issue_numbers(files) if where.rpartition(":")[0] not in ISSUE_NUMBER_PENDING]


def test_the_issue_number_rule_can_fail(tmp_path, monkeypatch):
    """The rule finds an issue number written the usual ways."""
    monkeypatch.setattr(sys.modules[__name__], "ROOT", tmp_path)
    lines = ["before issue 12 the count was slow", "(Issue 17, item 2)", "see issues 3, 12", "fixed in #123",
             "an issue with 3 patches", "the 12 issues", "colour #1f77b4"]
    (tmp_path / "a.py").write_text("\n".join(lines), encoding="utf-8")
    assert issue_numbers([tmp_path / "a.py"]) == ["a.py:1", "a.py:2", "a.py:3", "a.py:4"]


def test_generator_rules_and_oracles_follow_their_protocol():
    """Generator G asks its rules and oracles only what one declared protocol names, and
    every implementation gives all of it, methods with the same parameters."""
    import inspect

    from pagenum.generators.canonical_growth import rules_for
    from pagenum.generators.feasibility import FillingOracle
    from pagenum.generators.growth_rules import GrowthRules

    rules = [rules_for(6, 4), rules_for(6, 4, "NCNCNC")]
    assert {type(r).__name__ for r in rules} == {"FullRules", "PatternRules"}
    for protocol, instances in ((GrowthRules, rules), (FillingOracle, [r.oracle for r in rules])):
        members = {m for m in [*vars(protocol), *protocol.__annotations__] if not m.startswith("_")}
        assert {"bits"} < members
        for obj in instances:
            for m in members:
                assert hasattr(obj, m), (type(obj), m)
                want = vars(protocol).get(m)
                if inspect.isfunction(want):
                    assert list(inspect.signature(getattr(type(obj), m)).parameters) == \
                        list(inspect.signature(want).parameters), (type(obj), m)


PARSERS = ("xml", "csv", "json", "svgelements", "meshio", "pagenum.io.xmldoc", "pagenum.io.jsonio",
           "pagenum.io.lenient")
"""The modules that parse or write a file format (pagenum's catalog records are pagenum's own format)."""


def test_paramopt_parses_file_formats_only_in_paramopt_io():
    """One module per file format, all in :mod:`paramopt.io`; the command line prints JSON too."""
    bad = [f"{MODULES[name].relative_to(ROOT)}:{line} imports {target}"
           for name in MODULES if name.startswith("paramopt") and not name.startswith(("paramopt.io", "paramopt.cli"))
           for target, _, line in imports(name, MODULES[name])
           if any(target == p or target.startswith(p + ".") for p in PARSERS)]
    assert not bad


def test_the_old_module_paths_are_only_aliases():
    """``paramopt.export`` (readers and writers of earlier versions), ``paramopt.geometry.svg`` and
    ``paramopt.geometry.readers`` define nothing: they point at :mod:`paramopt.io` and :mod:`paramopt.pictures`."""
    old = [n for n in MODULES if n.startswith("paramopt.export.") or n in ("paramopt.geometry.svg",
                                                                           "paramopt.geometry.readers")]
    assert len(old) >= 9
    for name in old:
        tree = ast.parse(MODULES[name].read_text(encoding="utf-8"))
        assert not [n for n in tree.body if isinstance(n, (ast.FunctionDef, ast.ClassDef))], name
        assert {t for t, _, _ in imports(name, MODULES[name])} == {"paramopt.deprecation"}, name


def test_the_mathematics_reaches_the_file_formats_only_through_the_boundary():
    """:mod:`paramopt.io` builds Boundaries, so it sits above :mod:`paramopt.geometry` and the solver; the one
    import upwards is :meth:`Boundary.from_file` (and its deprecated aliases) in ``paramopt.geometry.boundary``."""
    up = [(m, t) for m, t in graph().edges if t.startswith(("paramopt.io", "paramopt.pictures"))
          and m.startswith(("paramopt.geometry", "paramopt.solver", "paramopt.regularity", "paramopt.reference"))]
    assert set(up) <= {("paramopt.geometry.boundary", "paramopt.io"), ("paramopt.solver.solution",
                                                                      "paramopt.pictures.plot")}, up


# ------------------------------------------------------------------ the command-line packages
CLI_RUNNER = "pagenum.cli.run"  # the one layer that sees the argparse Namespace (it unpacks it: dispatch)
CLI_PACKAGES = [p for p in ("pagenum.cli", "paramopt.cli") if (ROOT / p.replace(".", "/") / "__init__.py").is_file()]
CLI_MODULES = sorted(m for m in MODULES if any(m == p or m.startswith(p + ".") for p in CLI_PACKAGES))


def namespace_takers(path):
    """``line: function(param)`` of every function in ``path`` taking an ``args`` parameter, one annotated
    as a Namespace, or registered with ``set_defaults(func=...)`` (called with the Namespace)."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    bad = []
    for node in ast.walk(tree):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda)):
            a = node.args
            for param in [*a.posonlyargs, *a.args, *a.kwonlyargs, a.vararg, a.kwarg]:
                if param is not None and (param.arg == "args" or "Namespace" in ast.dump(param.annotation or ast.Pass())):
                    bad.append(f"{node.lineno}: {getattr(node, 'name', 'lambda')}({param.arg})")
        elif isinstance(node, ast.Call) and getattr(node.func, "attr", None) == "set_defaults":
            bad += [f"{node.lineno}: set_defaults(func=...)" for k in node.keywords if k.arg == "func"]
    return bad


def test_pagenum_has_a_cli_package():
    assert "pagenum.cli" in CLI_PACKAGES and "pagenum.cli.run" in MODULES


def test_paramopt_has_a_cli_package():
    """paramopt's command line is a package like pagenum's (one module per command group, the option
    groups as modules); the old flat modules paramopt.cli_* are gone, nothing imported them."""
    assert "paramopt.cli" in CLI_PACKAGES
    assert {"paramopt.cli.solve", "paramopt.cli.inputs", "paramopt.cli.space", "paramopt.cli.search_options"} <= set(MODULES)
    assert not [m for m in MODULES if m.startswith("paramopt.cli_")]


@pytest.mark.parametrize("name", [m for m in MODULES if m != CLI_RUNNER])
def test_no_namespace_below_the_dispatch_layer(name):
    """Commands take the parsed values as keyword arguments; only the runner unpacks the Namespace: no other
    module (of the command line or below it) has a function taking ``args`` or a Namespace."""
    assert not namespace_takers(MODULES[name]), f"{name} passes the argparse Namespace: {namespace_takers(MODULES[name])}"


def test_only_the_command_line_imports_argparse():
    """Option types and parsers live in the CLI packages; the mathematics and the readers never see argparse."""
    bad = [f"{m}:{line}" for m in MODULES if m not in CLI_MODULES
           for target, _, line in imports(m, MODULES[m]) if target == "argparse"]
    assert not bad


def test_the_namespace_rule_can_fail(tmp_path):
    sample = tmp_path / "sample.py"
    sample.write_text("def solved(args):\n    return args.p_max\n\n\ndef typed(ns: 'argparse.Namespace'):\n"
                      "    return ns\n\n\nparser.set_defaults(func=solved)\n", encoding="utf-8")
    assert [t.split(":")[1].strip() for t in namespace_takers(sample)] == ["solved(args)", "typed(ns)",
                                                                           "set_defaults(func=...)"]


@pytest.mark.parametrize("name", CLI_MODULES)
def test_cli_modules_stay_small(name):
    """One module per command group: none of the command-line package reaches 400 lines."""
    assert len(MODULES[name].read_text(encoding="utf-8").splitlines()) < 400


def calls(path):
    """``(called name, line)`` of every call in a module (``f(...)`` and ``x.f(...)`` both give ``f``)."""
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Call):
            f = node.func
            name = f.id if isinstance(f, ast.Name) else f.attr if isinstance(f, ast.Attribute) else None
            if name:
                yield name, node.lineno


MAKERS = {"worker_pool", "ProcessPoolExecutor", "ThreadPoolExecutor", "Client", "get_executor", "LocalCluster"}
SEARCH = "paramopt.layout_search"


def test_only_the_cluster_module_makes_executors_and_search_progress_bars():
    """The search's pools, dask clients and progress bars are made (and closed) in one place:
    paramopt.layout_search.cluster (executor_for, progress_bar)."""
    bad = [f"{MODULES[m].relative_to(ROOT)}:{line} calls {f}" for m in MODULES if m.startswith("paramopt")
           and m != f"{SEARCH}.cluster" for f, line in calls(MODULES[m])
           if f in MAKERS or (f == "tqdm" and m.startswith(SEARCH))]
    assert not bad


def test_one_search_entry_point():
    """paramopt.search takes at most 8 parameters (the method and three values say the rest); the only
    other module-level 'search' functions are the deprecated alias local_search; the command line tells
    results apart by their method, never by hasattr."""
    tree = ast.parse(MODULES[f"{SEARCH}.search"].read_text(encoding="utf-8"))
    (fn,) = [n for n in tree.body if isinstance(n, ast.FunctionDef) and n.name == "search"]
    a = fn.args
    assert len(a.posonlyargs + a.args + a.kwonlyargs) <= 8 and a.vararg is None and a.kwarg is None
    entry = [f"{m}.{n.name}" for m in MODULES if m.startswith("paramopt")
             for n in ast.parse(MODULES[m].read_text(encoding="utf-8")).body
             if isinstance(n, ast.FunctionDef) and n.name.endswith("search") and not n.name.startswith("_")]
    assert sorted(entry) == [f"{SEARCH}.local.local_search", f"{SEARCH}.search.search"]
    takers = [f"{m}.{n.name}" for m in MODULES if m.startswith("paramopt")
              for n in ast.parse(MODULES[m].read_text(encoding="utf-8")).body
              if isinstance(n, ast.FunctionDef) and not n.name.startswith("_")
              and {"boundary", "p_max"} <= {a.arg for a in n.args.args + n.args.kwonlyargs + n.args.posonlyargs}]
    assert sorted(takers) == [f"{SEARCH}.local.local_search", f"{SEARCH}.search.p_max_of", f"{SEARCH}.search.search"]
    (table,) = [n.value for n in tree.body if isinstance(n, ast.Assign) and ast.unparse(n.targets[0]) == "RUNNERS"]
    methods = {v.id for v in table.values}  # the runner of each method, as search() dispatches
    assert methods >= {"run_full", "run_pruned", "run_sharded", "run_local"}
    runners = [f"{m}:{line} imports {', '.join(set(names) & methods)}" for m in MODULES if m.startswith("paramopt")
               and m != f"{SEARCH}.search" for target, names, line in imports(m, MODULES[m])
               if target.startswith(SEARCH) and set(names) & methods]
    assert not runners, "the methods' runners are called only by paramopt.search: " + "; ".join(runners)
    bad = [f"{m}:{line}" for m in MODULES if m.startswith("paramopt.cli") for f, line in calls(MODULES[m])
           if f == "hasattr"]
    assert not bad
    new = {"method", "settings", "execution", "budget", "progress", "options"}
    old = [f"{m}:{node.lineno} search({', '.join(sorted(str(k.arg) for k in node.keywords if k.arg not in new))})"
           for m in MODULES if m.startswith("paramopt") and m not in (f"{SEARCH}.local", f"{SEARCH}.legacy")
           for node in ast.walk(ast.parse(MODULES[m].read_text(encoding="utf-8")))
           if isinstance(node, ast.Call) and getattr(node.func, "id", None) == "search"
           and ({k.arg for k in node.keywords} - new or len(node.args) > 2)]
    assert not old, "production code calls search() with the deprecated keywords: " + "; ".join(old)


def test_old_names_warn_so_that_the_test_run_fails():
    """Every DeprecationWarning of pagenum and paramopt is a ``PagDeprecationWarning`` (a DeprecationWarning),
    and pyproject's pytest settings turn it into an error: a test that quietly uses an old name fails; the
    tests of the old names catch it with pytest.warns."""
    import tomllib

    from pagenum.deprecation import PagDeprecationWarning

    assert issubclass(PagDeprecationWarning, DeprecationWarning)
    settings = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["tool"]["pytest"]["ini_options"]
    assert "error::pagenum.deprecation.PagDeprecationWarning" in settings["filterwarnings"]
    def categories(call):
        return {getattr(a, "id", None) for a in [*call.args, *(k.value for k in call.keywords)]}

    plain = [f"{m}:{node.lineno}" for m, path in MODULES.items()
             for node in ast.walk(ast.parse(path.read_text(encoding="utf-8")))
             if isinstance(node, ast.Call) and getattr(node.func, "attr", None) == "warn"
             and "DeprecationWarning" in categories(node)]
    assert not plain, "warn with PagDeprecationWarning: " + ", ".join(plain)
