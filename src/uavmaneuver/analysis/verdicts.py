"""The verdict rules: when an interval says a claim holds, is refuted, or shows neither.

A claim is decided from a confidence interval of its effect. It *holds* when the interval lies
wholly where the claim says the effect is (the rule registered with each claim, the ``holds``
column of every claims table); it is *refuted* when the interval lies wholly where the claim says
the effect is not; otherwise the data do *not show* it either way. A claim over several pairs
("every design at every duration") holds when every pair's interval does (the deciding pair is the
one whose interval reaches furthest towards the wrong side) and is refuted by one pair refuted. A
conjunction of parts holds when every part holds and is refuted when any part is.

The rules are plain functions of interval bounds, so that each can be tested on known answers,
and every table, figure and sentence takes its verdict words from here (:func:`word`).
Registered in docs/preregistration.md ("Three verdicts"); numpy only.
"""

import numpy as np

HOLDS, REFUTED, NOT_SHOWN = "holds", "refuted", "not shown"
#: The three verdicts, in the order tables count them.
VERDICTS = (HOLDS, REFUTED, NOT_SHOWN)
#: The word for a verdict that was not decided (a missing cell).
UNDECIDED = "n/a"
#: Sides of a threshold claim: the effect is claimed to lie above the threshold, or below it.
SIDES = ("above", "below")


def above(low, threshold=0.0):
    """A claim "effect > threshold" holds when its CI's lower bound is strictly above the threshold."""
    return np.asarray(low) > threshold


def inside(low, high, band):
    """A claim stated as a band ("about 4,000 slots") holds when the whole CI lies inside it."""
    lo, hi = band
    return (lo <= np.asarray(low)) & (np.asarray(high) <= hi)


def holds_beyond(low, high, threshold, side="above"):
    """The registered rule of a threshold claim: the whole CI beyond `threshold` on `side`
    (strictly above it, or strictly below it)."""
    _check_side(side)
    return above(low, threshold) if side == "above" else np.asarray(high) < threshold


def refuted_beyond(low, high, threshold, side="above"):
    """A threshold claim is refuted when its whole CI lies on the other side: for "effect >
    threshold" the upper bound is at most the threshold, for "effect < threshold" the lower bound
    is at least it."""
    _check_side(side)
    return np.asarray(high) <= threshold if side == "above" else np.asarray(low) >= threshold


def outside(low, high, band):
    """A band claim is refuted when its whole CI lies outside the band (below or above it)."""
    lo, hi = band
    return (np.asarray(high) < lo) | (np.asarray(low) > hi)


def in_direction(mean, threshold, side="above"):
    """Whether a point estimate lies on the side the claim says (no interval: the effect's sign)."""
    _check_side(side)
    return np.asarray(mean) > threshold if side == "above" else np.asarray(mean) < threshold


def verdict(holds, refuted):
    """The verdict word(s) from the registered ``holds`` and the refutation test, elementwise.

    A claim that holds is never also refuted by the rules above (its interval cannot lie on both
    sides); should a caller pass both, ``holds`` wins, so the registered verdict is never changed.

    Returns
    -------
    str for scalars, else ndarray of str with the broadcast shape
    """
    out = np.where(holds, HOLDS, np.where(refuted, REFUTED, NOT_SHOWN))
    return str(out) if out.ndim == 0 else out


def every(verdicts, axis=0):
    """The verdict of "every one of these" from its members' verdicts along `axis`: holds when every
    member holds, refuted when any member is refuted, else not shown (conjunctions of parts, and
    claims over several pairs)."""
    v = np.asarray(verdicts)
    holds = (v == HOLDS).all(axis=axis)
    return verdict(holds, (v == REFUTED).any(axis=axis))


def deciding(mean, low, high=None, side="above", axis=0):
    """Which of several pairs that must all hold decides the verdict: the one whose CI reaches
    furthest towards the wrong side (the lowest lower bound for "effect > threshold", the highest
    upper bound for "effect < threshold"), not the one with the worst mean.

    Parameters
    ----------
    mean, low, high : ndarray, shape (P, ...)
        Each pair's mean and CI bounds along `axis` (`high` is needed for ``side="below"``).

    Returns
    -------
    int or ndarray of int: the index of the deciding pair (the first of ties)
    """
    _check_side(side)
    return np.argmin(np.asarray(low), axis=axis) if side == "above" else np.argmax(np.asarray(high), axis=axis)


def word(value):
    """How every table and sentence writes a verdict: one of :data:`VERDICTS` as it is, and an
    empty cell (None, NaN, "") as :data:`UNDECIDED`. Anything else is an error, so that no table
    can print a fourth word (a ``holds`` flag is turned into a verdict by :func:`verdict`)."""
    if value is None or (isinstance(value, float) and np.isnan(value)):
        return UNDECIDED
    text = str(value).strip()
    if text in VERDICTS:
        return text
    if text in ("", "nan"):
        return UNDECIDED
    raise ValueError(f"not a verdict: {value!r} (verdicts are {', '.join(VERDICTS)})")


#: A verdict as the predicate of a sentence about one claim, and about several ("claim II holds",
#: "claims I and IV are refuted").
PREDICATES = {HOLDS: ("holds", "hold"), REFUTED: ("is refuted", "are refuted"),
              NOT_SHOWN: ("is not shown", "are not shown"), UNDECIDED: ("is undecided", "are undecided")}


def predicate(value, n=1):
    """The verdict `value` (:func:`word`'s input) as a sentence's predicate for `n` claims."""
    return PREDICATES[word(value)][n != 1]


def parse_flag(value):
    """A ``holds`` cell as a bool (None when empty or not a truth value): a CSV round trip turns
    booleans into strings when a column has gaps, so the cell is parsed, never trusted."""
    if value is None:
        return None
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    if isinstance(value, (int, np.integer, float, np.floating)):
        return None if isinstance(value, (float, np.floating)) and np.isnan(value) else bool(value)
    text = str(value).strip().lower()
    return {"true": True, "t": True, "yes": True, "1": True,
            "false": False, "f": False, "no": False, "0": False}.get(text)


def counts(verdicts):
    """How many of `verdicts` are of each word: a dict over :data:`VERDICTS` (zeros included)."""
    values = [word(v) for v in verdicts]
    return {w: sum(v == w for v in values) for w in VERDICTS}


def _check_side(side):
    if side not in SIDES:
        raise ValueError(f"side must be one of {SIDES}, got {side!r}")
