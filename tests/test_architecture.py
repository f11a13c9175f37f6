"""The layout rules of the code base, checked on the source: pagenum never imports
paramopt; no import circles (imports inside functions included); no private name
imported from another module; no module over 400 lines; the oracles and the
reference are not used by the production code."""
import ast
import pathlib
import re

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
            and isinstance(body[1], ast.Assign) and ast.unparse(body[1].value).startswith("moved_module("))


def test_no_two_modules_of_pagenum_share_a_name():
    """A module's name says what it is, once in the package tree (a traceback's ``fewest.py``
    must not leave open which); the deprecated old names of moved modules do not count."""
    by_name = {}
    for name, path in MODULES.items():
        if name.startswith("pagenum") and path.name not in ("__init__.py", "__main__.py") \
                and not _moved_module_shim(path):
            by_name.setdefault(path.name, []).append(name)
    assert not {k: v for k, v in by_name.items() if len(v) > 1}


def test_moved_module_shims_point_at_a_module():
    shims = {name: path for name, path in MODULES.items() if _moved_module_shim(path)}
    assert "pagenum.generators.g" in shims  # the check sees the shims
    for name, path in shims.items():
        target = ast.parse(path.read_text(encoding="utf-8")).body[-1].value.args[1].value
        assert target in MODULES and not _moved_module_shim(MODULES[target]), (name, target)


ISSUE_NUMBER = re.compile(r"\bissues?\s*#?\s*\d+|#\d{2,}\b", re.IGNORECASE)
# the command line's modules, until their rewrite as a package: a docstring that says "issue 12"
ISSUE_NUMBER_PENDING = {"pagenum/commands.py"}


def test_no_issue_numbers_in_pagenum():
    """Comments and docstrings say what a thing is, not which issue brought it."""
    bad = []
    for name, path in MODULES.items():
        rel = path.relative_to(ROOT).as_posix()
        if name.startswith("pagenum") and rel not in ISSUE_NUMBER_PENDING:
            bad += [f"{rel}:{k}" for k, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1)
                    if ISSUE_NUMBER.search(line)]
    assert not bad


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
