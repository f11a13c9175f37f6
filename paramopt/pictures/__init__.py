"""The layout picture: drawn from a solution (:mod:`~paramopt.pictures.plot`) and
redrawn from a result folder (:mod:`~paramopt.pictures.redraw`)."""
