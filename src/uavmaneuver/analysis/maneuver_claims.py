"""Claims M1-M5 of the paper's extension, and the table of every design under both maneuver sets.

The paper closes by conjecturing that with moves in any direction in 3D the state-action space
grows so much that a deep Q-network may be needed. docs/preregistration.md ("The paper's
extension") turns that into five claims, each one function here of the study's two ensembles
(:mod:`uavmaneuver.ensembles.maneuvers`): the city ensemble's summaries under ``four`` and under
``full``, over the same cities, seeds and channel draws, so that every quantity is paired per
run. Each claim is decided by the claims engine's rules (:func:`~uavmaneuver.analysis.pooling.decide_pairs`:
the pooled two-stage bootstrap interval, every city on its own seeds, the three verdicts), and
its rows have the claims table's columns.

Every quantity is an average throughput over the whole horizon (the ``prefix`` summary's last
duration), bps/Hz, per (city, seed); M4's is a ratio.
"""

import numpy as np
import pandas as pd

from .claim_context import Ensemble, row
from .claims import M4_MARGIN, rule_of
from .ensemble_claims import COLUMNS, share_columns
from .pooling import Pooling, decide_pairs

#: Wording of each claim, as :data:`uavmaneuver.analysis.claims.TEXT`: (claim, metric, measure, rule).
TEXT = {
    "M1": ("The oracle with full out-earns the oracle with four.",
           "oracle (full) - oracle (four), bps/Hz",
           "per seed, difference of the two oracles' average throughputs over the whole horizon", "holds if above 0"),
    "M2": ("Zero-initialised Q-learning's regret against its own oracle is larger with full.",
           "regret of rl against its set's oracle, full minus four, bps/Hz",
           "per seed, (oracle - rl) with full minus (oracle - rl) with four, average throughputs over the horizon",
           "holds if above 0"),
    "M3": ("With full, the Q-network beats tabular Q-learning.", "dqn - rl with full, bps/Hz",
           "per seed, difference of average throughputs over the whole horizon", "holds if above 0"),
    "M4": ("With four, tabular Q-learning does as well as the Q-network, within {margin:.0%}.",
           "dqn / rl - 1 with four (ratio)",
           "per seed, the Q-network's average throughput over the whole horizon divided by rl's, less 1",
           "holds if below {margin}"),
    "M5": ("The expert's pre-training gains more over zero-initialised learning with full.",
           "gain of enhanced_plos over rl, full minus four, bps/Hz",
           "per seed, (enhanced_plos - rl) with full minus (enhanced_plos - rl) with four, average throughputs "
           "over the horizon", "holds if above 0"),
}


def horizon_throughput(summaries, design):
    """(B, S) average throughput of `design` over the whole horizon, bps/Hz."""
    return np.asarray(summaries[f"prefix__{design}"][..., -1], float)


def claim_quantities(four, full):
    """The per-run quantity (B, S) of each claim, from the two sets' summaries."""
    h4, hf = (lambda p: horizon_throughput(four, p)), (lambda p: horizon_throughput(full, p))
    return {
        "M1": hf("oracle") - h4("oracle"),
        "M2": (hf("oracle") - hf("rl")) - (h4("oracle") - h4("rl")),
        "M3": hf("dqn") - hf("rl"),
        "M4": h4("dqn") / h4("rl") - 1.0,
        "M5": (hf("enhanced_plos") - hf("rl")) - (h4("enhanced_plos") - h4("rl")),
    }


def _check_paired(four, full):
    """The two ensembles must hold the same cities and seeds: every quantity is paired per run."""
    for key in ("cities", "seeds"):
        if not np.array_equal(four[key], full[key]):
            raise ValueError(f"maneuvers: the four and full batches differ in {key} "
                             f"({np.asarray(four[key]).tolist()} against {np.asarray(full[key]).tolist()})")


