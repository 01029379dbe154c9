"""What every claim function reads (:class:`Ensemble`) and the one shape of a claims-table row.

A claim function (:mod:`uavmaneuver.analysis.paper_claims`, :mod:`uavmaneuver.analysis.our_claims`) takes an
:class:`Ensemble` and returns its rows, built by :func:`row` or :func:`pairs_row`: no claim reads
another's state. The summaries are those of :mod:`uavmaneuver.analysis.ensemble_claims` (its module
docstring lists them).
"""

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from ..core.progress import log
from ..names import CITY_POLICIES, FAIR_POLICIES, SWEEP_PREFIX
from .claims import describe, kind, source
from .convergence_claims import measure
from .pooling import Pooling, decide_pairs


@dataclass
class Ensemble:
    """One ensemble's summaries within the horizon, and how its claims are pooled.

    ``durations`` are the flight durations N of the ``prefix__`` arrays (slots, the last the
    horizon); ``present`` the designs it has (the registry's, then plug-ins); ``cfg`` the
    ``claims`` config section with ``moving_average_slots``.
    """

    summaries: dict
    durations: list
    block_slots: int
    cfg: dict
    pooling: Pooling

    @classmethod
    def build(cls, summaries, durations, block_slots, cfg, pooling):
        summaries, durations = within_horizon(summaries, durations, block_slots)
        return cls(summaries, durations, int(block_slots), cfg, pooling)

    @cached_property
    def convergence(self):
        """The learners' convergence slots (:class:`uavmaneuver.analysis.convergence_claims.Convergence`),
        measured once for claims 1-4."""
        return measure(self.summaries, self.block_slots, self.cfg, self.pooling)

    @property
    def n_cities(self):
        return self.summaries["blocks__rl"].shape[0]

    @property
    def n_seeds(self):
        return self.summaries["blocks__rl"].shape[1]

    @property
    def horizon_slots(self):
        return self.durations[-1]

    @property
    def present(self):
        s = self.summaries
        plugins = [str(p) for p in s.get("policies", [])
                   if str(p) not in CITY_POLICIES + FAIR_POLICIES and not str(p).startswith(SWEEP_PREFIX)]
        return [p for p in CITY_POLICIES if f"prefix__{p}" in s] + plugins

    def gain(self, design, reference, n=None):
        """(B, S) paired gain in average throughput over the first `n` slots (default the horizon),
        bps/Hz, and the name of that quantity (its stream; the horizon is named "horizon", so that
        a table that does not know its length, the fairness table's regret, names it alike)."""
        n = self.horizon_slots if n is None else n
        d = self.durations.index(n)
        s = self.summaries
        label = "horizon" if n == self.horizon_slots else n
        return s[f"prefix__{design}"][..., d] - s[f"prefix__{reference}"][..., d], ("gain", design, reference, label)

    def gains(self, pairs, n=None):
        """Values (P, B, S) and keys of the gains of (design, reference) `pairs` at duration `n`."""
        values, keys = zip(*(self.gain(p, r, n) for p, r in pairs))
        return np.asarray(values), list(keys)

    @property
    def pooled_text(self):
        """How a paired quantity's CIs are computed, as the definition column says it."""
        r = self.pooling.resamples
        if self.n_cities == 1:
            return f"95% CI by a bootstrap over seeds ({r} resamples)"
        if self.pooling.method == "t":
            return ("pooled: 95% t interval over the city means (cities - 1 degrees of freedom); per city: t-based "
                    "95% CI over its seeds")
        return (f"pooled: 95% CI by a two-stage bootstrap (cities, then seeds within each; {r} resamples); "
                "per city: t-based 95% CI over its seeds")

    @property
    def convergence_text(self):
        """How the convergence claims' CIs are computed."""
        r = self.pooling.resamples
        if self.n_cities == 1:
            return f"on the seed-mean curves; 95% CI by a paired bootstrap over seeds ({r} resamples)"
        pooled = ("95% t interval over the city values" if self.pooling.method == "t"
                  else "95% CI by a bootstrap over cities")
        return (f"per city on its seed-mean curves in {self.block_slots}-slot blocks; pooled: the mean over cities, "
                f"{pooled}; per city: 95% CI by a paired bootstrap over its seeds ({r} resamples each)")


def within_horizon(summaries, durations, block_slots):
    """`durations` and the summaries without the durations past the horizon (the horizon itself
    is one), which are dropped with a note in the log; the summaries may hold them or not."""
    durations = [int(n) for n in durations]
    horizon = summaries["blocks__rl"].shape[-1] * int(block_slots)
    columns = summaries["prefix__rl"].shape[-1]
    keep = [n <= horizon for n in durations]
    if columns not in (len(durations), sum(keep)):
        raise ValueError(f"figures.durations {durations}: summaries of {columns} durations")
    if not all(keep):
        log.info("claims: durations %s lie past the horizon (%d slots) and are dropped",
                 [n for n, k in zip(durations, keep) if not k], horizon)
        if columns == len(durations):
            summaries = {k: v[..., keep] if k.startswith("prefix__") else v for k, v in summaries.items()}
        durations = [n for n, k in zip(durations, keep) if k]
    if not durations or durations[-1] != horizon:
        raise ValueError(f"figures.durations {durations}: the last must be the horizon ({horizon} slots)")
    return summaries, durations


def row(claim_id, text, ci, fields, pooled, holds, verdict, city, holds_at="", censored_share=np.nan, pairs=None):
    """One claims-table row (a dict; ``city`` and ``pairs`` are popped by the table builders).

    Parameters
    ----------
    claim_id : str
    text : tuple
        The claim's wording (:data:`uavmaneuver.analysis.claims.TEXT` entry).
    ci : str
        The CI method, for the definition column.
    fields : callable(label) -> dict
        Format fields of the wording for a deciding pair's label.
    pooled : (label, value, low, high)
    holds : bool
        The registered verdict.
    verdict : str
        One of :data:`uavmaneuver.analysis.verdicts.VERDICTS`.
    city : dict
        Per city (B,): ``label``, ``effect``, ``ci_low``, ``ci_high``, ``holds``, ``verdict``, ``direction``.
    pairs : list, optional
        Every pair the claim is decided on, as :meth:`uavmaneuver.analysis.pooling.Decision.pairs` gives
        them; default the deciding pair alone, with the row's verdict.
    """
    pairs = pairs if pairs is not None else [(*pooled, str(verdict), "deciding")]
    claim, metric, definition = describe(text, ci, **fields(pooled[0]))
    city = dict(city, metric=[describe(text, ci, **fields(label))[1] for label in city["label"]])
    return {"claim_id": str(claim_id), "claim": claim, "metric": metric, "definition": definition,
            "value": pooled[1], "ci_low": pooled[2], "ci_high": pooled[3], "holds": bool(holds),
            "verdict": str(verdict), "source": source(claim_id), "kind": kind(claim_id), "holds_at": holds_at,
            "censored_share": censored_share, "city": city, "pairs": pairs}


def pairs_row(ens, claim_id, text, values, labels, keys, fields, by="bound", threshold=0.0, side="above"):
    """The row of a claim over several pairs, decided by :func:`uavmaneuver.analysis.pooling.decide_pairs`."""
    d = decide_pairs(values, labels, keys, ens.pooling, threshold, side, by)
    return row(claim_id, text, ens.pooled_text, fields, d.pooled, d.holds, d.verdict, d.city, pairs=d.pairs())
