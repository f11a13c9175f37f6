"""The old names of renamed modules and errors keep working for one release, each with a
DeprecationWarning that names the new place, and give the very object of the new name."""
import importlib
import warnings

import pytest

from pagenum.deprecation import PagDeprecationWarning

MOVED = [  # old module, new module, a name it holds
    ("pagenum.generators.g", "pagenum.generators.canonical_growth", "iter_codes"),
    ("pagenum.generators.t", "pagenum.generators.tree_gluing", "iter_codes_tree"),
    ("pagenum.generators.ternary", "pagenum.generators.ternary_trees", "count_ternary_trees"),
    ("pagenum.generators.shards", "pagenum.generators.parallel_listing", "iter_codes_sharded"),
    ("pagenum.generators.valid", "pagenum.generators.pattern_rules", "PatternRules"),
    ("pagenum.model.corners", "pagenum.model.corner_pattern", "CornerPattern"),
    ("pagenum.tables.fewest", "pagenum.tables.fewest_table", "write_fewest_table"),
    ("pagenum.tables.diagonals", "pagenum.tables.diagonals_table", "write_diagonal_table"),
    ("pagenum.tables.asymptotics", "pagenum.tables.asymptotics_table", "write_asymptotics_table"),
    ("pagenum.tables.symmetry", "pagenum.tables.symmetry_table", "write_symmetry_table"),
]
RENAMED = [  # module, old name, new name
    ("pagenum", "PAGError", "InvalidPAGError"),
    ("pagenum.errors", "PAGError", "InvalidPAGError"),
    ("paramopt.paper.valid_counts", "count_valid", "count_valid_in_catalog"),
]


def _warned_get(module, name):
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        obj = getattr(importlib.import_module(module), name)
    assert [w.category for w in caught] == [PagDeprecationWarning], (module, name)  # a DeprecationWarning
    return obj, str(caught[0].message)


@pytest.mark.parametrize("old,new,name", MOVED)
def test_moved_module(old, new, name):
    obj, message = _warned_get(old, name)
    assert obj is getattr(importlib.import_module(new), name)
    assert f"{new}.{name}" in message
    with pytest.raises(AttributeError, match=new):
        importlib.import_module(old).no_such_name


@pytest.mark.parametrize("module,old,new", RENAMED)
def test_renamed_name(module, old, new):
    obj, message = _warned_get(module, old)
    assert obj is getattr(importlib.import_module(module), new) and new in message


def test_the_old_error_name_still_catches():
    from pagenum import Cell, PagError

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)
        from pagenum import PAGError
    assert issubclass(PAGError, PagError)
    with pytest.raises(PAGError):
        Cell(8, 5).rank(Cell(8, 6).unrank(0))
