"""The commands that regenerate the paper's tables of the parameterization: ``paramopt table1``
(``tables/table1.md``, Table 1: hexagon, tunnel and yacht, §4.1) and ``paramopt table2``
(``tables/table2.md``, Table 2: the further examples of §4.2).  A table's own file is rewritten; a
file of the same name that the tools did not write is refused (:mod:`pagenum.io.outputs`).
"""
from __future__ import annotations

from pagenum.cli.options import add_table_outputs, add_workers, set_command


def cmd_table1(*, out_dir, force, quiet):
    """``paramopt table1``: ``table1.md`` in ``out_dir``."""
    from ..paper.table1 import write_table1

    print(f"wrote {write_table1(out_dir, quiet=quiet, force=force)}")


def cmd_table2(*, out_dir, workers, force, quiet):
    """``paramopt table2``: ``table2.md`` in ``out_dir``, its solves on ``workers`` processes."""
    from ..paper.table2 import write_table2

    print(f"wrote {write_table2(out_dir, workers=workers, quiet=quiet, force=force)}")


def add_table1(sub):
    c = sub.add_parser("table1", help="regenerate tables/table1.md (Table 1 of the paper)")
    add_table_outputs(c)
    set_command(c, cmd_table1)


def add_table2(sub):
    c = sub.add_parser("table2", help="regenerate tables/table2.md (Table 2 of the paper)")
    add_table_outputs(c)
    add_workers(c, "worker processes (default 1)")
    set_command(c, cmd_table2)


PARSERS = {"table1": add_table1, "table2": add_table2}
