"""The multiverse: the claims decided under every pre-registered reading of the paper's open choices.

The ``multiverse`` config section lists each open choice by its config key path with its
readings, the pre-registered one first (docs/preregistration.md, "The multiverse"). A specification is
one reading of every choice. Three designs: *one at a time* (every other reading of one choice on
the headline ensemble), *joint* (a seeded sample of full combinations on cities of their own) and
*favourable_fresh* (the joint specification under which most of the paper's claims hold, on fresh
cities). Simulation choices change what is simulated; analysis-only choices only the claims
computed from the stored per-seed curves. Specifications change no random stream (their cities,
walks, channel and exploration draws are keyed by the same names), so they are paired; every
specification's claims use the headline's bootstrap stream, so the pre-registered specification
gives the headline's table number for number (its numbered claims: the fairness claims F1-F3 are
decided on the headline's fair runs, which no specification runs). The choices, readings and
designs were committed (commit f667654) before any multiverse run.

This module decides the claims under each specification; the config's choices are
:mod:`~uavmaneuver.analysis.multiverse_choices`, the cutting into jobs
:mod:`~uavmaneuver.analysis.multiverse_jobs`, the robustness of each claim
:mod:`~uavmaneuver.analysis.multiverse_robustness` and the check against the committed digest
:mod:`~uavmaneuver.analysis.multiverse_compare`; their names are importable from here.

Specifications are named by a hash of their readings (:func:`~uavmaneuver.core.keypaths.spec_id`)
rather than by ``snakemake.utils.Paramspace`` patterns: Paramspace makes one job per combination
with one wildcard per parameter, while here a job runs every specification sharing a city build
(many combinations), and a name of six to nine ``key~value`` parts would not fit a table cell.
"""

import pandas as pd

from ..core.keypaths import same_reading
from .multiverse_choices import (
    ANALYSIS_KEYS,
    DESIGNS,
    WINDOWS,
    Choices,
    MultiverseUnavailable,
    Specification,
    specification,
)
from .multiverse_compare import DIGEST_COLUMNS, compare_robustness, robustness_digest
from .multiverse_jobs import city_chunks, city_groups, pack, unpack
from .multiverse_robustness import (
    PAPER_CLAIMS,
    ROBUSTNESS_COLUMNS,
    curve_table,
    pick_favourable,
    robustness_table,
    wording,
)

__all__ = ["ANALYSIS_KEYS", "CLAIM_COLUMNS", "DESIGNS", "DIGEST_COLUMNS", "PAPER_CLAIMS", "ROBUSTNESS_COLUMNS",
           "WINDOWS", "Choices", "MultiverseUnavailable", "Specification", "city_chunks", "city_groups",
           "claims_settings", "compare_robustness", "curve_table", "pack", "pick_favourable", "robustness_digest",
           "robustness_table", "same_reading", "specification", "specification_rows", "specification_table", "unpack",
           "wording"]

#: Columns of ``specifications.csv`` after the one per choice.
CLAIM_COLUMNS = ("claim_id", "source", "value", "ci_low", "ci_high", "holds", "verdict", "n_cities", "n_seeds",
                 "share_of_cities_holding")


def claims_settings(config, spec, choices):
    """The claims engine's settings under `spec`'s analysis readings: the ``claims`` section
    plus ``moving_average_slots``, as the headline's claims rule passes them."""
    out = {**config["claims"], "moving_average_slots": config["figures"]["moving_average_slots"]}
    for path, value in spec.analysis(choices):
        out[ANALYSIS_KEYS[path]] = value
    return out


def specification_rows(spec, table, choices):
    """`table` (the claims engine's) as rows of ``specifications.csv`` for `spec`."""
    rows = table[list(CLAIM_COLUMNS)].copy()
    rows["claim_id"] = rows["claim_id"].astype(str)
    readings = dict(spec.readings)
    front = pd.DataFrame({"spec_id": spec.spec_id, "design": spec.design,
                          **{k: [readings[k]] * len(rows) for k in choices.keys}}, index=rows.index)
    return pd.concat([front, rows], axis=1)


def specification_table(specs, summaries, choices, config, rng_of):
    """``specifications.csv`` rows of `specs`, each decided by the one claims engine.

    Parameters
    ----------
    specs : list of Specification
    summaries : callable(spec) -> merged city summaries of the spec's batches
    choices : Choices
    config : dict
        With ``claims``, ``figures`` (``moving_average_slots``, ``durations``) and
        ``cities.block_slots``.
    rng_of : callable() -> numpy.random.Generator
        A fresh bootstrap stream for each specification: the headline's, so every specification
        resamples cities and seeds alike and the pre-registered one gives the headline's table.
    """
    from .ensemble_claims import evaluate_ensemble_claims

    frames = []
    for spec in specs:
        batch = summaries(spec)
        table = evaluate_ensemble_claims(batch, [int(n) for n in batch["durations"]], int(batch["block_slots"]),
                                         claims_settings(config, spec, choices), rng_of())
        frames.append(specification_rows(spec, table, choices))
    return pd.concat(frames, ignore_index=True)
