"""The random PAG sampler, exactly: every decision path of one trial of ``pagenum.random_pag``
is enumerated with its exact probability (fractions), and every PAG of the cell must come out
with probability exactly 1/#cell (after rejection).  A chi-square test cannot see a 10 % bias
in one branch with a few thousand draws; this test sees any bias at all.

How.  The sampler itself runs, driven by a scripted random source: ``randrange(n)`` returns a
*symbolic* integer, uniform on ``[0, n)``, that the code may only compare (``<``) and shift
(``-``); every comparison whose outcome is not yet forced by the interval forks the run (the
run is repeated with each outcome, depth first).  A finished path has probability
``prod(width / n)`` over its ``randrange`` calls, the width being what is left of ``[0, n)``.
Any other use of the value (``int``, indexing, hashing) raises, so the enumeration cannot be
silently wrong.  Rejection: the sampler's module-level ``random_general_layout`` is wrapped so
that a second call in one run (the next trial after a rejected one) stops the path; the
output law is then the law of one trial conditioned on acceptance, which is what the loop
produces.  The listing to compare with is generator G's (``pagenum.iter_codes``), and the
accepted mass is compared with the sampler's exact acceptance rate.

Imported: ``pagenum.random_pag`` (top-level) and, through ``random_pag.__module__``, its own
module (today ``pagenum.theory.sampling``) for ``random_general_layout``, ``_draw``,
``acceptance`` and ``general_count_closed`` (Brown's formula); ``pagenum.iter_codes`` (generator G,
the support); ``pagenum.Cell`` for ``random_element(method="unrank")``.
"""
import random
import sys
from collections import defaultdict
from fractions import Fraction
from math import ceil

import pytest

from pagenum import Cell, iter_codes, random_pag

SAMPLING = sys.modules[random_pag.__module__]

# (b, p, P): P is the size of the general layouts drawn (any P >= p gives uniform PAGs)
CELLS = [(4, 1, 3), (6, 2, 3), (6, 2, 4), (6, 3, 4), (8, 3, 4)]
SLOW_CELLS = [(6, 4, 5), (4, 5, 5), (2, 6, 6), (10, 4, 4)]


class _Fork(Exception):
    pass


class _Rejected(Exception):
    pass


class _Value:
    """An unknown integer of one ``randrange`` call, ``call.lo <= value + shift < call.hi``."""

    def __init__(self, call, shift=0):
        self.call, self.shift = call, shift

    def __lt__(self, c):
        return self.call.run.decide(self.call, c + self.shift)

    def __ge__(self, c):
        return not self < c

    def __gt__(self, c):
        return not self.call.run.decide(self.call, c + self.shift + 1)

    def __le__(self, c):
        return not self > c

    def __sub__(self, c):
        return _Value(self.call, self.shift + c)

    def __add__(self, c):
        return _Value(self.call, self.shift - c)

    def _refuse(self, *args):
        raise TypeError("the sampler used a random value other than by < and -")

    __int__ = __index__ = __hash__ = __eq__ = __ne__ = __bool__ = __float__ = __mul__ = _refuse
    __rsub__ = __radd__ = __mod__ = __floordiv__ = __truediv__ = _refuse


class _Call:
    def __init__(self, run, n):
        self.run, self.n, self.lo, self.hi = run, n, 0, n


class ScriptedRandom(random.Random):
    """A random source whose comparisons follow ``script`` and fork beyond it."""

    def __init__(self, script):
        super().__init__(0)
        self.script, self.pos, self.calls = script, 0, []

    def randrange(self, start, stop=None, step=1):
        assert stop is None and step == 1 and start >= 1
        call = _Call(self, start)
        self.calls.append(call)
        return _Value(call)

    def decide(self, call, c):
        c = ceil(c)                                  # value < c  <=>  value <= ceil(c) - 1
        can_true, can_false = call.lo < min(c, call.hi), max(c, call.lo) < call.hi
        if can_true and can_false:
            if self.pos == len(self.script):
                raise _Fork
            outcome = self.script[self.pos]
            self.pos += 1
        else:
            outcome = can_true
        if outcome:
            call.hi = min(call.hi, c)
        else:
            call.lo = max(call.lo, c)
        return outcome

    def probability(self):
        out = Fraction(1)
        for call in self.calls:
            out *= Fraction(call.hi - call.lo, call.n)
        return out

    def _refuse(self, *args, **kwargs):
        raise AssertionError("the sampler drew randomness other than by randrange(n)")

    random = getrandbits = randint = choice = shuffle = sample = uniform = choices = _refuse


def exact_law(run):
    """``{outcome: probability}`` of ``run(rng)`` over every decision path."""
    law = defaultdict(Fraction)
    stack = [[]]
    while stack:
        script = stack.pop()
        rng = ScriptedRandom(script)
        try:
            outcome = run(rng)
        except _Fork:
            stack.extend((script + [False], script + [True]))
            continue
        except _Rejected:
            outcome = _Rejected
        law[outcome] += rng.probability()
    assert sum(law.values()) == 1
    return law


