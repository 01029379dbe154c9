"""The paper's claims 1-8, one function each: an :class:`~uavmaneuver.analysis.claim_context.Ensemble`
in, the claim's rows out (a conjunctive claim's row and then its parts').

The wording of each claim is :data:`uavmaneuver.analysis.claims.TEXT`, the verdict rules are
:mod:`uavmaneuver.analysis.verdicts`, and the registered rule of each claim is in its ``rule`` column.
"""

import numpy as np

from ..core.progress import log
from ..names import ENHANCED, LEARNERS, PAPER_LEARNING_SET, SWEEP_PREFIX
from .claim_context import pairs_row, row
from .claims import MAJORITY_SHARE, TEXT
from .convergence_claims import claim_effects, rule
from .pooling import city_t_interval, conjunction, decide_pairs
from .verdicts import verdict

LEVEL = 0.95


def _linear_ci(samples):
    """The registered percentile CI along the first axis (the resamples), linear interpolation."""
    return np.percentile(samples, [50 * (1 - LEVEL), 50 * (1 + LEVEL)], axis=0)


def claim_1(ens):
    """Zero-initialised Q-learning converges after about 4,000 slots (its slot in the band)."""
    return [convergence_claim(ens, "1")]


def claim_2(ens):
    """Both enhanced designs converge faster than rl (the smaller difference above 0)."""
    return [convergence_claim(ens, "2")]


def claim_3(ens):
    """The probabilistic-LoS expert converges faster than the pure-LoS expert."""
    return [convergence_claim(ens, "3")]


def convergence_claim(ens, claim_id):
    """Claims 1-3 from the learners' convergence slots (:mod:`uavmaneuver.analysis.convergence_claims`).

    With one city the pooled CI is that city's seed bootstrap; with the ``"t"`` method the t
    interval of the city values; else the bootstrap over cities.
    """
    conv = ens.convergence
    value, per_city, city_boot, pooled_boot, censored = claim_effects(conv)[claim_id]
    holds, refuted, direction = rule(claim_id, conv.band)
    c_low, c_high = _linear_ci(city_boot)
    if ens.n_cities == 1:
        low, high = c_low[0], c_high[0]
    elif ens.pooling.method == "t":
        value, low, high = city_t_interval(per_city)
    else:
        low, high = _linear_ci(pooled_boot)
    city = {"label": [None] * ens.n_cities, "effect": per_city, "ci_low": c_low, "ci_high": c_high,
            "holds": holds(c_low, c_high), "verdict": verdict(holds(c_low, c_high), refuted(c_low, c_high)),
            "direction": direction(per_city)}
    band = conv.band
    fields = {"window": ens.cfg["moving_average_slots"], "tol": ens.cfg["convergence_tolerance"],
              "final": ens.cfg["final_window_slots"], "lo": band[0], "hi": band[1]}
    return row(claim_id, TEXT[claim_id], ens.convergence_text, lambda _: fields, (None, value, low, high),
               holds(low, high), verdict(holds(low, high), refuted(low, high)), city,
               censored_share=float(np.mean(censored)))


