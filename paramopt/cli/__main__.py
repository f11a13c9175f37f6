"""``python -m paramopt.cli``: the same as ``python -m paramopt`` (the command line runs only when
this module is run, never when it is imported, e.g. by the API reference)."""
import sys

from . import main

if __name__ == "__main__":
    sys.exit(main())
