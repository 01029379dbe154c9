"""Inference over the joint multiverse (docs/preregistration.md, "Across the joint multiverse, per
claim"): every specification's city effects from the one evaluation of its claims."""

import numpy as np
import pandas as pd
import pytest

from uavmaneuver.analysis.ensemble_claims import city_effects_table, claims_and_pairs, claims_pairs_and_cities
from uavmaneuver.analysis.multiverse import Choices, Specification, claims_settings, specification_table
from uavmaneuver.analysis.multiverse_cities import CITY_EFFECT_COLUMNS, specification_tables
from uavmaneuver.core.streams import stream

CFG = {"convergence_tolerance": 0.05, "final_window_slots": 200, "rl_convergence_band_slots": [300, 600],
       "bootstrap_resamples": 40, "moving_average_slots": 50}
POLICIES = ("rl", "enhanced_plos", "enhanced_los", "enhanced_fitted", "heuristic", "oracle", "static_best", "random")


def summaries(n_cities=4, n_seeds=3, n_blocks=100, block=10, durations=(100, 500, 1000), seed=0):
    """Cities with their own levels and noisy curves, every policy of the engine, a learning sweep."""
    g = np.random.default_rng(seed)
    s = {"cities": np.arange(n_cities), "seeds": np.arange(n_seeds), "durations": np.array(durations),
         "block_slots": np.int64(block), "los_share": np.linspace(0.2, 0.8, n_cities),
         "heuristic_no_los_share": np.linspace(0.5, 0.1, n_cities), "built_share": np.linspace(0.6, 0.1, n_cities)}
    rise = 1 - np.exp(-np.arange(n_blocks) / g.uniform(5, 40, (n_cities, 1, 1)))  # (B, 1, blocks)
    for i, p in enumerate((*POLICIES, "sweep.alpha0.1")):
        curve = (1 + i / 8) * rise + 0.05 * g.normal(size=(n_cities, n_seeds, n_blocks))
        s[f"blocks__{p}"] = curve.astype(np.float32)
        s[f"majority__{p}"] = g.uniform(0.3, 0.9, (n_cities, n_seeds, n_blocks)).astype(np.float32)
        means = np.cumsum(curve, axis=-1) / np.arange(1, n_blocks + 1)
        s[f"prefix__{p}"] = means[..., [n // block - 1 for n in durations]]
    return s


# --- step 1: the city effects beside the claims, from one evaluation ------------------------------------


def test_one_evaluation_gives_the_claims_pairs_and_city_effects():
    s = summaries()
    claims, pairs, cities = claims_pairs_and_cities(s, [100, 500, 1000], 10, CFG, np.random.default_rng(4))
    alone_claims, alone_pairs = claims_and_pairs(s, [100, 500, 1000], 10, CFG, np.random.default_rng(4))
    pd.testing.assert_frame_equal(claims, alone_claims)
    pd.testing.assert_frame_equal(pairs, alone_pairs)
    pd.testing.assert_frame_equal(cities, city_effects_table(s, [100, 500, 1000], 10, CFG, np.random.default_rng(4)))
    assert len(cities) == 4 * len(claims) and cities.effect.notna().all()


def test_every_specification_keeps_its_city_effects_under_its_own_readings():
    """The rows are specification_table's; each specification's city effects are the engine's under
    its analysis readings (a changed smoothing window moves the convergence slots)."""
    choices = Choices({}, {"figures.moving_average_slots": (50, 100), "claims.convergence_tolerance": (0.05, 0.1)},
                      {}, {})
    specs = [Specification("joint", (("figures.moving_average_slots", w), ("claims.convergence_tolerance", 0.05)))
             for w in (50, 100)]
    config = {"claims": {k: v for k, v in CFG.items() if k != "moving_average_slots"},
              "figures": {"moving_average_slots": 50}}
    s = summaries(seed=1)
    rows, cities = specification_tables(specs, lambda spec: s, choices, config, lambda: stream(3, "claims", "boot"))
    pd.testing.assert_frame_equal(rows, specification_table(specs, lambda spec: s, choices, config,
                                                            lambda: stream(3, "claims", "boot")))
    assert tuple(cities.columns) == CITY_EFFECT_COLUMNS
    for spec in specs:
        own = city_effects_table(s, [100, 500, 1000], 10, claims_settings(config, spec, choices),
                                 stream(3, "claims", "boot"))
        mine = cities[cities.spec_id == spec.spec_id].reset_index(drop=True)
        pd.testing.assert_frame_equal(mine[["claim_id", "city", "effect", "verdict"]],
                                      own[["claim_id", "city", "effect", "verdict"]].astype({"claim_id": str}))
        assert set(mine.design) == {"joint"}
    one = cities[cities.claim_id == "1"].groupby("spec_id").effect.apply(list)
    assert one[specs[0].spec_id] != one[specs[1].spec_id]