def maneuver_claims_table(four, full, durations, block_slots, cfg, rng):
    """Rows M1-M5, columns :data:`~uavmaneuver.analysis.ensemble_claims.COLUMNS`.

    Parameters
    ----------
    four, full : dict of ndarray
        The study's merged batches of each set (:func:`~uavmaneuver.ensembles.ensemble.merge_batches`):
        ``prefix__<design>`` (B, S, D) and the city keys.
    durations : list of int
        The ``prefix`` durations, slots (the last the horizon).
    block_slots : int
    cfg : dict
        The ``claims`` section (``bootstrap_resamples``; ``moving_average_slots`` is not read).
    rng : numpy.random.Generator
        The parent of every quantity's stream (from a SeedSequence; never advanced).
    """
    _check_paired(four, full)
    pooling = Pooling(rng, int(cfg["bootstrap_resamples"]))
    ens = Ensemble.build(four, durations, block_slots, cfg, pooling)  # its CI wording and shape
    rows = []
    for claim_id, values in claim_quantities(four, full).items():
        rule = rule_of(claim_id, cfg)
        d = decide_pairs(values[None], [None], [("maneuvers", claim_id)], pooling, rule.threshold, rule.side)
        r = row(claim_id, TEXT[claim_id], ens.pooled_text, lambda _: {"margin": M4_MARGIN}, d.pooled, d.holds,
                d.verdict, d.city)
        r.pop("pairs")
        r.update(share_columns(r.pop("city"), ens.n_cities), n_seeds=ens.n_seeds, n_cities=ens.n_cities)
        rows.append(r)
    return pd.DataFrame(rows, columns=list(COLUMNS))


def design_table(batches, rng, resamples):
    """Every design under every set: average throughput and regret against the set's own oracle
    over the horizon, bps/Hz, each with its two-stage bootstrap interval (cities, then seeds).

    Parameters
    ----------
    batches : dict set name -> merged batch (as :func:`maneuver_claims_table`'s)
    rng : numpy.random.Generator
        The parent of every quantity's stream.
    resamples : int

    Returns
    -------
    pandas.DataFrame
        One row per (set, design): ``set``, ``design``, ``throughput``, ``throughput_ci_low``,
        ``throughput_ci_high``, ``regret``, ``regret_ci_low``, ``regret_ci_high`` (bps/Hz),
        ``mean_altitude_m`` (over cities, seeds and slots; the one level where the set has one),
        ``n_cities``, ``n_seeds``.
    """
    pooling, rows = Pooling(rng, int(resamples)), []
    for name, batch in batches.items():
        oracle = horizon_throughput(batch, "oracle")
        for design in [str(p) for p in batch["policies"]]:
            value = horizon_throughput(batch, design)
            t = pooling.interval(value, "maneuvers", "throughput", name, design)
            g = pooling.interval(oracle - value, "maneuvers", "regret", name, design)
            altitude = batch.get(f"altitude__{design}")
            rows.append({"set": name, "design": design, "throughput": t[0], "throughput_ci_low": t[1],
                         "throughput_ci_high": t[2], "regret": g[0], "regret_ci_low": g[1], "regret_ci_high": g[2],
                         "mean_altitude_m": np.nan if altitude is None else float(np.mean(altitude, dtype=float)),
                         "n_cities": value.shape[0], "n_seeds": value.shape[1]})
    return pd.DataFrame(rows)


def altitude_table(batch, block_slots, city_row=0, seed_row=0):
    """One seed's flight height under a layered set: per design and block, the UAV's mean altitude,
    m, on the batch's city `city_row` and seed `seed_row` (fig8's lower panel).

    Returns columns ``city``, ``seed``, ``design``, ``slot`` (the block's first slot), ``altitude_m``.
    """
    frames = []
    for design in [str(p) for p in batch["policies"]]:
        altitude = np.asarray(batch[f"altitude__{design}"][city_row, seed_row], float)
        frames.append(pd.DataFrame({"city": int(batch["cities"][city_row]), "seed": int(batch["seeds"][seed_row]),
                                    "design": design, "slot": np.arange(len(altitude)) * int(block_slots),
                                    "altitude_m": altitude}))
    return pd.concat(frames, ignore_index=True)


__all__ = ["TEXT", "altitude_table", "claim_quantities", "design_table", "horizon_throughput",
           "maneuver_claims_table"]
