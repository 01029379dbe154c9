"""The late decline in words: each learner's peak, final level and decline beyond the oracle's
(:func:`uavmaneuver.analysis.decline.decline_table`), and what the registered test of its
walk-and-exploration explanation found (:func:`uavmaneuver.analysis.decline.mechanism_tables`),
read from those tables for the report and the README."""

from ..analysis.decline import FLOOR, PREDICTIONS, PREREGISTERED, STILL, TESTED
from ..analysis.verdicts import HOLDS, word
from ..names import DESIGN_WORDS
from .formatting import ci_text, format_number

__all__ = ["decline_sentences"]


def _num(value):
    return format_number(float(value))


def _interval(row, low, high):
    return ci_text(float(row[low]), float(row[high]))


def decline_sentences(decline, mechanism=None, predictions=None, learners=TESTED, floor=None):
    """One or two sentences for the report and the README: each learner's peak, its slot, its final
    level and its decline beyond the oracle's (fixed slot and held out, with intervals), then what
    the registered mechanism test found, with the cities and seeds of each. Plain text (no markup).

    Parameters
    ----------
    decline : DataFrame
        :func:`decline_table` of the headline ensemble.
    mechanism, predictions : DataFrame, optional
        :func:`mechanism_tables`; without them, only the first sentence.
    learners : sequence of str
        The designs to describe, in this order.
    floor : float, optional
        The exploration floor of the ``exploration_floor`` variant, to name it.
    """

    rows = decline.set_index("policy")
    first = rows.loc[learners[0]]
    parts = []
    for learner in learners:
        r = rows.loc[learner]
        parts.append(f"{DESIGN_WORDS.get(learner, learner)} peaks at {_num(r.peak_bps_hz)} bps/Hz at slot "
                     f"{int(r.peak_slot):,} and ends at {_num(r.final_bps_hz)} in its final window, a decline beyond "
                     f"the oracle's of {_num(r.beyond_oracle_bps_hz)} {_interval(r, 'beyond_ci_low', 'beyond_ci_high')}"
                     f" bps/Hz ({_num(r.heldout_beyond_bps_hz)} {_interval(r, 'heldout_ci_low', 'heldout_ci_high')}"
                     " from the other half of the cities' peak slot)")
    text = (f"Over the headline ensemble ({int(first.n_cities)} cities x {int(first.n_seeds)} seeds), "
            + "; ".join(parts) + ". A peak picked on the same cities biases the first value upward (its interval, "
            "over cities then seeds at that slot, leaves the pick out); the second is free of the pick.")
    if mechanism is None or predictions is None:
        return text
    return text + " " + _mechanism_sentence(mechanism, predictions, learners, floor, int(first.n_cities))


def _mechanism_sentence(mechanism, predictions, learners, floor, n_headline):
    """The second sentence: the drop beyond the oracle's under each variant and the verdicts."""

    drop = mechanism.set_index(["variant", "policy"])
    said = predictions.set_index(["prediction", "policy"])["verdict"].map(word)
    n_cities, n_seeds = int(mechanism.n_cities.iloc[0]), int(mechanism.n_seeds.iloc[0])
    floor_words = "an exploration floor" + (f" of {_num(floor)}" if floor is not None else "")

    def value(name, learner):
        r = drop.loc[(name, learner)]
        return f"{_num(r.drop_beyond_bps_hz)} {_interval(r, 'drop_ci_low', 'drop_ci_high')}"

    parts = [f"{value(PREREGISTERED, learner)} bps/Hz for {DESIGN_WORDS.get(learner, learner)} as registered, "
             f"{value(STILL, learner)} with users standing still (W1 {said['W1', learner]}, W2 {said['W2', learner]}), "
             f"{value(FLOOR, learner)} with {floor_words} (E1 {said['E1', learner]})" for learner in learners]
    def holding(predictions_):
        return [DESIGN_WORDS.get(learner, learner) for learner in learners
                if all(said[p, learner] == HOLDS for p in predictions_)]

    supported, walk = holding(PREDICTIONS), holding(("W1", "W2"))
    walk_only = [w for w in walk if w not in supported]
    return (f"The registered test of the walk-and-exploration explanation ({n_cities} of these cities, {n_seeds} "
            f"seeds each, from the slot where the other {n_headline - n_cities} cities peak) finds declines beyond "
            "the oracle's of " + "; ".join(parts) + ", so the explanation (all three predictions "
            f"holding) is supported for {' and '.join(supported) if supported else 'neither learner'}"
            + (f", and the walk's part alone (W1 and W2) for {' and '.join(walk_only)}" if walk_only else "") + ".")
