"""What each sensitivity study found, from the paired intervals of its table
(:func:`uavmaneuver.analysis.aggregate.study_table`): every comparison within a study is the paired
difference of two policies (or two settings) run on the same seeds and channel draws, never two
overlapping unpaired intervals.
"""

from collections.abc import Mapping, Sequence

import pandas as pd

from .formatting import format_number, value_ci_text
from .phrases import join_words


def horizon_seeds_phrase(table):
    """'16 seeds over 4,000 slots', from a study table's ``n_seeds`` and ``horizon_slots``."""
    seeds, horizon = sorted(set(table.n_seeds.astype(int))), sorted(set(table.horizon_slots.astype(int)))
    count = (lambda v: f"{v[0]:,}" if len(v) == 1 else f"{v[0]:,} to {v[-1]:,}")  # noqa: E731
    return f"{count(seeds)} seeds over {count(horizon)} slots"


def _interval(row, prefix="paired_gain_bps_hz"):
    return value_ci_text(row[f"{prefix}_mean"], row[f"{prefix}_ci_low"], row[f"{prefix}_ci_high"])


def _excludes_zero(row, prefix="paired_gain_bps_hz"):
    return bool(row[f"{prefix}_ci_low"] > 0 or row[f"{prefix}_ci_high"] < 0)


def _cell_name(row):
    return f"({row.C:g}, {row.D:g})" if {"C", "D"} <= set(row.index) else format_number(row.value)


def identical_groups(study):
    """The settings whose runs are bit-identical, as lists of rows (a class of one is no group):
    rows of the same policy with the same ``identical_to`` (:func:`uavmaneuver.analysis.aggregate.study_table`)."""
    classes = study.groupby([study.policy, study.identical_to.astype(str)], sort=False)
    return [rows for _, rows in classes if len(rows) > 1]


def _identical_phrase(study):
    """Which settings' runs are bit-identical, in words."""
    groups = identical_groups(study)
    if not groups:
        return "no two settings fly bit-identical runs"
    cells = "; ".join(join_words([_cell_name(r) for _, r in g.iterrows()]) for g in groups)
    n = sum(len(g) for g in groups)
    return (f"{n} settings fly bit-identical runs, seed by seed ({'(C, D) = ' if 'C' in study else ''}{cells}): "
            "there the setting does not change the flights")


def _single_policy_finding(study, parameter):
    """The mismatch study: each cell paired with the reference cell (the paper's expert)."""
    mean = "throughput_bps_hz_mean"
    text = (f"At each of its {len(study)} settings of the {parameter}, the "
            f"{study.policy.iloc[0]} learner's mean ranges from {format_number(study[mean].min())} to "
            f"{format_number(study[mean].max())} bps/Hz")
    paired = study.dropna(subset=["paired_gain_bps_hz_mean"])
    if paired.empty:
        return f"{text}; no setting is paired with a reference; {_identical_phrase(study)}."
    ref = study[study.value.astype(str) == str(paired.paired_against.iloc[0])].iloc[0]
    apart = [f"{_cell_name(r)}: {_interval(r)}" for _, r in paired.iterrows() if _excludes_zero(r)]
    gains = paired.paired_gain_bps_hz_mean
    return (f"{text}; paired with the cell {'(C, D) = ' if 'C' in study else ''}{_cell_name(ref)} seed by seed, the "
            f"others differ by {format_number(gains.min())} to {format_number(gains.max())} bps/Hz, with a paired "
            f"interval that excludes 0 at {len(apart) or 'none'} of the {len(paired)}"
            f"{' (' + '; '.join(apart) + ')' if apart else ''}; "
            f"{_identical_phrase(study)}.")


def _leaders(study, causal):
    """At each value, in table order: (value, leader, best learner's row) where the best learner is
    the causal policy paired with the reference that has the highest mean, and the leader is it
    or the reference (the heuristic), whichever the paired difference puts ahead."""
    out = []
    for value, group in study[study.policy.isin(causal)].groupby("value", sort=False):
        learners = group.dropna(subset=["paired_gain_bps_hz_mean"])
        best = learners.loc[learners.throughput_bps_hz_mean.idxmax()]
        leader = best.policy if best.paired_gain_bps_hz_mean > 0 else str(best.paired_against)
        out.append((format_number(value), leader, best))
    return out


def study_finding(study: pd.DataFrame, causal: Sequence[str], parameter: str) -> str:
    """What a sensitivity study found, from the paired intervals of its table
    (:func:`uavmaneuver.analysis.aggregate.study_table`), never from overlapping unpaired ones.

    With one policy (the mismatch study): the range of its means, the paired difference of each
    setting with the reference cell and where its interval excludes 0, and the settings whose
    runs are bit-identical. With several: at each setting, whether the reference (the heuristic)
    or the best causal learner (highest mean) is ahead by their paired difference, where that
    paired interval excludes 0, and the largest gains either way. The study's seeds and horizon are
    :func:`studies_scope_phrase`'s (the report says them once, before the verdicts).
    """
    if study.policy.nunique() == 1:
        return _single_policy_finding(study, parameter)
    scope = f"At each setting of the {parameter}"  # seeds and horizon: studies_scope_phrase, the figures
    if study.paired_gain_bps_hz_mean.isna().all():
        return f"{scope}, the study's table pairs no policy with a reference, so it draws no comparison."
    leaders = _leaders(study, causal)
    reference = f"the {leaders[0][2].paired_against}"
    by_leader: dict[str, list[str]] = {}
    for value, leader, _ in leaders:
        by_leader.setdefault(reference if leader == str(leaders[0][2].paired_against) else leader, []).append(value)
    ahead = join_words([f"{who} {'is ahead ' if i == 0 else ''}at {join_words(values)}"
                        for i, (who, values) in enumerate(by_leader.items())])
    learners = {b.policy for _, _, b in leaders}
    best = (f"the best learner, {next(iter(learners))}," if len(learners) == 1
            else f"the best learner ({join_words(sorted(learners), 'or')})")
    rows = sorted((b for _, _, b in leaders), key=lambda b: b.paired_gain_bps_hz_mean)
    span = (f"{_interval(rows[0])} to {_interval(rows[-1])} bps/Hz" if len(rows) > 1
            else f"{_interval(rows[0])} bps/Hz")
    open_at = [v for v, _, b in leaders if not _excludes_zero(b)]
    decided = (f"at all {len(leaders)} settings" if not open_at
               else f"at {len(leaders) - len(open_at)} of the {len(leaders)} settings (not at {join_words(open_at)})")
    return (f"{scope}, {best} compared with {reference} seed by seed: {ahead}; the learner's paired gain runs from "
            f"{span} (mean [95% CI]), its interval excluding 0 {decided}.")


def studies_scope_phrase(tables: Mapping[str, pd.DataFrame]) -> str:
    """How many seeds and slots the studies run, from their tables, grouped: "the mismatch study
    runs 16 seeds over 10,000 slots and the speed, users and density studies run 16 seeds over
    4,000 slots" (`tables`: study name -> its table)."""
    groups: dict[str, list[str]] = {}
    for study, table in tables.items():
        groups.setdefault(horizon_seeds_phrase(table), []).append(study)
    return join_words([f"the {join_words(studies)} {'studies run' if len(studies) > 1 else 'study runs'} {scope}"
                       for scope, studies in groups.items()])
