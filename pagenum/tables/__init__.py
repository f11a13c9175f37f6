"""Writers of the generated tables in ``tables/`` (never edited by hand):
Table A.3 of the paper, the diagonals, the fewest patches, and the
large counts, the asymptotics, the symmetry classes and the definitions."""
