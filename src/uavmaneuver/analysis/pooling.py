"""Intervals of the claims' quantities, pooled over an ensemble and city by city, and the
decision of a claim over several pairs.

Every pooled interval is drawn from a stream named by the quantity it estimates
(:func:`quantity_stream`), derived from the table's generator without advancing it: the same
quantity gets the same interval in every table that shows it (a claim and the regret row of the
same design, the regime map's headline level and the claims table), and adding or removing a row
moves no other row's interval. Two methods pool a quantity over cities: the two-stage (cities,
then seeds) bootstrap of the claims table (:func:`uavmaneuver.analysis.stats.nested_mean_ci`), and the t
interval of the city means (``"t"``), which keeps its coverage with the few cities of a regime
map level, where the percentile bootstrap's falls short (docs/preregistration.md, "Small levels").
"""

import hashlib
from dataclasses import dataclass, field

import numpy as np

from ..core.streams import name_key
from .stats import mean_ci, nested_mean_ci
from .verdicts import deciding, every, holds_beyond, in_direction, refuted_beyond, verdict

LEVEL = 0.95
#: How an ensemble's pooled interval is computed: the nested bootstrap, or the t interval of city means.
METHODS = ("nested", "t")


def quantity_stream(rng, *names):
    """The generator of one quantity's resamples: a child of `rng`'s seed sequence keyed by
    `names` (strings or numbers), whatever `rng`'s state. `rng` must come from a SeedSequence
    (``numpy.random.default_rng(seed)`` or :func:`uavmaneuver.core.streams.stream`)."""
    seq = rng.bit_generator.seed_seq
    key = tuple(seq.spawn_key) + tuple(name_key(str(n)) for n in names)
    return np.random.Generator(np.random.SFC64(np.random.SeedSequence(seq.entropy, spawn_key=key)))


@dataclass(frozen=True)
class Pooling:
    """How a table pools: its generator (the parent of every quantity's stream), the bootstrap's
    resamples and the method (:data:`METHODS`)."""

    rng: np.random.Generator
    resamples: int
    method: str = "nested"
    _memo: dict = field(default_factory=dict, compare=False, repr=False)

    def __post_init__(self):
        if self.method not in METHODS:
            raise ValueError(f"pooling method must be one of {METHODS}, got {self.method!r}")

    def interval(self, values, *key):
        """(mean, low, high) of `values` (cities, seeds) pooled over the ensemble; `key` names the
        quantity (its stream)."""
        values = np.ascontiguousarray(values, float)
        memo = (key, values.shape, hashlib.blake2b(values.tobytes(), digest_size=16).digest())
        if memo not in self._memo:  # a quantity several rows show (a claim and its parts) is pooled once
            self._memo[memo] = (city_t_interval(values.mean(axis=1)) if self.method == "t" else
                                nested_mean_ci(values, LEVEL, self.resamples, quantity_stream(self.rng, *key)))
        return self._memo[memo]

    def stream(self, *key):
        return quantity_stream(self.rng, *key)


def city_t_interval(city_values):
    """(mean, low, high): the t interval over cities of one value per city (B,); a point when B is 1."""
    mean, low, high, _ = mean_ci(np.asarray(city_values, float), axis=0, level=LEVEL)
    return float(mean), float(low), float(high)


@dataclass
class Decision:
    """A claim over P pairs that must all hold, decided pooled and in every city.

    ``mean``, ``low``, ``high`` (P,) are the pooled intervals and ``verdicts`` (P,) each pair's
    verdict on its own; ``pick`` the deciding pair; ``holds`` the registered verdict, ``verdict``
    the claim's (one of the three words); ``city`` per city
    (B,): ``label`` (deciding pair), ``effect``, ``ci_low``, ``ci_high``, ``holds``, ``verdict``
    and ``direction`` (every pair's point estimate on the claim's side).
    """

    labels: list
    mean: np.ndarray
    low: np.ndarray
    high: np.ndarray
    verdicts: np.ndarray
    pick: int
    holds: bool
    verdict: str
    city: dict

    @property
    def pooled(self):
        """(label, mean, low, high) of the deciding pair."""
        i = self.pick
        return self.labels[i], float(self.mean[i]), float(self.low[i]), float(self.high[i])

    def pairs(self):
        """Each pair's (label, mean, low, high, verdict, role), for the pairs table: role "deciding"
        for the pair the claim's row shows, else "pair"."""
        return [(label, float(m), float(lo), float(hi), str(v), "deciding" if i == self.pick else "pair")
                for i, (label, m, lo, hi, v) in enumerate(zip(self.labels, self.mean, self.low, self.high,
                                                               self.verdicts))]


