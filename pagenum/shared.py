"""Where the shared material is: the paper's text and the authors' catalogs.

``$PAG_SHARED`` if set, else ``../shared`` beside the project checkout, else
``../shared`` beside the current directory.  Everything that reads it says so
and copes when it is absent.
"""
from __future__ import annotations

import os
import pathlib
import re


def shared_dir():
    """The shared folder, or None where there is none."""
    candidates = []
    if os.environ.get("PAG_SHARED"):
        candidates.append(pathlib.Path(os.environ["PAG_SHARED"]))
    candidates.append(pathlib.Path(__file__).resolve().parents[2] / "shared")
    candidates.append(pathlib.Path.cwd().parent / "shared")
    for c in candidates:
        if c.is_dir():
            return c
    return None


def authors_catalog_path(b):
    """``Top{b}.xml`` of the authors, or None."""
    root = shared_dir()
    path = root / "reference-catalogs" / f"Top{b}.xml" if root else None
    return path if path and path.is_file() else None


def paper_table_a3():
    """Table A.3 as printed in the paper's text: ``{(b, p): count}``, or {}
    where the paper is not at hand.  Read from the text, never typed in."""
    root = shared_dir()
    path = root / "paper" / "buchegger-juettler-pag.txt" if root else None
    if not path or not path.is_file():
        return {}
    lines = path.read_text(encoding="utf-8").splitlines()
    table = {}
    for n, line in enumerate(lines):
        if line.startswith("# patches"):
            bs = [int(v) for v in re.findall(r"\d+", line)]
            for row in lines[n + 1:]:
                values = [int(v) for v in re.findall(r"\d+", row)]
                if len(values) != len(bs) + 1:
                    break
                for b, v in zip(bs, values[1:]):
                    table[(b, values[0])] = v
            break
    return table
