"""Sphinx configuration of the PAG toolkit's documentation (MyST markdown, API reference by autosummary).

Two folders are generated on every build and are git-ignored (docs/.gitignore): ``reference/api/`` (one page
per module, found by autosummary's recursive walk over ``pagenum`` and ``paramopt``, so renamed or new modules
appear without editing the docs) and ``proofs/`` (one page per file of the repository's ``proofs/`` folder).
"""
import pathlib
import re
import shutil

from pagenum.about import installed_version

release = installed_version()

DOCS = pathlib.Path(__file__).resolve().parent
ROOT = DOCS.parent

project = "PAG toolkit"
author = "the pagtoolkit authors"
copyright = "the pagtoolkit authors (MIT licence)"
version = release

extensions = [
    "myst_parser",
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.napoleon",
    "sphinx.ext.viewcode",
    "sphinx.ext.mathjax",
]
source_suffix = {".md": "markdown", ".rst": "restructuredtext"}
exclude_patterns = ["_build", "README.md"]
templates_path = ["_templates"]
myst_heading_anchors = 3
myst_enable_extensions = ["colon_fence"]

autosummary_generate = True
autosummary_imported_members = False
autosummary_mock_imports = ["pagenum.__main__", "paramopt.__main__"]  # they run the command line when imported
autodoc_default_options = {"members": True, "show-inheritance": True, "ignore-module-all": True}
autodoc_member_order = "bysource"
autodoc_typehints = "none"
napoleon_numpy_docstring = True
napoleon_google_docstring = True

html_theme = "alabaster"
html_title = f"PAG toolkit {release}"


def _fresh(folder):
    """Remove a generated folder, so that pages of renamed or deleted modules and proofs do not linger."""
    if folder.exists():
        shutil.rmtree(folder)
    folder.mkdir(parents=True)


_LINK = re.compile(r"\[([^\[\]]*)\]\(([^()]*)\)")
_CODE = re.compile(r"(``.*?``|`[^`]*`)")


def _not_a_link(match):
    """Formulas such as ``[s^{n-1}](1-s)^{-N}`` look like markdown links: keep only real ones (a file or a URL)."""
    target = match.group(2)
    if re.fullmatch(r"[\w./#-]+", target) or target.startswith(("http://", "https://")):
        return match.group(0)
    return "\\" + match.group(0)


def _proof_pages():
    """One page per file of proofs/ (the text itself, with formulas that look like links escaped), and an index."""
    out = DOCS / "proofs"
    _fresh(out)
    for src in sorted((ROOT / "proofs").glob("*.md")):
        name = "index" if src.name == "README.md" else src.stem
        text = _LINK.sub(_not_a_link, src.read_text(encoding="utf-8"))
        if name == "index":
            text += "\n```{toctree}\n:hidden:\n:glob:\n\n*\n```\n"
        (out / f"{name}.md").write_text(text, encoding="utf-8")


def _escape_bars(line):
    """A bar in a docstring is an absolute value or a norm (|x|), never a reST substitution: escape it outside
    inline literals."""
    parts = _CODE.split(line)
    return "".join(part if k % 2 else part.replace("|", "\\|") for k, part in enumerate(parts))


def _docstring(app, what, name, obj, options, lines):
    lines[:] = [_escape_bars(line) for line in lines]


def _skip(app, what, name, obj, skip, options):
    """``__main__`` modules run the command line when imported: never document them."""
    return True if name.endswith("__main__") else None


def setup(app):
    app.connect("autodoc-process-docstring", _docstring)
    app.connect("autodoc-skip-member", _skip)


_fresh(DOCS / "reference" / "api")
_proof_pages()
