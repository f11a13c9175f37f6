"""Small helpers shared by several test files (not tests themselves)."""
from itertools import combinations

import numpy as np

from paramopt.geometry.fitting import greville  # noqa: F401  (re-exported for the tests)


def bilinear_net(space, P00, P10, P01, P11):
    """Control net of the bilinear map through four corners (exact)."""
    xi = greville(space)
    U, V = np.meshgrid(xi, xi, indexing="ij")
    U, V = U[..., None], V[..., None]
    return (np.asarray(P00) * (1 - U) * (1 - V) + np.asarray(P10) * U * (1 - V)
            + np.asarray(P01) * (1 - U) * V + np.asarray(P11) * U * V)


def even_gap_sequences(n, k):
    """Step 1 of Appendix A.2 by brute force: f_1 < ... < f_k in 1..n leaving
    only even gaps (before f_1, between, after f_k)."""
    out = []
    for f in combinations(range(1, n + 1), k):
        cuts = (0,) + f + (n + 1,)
        if all((hi - lo - 1) % 2 == 0 for lo, hi in zip(cuts, cuts[1:])):
            out.append(f)
    return out


def run_main(main, args, capsys=None):
    """Run a command's ``main(args)`` in-process: ``(exit code, stdout, stderr)``.
    argparse's SystemExit becomes its code; any other exception propagates,
    so a traceback fails the calling test."""
    import contextlib
    import io

    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            code = main(list(args))
        except SystemExit as exc:
            code = exc.code if isinstance(exc.code, int) else 2
    return code, out.getvalue(), err.getvalue()


def snapshot(folder):
    """Every path below ``folder`` (relative) with its size and modification time."""
    import pathlib

    root = pathlib.Path(folder)
    return {str(p.relative_to(root)): (p.stat().st_size, p.stat().st_mtime_ns) if p.is_file() else None
            for p in root.rglob("*")} if root.exists() else {}


def reseal(path, mutate):
    """Rewrite a catalog with its body lines changed by ``mutate(list of lines)``
    and its header's count, cells and digest recomputed to match: a damaged file
    that the digest alone cannot catch."""
    import hashlib
    import json
    import pathlib

    path = pathlib.Path(path)
    lines = path.read_text().splitlines(keepends=True)
    header, body = json.loads(lines[0]), mutate(lines[1:])
    cells = {}
    for line in body:
        try:
            p = json.loads(line)["p"]
        except (ValueError, KeyError, TypeError):
            continue
        cells[str(p)] = cells.get(str(p), 0) + 1
    if sum(cells.values()) == len(body):
        header["cells"] = cells
    header["count"] = len(body)
    header["sha256"] = hashlib.sha256("".join(body).encode()).hexdigest()
    path.write_text(json.dumps(header, separators=(",", ":")) + "\n" + "".join(body))
    return path


def nth_pag(b, p, ident):
    """The PAG ``(b|p|ident)``: the ``ident``-th (1-based) of generator G's catalog order."""
    from pagenum import iter_pags

    for k, pag in enumerate(iter_pags(b, p), 1):
        if k == ident:
            return pag
    raise LookupError((b, p, ident))


def slow_params(params, slow):
    """``params`` for ``pytest.mark.parametrize``, those in ``slow`` marked slow (same test ids): the
    fast set (``-m "not slow"``) keeps the others."""
    import pytest

    return [pytest.param(*(v if isinstance(v, tuple) else (v,)), marks=pytest.mark.slow) if v in slow else v
            for v in params]
