"""Reading JSON a user gives us: strict, finite, and checked against a shipped schema.

Every JSON input of both packages goes through here, so that a damaged or
wrong file can only end in one domain error that names the file, the place
(a line and column for a syntax error, a JSON path such as
``$.segments[3][1]`` for a structural one) and what was expected:

* :func:`loads` parses strictly: ``NaN``/``Infinity`` literals, numbers
  that overflow to infinity and integers of more than
  :data:`~pagenum.io.limits.MAX_INT_DIGITS` digits are refused (JSON has no
  such numbers, and Python would raise on 4300 digits), with their line;
* :func:`validate` checks an object against a JSON Schema (draft-07) shipped
  in a package's ``schemas/`` folder (:func:`schema`): ``fastjsonschema``
  (the schema compiled to Python, fast enough for every line of a catalog)
  decides, and where it says no, ``jsonschema``'s ``best_match`` explains
  (the same schema; it finds the most specific violation);
* :func:`read_json` does both for a file.

The error class is the caller's (a subclass of ``pagenum.errors.PagError``
or ``paramopt.errors.ParamoptError``), so the command line maps it to exit 2.
"""
from __future__ import annotations

import json
import math
from functools import lru_cache
from importlib import resources

from ..errors import PagError
from .limits import MAX_INT_DIGITS, MAX_JSON_BYTES, clip, excerpt, size_text


class _Refused(ValueError):
    """A number JSON cannot mean: ``text`` as written and ``why``."""

    def __init__(self, text, why):
        super().__init__(why)
        self.text, self.why = text, why


def _constant(name):
    raise _Refused(name, f"{name} is not a JSON number; every number must be finite")


def _float(text):
    value = float(text)
    if not math.isfinite(value):
        raise _Refused(text, f"the number {excerpt(text, 30)} is too large (not finite); every number must be finite")
    return value


def _int(text):
    digits = len(text.lstrip("-"))
    if digits > MAX_INT_DIGITS:
        raise _Refused(text, f"an integer of {digits} digits; at most {MAX_INT_DIGITS} digits are accepted (no "
                             "count, id or coordinate of these files is that large)")
    return int(text)


def _place_at(text, at):
    """``line L, column C`` of the character ``at`` of ``text`` (``column C`` for one line of text)."""
    line, start = text.count("\n", 0, at) + 1, text.rfind("\n", 0, at)
    return f"line {line}, column {at - start}" if "\n" in text.rstrip("\n") else f"column {at - start}"


def _place(text, needle):
    """:func:`_place_at` of the first ``needle`` in ``text``."""
    return _place_at(text, max(0, text.find(needle)))


DEEP = 100  # nesting reported where it passes this depth (the files of the toolkit nest at most 6 deep)


def _deep_place(text):
    """``line L, column C`` where the nesting of ``text`` first passes :data:`DEEP` (strings skipped)."""
    depth, in_string, escaped = 0, False, False
    for at, ch in enumerate(text):
        if in_string:
            escaped, in_string = (not escaped and ch == "\\"), in_string and (escaped or ch != '"')
        elif ch == '"':
            in_string = True
        elif ch in "[{":
            depth += 1
            if depth > DEEP:
                return _place_at(text, at)
        elif ch in "]}":
            depth -= 1
    return "somewhere"


def loads(text, where="<input>", error=PagError):
    """Parse JSON text strictly; ``where`` names the source in messages."""
    try:
        return json.loads(text, parse_constant=_constant, parse_float=_float, parse_int=_int)
    except _Refused as exc:
        raise error(f"{where}: {_place(text, exc.text)}: {exc.why}") from None
    except json.JSONDecodeError as exc:
        raise error(f"{where}: line {exc.lineno}, column {exc.colno}: not valid JSON ({exc.msg})") from None
    except RecursionError:
        raise error(f"{where}: {_deep_place(text)}: nested more than {DEEP} levels deep (no file of this kind "
                    "nests more than a few)") from None


def read_head(path, limit, error=PagError, line=False) -> bytes:
    """The first ``limit + 1`` bytes of the file ``path`` (of its first line if ``line``):
    more than ``limit`` of them says the file is too large for its kind; ``error`` if unreadable."""
    try:
        with open(path, "rb") as fh:
            return fh.readline(limit + 1) if line else fh.read(limit + 1)
    except OSError as exc:
        raise error(f"{path}: cannot read: {exc.strerror or exc}") from None


def read_json(path, schema_ref=None, error=PagError):
    """The object in the JSON file ``path``, checked against ``schema_ref``
    (``(package, name)``, see :func:`schema`) if given."""
    raw = read_head(path, MAX_JSON_BYTES, error)
    if len(raw) > MAX_JSON_BYTES:
        raise error(f"{path}: larger than {size_text(MAX_JSON_BYTES)}, the limit for a JSON file read whole; "
                    "is this the right file?")
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise error(f"{path}: byte {exc.start} is not UTF-8 text; is this a JSON file?") from None
    obj = loads(text, str(path), error)
    if schema_ref is not None:
        validate(obj, schema_ref, str(path), error)
    return obj


@lru_cache(maxsize=None)
def schema(package: str, name: str) -> dict:
    """The JSON Schema ``name`` (e.g. ``"geometry"``) shipped as
    ``<package>/schemas/<name>.schema.json``."""
    text = resources.files(package).joinpath("schemas", f"{name}.schema.json").read_text(encoding="utf-8")
    return json.loads(text)


@lru_cache(maxsize=None)
def _validator(package, name):
    from jsonschema import Draft7Validator

    spec = schema(package, name)
    Draft7Validator.check_schema(spec)
    return Draft7Validator(spec)


@lru_cache(maxsize=None)
def _compiled(package, name):
    import fastjsonschema

    return fastjsonschema.compile(schema(package, name))


def is_valid(obj, schema_ref) -> bool:
    """Does ``obj`` satisfy the schema (fast)?"""
    from fastjsonschema import JsonSchemaValueException

    try:
        _compiled(*schema_ref)(obj)
    except JsonSchemaValueException:
        return False
    return True


def json_path(parts) -> str:
    """``$.a[0].b`` for the path ``("a", 0, "b")``."""
    out = "$"
    for p in parts:
        out += f"[{p}]" if isinstance(p, int) else (f".{p}" if str(p).isidentifier() else f"[{p!r}]")
    return out


def problems(obj, schema_ref):
    """``(n, path parts, message)``: how many schema violations ``obj`` has
    and the most relevant one (``jsonschema.exceptions.best_match``), or ``(0, (), "")``."""
    from jsonschema.exceptions import best_match

    errors = list(_validator(*schema_ref).iter_errors(obj))
    if not errors:
        return 0, (), ""
    e = best_match(errors)
    message, shown = e.message, repr(e.instance)
    if e.instance is None and message.startswith("None "):  # JSON's null, not Python's None
        message = "null" + message[4:]
    if len(shown) > 60 and shown in message:  # quote an excerpt of a long value, never all of it
        message = message.replace(shown, clip(shown), 1)
    return len(errors), tuple(e.absolute_path), clip(message, 160)


def validate(obj, schema_ref, where="<input>", error=PagError, locate=None):
    """Raise ``error`` with the first schema violation of ``obj``.  ``locate``
    (path parts -> text) may name the place better than the JSON path."""
    if is_valid(obj, schema_ref):
        return obj
    n, parts, message = problems(obj, schema_ref)
    if n:
        place = locate(parts) if locate else json_path(parts)
        more = f" (and {n - 1} more problem{'s' if n > 2 else ''})" if n > 1 else ""
        raise error(f"{where}: {place}: {message}{more}")
    return obj
