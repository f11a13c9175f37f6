"""pagenum.io.lenient: null as absent and unknown keys as warnings, against any shipped schema."""
import warnings

import pytest

from pagenum.errors import PagWarning
from pagenum.io.jsonio import is_valid, validate
from pagenum.io.lenient import tolerate, unknown_keys

GEOMETRY = ("paramopt", "geometry")


def test_nulls_are_dropped_and_unknown_keys_found_at_every_level():
    data = {"segments": [[[0, 0], [1, 0]]], "paper_name": None, "scale_to_square": None,
            "note": 1, "weights": {"area": 1, "aera": 2, "length": None}}
    out, found = unknown_keys(data, GEOMETRY)
    # scale_to_square allows null in the schema: kept; paper_name does not: dropped (absent)
    assert out == {"segments": [[[0, 0], [1, 0]]], "scale_to_square": None, "weights": {"area": 1}}
    assert [(path, key) for path, key, _ in found] == [((), "note"), (("weights",), "aera")]
    assert data["weights"]["aera"] == 2  # the caller's object is not changed


def test_refs_made_absolute_by_the_validators_are_followed():
    """jsonschema/fastjsonschema rewrite '$ref' in the cached schema in place; the walk must not care."""
    validate({"segments": [[[0, 0], [1, 0]]], "weights": {"area": 1}}, GEOMETRY)
    is_valid({"segments": []}, GEOMETRY)
    _, found = unknown_keys({"segments": [], "weights": {"aera": 1}}, GEOMETRY)
    assert [key for _, key, _ in found] == ["aera"]


def test_one_warning_per_key_with_path_and_nearest_key():
    with pytest.warns(PagWarning) as record:
        tolerate({"segments": [], "wieghts": {}, "x" * 300: 1}, GEOMETRY, "f.json")
    messages = [str(w.message) for w in record]
    assert messages[0] == "f.json: $.wieghts: unknown key, ignored; did you mean 'weights'?"
    assert len(messages[1]) < 120 and "..." in messages[1]  # a long key is quoted in part


def test_required_keys_and_known_values_are_left_to_the_schema():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        out = tolerate({"segments": None, "degree": "two"}, GEOMETRY, "f.json")
    assert out == {"segments": None, "degree": "two"}  # the schema check that follows refuses both
    assert not is_valid(out, GEOMETRY)
