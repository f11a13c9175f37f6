"""Files of earlier versions and the user's own keys: ``null`` as absent, unknown keys as warnings.

A shipped JSON Schema (:mod:`pagenum.io.jsonio`) says what a format holds, strictly
(``additionalProperties: false``), so that a misspelt key cannot pass unnoticed.  But a
file written for an earlier version, or one where the user keeps notes of their own
(``"comment"``, ``"author"``), may have keys the schema does not list, and ``null``
where it leaves a field out.  Earlier versions read such files; so does
:func:`tolerate`, before the schema is checked:

* ``null`` for an optional key whose schema does not allow ``null`` means the key is
  absent, and it is dropped;
* a key the schema does not know is dropped with one warning naming the file, the
  JSON path of the key and the nearest known key (:func:`difflib.get_close_matches`:
  "did you mean 'weights'?"), also in nested objects (``$.weights.aera``).

It follows ``$ref``, ``properties``, ``additionalProperties``, ``items`` and ``allOf``,
and into the one object branch of an ``anyOf``/``oneOf`` whose other branches are not
objects (``{"anyOf": [{"$ref": ...}, {"type": "null"}]}``: an object or null); it does
not choose between object branches or follow ``if`` (the schema decides, afterwards).
"""
from __future__ import annotations

import difflib
import warnings

from ..errors import PagWarning
from .jsonio import json_path, schema

MAX_KEY = 40  # characters of an unknown key quoted in a warning


def _resolve(node, root):
    while isinstance(node, dict) and "$ref" in node:
        base, _, fragment = node["$ref"].partition("#")  # the validators may make refs absolute in place
        if base not in ("", root.get("$id", "")) or not fragment.startswith("/"):
            return {}
        node = root
        for part in fragment[1:].split("/"):
            node = node[part]
    return node if isinstance(node, dict) else {}


def _allows_null(node, root):
    node = _resolve(node, root)
    kind = node.get("type")
    if kind == "null" or (isinstance(kind, list) and "null" in kind):
        return True
    if "const" in node:
        return node["const"] is None
    if "enum" in node:
        return None in node["enum"]
    return any(_allows_null(n, root) for key in ("oneOf", "anyOf") for n in node.get(key, ()))


def unknown_key_message(where, path, key, known):
    """The warning for ``key`` at ``path`` (parts) that the format does not know."""
    shown = key if len(key) <= MAX_KEY else key[:MAX_KEY] + "..."
    near = difflib.get_close_matches(key, sorted(known), n=1, cutoff=0.6)
    hint = f"; did you mean {near[0]!r}?" if near else ""
    return f"{where}: {json_path(tuple(path) + (shown,))}: unknown key, ignored{hint}"


def _is_object(node, root):
    node = _resolve(node, root)
    kind = node.get("type")
    return kind == "object" or (kind is None and ("properties" in node or "additionalProperties" in node
                                                  or any(_is_object(n, root) for n in node.get("allOf", ()))))


def _walk(obj, node, root, path, found):
    node = _resolve(node, root)
    for sub in node.get("allOf", ()):
        obj = _walk(obj, sub, root, path, found)
    if isinstance(obj, dict):
        objects = [n for key in ("anyOf", "oneOf") for n in node.get(key, ()) if _is_object(n, root)]
        if len(objects) == 1:
            obj = _walk(obj, objects[0], root, path, found)
    if isinstance(obj, dict) and ("properties" in node or "additionalProperties" in node):
        props, extra = node.get("properties", {}), node.get("additionalProperties", True)
        required = set(node.get("required", ()))
        out = {}
        for key, value in obj.items():
            if key in props:
                if value is None and key not in required and not _allows_null(props[key], root):
                    continue  # null: absent
                out[key] = _walk(value, props[key], root, path + (key,), found)
            elif extra is False:
                found.append((path, key, tuple(props)))
            else:
                out[key] = _walk(value, extra, root, path + (key,), found) if isinstance(extra, dict) else value
        return out
    if isinstance(obj, list):
        items = node.get("items")
        if isinstance(items, dict):
            return [_walk(v, items, root, path + (i,), found) for i, v in enumerate(obj)]
        if isinstance(items, list):
            return [_walk(v, items[i], root, path + (i,), found) if i < len(items) else v
                    for i, v in enumerate(obj)]
    return obj


def unknown_keys(obj, schema_ref):
    """``(tolerated copy, [(path parts, key, known keys), ...])`` of ``obj`` against the schema."""
    found = []
    root = schema(*schema_ref)
    return _walk(obj, root, root, (), found), found


def tolerate(obj, schema_ref, where, warning=PagWarning, stacklevel=2):
    """``obj`` without ``null`` optional fields and unknown keys (see the module
    docstring), warning with ``warning`` once per unknown key."""
    out, found = unknown_keys(obj, schema_ref)
    for path, key, known in found:
        warnings.warn(unknown_key_message(where, path, str(key), known), warning, stacklevel=stacklevel + 1)
    return out