def decide_pairs(values, labels, keys, pooling, threshold=0.0, side="above", by="bound"):
    """Decide "for every pair, effect beyond `threshold`" pooled and city by city.

    Parameters
    ----------
    values : ndarray, shape (P, B, S)
        The effect per pair, city and seed (e.g. a paired throughput gain, bps/Hz).
    labels : sequence of P
        What each pair is (a design, a (design, duration) pair, ...), as the tables name it.
    keys : sequence of P tuples
        The name of each pair's quantity (its stream; see :func:`quantity_stream`).
    pooling : Pooling
    threshold : float
    side : {"above", "below"}
        The claim says the effect is above (or below) the threshold.
    by : {"bound", "mean"}
        The deciding pair: the one whose CI reaches furthest to the wrong side (claims over every
        pair) or the one with the worst mean (claims about the worst design: 4, 9, 10). Either
        way the claim is refuted when any pair's interval lies wholly on the wrong side.

    Returns
    -------
    Decision
    """
    values = np.asarray(values, float)
    pooled = np.array([pooling.interval(v, *k) for v, k in zip(values, keys)])  # (P, 3)
    mean, low, high = pooled.T
    pick = int(_pick(mean, low, high, side, by))
    holds = bool(holds_beyond(low[pick], high[pick], threshold, side))
    refuted = refuted_beyond(low, high, threshold, side)
    pairs = np.atleast_1d(verdict(holds_beyond(low, high, threshold, side), refuted))
    return Decision(list(labels), mean, low, high, pairs, pick, holds, verdict(holds, bool(refuted.any())),
                    per_city(values, labels, threshold, side, by))


def per_city(values, labels, threshold=0.0, side="above", by="bound"):
    """Each city decided on its own seeds (t-based CIs over seeds), the deciding pair picked as pooled.

    Parameters as :func:`decide_pairs`. Returns the ``city`` dict of :class:`Decision`.
    """
    mean, low, high, _ = mean_ci(np.asarray(values, float), axis=2, level=LEVEL)  # (P, B) each
    pick = _pick(mean, low, high, side, by)  # (B,)
    b = np.arange(mean.shape[1])
    holds = holds_beyond(low[pick, b], high[pick, b], threshold, side)
    refuted = refuted_beyond(low, high, threshold, side).any(axis=0)
    return {"label": [labels[i] for i in pick], "effect": mean[pick, b], "ci_low": low[pick, b],
            "ci_high": high[pick, b], "holds": holds, "verdict": verdict(holds, refuted),
            "direction": in_direction(mean, threshold, side).all(axis=0)}


def _pick(mean, low, high, side, by):
    """Index of the deciding pair along the first axis."""
    if by == "bound":
        return deciding(mean, low, high, side)
    if by == "mean":
        return np.argmin(mean, axis=0) if side == "above" else np.argmax(mean, axis=0)
    raise ValueError(f"by must be 'bound' or 'mean', got {by!r}")


def conjunction(parts):
    """(holds, verdict, city) of a claim that is the conjunction of `parts` (each a dict with
    ``holds``, ``verdict`` and a ``city`` dict of ``holds``, ``verdict``, ``direction``)."""
    city = {"holds": np.logical_and.reduce([p["city"]["holds"] for p in parts]),
            "verdict": every([p["city"]["verdict"] for p in parts], axis=0),
            "direction": np.logical_and.reduce([p["city"]["direction"] for p in parts])}
    return all(p["holds"] for p in parts), every([p["verdict"] for p in parts]), city
