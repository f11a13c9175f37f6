"""The layout rules of the code base, checked on the source: pagenum never imports
paramopt; no import circles (imports inside functions included); no private name
imported from another module; no module over 400 lines; the oracles and the
reference are not used by the production code."""
import ast
import pathlib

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
