"""The size limits of every file a user gives us, and quoting bits of a bad file in a message.

A hostile or damaged file must end in one short line, never in a traceback,
an unbounded read or a message megabytes long.  The limits, each far above
anything the formats hold:

* :data:`MAX_INT_DIGITS`: an integer in a JSON file (geometry, catalog header
  and record, ``result.json``) or a number in an authors' catalog row has at
  most 40 digits.  Every integer of the formats (a count, an id, a degree, a
  vertex, a seed, a coordinate written without a point) is below
  ``2^128 ~ 3.4e38`` (39 digits); Python refuses to convert more than 4300
  digits at all, and an integer above ~1.8e308 (309 digits) is no float.
* :data:`MAX_LINE_BYTES`: a catalog line (header or record) has at most
  64 KiB.  A record of the largest cells a listing reaches (p <= 14, hence
  b <= 30) has under 1 KiB (730 bytes at (30, 14)), the header a few hundred
  bytes; so ``pagenum verify /dev/zero`` stops after 64 KiB.
* :data:`MAX_CATALOG_P`, :data:`MAX_CATALOG_B`: a catalog's cells have
  ``p <= 2849`` patches and its ``b <= 5700``.  A record of ``p`` patches has
  at least 23 bytes a patch (E, N, W, S: 4 entries, ``mates``: one 6-byte
  string, ``code``: 4 entries, each entry a digit and a comma), so a record of
  more patches no longer fits in a line of :data:`MAX_LINE_BYTES`; and a cell of
  ``b > 2p + 2`` is empty (Euler).  Listings stop at p = 14, the authors'
  catalogs at p = 9.
* :data:`MAX_JSON_BYTES`: a JSON document read whole (geometry,
  ``result.json``) has at most 256 MiB; ``result.json`` holds under 1 KiB
  per PAG solved (33 KB for the hexagon's 34), so the largest search in the
  README (8608 PAGs) writes about 7 MiB.
* :data:`MAX_XML_DEPTH`: XML elements nest at most 100 deep.  G+Smo files
  nest 6 deep, SVG drawings rarely 20; thousands of levels would otherwise
  end in a ``RecursionError``.
* No XML file may have a ``<!DOCTYPE``: none of the formats uses one, and a
  DTD is what entity expansion ("billion laughs") and external entities need
  (:mod:`pagenum.io.xmldoc` refuses it by itself, whatever libexpat allows).

:func:`excerpt` quotes at most :data:`EXCERPT_CHARS` characters of a bad value.
"""
from __future__ import annotations

MAX_INT_DIGITS = 40
MAX_LINE_BYTES = 64 * 1024
MAX_CATALOG_P = MAX_LINE_BYTES // 23  # 2849
MAX_CATALOG_B = 2 * MAX_CATALOG_P + 2  # 5700
MAX_JSON_BYTES = 256 * 1024 * 1024
MAX_XML_DEPTH = 100
EXCERPT_CHARS = 60


def excerpt(text, limit=EXCERPT_CHARS) -> str:
    """``repr`` of ``text`` cut to about ``limit`` characters (``'12345...' (5000 characters)``)."""
    text = str(text)
    if len(text) <= limit:
        return repr(text)
    return f"{text[:limit - 20]!r}...{text[-12:]!r} ({len(text)} characters)"


def clip(text, limit=EXCERPT_CHARS) -> str:
    """``text`` (already quoted, e.g. a ``repr``) cut to about ``limit`` characters in the middle."""
    text = str(text)
    return text if len(text) <= limit else f"{text[:limit - 20]}...{text[-12:]} ({len(text)} characters)"


def size_text(n_bytes) -> str:
    """``64 KiB``, ``256 MiB``: a limit in words."""
    for unit, size in (("GiB", 1 << 30), ("MiB", 1 << 20), ("KiB", 1 << 10)):
        if n_bytes >= size and n_bytes % size == 0:
            return f"{n_bytes // size} {unit}"
    return f"{n_bytes} bytes"
