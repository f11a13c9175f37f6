"""The names of earlier versions keep working for one release, with a DeprecationWarning:
the old module paths (the same objects as the new ones), the old Boundary constructors (the
same boundary as the new ones) and ``steps=n`` without a scheme (the undamped scheme)."""
import importlib
import pathlib
import sys

import numpy as np
import pytest

from paramopt.errors import BoundaryError, SettingsError
from paramopt.geometry.boundary import (
    Boundary,
    fitted_to_points,
    from_control_points,
    polygon,
)
from paramopt.solver.settings import PAPER_STEPS, Settings

MOVED = {"paramopt.export.gismo": "paramopt.io.gismo_multipatch", "paramopt.export.result": "paramopt.io.result_json",
         "paramopt.export.result_versions": "paramopt.io.result_json", "paramopt.export.vtk": "paramopt.io.vtk",
         "paramopt.export.plot": "paramopt.pictures.plot", "paramopt.export.redraw": "paramopt.pictures.redraw",
         "paramopt.export.boundary_report": "paramopt.io.check_json", "paramopt.geometry.svg": "paramopt.io.svg",
         "paramopt.reference.solve": "paramopt.reference.sparse_solve"}
L_CORNERS = [(0, 0), (2, 0), (2, 1), (1, 1), (1, 2), (0, 2)]


@pytest.mark.parametrize("old", sorted(MOVED))
def test_an_old_module_path_is_the_new_module(old):
    sys.modules.pop(old, None)
    with pytest.warns(DeprecationWarning, match=f"{old} is deprecated.*{MOVED[old]}"):
        module = importlib.import_module(old)
    assert module is importlib.import_module(MOVED[old])


def test_the_readers_module_serves_its_names_from_their_new_places():
    from paramopt.geometry import readers
    from paramopt.geometry.limits import check_segment_count
    from paramopt.io.csv_points import csv_boundary_data
    from paramopt.io.gismo_curves import read_gismo_curves

    for name, new in (("check_segment_count", check_segment_count), ("read_gismo_curves", read_gismo_curves),
                      ("csv_boundary_data", csv_boundary_data)):
        with pytest.warns(DeprecationWarning, match=name):
            assert getattr(readers, name) is new
    with pytest.raises(AttributeError):
        getattr(readers, "no_such_name")


def same(a, b):
    return a.b == b.b and all(np.array_equal(s.ctrl, t.ctrl) and np.array_equal(s.knots, t.knots)
                              for s, t in zip(a.segments, b.segments))


def test_the_old_constructors_build_the_same_boundaries(tmp_path):
    from paramopt import examples
    from paramopt.io.gismo_curves import write_boundary

    cases = [("from_arrays", lambda: Boundary.from_arrays([np.array([L_CORNERS[k], L_CORNERS[(k + 1) % 6]], float)
                                                           for k in range(6)]),
              lambda: from_control_points([np.array([L_CORNERS[k], L_CORNERS[(k + 1) % 6]], float)
                                           for k in range(6)])),
             ("polygon", lambda: Boundary.polygon(L_CORNERS), lambda: polygon(L_CORNERS)),
             ("from_points", lambda: Boundary.from_points([np.linspace(L_CORNERS[k], L_CORNERS[(k + 1) % 6], 5)
                                                           for k in range(6)], degree=2, n_ctrl=4),
              lambda: fitted_to_points([np.linspace(L_CORNERS[k], L_CORNERS[(k + 1) % 6], 5) for k in range(6)],
                                       degree=2, n_ctrl=4))]
    folder = pathlib.Path(examples.__file__).parent
    for name in ("hexagon.json", "plate_with_hole.xml", "fillet_bracket_mm.svg", "cam_points.csv"):
        old = {"json": "from_json", "xml": "from_gismo_xml", "svg": "from_svg", "csv": "from_csv"}[name.rsplit(".", 1)[1]]
        cases.append((old, lambda p=folder / name, o=old: getattr(Boundary, o)(p),
                      lambda p=folder / name: Boundary.from_file(p)))
    for name, old, new in cases:
        with pytest.warns(DeprecationWarning, match=f"Boundary.{name}"):
            a = old()
        assert same(a, new()), name
    B = polygon(L_CORNERS)
    with pytest.warns(DeprecationWarning, match="to_gismo_xml"):
        B.to_gismo_xml(tmp_path / "old.xml")
    write_boundary(tmp_path / "new.xml", B)
    assert (tmp_path / "old.xml").read_bytes() == (tmp_path / "new.xml").read_bytes()


def test_from_file_reads_by_the_suffix_else_by_the_contents(tmp_path):
    from paramopt import examples

    folder = pathlib.Path(examples.__file__).parent
    for name in ("hexagon.json", "plate_with_hole.xml", "fillet_bracket_mm.svg"):
        unnamed = tmp_path / name.replace(".", "_")
        unnamed.write_bytes((folder / name).read_bytes())
        assert same(Boundary.from_file(unnamed), Boundary.from_file(folder / name)), name
    path = tmp_path / "domain.step"
    path.write_text("ISO-10303-21;")
    with pytest.raises(BoundaryError, match=r"domain.step: cannot tell the geometry format.*\.json or \.xml"):
        Boundary.from_file(path)


def test_the_scheme_is_explicit():
    assert Settings().scheme == "damped" and Settings().steps is None and Settings().damped
    undamped = Settings(scheme="undamped")
    assert (undamped.steps, undamped.scheme_text) == (PAPER_STEPS, "undamped, 25 steps")
    assert Settings(scheme="undamped", steps=3).steps == 3
    with pytest.warns(DeprecationWarning, match='scheme="undamped"'):
        old = Settings(steps=7)
    assert old == Settings(scheme="undamped", steps=7)
    with pytest.warns(DeprecationWarning):
        assert Settings().but(steps=4) == Settings(scheme="undamped", steps=4)
    assert undamped.but(scheme="damped") == Settings()
    with pytest.raises(SettingsError, match="steps apply to scheme='undamped'"):
        Settings(scheme="damped", steps=3)
    with pytest.raises(SettingsError, match="expected one of damped, undamped"):
        Settings(scheme="lm")
    with pytest.raises(SettingsError, match="whole number"):
        Settings(scheme="undamped", steps=-1)
