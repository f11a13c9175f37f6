"""``python -m paramopt.cli``: the same as ``python -m paramopt``."""
import sys

from . import main

sys.exit(main())
