"""What each sensitivity study found, from the paired intervals of its table
(:func:`uavmaneuver.aggregate.study_table`): every comparison within a study is the paired
difference of two policies (or two settings) run on the same seeds and channel draws, never two
overlapping unpaired intervals. Re-exported by :mod:`.report_text`.
"""

from collections.abc import Mapping, Sequence

import pandas as pd

from .tables import format_number


def horizon_seeds_phrase(table):
    """'16 seeds over 4,000 slots', from a study table's ``n_seeds`` and ``horizon_slots``."""
    seeds, horizon = sorted(set(table.n_seeds.astype(int))), sorted(set(table.horizon_slots.astype(int)))
    count = (lambda v: f"{v[0]:,}" if len(v) == 1 else f"{v[0]:,} to {v[-1]:,}")  # noqa: E731
    return f"{count(seeds)} seeds over {count(horizon)} slots"


def _interval(row, prefix="paired_gain_bps_hz"):
    return (f"{format_number(row[f'{prefix}_mean'])} [{format_number(row[f'{prefix}_ci_low'])}, "
            f"{format_number(row[f'{prefix}_ci_high'])}]")


def _excludes_zero(row, prefix="paired_gain_bps_hz"):
    return bool(row[f"{prefix}_ci_low"] > 0 or row[f"{prefix}_ci_high"] < 0)


def _cell_name(row):
    return f"({row.C:g}, {row.D:g})" if {"C", "D"} <= set(row.index) else format_number(row.value)


def _identical_phrase(study):
    """Which cells' runs are bit-identical, from the table's ``identical_to``."""
    marked = study[study.identical_to.fillna("").astype(str) != ""]
    if marked.empty:
        return "no two settings give bit-identical runs"
    from .report_text import join_words

    groups = [join_words([_cell_name(r) for _, r in g.iterrows()])
              for _, g in marked.groupby(marked.identical_to.astype(str), sort=False)]
    return (f"{len(marked)} of its {len(study)} settings give bit-identical runs, slot by slot and seed by seed: "
            f"{'(C, D) = ' if 'C' in study else ''}{'; '.join(groups)}, so at these settings the expert does not change the learner's flights")


def _single_policy_finding(study, parameter):
    """The mismatch study: each cell paired with the reference cell (the paper's expert)."""
    mean = "throughput_bps_hz_mean"
    best, worst = study.loc[study[mean].idxmax()], study.loc[study[mean].idxmin()]
    text = (f"With {horizon_seeds_phrase(study)} at each of its {len(study)} settings of the {parameter}, the "
            f"{study.policy.iloc[0]} learner's mean throughput ranges from {format_number(worst[mean])} to "
            f"{format_number(best[mean])} bps/Hz")
    paired = study.dropna(subset=["paired_gain_bps_hz_mean"])
    if paired.empty:
        return text + f"; no setting is paired with a reference, so none is compared; {_identical_phrase(study)}."
    ref = study[study.value.astype(str) == str(paired.paired_against.iloc[0])].iloc[0]
    apart = paired[[_excludes_zero(r) for _, r in paired.iterrows()]]
    said = "; ".join(f"{_cell_name(r)}: {_interval(r)}" for _, r in apart.iterrows())
    verdict = (f"at {len(apart)} of them the paired interval excludes 0 ({said})" if len(apart)
               else "at none of them does the paired interval exclude 0")
    others = f"the other {len(paired)} settings differ" if len(paired) > 1 else "the other setting differs"
    return (f"{text}. Compared with the reference cell {'(C, D) = ' if 'C' in study else ''}{_cell_name(ref)} by the "
            f"paired difference over seeds, {others} from it by {format_number(paired.paired_gain_bps_hz_mean.min())} "
            f"to {format_number(paired.paired_gain_bps_hz_mean.max())} bps/Hz, and {verdict}; "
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
    (:func:`uavmaneuver.aggregate.study_table`), never from overlapping unpaired ones.

    With one policy (the mismatch study): the range of its means, the paired difference of each
    setting with the reference cell and where its interval excludes 0, and the settings whose
    runs are bit-identical. With several: at each setting, the paired gain of the best causal
    learner (highest mean) over the reference (the heuristic), hence which of the two leads, and
    where that paired interval includes 0 (neither leads beyond it); horizon and seeds from the
    table.
    """
    from .report_text import join_words

    if study.policy.nunique() == 1:
        return _single_policy_finding(study, parameter)
    scope = f"With {horizon_seeds_phrase(study)} at each setting of the {parameter}"
    if study.paired_gain_bps_hz_mean.isna().all():
        return f"{scope}, the study's table pairs no policy with a reference, so it draws no comparison."
    leaders = _leaders(study, causal)
    reference = f"the {leaders[0][2].paired_against}"
    same = len({b.policy for _, _, b in leaders}) == 1
    best = f"the best learner, {leaders[0][2].policy} at every setting," if same else "the best learner at each setting"
    gains = ", ".join(f"{'' if same else b.policy + ' '}{_interval(b)} at {v}" for v, _, b in leaders)
    by_leader: dict[str, list[str]] = {}
    for value, leader, _ in leaders:
        by_leader.setdefault(reference if leader == str(leaders[0][2].paired_against) else leader, []).append(value)
    ahead = [f"{who} {'is ahead ' if i == 0 else ''}at {join_words(values)}" for i, (who, values) in
             enumerate(by_leader.items())]
    open_at = [v for v, _, b in leaders if not _excludes_zero(b)]
    return (f"{scope}, each learner compared with {reference} by the paired difference over seeds: {best} gains "
            f"{gains} bps/Hz (mean [95% CI]) over {reference}, so {join_words(ahead)}; the paired interval "
            f"excludes 0 at {len(leaders) - len(open_at)} of the {len(leaders)} settings"
            + (f" (not at {join_words(open_at)})." if open_at else "."))


def studies_scope_phrase(tables: Mapping[str, pd.DataFrame]) -> str:
    """How many seeds and slots the studies run, from their tables, grouped: "the mismatch study
    runs 16 seeds over 10,000 slots and the speed, users and density studies run 16 seeds over
    4,000 slots" (`tables`: study name -> its table)."""
    from .report_text import join_words

    groups: dict[str, list[str]] = {}
    for study, table in tables.items():
        groups.setdefault(horizon_seeds_phrase(table), []).append(study)
    return join_words([f"the {join_words(studies)} {'studies run' if len(studies) > 1 else 'study runs'} {scope}"
                       for scope, studies in groups.items()])
