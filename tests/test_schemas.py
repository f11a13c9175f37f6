"""The JSON Schemas shipped with the packages are valid schemas, and the files they
describe validate against them (the paper's geometries, our catalogs)."""
import json
from importlib import resources

import pytest
from jsonschema import Draft7Validator

from pagenum.generators.canonical_growth import iter_codes
from pagenum.io.catalog import record, write_catalog
from pagenum.model.pag import PAG

SCHEMAS = [(pkg, p.name.removesuffix(".schema.json"))
           for pkg in ("pagenum", "paramopt")
           for p in resources.files(pkg).joinpath("schemas").iterdir() if p.name.endswith(".schema.json")]


@pytest.mark.parametrize("pkg,name", SCHEMAS, ids=[f"{p}/{n}" for p, n in SCHEMAS])
def test_schema_is_a_valid_schema(pkg, name):
    text = resources.files(pkg).joinpath("schemas", f"{name}.schema.json").read_text()
    Draft7Validator.check_schema(json.loads(text))


def test_the_papers_geometries_validate(shared_dir):
    spec = json.loads(resources.files("paramopt").joinpath("schemas", "geometry.schema.json").read_text())
    for path in sorted((shared_dir / "geometries").glob("*.json")):
        errors = list(Draft7Validator(spec).iter_errors(json.loads(path.read_text())))
        assert not errors, (path.name, errors[0].message)


def test_catalog_lines_validate(tmp_path):
    path = tmp_path / "c.jsonl"
    write_catalog(path, 8, ((p, iter_codes(8, p)) for p in (3, 4, 5)))
    lines = path.read_text().splitlines()
    head = json.loads(resources.files("pagenum").joinpath("schemas", "catalog-header.schema.json").read_text())
    rec = json.loads(resources.files("pagenum").joinpath("schemas", "catalog-record.schema.json").read_text())
    assert not list(Draft7Validator(head).iter_errors(json.loads(lines[0])))
    for line in lines[1:]:
        assert not list(Draft7Validator(rec).iter_errors(json.loads(line)))
    # a record with a field the schema does not know is refused by the schema
    bad = record(PAG.from_code(8, next(iter(iter_codes(8, 3)))), 1)
    bad["colour"] = "red"
    assert list(Draft7Validator(rec).iter_errors(bad))
