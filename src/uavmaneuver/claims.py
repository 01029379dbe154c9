"""The paper's claims (Section IV), each measured on the runs with a CI and a verdict.

A claim holds only when the stated threshold is met by the whole confidence interval, or when the
CI of the paired difference across seeds excludes zero in the claimed direction. Policies share
the channel draws of each seed, so per-seed differences are paired.
"""

import numpy as np
import pandas as pd

from .names import ENHANCED, LEARNERS as RL_DESIGNS, PAPER_LEARNING_SET
from .stats import bootstrap, convergence_slot, mean_ci, moving_average, percentile_ci


CONVERGENCE_MEASURE = ("convergence slot: first slot after which the seed-mean {window}-slot moving average, "
                       "divided by the oracle's, stays within {tol:.0%} of its mean over the last {final} slots")

#: Wording of each claim, shared by the single-city and the ensemble tables so that one claim reads
#: the same in both: (claim, metric, measure, rule), format strings. The definition column is
#: "measure; CI method; rule", the CI method being what differs between the tables.
TEXT = {
    1: ("Zero-initialised Q-learning converges after about 4,000 slots.", "convergence slot of rl",
        CONVERGENCE_MEASURE, "holds if the CI lies in [{lo}, {hi}] slots"),
    2: ("Both enhanced designs converge faster than zero-initialised Q-learning.",
        "min over enhanced designs of (convergence slot of rl - that of the design)",
        CONVERGENCE_MEASURE, "holds if the CI is above 0"),
    3: ("The probabilistic-LoS expert converges faster than the pure-LoS expert.",
        "convergence slot of enhanced_los - that of enhanced_plos", CONVERGENCE_MEASURE, "holds if the CI is above 0"),
    4: ("After convergence the UAV tracks the users and stays in LoS of most of them.",
        "min over RL designs of the share of post-convergence slots with {majority} users in LoS ({p})",
        "per seed, share of slots from the design's convergence slot on in which at least a majority of "
        "users has LoS to the UAV", "holds if the CI is above 0.5"),
    5: ("Every RL design beats the probabilistic-LoS heuristic in average throughput at every duration.",
        "worst paired gain over designs and durations ({p} - heuristic at N={n}), bps/Hz",
        "per seed, average throughput over the first N slots of the design minus the heuristic's",
        "holds if the lowest CI bound over all (design, N) is above 0"),
    6: ("The enhanced designs beat zero-initialised Q-learning, most for short durations.",
        "worst paired gain over enhanced designs and durations ({p} - rl at N={n}), bps/Hz", "as claim 5 against rl",
        "also requires the gain at N={short} to exceed the gain at N={long} (paired CI above 0) for both "
        "enhanced designs"),
    7: ("The probabilistic-LoS expert beats the pure-LoS expert in average throughput.",
        "paired gain enhanced_plos - enhanced_los over the horizon, bps/Hz",
        "per seed, difference of average throughputs over the whole horizon", "holds if above 0"),
    8: ("alpha = 0.3, gamma = 0.9, epsilon = 0.9 give the highest throughput among the swept settings.",
        "worst paired gain of the paper's set over another set ({p}), bps/Hz",
        "enhanced_plos; per seed, average throughput of the paper's set minus another set's",
        "holds if the lowest CI bound over all other sets is above 0"),
    9: ("Beyond the paper: even the best causal design stays below the clairvoyant oracle.",
        "regret of the best causal design ({p}) vs oracle, bps/Hz",
        "per seed, oracle average throughput minus the design's over the horizon", "holds if above 0"),
    10: ("Beyond the paper: moving pays; every RL design beats the best static hovering cell in hindsight.",
         "worst paired gain of an RL design over static_best ({p}), bps/Hz",
         "per seed, average throughput over the horizon of the design minus that of the best static cell",
         "holds if above 0"),
    "regret": ("Beyond the paper: {ref} does better than {p}.", "regret of {p} against {ref}, bps/Hz",
               "per seed, average throughput over the horizon of {ref} minus that of {p}", "holds if above 0"),
}


