"""Deprecated: the writers and readers are in :mod:`paramopt.io` (one module per
file format) and the pictures in :mod:`paramopt.pictures`; the modules of this
package are aliases of those for one release."""
