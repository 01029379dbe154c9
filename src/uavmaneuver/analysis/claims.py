"""The claims' wording and ids, shared by every table that decides them.

Claims 1-8 are the paper's (Section IV), the rest ours. A claim that is a conjunction ("every RL
design ... at every duration", "beat ..., most for short durations") is also decided part by part:
its parts are rows ``5a``, ``5b``, ... right after it, and it holds when every part does. A claim
id is therefore a string label ("1", ..., "5", "5a", "5b", "6", ...), sorted by :func:`sort_key`;
a series of claims of their own (the fairness claims "F1", "F2", ...) carries a capital letter
before its number and comes after the numbered claims.
The rules that decide them live in :mod:`uavmaneuver.analysis.ensemble_claims`.
"""

import re
from typing import NamedTuple, Optional

from .verdicts import holds_beyond, inside, outside, refuted_beyond

CONVERGENCE_MEASURE = ("convergence slot: first slot after which the seed-mean {window}-slot moving average, "
                       "divided by the oracle's, stays within {tol:.0%} of its mean over the last {final} slots")

#: Wording of each claim: (claim, metric, measure, rule), format strings. The definition column is
#: "measure; CI method; rule", the CI method depending on the table (one city or many).
TEXT = {
    "1": ("Zero-initialised Q-learning converges after about 4,000 slots.", "convergence slot of rl",
          CONVERGENCE_MEASURE, "holds if the CI lies in [{lo}, {hi}] slots"),
    "2": ("Both enhanced designs converge faster than zero-initialised Q-learning.",
          "min over enhanced designs of (convergence slot of rl - that of the design)",
          CONVERGENCE_MEASURE, "holds if the CI is above 0"),
    "3": ("The probabilistic-LoS expert converges faster than the pure-LoS expert.",
          "convergence slot of enhanced_los - that of enhanced_plos", CONVERGENCE_MEASURE,
          "holds if the CI is above 0"),
    "4": ("After convergence the UAV tracks the users and stays in LoS of most of them.",
          "min over RL designs of the share of post-convergence slots with {majority} users in LoS ({p})",
          "per seed, share of slots from the design's convergence slot on in which at least a majority of "
          "users has LoS to the UAV", "holds if the CI is above 0.5"),
    "5": ("Every RL design beats the probabilistic-LoS heuristic in average throughput at every duration.",
          "worst paired gain over designs and durations ({p} - heuristic at N={n}), bps/Hz",
          "per seed, average throughput over the first N slots of the design minus the heuristic's",
          "holds if the lowest CI bound over all (design, N) is above 0"),
    "5a": ("Zero-initialised Q-learning beats the probabilistic-LoS heuristic in average throughput at every "
           "duration.", "worst paired gain over durations ({p} - heuristic at N={n}), bps/Hz",
           "as claim 5, for rl alone", "holds if the lowest CI bound over all N is above 0"),
    "5b": ("Each enhanced design beats the probabilistic-LoS heuristic in average throughput at every duration.",
           "worst paired gain over enhanced designs and durations ({p} - heuristic at N={n}), bps/Hz",
           "as claim 5, for enhanced_plos and enhanced_los", "holds if the lowest CI bound over all (design, N) "
           "is above 0"),
    "6": ("The enhanced designs beat zero-initialised Q-learning, most for short durations.",
          "worst paired gain over enhanced designs and durations ({p} - rl at N={n}), bps/Hz", "as claim 5 against rl",
          "also requires the gain at N={short} to exceed the gain at N={long} (paired CI above 0) for both "
          "enhanced designs"),
    "6a": ("Each enhanced design beats zero-initialised Q-learning in average throughput at every duration.",
           "worst paired gain over enhanced designs and durations ({p} - rl at N={n}), bps/Hz",
           "per seed, average throughput over the first N slots of the design minus rl's",
           "holds if the lowest CI bound over all (design, N) is above 0"),
    "6b": ("Each enhanced design's gain over zero-initialised Q-learning is larger at the shortest duration than "
           "at the longest.",
           "smaller excess of the gain over rl at N={short} over that at N={long} ({p}), bps/Hz",
           "per seed, (design - rl) at N={short} minus (design - rl) at N={long}",
           "holds if the lowest CI bound over the enhanced designs is above 0"),
    "7": ("The probabilistic-LoS expert beats the pure-LoS expert in average throughput.",
          "paired gain enhanced_plos - enhanced_los over the horizon, bps/Hz",
          "per seed, difference of average throughputs over the whole horizon", "holds if above 0"),
    "8": ("alpha = 0.3, gamma = 0.9, epsilon = 0.9 give the highest throughput among the swept settings.",
          "worst paired gain of the paper's set over another set ({p}), bps/Hz",
          "enhanced_plos; per seed, average throughput of the paper's set minus another set's",
          "holds if the lowest CI bound over all other sets is above 0"),
    "9": ("Beyond the paper: even the best causal design stays below the clairvoyant oracle.",
          "regret of the best causal design ({p}) vs oracle, bps/Hz",
          "per seed, oracle average throughput minus the design's over the horizon", "holds if above 0"),
    "10": ("Beyond the paper: moving pays; every RL design beats the best static hovering cell in hindsight.",
           "worst paired gain of an RL design over static_best ({p}), bps/Hz",
           "per seed, average throughput over the horizon of the design minus that of the best static cell",
           "holds if above 0"),
    "regret": ("Beyond the paper: {ref} does better than {p}.", "regret of {p} against {ref}, bps/Hz",
               "per seed, average throughput over the horizon of {ref} minus that of {p}", "holds if above 0"),
}

