"""The multiverse's robustness table rendered for people: Markdown with one sentence per claim in
the pre-registered wording, and a LaTeX tabular, both laid out by :mod:`.render`. Kept apart from
:mod:`uavmaneuver.analysis.multiverse`, which the simulation jobs import, so that editing how a
table reads reruns no simulation. A table with the joint null test's columns
(:data:`~uavmaneuver.analysis.multiverse_inference.INFERENCE_COLUMNS`) shows them last, with its
registered wording per claim."""

import numpy as np

from ..analysis.multiverse_inference import INFERENCE_COLUMNS, null_wording
from ..analysis.verdicts import word
from .render import latex_escape, latex_tabular, markdown_table

_HEADER = ("claim", "pre-registered", "joint: holds in", "joint: refuted in", "flipped by (one at a time)",
           "favourable reading, fresh cities")
_NULL_HEADER = ("joint, t rule: holds in", "null test p")


def _tested(robustness):
    """Whether `robustness` has the joint null test's columns."""
    return set(INFERENCE_COLUMNS) <= set(robustness.columns)


def p_text(p):
    """A p-value as the tables print it (three decimals; "--" for none)."""
    return "--" if np.isnan(float(p)) else f"{float(p):.3f}"


def null_cells(r):
    """A claim's joint null test as two cells: "k of n" specifications holding by the t rule, and
    its p-value ("--" for a claim without joint readings)."""
    if not r.joint_total or np.isnan(float(r.joint_null_p)):
        return ["--", "--"]
    return [f"{int(r.joint_holding_t)} of {r.joint_total}", p_text(r.joint_null_p)]


def n_tested(robustness):
    """How many claims the joint null test was run on (each with a p-value)."""
    return int(robustness.joint_null_p.notna().sum())


def _markdown_cells(r):
    """One claim's row of the Markdown table (`r` a row of the robustness table)."""
    joint = (f"{r.joint_holding} of {r.joint_total} [{r.joint_share_ci_low:.2f}, {r.joint_share_ci_high:.2f}]"
             if r.joint_total else "none run")
    refuted = f"{r.joint_refuted} of {r.joint_total}" if r.joint_total else "none run"
    flipped = ", ".join(f"`{p}`" for p in r.flipped_by.split(";")) if r.flipped_by else "none"
    fresh = f"{word(r.verdict_favourable_fresh)} (`{r.favourable_spec_id}`)" if r.favourable_spec_id else ""
    return [r.claim_id, word(r.verdict_preregistered), joint, refuted, flipped, fresh]


def robustness_markdown(robustness):
    """The robustness table in Markdown, then one sentence per claim in the pre-registered wording
    (and, with the joint null test, one more per claim and how many claims it tested)."""
    tested = _tested(robustness)
    header = (*_HEADER, *_NULL_HEADER) if tested else _HEADER
    lines = markdown_table(header, [_markdown_cells(r) + (null_cells(r) if tested else [])
                                    for r in robustness.itertuples()])
    lines.append("")
    lines += [f"- Claim {r.claim_id} {r.wording}." for r in robustness.itertuples()]
    if tested:
        lines += ["", f"The joint null test ran on {n_tested(robustness)} claims; its p-values are not adjusted for "
                      "that number.", ""]
        lines += [f"- Claim {r.claim_id}: {null_wording(float(r.joint_null_p))}." for r in robustness.itertuples()]
    return "\n".join(lines) + "\n"


def robustness_latex(robustness):
    """The robustness table as a LaTeX tabular (booktabs), the wording in its last column but the
    joint null test's."""
    tested = _tested(robustness)
    body = []
    for r in robustness.itertuples():
        joint = f"{r.joint_holding} / {r.joint_refuted} of {r.joint_total}" if r.joint_total else "--"
        body.append([r.claim_id, word(r.verdict_preregistered), joint, word(r.verdict_favourable_fresh),
                     latex_escape(r.wording.replace("`", "")), *(null_cells(r) if tested else [])])
    header = ["Claim", "Pre-registered", "Joint: holds / refuted in", "Fresh cities", "Robustness"]
    return latex_tabular("lllll" + ("ll" if tested else ""),
                         header + (["Joint, t rule: holds in", "Null test p"] if tested else []), body)
