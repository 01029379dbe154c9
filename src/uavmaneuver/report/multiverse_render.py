"""The multiverse's robustness table rendered for people: Markdown with one sentence per claim in
the pre-registered wording, and a LaTeX tabular, both laid out by :mod:`.render`. Kept apart from
:mod:`uavmaneuver.analysis.multiverse`, which the simulation jobs import, so that editing how a
table reads reruns no simulation."""

from ..analysis.verdicts import word
from .render import latex_escape, latex_tabular, markdown_table

_HEADER = ("claim", "pre-registered", "joint: holds in", "joint: refuted in", "flipped by (one at a time)",
           "favourable reading, fresh cities")


def _markdown_cells(r):
    """One claim's row of the Markdown table (`r` a row of the robustness table)."""
    joint = (f"{r.joint_holding} of {r.joint_total} [{r.joint_share_ci_low:.2f}, {r.joint_share_ci_high:.2f}]"
             if r.joint_total else "none run")
    refuted = f"{r.joint_refuted} of {r.joint_total}" if r.joint_total else "none run"
    flipped = ", ".join(f"`{p}`" for p in r.flipped_by.split(";")) if r.flipped_by else "none"
    fresh = f"{word(r.verdict_favourable_fresh)} (`{r.favourable_spec_id}`)" if r.favourable_spec_id else ""
    return [r.claim_id, word(r.verdict_preregistered), joint, refuted, flipped, fresh]


def robustness_markdown(robustness):
    """The robustness table in Markdown, then one sentence per claim in the pre-registered wording."""
    lines = markdown_table(_HEADER, [_markdown_cells(r) for r in robustness.itertuples()])
    lines.append("")
    lines += [f"- Claim {r.claim_id} {r.wording}." for r in robustness.itertuples()]
    return "\n".join(lines) + "\n"


def robustness_latex(robustness):
    """The robustness table as a LaTeX tabular (booktabs), the wording in its last column."""
    body = []
    for r in robustness.itertuples():
        joint = f"{r.joint_holding} / {r.joint_refuted} of {r.joint_total}" if r.joint_total else "--"
        body.append([r.claim_id, word(r.verdict_preregistered), joint, word(r.verdict_favourable_fresh),
                     latex_escape(r.wording.replace("`", ""))])
    return latex_tabular("lllll", ["Claim", "Pre-registered", "Joint: holds / refuted in", "Fresh cities",
                                   "Robustness"], body)