def describe(text, ci, **fields):
    """(claim, metric, definition) of a ``TEXT`` entry, with the CI method `ci` ("" for none)."""
    claim, metric, measure, rule = (part.format(**fields) for part in text)
    return claim, metric, "; ".join(part for part in (measure, ci, rule) if part)


def normalised_curve(runs, policy, seeds, window):
    """Seed-mean moving-average throughput divided by the oracle's: removes the level changes
    caused by the users' walk, so "converged" means "as close to the best possible as it gets"."""
    ma = moving_average(runs[policy]["rate"][seeds].mean(axis=0), window)
    return ma / moving_average(runs["oracle"]["rate"][seeds].mean(axis=0), window)


def convergence_slots(runs, policies, cfg, seeds):
    return {p: convergence_slot(normalised_curve(runs, p, seeds, cfg["moving_average_slots"]),
                                cfg["convergence_tolerance"], cfg["final_window_slots"]) for p in policies}


def _paired(values):
    mean, low, high, n = mean_ci(values)
    return float(mean), float(low), float(high), int(n)


#: Claims 1-8 are the paper's (Section IV); the rest are ours.
N_PAPER_CLAIMS = 8


def _row(cid, claim, metric, definition, value, low, high, n, holds):
    return {"claim_id": cid, "claim": claim, "metric": metric, "definition": definition,
            "value": float(value), "ci_low": float(low), "ci_high": float(high), "n_seeds": int(n),
            "holds": bool(holds), "source": "paper" if cid <= N_PAPER_CLAIMS else "ours"}