def pag_law(monkeypatch, b, p, P):
    """The exact law of one trial of ``random_pag(b, p, P=P)``: {code or _Rejected: prob}."""
    original = SAMPLING.random_general_layout
    calls = []

    def one_trial_only(*args, **kwargs):
        calls.append(1)
        if len(calls) > 1:
            raise _Rejected
        return original(*args, **kwargs)

    monkeypatch.setattr(SAMPLING, "random_general_layout", one_trial_only)

    def run(rng):
        calls.clear()
        return random_pag(b, p, rng, P=P).code

    try:
        return exact_law(run)
    finally:
        monkeypatch.setattr(SAMPLING, "random_general_layout", original)


def uniformity_defect(law, support):
    """Largest |P(code | accepted) - 1/#cell| (0 exactly when the sampler is uniform)."""
    accepted = 1 - law.get(_Rejected, 0)
    assert set(law) - {_Rejected} <= set(support), "a code outside the cell was drawn"
    return max(abs(law.get(c, 0) / accepted - Fraction(1, len(support))) for c in support)


def _check_cell(monkeypatch, b, p, P):
    support = list(iter_codes(b, p))
    law = pag_law(monkeypatch, b, p, P)
    assert set(law) - {_Rejected} == set(support)            # every PAG, nothing else
    assert uniformity_defect(law, support) == 0              # each exactly 1/#cell
    assert 1 - law.get(_Rejected, 0) == SAMPLING.acceptance(b, p, P)   # the exact rate


@pytest.mark.parametrize("b,p,P", CELLS)
def test_every_pag_has_probability_exactly_one_over_the_cell(monkeypatch, b, p, P):
    _check_cell(monkeypatch, b, p, P)


@pytest.mark.slow
@pytest.mark.parametrize("b,p,P", SLOW_CELLS)
def test_exact_law_more_cells(monkeypatch, b, p, P):
    _check_cell(monkeypatch, b, p, P)


def test_general_layouts_are_exactly_uniform():
    # one step below: random_general_layout gives each decomposition tree of (R), i.e. each
    # general layout (proofs/counting.md §2), probability exactly 1/G(n, P)
    for n, P in [(2, 3), (3, 3), (3, 4), (1, 4)]:
        law = exact_law(lambda rng, n=n, P=P: _tree(SAMPLING.random_general_layout(n, P, rng)))
        assert len(set(law.values())) == 1, (n, P)
        assert len(law) == SAMPLING.general_count_closed(n, P)      # Brown's formula


def _tree(layout):
    return (layout.kind, tuple(_tree(x) for x in layout.pieces))


# ---------------------------------------------------------------- the test can fail
def _biased_draw(original, kind_from, kind_to, tenths):
    """``_draw`` with a bias in one branch choice: where it picks ``kind_from`` it switches to
    ``kind_to`` with probability tenths/10 (one extra ``randrange(10)``).  Types 2 and 3 have
    the same numbers of pieces, so tenths = 1 turns their 50/50 split into 55/45."""

    def draw(k, q, t, rng):
        kind, pieces = original(k, q, t, rng)
        if kind == kind_from and rng.randrange(10) < tenths:
            kind = kind_to
        return kind, pieces

    return draw


@pytest.mark.parametrize("kind_from,kind_to", [pytest.param("3", "2", marks=pytest.mark.slow), ("2", "3")])
def test_a_55_45_bias_between_types_2_and_3_is_caught(monkeypatch, kind_from, kind_to):
    # (6, 3) has two PAGs; the bias moves their probabilities from 1/2 each by 120/2401
    # (about 0.05: 55/45).  Cells with a symmetry that swaps types 2 and 3, e.g. (6, 2)
    # and (8, 3), do not see this particular bias, so the test uses (6, 3).
    b, p, P = 6, 3, 4
    support = list(iter_codes(b, p))
    monkeypatch.setattr(SAMPLING, "_draw", _biased_draw(SAMPLING._draw, kind_from, kind_to, 1))
    law = pag_law(monkeypatch, b, p, P)
    assert uniformity_defect(law, support) == Fraction(120, 2401)
    with pytest.raises(AssertionError):              # so the exact test of this cell fails
        _check_cell(monkeypatch, b, p, P)
    with pytest.raises(AssertionError):
        _check_cell(monkeypatch, b, p, P)


def test_unrank_sampler_is_a_bijection_on_ranks():
    # random_element(method="unrank") draws one rank uniformly; every rank must give a
    # different PAG of the cell, so each has probability exactly 1/#cell
    class Ranks(random.Random):
        def __init__(self, value):
            super().__init__(0)
            self.value, self.n = value, None

        def randrange(self, n):
            self.n = n
            return self.value

    for b, p in [(6, 4), (8, 4), (2, 7)]:
        support = list(iter_codes(b, p))
        got = []
        for r in range(len(support)):
            rng = Ranks(r)
            got.append(Cell(b, p).random_element(rng, method="unrank").code)
            assert rng.n == len(support)
        assert sorted(got) == support