#: The parts of each conjunctive claim, in table order: the claim holds when all of them do.
PARTS = {"5": ("5a", "5b"), "6": ("6a", "6b")}

#: Claim 4's threshold: a majority of users is more than half of them.
MAJORITY_SHARE = 0.5
#: Claim M4's margin (docs/preregistration.md, "The paper's extension"): the Q-network with the
#: paper's four moves earns less than 1% more than tabular Q-learning.
M4_MARGIN = 0.01


class Rule(NamedTuple):
    """How an interval decides a claim (:mod:`uavmaneuver.analysis.verdicts`): wholly beyond
    `threshold` on `side` ("above" or "below"), or, for a band claim, wholly inside `band`
    (low, high), in the claim's unit."""

    threshold: float = 0.0
    side: str = "above"
    band: Optional[tuple] = None

    def holds(self, low, high):
        """Whether intervals [low, high] (arrays) lie where the claim says (elementwise)."""
        if self.band is not None:
            return inside(low, high, self.band)
        return holds_beyond(low, high, self.threshold, self.side)

    def refuted(self, low, high):
        """Whether intervals [low, high] lie wholly where the claim says the effect is not."""
        if self.band is not None:
            return outside(low, high, self.band)
        return refuted_beyond(low, high, self.threshold, self.side)

    def bounds(self):
        """(low, high): where the claim says its effect lies, as a figure draws it: the band, or
        (threshold, inf) for "above", (-inf, threshold) for "below"."""
        if self.band is not None:
            return tuple(self.band)
        return (self.threshold, float("inf")) if self.side == "above" else (float("-inf"), self.threshold)


def rule_of(claim_id, cfg):
    """The registered rule of a claim row, or None for a conjunction (:data:`PARTS`: its parts
    decide it). Every rule but claim 1's band, claim 4's majority, claim M4's margin and the fairness claims' bounds
    (read from the ``claims`` config section `cfg`) is "above 0"; the claims engine decides
    with the same values, and a test checks every row of the committed claims table against them."""
    claim_id = str(claim_id)
    if claim_id in PARTS:
        return None
    if claim_id == "1":
        return Rule(band=tuple(float(b) for b in cfg["rl_convergence_band_slots"]))
    if claim_id == "4":
        return Rule(MAJORITY_SHARE)
    if claim_id == "M4":
        return Rule(M4_MARGIN, "below")
    bounds = {"F1": "fair_equal_share_below", "F3": "fair_sum_rate_loss_below"}
    if claim_id in bounds:
        return Rule(float(cfg[bounds[claim_id]]), "below")
    return Rule()

#: Claims 1-8 are the paper's (Section IV); the rest are ours.
N_PAPER_CLAIMS = 8