def evaluate_claims(runs, sweep_runs, durations, cfg, rng, n_users):
    """Compute the claims table.

    Parameters
    ----------
    runs : dict policy -> run dict (``rate``, ``los_users`` (S, N)); needs every RL design,
        ``heuristic``, ``oracle`` and ``static_best``; ``random`` joins the regret rows if present
    sweep_runs : dict learning-set name -> run dict of enhanced_plos (includes ``paper``)
    durations : list of int
    cfg : dict, the ``claims`` config section plus ``moving_average_slots``
    rng : numpy Generator for the bootstrap
    n_users : int
    """
    n_seeds = runs["rl"]["rate"].shape[0]
    all_seeds = np.arange(n_seeds)
    conv = {"window": cfg["moving_average_slots"], "tol": cfg["convergence_tolerance"],
            "final": cfg["final_window_slots"]}
    boot_ci = f"95% CI by a paired bootstrap over seeds ({cfg['bootstrap_resamples']} resamples)"
    t_ci = "t-based 95% CI"
    boot = bootstrap(lambda s: list(convergence_slots(runs, RL_DESIGNS, cfg, s).values()), n_seeds,
                     cfg["bootstrap_resamples"], rng)  # (R, 3)
    point = convergence_slots(runs, RL_DESIGNS, cfg, all_seeds)
    rows = []

    lo_band, hi_band = cfg["rl_convergence_band_slots"]
    low, high = percentile_ci(boot[:, 0])
    rows.append(_row(1, *describe(TEXT[1], boot_ci, lo=lo_band, hi=hi_band, **conv),
                     point["rl"], low, high, n_seeds, lo_band <= low and high <= hi_band))

    gains = boot[:, :1] - boot[:, 1:]  # rl minus each enhanced design
    worst = gains.min(axis=1)
    low, high = percentile_ci(worst)
    value = min(point["rl"] - point[p] for p in ENHANCED)
    rows.append(_row(2, *describe(TEXT[2], boot_ci, **conv), value, low, high, n_seeds, low > 0))

    diff = boot[:, 2] - boot[:, 1]
    low, high = percentile_ci(diff)
    rows.append(_row(3, *describe(TEXT[3], boot_ci, **conv), point["enhanced_los"] - point["enhanced_plos"],
                     low, high, n_seeds, low > 0))

    majority = n_users // 2 + 1
    shares = {p: (runs[p]["los_users"][:, point[p]:] >= majority).mean(axis=1) for p in RL_DESIGNS}
    worst_p = min(RL_DESIGNS, key=lambda p: shares[p].mean())
    mean, low, high, n = _paired(shares[worst_p])
    rows.append(_row(4, *describe(TEXT[4], "t-based 95% CI over seeds", majority=f">= {majority} of {n_users}",
                                  p=worst_p), mean, low, high, n, low > 0.5))

    def prefix_mean(policy, n):
        return runs[policy]["rate"][:, :n].mean(axis=1)

    def worst_pair(pairs):
        stats = [(_paired(prefix_mean(a, n) - prefix_mean(b, n)), a, b, n) for a, b, n in pairs]
        return min(stats, key=lambda s: s[0][1]), stats

    (m, lo_, hi_, n), a, b, d = worst_pair([(p, "heuristic", n) for p in RL_DESIGNS for n in durations])[0]
    rows.append(_row(5, *describe(TEXT[5], t_ci, p=a, n=d), m, lo_, hi_, n, lo_ > 0))

    (m, lo_, hi_, n), a, b, d = worst_pair([(p, "rl", n) for p in ENHANCED for n in durations])[0]
    short, long_ = min(durations), max(durations)
    shrink = [_paired((prefix_mean(p, short) - prefix_mean("rl", short)) - (prefix_mean(p, long_) - prefix_mean("rl", long_)))
              for p in ENHANCED]
    rows.append(_row(6, *describe(TEXT[6], "", p=a, n=d, short=short, long=long_),
                     m, lo_, hi_, n, lo_ > 0 and all(s[1] > 0 for s in shrink)))

    mean, low, high, n = _paired(runs["enhanced_plos"]["rate"].mean(axis=1) - runs["enhanced_los"]["rate"].mean(axis=1))
    rows.append(_row(7, *describe(TEXT[7], t_ci), mean, low, high, n, low > 0))

    paper = sweep_runs[PAPER_LEARNING_SET]["rate"].mean(axis=1)
    others = {k: v["rate"].mean(axis=1) for k, v in sweep_runs.items() if k != PAPER_LEARNING_SET}
    if others:
        worst_set = min(others, key=lambda k: _paired(paper - others[k])[1])
        mean, low, high, n = _paired(paper - others[worst_set])
        rows.append(_row(8, *describe(TEXT[8], t_ci, p=worst_set), mean, low, high, n, low > 0))

    oracle = runs["oracle"]["rate"].mean(axis=1)
    regrets = {p: oracle - runs[p]["rate"].mean(axis=1) for p in RL_DESIGNS + ("heuristic",)}
    best = min(regrets, key=lambda p: regrets[p].mean())
    mean, low, high, n = _paired(regrets[best])
    rows.append(_row(9, *describe(TEXT[9], t_ci, p=best), mean, low, high, n, low > 0))

    static = runs["static_best"]["rate"].mean(axis=1)
    worst_mv = max(RL_DESIGNS, key=lambda p: (static - runs[p]["rate"].mean(axis=1)).mean())
    mean, low, high, n = _paired(runs[worst_mv]["rate"].mean(axis=1) - static)
    rows.append(_row(10, *describe(TEXT[10], t_ci, p=worst_mv), mean, low, high, n, low > 0))

    cid = 11
    for ref in ("oracle", "static_best"):
        ref_avg = runs[ref]["rate"].mean(axis=1)
        for p in [q for q in runs if q not in (ref, "oracle")]:  # the registry's order, then plug-ins
            mean, low, high, n = _paired(ref_avg - runs[p]["rate"].mean(axis=1))
            rows.append(_row(cid, *describe(TEXT["regret"], t_ci, ref=ref, p=p), mean, low, high, n, low > 0))
            cid += 1
    return pd.DataFrame(rows)
