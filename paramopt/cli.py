"""Command line ``paramopt`` (grows with the search issue): ``paramopt table1``."""
from __future__ import annotations

import argparse
import sys


def cmd_table1(args):
    from .table1 import write_table1

    print(f"wrote {write_table1(args.out_dir, quiet=args.quiet)}")


def build_parser():
    ap = argparse.ArgumentParser(prog="paramopt", description="Multi-patch parameterization over PAGs (§3).")
    ap.add_argument("-q", "--quiet", action="store_true", help="no progress bars")
    sub = ap.add_subparsers(dest="command", required=True)
    c = sub.add_parser("table1", help="regenerate tables/table1.md (Table 1 of the paper)")
    c.add_argument("--out-dir", default="tables")
    c.set_defaults(func=cmd_table1)
    return ap


def main(argv=None):
    args = build_parser().parse_args(argv)
    try:
        args.func(args)
    except (ValueError, OSError) as exc:
        print(f"paramopt: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("paramopt: interrupted; no partial output was left", file=sys.stderr)
        return 130
    return 0


if __name__ == "__main__":
    sys.exit(main())
