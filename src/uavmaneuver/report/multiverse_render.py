"""The multiverse's robustness table rendered for people: Markdown with one sentence per claim in
the pre-registered wording, and a LaTeX tabular. Kept apart from :mod:`uavmaneuver.analysis.multiverse`,
which the simulation jobs import, so that editing how a table reads reruns no simulation."""

from ..analysis.verdicts import word
from .tables import latex_escape


def robustness_markdown(robustness):
    """The robustness table in Markdown, then one sentence per claim in the pre-registered wording."""
    lines = ["| claim | pre-registered | joint: holds in | joint: refuted in | flipped by (one at a time) | "
             "favourable reading, fresh cities |", "|---|---|---|---|---|---|"]
    for r in robustness.itertuples():
        joint = (f"{r.joint_holding} of {r.joint_total} [{r.joint_share_ci_low:.2f}, {r.joint_share_ci_high:.2f}]"
                 if r.joint_total else "none run")
        refuted = f"{r.joint_refuted} of {r.joint_total}" if r.joint_total else "none run"
        flipped = ", ".join(f"`{p}`" for p in r.flipped_by.split(";")) if r.flipped_by else "none"
        fresh = f"{word(r.verdict_favourable_fresh)} (`{r.favourable_spec_id}`)" if r.favourable_spec_id else ""
        lines.append(f"| {r.claim_id} | {word(r.verdict_preregistered)} | {joint} | {refuted} | {flipped} | {fresh} |")
    lines.append("")
    lines += [f"- Claim {r.claim_id} {r.wording}." for r in robustness.itertuples()]
    return "\n".join(lines) + "\n"


def robustness_latex(robustness):
    """The robustness table as a LaTeX tabular (booktabs), the wording in its last column."""
    lines = [r"\begin{tabular}{lllll}", r"\toprule",
             r"Claim & Pre-registered & Joint: holds / refuted in & Fresh cities & Robustness \\", r"\midrule"]
    for r in robustness.itertuples():
        joint = f"{r.joint_holding} / {r.joint_refuted} of {r.joint_total}" if r.joint_total else "--"
        wording = r.wording.replace("`", "")
        lines.append(f"{r.claim_id} & {word(r.verdict_preregistered)} & {joint} & "
                     f"{word(r.verdict_favourable_fresh)} & {latex_escape(wording)} \\\\")
    lines += [r"\bottomrule", r"\end{tabular}"]
    return "\n".join(lines) + "\n"