#: Our rows have fixed ids, so that an id names one claim in every table (a table without a
#: design leaves its ids unused): 11-17 each design's regret against the oracle, 18-19 the
#: regret against the best static cell of the designs claim 10 does not already compare with it
#: (the RL designs' would repeat claim 10's pairs with the sign flipped), 20-21 the thesis rows,
#: and from 22 two rows per plug-in (against the oracle, then against the best static cell).
ORACLE_REGRET = ("rl", "enhanced_plos", "enhanced_los", "enhanced_fitted", "heuristic", "static_best", "random")
STATIC_REGRET = ("heuristic", "random")
THESIS_IDS = {"enhanced_plos": "20", "enhanced_los": "21"}
FIRST_PLUGIN_ID = 22
#: Rows true by construction (sanity checks, not findings): the clairvoyant oracle maximises the
#: expected throughput over every flight the movement rule allows, static ones included, so its
#: regret against any design is positive in expectation (claim 9 and the oracle's regret rows).
#: M1 too (the extension's): ``full`` at its first level holds every flight of ``four``.
SANITY_IDS = frozenset({"9", "M1", *(str(11 + i) for i in range(len(ORACLE_REGRET)))})

_ID = re.compile(r"([A-Z]?)(\d+)([a-z]*)")


def describe(text, ci, **fields):
    """(claim, metric, definition) of a ``TEXT`` entry, with the CI method `ci` ("" for none)."""
    claim, metric, measure, rule = (part.format(**fields) for part in text)
    return claim, metric, "; ".join(part for part in (measure, ci, rule) if part)


def _match(claim_id):
    match = _ID.fullmatch(str(claim_id).strip())
    if match is None:
        raise ValueError(f"claim_id {claim_id!r} is not a claim number with an optional series letter before it "
                         "and part letter after it (e.g. 5, 5a, F1)")
    return match


def split_id(claim_id):
    """(number, part letter) of a claim id: ``"5a"`` -> ``(5, "a")``, ``5`` -> ``(5, "")``, ``"F2"`` -> ``(2, "")``."""
    match = _match(claim_id)
    return int(match.group(2)), match.group(3)


def series(claim_id):
    """The series letter of a claim id: "" for the numbered claims, ``"F"`` for ``"F2"``."""
    return _match(claim_id).group(1)


def sort_key(claim_id):
    """Table order of a claim id: by number, a claim before its parts ("5" < "5a" < "5b" < "6" < "10"),
    a lettered series after the numbered claims ("10" < "F1")."""
    return (series(claim_id), *split_id(claim_id))


def parent(claim_id):
    """The whole claim a part belongs to ("5" for "5a"); a whole claim is its own parent."""
    return series(claim_id) + str(split_id(claim_id)[0])


def is_part(claim_id):
    """True for a part row of a conjunctive claim ("5a"), False for a whole claim ("5")."""
    return bool(split_id(claim_id)[1])


def source(claim_id):
    """"paper" for the paper's claims 1-8 and their parts, "ours" for the rest."""
    return "paper" if not series(claim_id) and split_id(claim_id)[0] <= N_PAPER_CLAIMS else "ours"


def regret_id(reference, design, plugins=()):
    """The fixed id of the row "`reference` does better than `design`" (`plugins`: the run's
    plug-in names, in config order); None for a pair that gets no row."""
    if design in plugins:
        return str(FIRST_PLUGIN_ID + 2 * list(plugins).index(design) + (reference != "oracle"))
    table = ORACLE_REGRET if reference == "oracle" else STATIC_REGRET
    first = 11 if reference == "oracle" else 11 + len(ORACLE_REGRET)
    return str(first + table.index(design)) if design in table else None


def kind(claim_id):
    """"claim" for the paper's claims and parts, "sanity" for our rows true by construction
    (:data:`SANITY_IDS`, and each plug-in's row against the oracle), "finding" for the rest of ours."""
    if source(claim_id) == "paper":
        return "claim"
    number = split_id(claim_id)[0]
    plugin_oracle = not series(claim_id) and number >= FIRST_PLUGIN_ID and (number - FIRST_PLUGIN_ID) % 2 == 0
    return "sanity" if str(claim_id) in SANITY_IDS or plugin_oracle else "finding"


def unit(claim_id):
    """Unit of a claim's value: convergence claims count slots, claim 4 is a share of slots, claim
    M4 a ratio."""
    if str(claim_id) == "M4":
        return "ratio"
    if series(claim_id):
        return "bps/Hz"
    return {1: "slots", 2: "slots", 3: "slots", 4: "share"}.get(split_id(claim_id)[0], "bps/Hz")
