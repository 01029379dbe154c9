"""Our claims beyond the paper, one function each: the clairvoyant and static references (9, 10),
every design's regret, and the thesis that an expert fitted to the city does better.

Rows have the fixed ids of :mod:`uavmaneuver.analysis.claims` (``regret_id``), so an id names one claim in
every table; rows true by construction are sanity checks (``kind``), not findings.
"""

from ..names import CITY_POLICIES, FAIR_POLICIES, LEARNERS
from ..names import FITTED_LEARNER as FITTED
from .claim_context import pairs_row
from .claims import TEXT, THESIS_IDS, regret_id

#: The paper's thesis, measured where it should matter most: an expert fitted to the city.
THESIS = {p: (f"Beyond the paper: the expert fitted to each city beats the {name} expert in average throughput.",
              f"paired gain {FITTED} - {p} over the horizon, bps/Hz",
              "per seed, difference of average throughputs over the whole horizon", "holds if above 0")
          for p, name in (("enhanced_plos", "paper's probabilistic-LoS"), ("enhanced_los", "pure-LoS"))}


def _learners(ens):
    return [p for p in LEARNERS + (FITTED,) if p in ens.present]


def _plugins(ens):
    return [p for p in ens.present if p not in CITY_POLICIES + FAIR_POLICIES]


def claim_9(ens):
    """Even the best causal design stays below the oracle (a sanity check: true by construction);
    its interval is the regret row's of the same design."""
    causal = _learners(ens) + ["heuristic"]
    values, keys = ens.gains([("oracle", p) for p in causal])
    return [pairs_row(ens, "9", TEXT["9"], values, causal, keys, lambda p: {"p": p}, by="mean")]


def claim_10(ens):
    """Moving pays: every RL design beats the best static cell in hindsight (the worst decides)."""
    designs = _learners(ens)
    values, keys = ens.gains([(p, "static_best") for p in designs])
    return [pairs_row(ens, "10", TEXT["10"], values, designs, keys, lambda p: {"p": p}, by="mean")]


def regret_rows(ens):
    """"`reference` does better than `design`" for the oracle and the best static cell, each
    design once (the pairs claim 10 already compares are left out: they would repeat its rows
    with the sign flipped)."""
    plugins = _plugins(ens)
    rows = []
    for reference in ("oracle", "static_best"):
        for design in [p for p in ens.present if p not in (reference, "oracle")]:
            cid = regret_id(reference, design, plugins)
            if cid is None:
                continue
            values, keys = ens.gains([(reference, design)])
            rows.append(pairs_row(ens, cid, TEXT["regret"], values, [design], keys,
                                  lambda p, ref=reference: {"ref": ref, "p": p}))
    return rows


def thesis_rows(ens):
    """The city-fitted expert beats each generic expert over the horizon (ensembles with the fitted learner)."""
    if FITTED not in ens.present:
        return []
    rows = []
    for other, text in THESIS.items():
        values, keys = ens.gains([(FITTED, other)])
        rows.append(pairs_row(ens, THESIS_IDS[other], text, values, [None], keys, lambda _: {}))
    return rows
