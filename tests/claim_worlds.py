"""Small synthetic city ensembles whose curves change over time, for the verdict-rule tests.

Six cities (two groups of three) and six seeds, 100 blocks of 10 slots (a 1,000-slot horizon),
flight durations N = 100, 200, 500, 1000. Each design's curve is the ensemble's base level plus a
value per *segment* of blocks: [0, 10), [10, 20), [20, 50), [50, 100), so that the mean over the
first N slots is a weighted mean a reader can work out by hand:

    P(100) = s1,  P(200) = (s1 + s2) / 2,  P(500) = (s1 + s2 + 3 s3) / 5,
    P(1000) = (s1 + s2 + 3 s3 + 5 s4) / 10.

The base level rises in steps every 10 blocks (the users walk into better spots) and is shared by
every design, so paired differences keep only the segment values and the noise put in on purpose.
Values are dyadic fractions, so block means and prefix means are exact in float32 and float64.
"""

import numpy as np

B, S, BLOCK, N_BLOCKS = 6, 6, 10, 100
DURATIONS = [100, 200, 500, 1000]
WIDTHS = (10, 10, 30, 50)  # blocks per segment
#: Cities 3, 4, 5 form the second group.
G1 = np.arange(B) >= 3
#: A per-seed sign pattern of mean 0 in every city: seeds' noise that cancels in each city's mean.
WOBBLE = np.array([1, -1, 1, -1, -1, 1], float)
CFG = {"convergence_tolerance": 0.05, "final_window_slots": 200, "rl_convergence_band_slots": [300, 600],
       "bootstrap_resamples": 300, "moving_average_slots": 50}
#: Every policy the engine reads; designs not under study keep these segment values.
DEFAULT = {"rl": 0.0, "enhanced_plos": 0.0, "enhanced_los": 0.0, "enhanced_fitted": 0.0, "heuristic": -0.5,
           "oracle": 3.0, "static_best": -1.0, "random": -2.0}


def group(first, second):
    """(B, 1, 1): `first` in cities 0-2, `second` in cities 3-5."""
    return np.where(G1, second, first)[:, None, None].astype(float)


def seeds(amplitude, where=True):
    """(B, S, 1): +-`amplitude` by seed (mean 0 in every city), in the cities `where` (B,) only."""
    return (amplitude * WOBBLE[None, :, None] * np.broadcast_to(where, (B,))[:, None, None]).astype(float)


def piecewise(s1, s2, s3, s4):
    """(B, S, N_BLOCKS) curve equal to each segment's value (scalars or (B, S, 1) arrays) in its segment."""
    parts = [np.broadcast_to(np.asarray(v, float), (B, S, 1)) for v in (s1, s2, s3, s4)]
    return np.repeat(np.concatenate(parts, axis=-1), WIDTHS, axis=-1)


def base_level():
    """(B, S, N_BLOCKS): 8 + a city level + a seed level + 1/16 more every 10 blocks."""
    return (8 + np.arange(B)[:, None, None] / 4 + np.arange(S)[None, :, None] / 8
            + (np.arange(N_BLOCKS) // 10)[None, None, :] / 16)


def properties(n=B):
    """Per-city properties (los_share, heuristic_no_los_share, built_share), distinct per city."""
    return {"los_share": np.linspace(0.2, 0.7, n), "heuristic_no_los_share": np.linspace(0.5, 0.25, n),
            "built_share": np.linspace(0.6, 0.35, n)}


def summarise(rates, majority=None, durations=DURATIONS, cities=None):
    """Summaries as a city batch stores them, from (B, S, N_BLOCKS) block rates per policy: the prefix
    means over the first N slots (every slot of a block has the block's rate), the block rates and
    the share of each block's slots with a majority of users in LoS (1 unless given)."""
    out = {"cities": np.arange(B) if cities is None else np.asarray(cities), "seeds": np.arange(S)}
    for p, r in rates.items():
        r = np.ascontiguousarray(np.broadcast_to(r, (B, S, N_BLOCKS)), dtype=np.float32)
        mean_to = np.cumsum(r, axis=-1, dtype=float) / np.arange(1, N_BLOCKS + 1)
        out[f"prefix__{p}"] = mean_to[..., [n // BLOCK - 1 for n in durations]]
        out[f"blocks__{p}"] = r
        m = (majority or {}).get(p)
        out[f"majority__{p}"] = np.ones_like(r) if m is None else np.asarray(m, np.float32)
    out.update(properties(len(out["cities"])))
    return out


def world(deltas, majority=None, durations=DURATIONS, cities=None):
    """Summaries of base level + segment deltas: `deltas` maps policy -> (B, S, N_BLOCKS) curve or
    scalar; the policies of :data:`DEFAULT` not named get their default offset."""
    base = base_level()
    curves = {p: base + np.broadcast_to(v, (B, S, N_BLOCKS)) for p, v in {**DEFAULT, **deltas}.items()}
    return summarise(curves, majority, durations, cities)


def by_id(table):
    """{claim_id: row} of a claims table."""
    return {r.claim_id: r for r in table.itertuples()}


def by_metric(table, metric):
    """The one row of `table` whose metric is `metric` (rows whose ids are not stable: regret, thesis)."""
    rows = table[table.metric == metric]
    assert len(rows) == 1, (metric, table.metric.tolist())
    return rows.iloc[0]
