"""Each multiverse specification's claims and its cities' own effects, from one evaluation of the
claims engine per specification: the rows of ``specifications.csv`` and, beside them, every
city's effect of every claim row, which the inference over the joint multiverse reads
(:mod:`uavmaneuver.analysis.multiverse_inference`; docs/preregistration.md, "Across the joint
multiverse, per claim").

Kept apart from :mod:`uavmaneuver.analysis.multiverse`, which the simulation jobs import: a
change here reruns the multiverse's claims jobs, never its simulations.
"""

import pandas as pd

from .ensemble_claims import claims_pairs_and_cities
from .multiverse import claims_settings, specification_rows

#: Columns of a claims job's city effects (``parts/<design>/<group>.cities.csv``): the
#: specification, then the claims engine's per-city columns (:data:`~.ensemble_claims.CITY_COLUMNS`)
#: that say what the city's effect is.
CITY_EFFECT_COLUMNS = ("spec_id", "design", "claim_id", "city", "metric", "effect", "ci_low", "ci_high", "holds",
                       "verdict")


def specification_tables(specs, summaries, choices, config, rng_of):
    """(rows, cities): ``specifications.csv`` rows of `specs` and their cities' effects, each
    specification decided once by the claims engine under its analysis readings.

    Parameters as :func:`uavmaneuver.analysis.multiverse.specification_table`, whose rows the first
    table is: a fresh bootstrap stream for each specification (the headline's).

    Returns
    -------
    rows : DataFrame
        As :func:`~uavmaneuver.analysis.multiverse.specification_table`.
    cities : DataFrame
        Columns :data:`CITY_EFFECT_COLUMNS`, one row per (specification, claim row, city): the
        city's own effect (in the claim's unit) of its deciding pair, with the city's interval
        over its seeds and verdict, as ``aggregates/city_effects.csv`` has them for the headline.
    """
    rows, cities = [], []
    for spec in specs:
        batch = summaries(spec)
        claims, _, effects = claims_pairs_and_cities(batch, [int(n) for n in batch["durations"]],
                                                     int(batch["block_slots"]), claims_settings(config, spec, choices),
                                                     rng_of())
        rows.append(specification_rows(spec, claims, choices))
        effects = effects.assign(spec_id=spec.spec_id, design=spec.design, claim_id=effects.claim_id.astype(str))
        cities.append(effects[list(CITY_EFFECT_COLUMNS)])
    return pd.concat(rows, ignore_index=True), pd.concat(cities, ignore_index=True)