def claim_4(ens):
    """After convergence the UAV stays in LoS of a majority of users: per seed, the share of
    blocks from each city's convergence slot on (that block included) with a majority in LoS;
    the worst design by mean decides. A design not converged by the horizon (its slot is the
    horizon itself) is measured on its last block alone."""
    s, bs, conv = ens.summaries, ens.block_slots, ens.convergence
    majority = np.stack([s[f"majority__{p}"] for p in LEARNERS]).astype(float)  # (3, B, S, blocks)
    n_blocks = majority.shape[-1]
    late = conv.point // bs >= n_blocks  # (3, B)
    if late.any():
        log.info("claim 4: %s, not converged by the horizon, measured on the last block",
                 ", ".join(f"{p} in {int(k)} of {ens.n_cities} cities" for p, k in zip(LEARNERS, late.sum(axis=1)) if k))
    after = from_convergence(n_blocks, np.minimum(conv.point // bs, n_blocks - 1))  # (3, B, blocks)
    shares = (majority * after[:, :, None]).sum(-1) / after.sum(-1)[..., None]  # (3, B, S)
    keys = [("majority after convergence", p) for p in LEARNERS]
    out = pairs_row(ens, "4", TEXT["4"], shares, LEARNERS, keys, lambda p: {"majority": "a majority of", "p": p},
                    by="mean", threshold=MAJORITY_SHARE)
    out["pairs"] += majority_context(ens)
    return [out]


def majority_context(ens, threshold=MAJORITY_SHARE):
    """Claim 4's context: each reference design's share of all slots with a majority of users in
    LoS (it learns nothing, so it has no convergence slot), pooled, beside the learners' shares."""
    refs = [p for p in ("oracle", "static_best", "heuristic") if f"majority__{p}" in ens.summaries]
    if not refs:
        return []
    shares = np.asarray([ens.summaries[f"majority__{p}"].astype(float).mean(axis=-1) for p in refs])  # (P, B, S)
    d = decide_pairs(shares, [f"{p} (every slot)" for p in refs], [("majority", p) for p in refs], ens.pooling,
                     threshold)
    return [(*pair[:-1], "context") for pair in d.pairs()]


def from_convergence(n_blocks, start):
    """Blocks counted as post-convergence (claim 4): from the block holding the convergence slot on,
    that block included.

    Parameters
    ----------
    n_blocks : int
    start : ndarray of int, any shape
        Block of each convergence slot.

    Returns
    -------
    ndarray of bool, shape ``start.shape + (n_blocks,)``
    """
    return np.arange(n_blocks) >= np.asarray(start)[..., None]


def shrink(gain, short, long_):
    """How much larger a gain is at the shortest duration than at the longest (claim 6b's
    "most for short durations"): positive when the gain shrinks with duration.

    Parameters
    ----------
    gain : ndarray, shape (..., D)
        Paired gain at each duration, bps/Hz.
    short, long_ : int
        Indices of the shortest and the longest duration along the last axis.
    """
    return gain[..., short] - gain[..., long_]


def holds_at(durations, holding):
    """"N >= 2,000" when a claim holds from some duration on, else the durations where it holds."""
    pairs = sorted(zip(durations, holding))
    held = [n for n, h in pairs if h]
    if not held:
        return "none"
    if all(h for n, h in pairs if n >= held[0]):
        return f"N >= {held[0]:,}"
    return ", ".join(str(n) for n in held)


def _sl(ens):
    return {"short": min(ens.durations), "long": max(ens.durations)}


def over_durations(ens, claim_id, designs, reference):
    """The row of "each of `designs` beats `reference` in average throughput at every duration":
    every (design, N) pair must hold, the pair whose CI reaches lowest decides; ``holds_at`` lists
    the durations at which every design's pair holds."""
    pairs = [(p, n) for p in designs for n in ens.durations]
    values, keys = zip(*(ens.gain(p, reference, n) for p, n in pairs))
    d = decide_pairs(np.asarray(values), pairs, keys, ens.pooling)
    at = [bool((d.low[[i for i, (_, m) in enumerate(pairs) if m == n]] > 0).all()) for n in ens.durations]
    return row(claim_id, TEXT[claim_id], ens.pooled_text, lambda pn: {"p": pn[0], "n": pn[1], **_sl(ens)}, d.pooled,
               d.holds, d.verdict, d.city, holds_at(ens.durations, at), pairs=d.pairs())


def with_parts(whole, parts):
    """A conjunctive claim's row with its verdicts (pooled and per city) from its parts', then the parts."""
    holds, word, city = conjunction(parts)
    whole["holds"], whole["verdict"] = holds, word
    whole["city"] = dict(whole["city"], **city)
    return [whole, *parts]


def part_5a(ens):
    """5a: rl beats the heuristic at every duration."""
    return over_durations(ens, "5a", ("rl",), "heuristic")


def part_5b(ens):
    """5b: both enhanced designs beat the heuristic at every duration."""
    return over_durations(ens, "5b", ENHANCED, "heuristic")


def part_6a(ens):
    """6a: both enhanced designs beat rl at every duration."""
    return over_durations(ens, "6a", ENHANCED, "rl")


def part_6b(ens):
    """6b: each enhanced design's gain over rl is larger at the shortest duration than at the
    longest, paired per seed (:func:`shrink`)."""
    s, durations = ens.summaries, ens.durations
    short, long_ = int(np.argmin(durations)), int(np.argmax(durations))
    gain = np.asarray([shrink(s[f"prefix__{p}"] - s["prefix__rl"], short, long_) for p in ENHANCED])  # (2, B, S)
    keys = [("shrink", p, "rl", durations[short], durations[long_]) for p in ENHANCED]
    return pairs_row(ens, "6b", TEXT["6b"], gain, ENHANCED, keys, lambda p: {"p": p, **_sl(ens)})


#: The parts of each conjunctive claim, in table order: the claim holds where all of them hold.
CLAIM_PARTS = {"5": (part_5a, part_5b), "6": (part_6a, part_6b)}


def claim_5(ens):
    """Every RL design beats the heuristic at every duration: 5a (rl) and 5b (the enhanced designs)."""
    return with_parts(over_durations(ens, "5", LEARNERS, "heuristic"), [part(ens) for part in CLAIM_PARTS["5"]])


def claim_6(ens):
    """The enhanced designs beat rl, most for short durations: 6a (at every duration) and 6b (each
    design's gain larger at the shortest duration than at the longest)."""
    return with_parts(over_durations(ens, "6", ENHANCED, "rl"), [part(ens) for part in CLAIM_PARTS["6"]])


def claim_7(ens):
    """The probabilistic-LoS expert beats the pure-LoS expert over the horizon."""
    values, keys = ens.gains([("enhanced_plos", "enhanced_los")])
    return [pairs_row(ens, "7", TEXT["7"], values, [None], keys, lambda _: {})]


def claim_8(ens):
    """The paper's learning set beats every other swept set over the horizon (none without a sweep)."""
    prefix = f"prefix__{SWEEP_PREFIX}"
    others = [k[len(prefix):] for k in ens.summaries if k.startswith(prefix) and k != prefix + PAPER_LEARNING_SET]
    if not others:
        return []
    values, keys = ens.gains([("enhanced_plos", SWEEP_PREFIX + k) for k in others])
    return [pairs_row(ens, "8", TEXT["8"], values, others, keys, lambda p: {"p": p})]
