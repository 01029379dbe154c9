"""How robust each claim is across the multiverse's specifications: its verdict under the
pre-registered reading, the share of joint specifications it holds in, the choices whose single
change flips it, the favourable reading (and its fresh-city verdict), the pre-registered wording
of all this, and what the multiverse's figure draws.
"""

import numpy as np
import pandas as pd

from ..core.keypaths import same_reading
from .stats import share_ci
from .verdicts import NOT_SHOWN, REFUTED, counts

ROBUSTNESS_COLUMNS = ("claim_id", "holds_preregistered", "joint_holding", "joint_total", "joint_share_ci_low",
                      "joint_share_ci_high", "flipped_by", "favourable_spec_id", "holds_favourable_fresh",
                      "verdict_preregistered", "joint_refuted", "joint_not_shown", "verdict_favourable_fresh")
#: The paper's claims a favourable reading is picked by.
PAPER_CLAIMS = tuple(str(i) for i in range(1, 9))


def pick_favourable(joint):
    """The joint specification under which most of the paper's claims 1 to 8 hold; ties go to
    the larger sum of their shares of cities holding, then to the first spec_id in sort order.

    Parameters
    ----------
    joint : DataFrame
        ``specifications.csv`` rows of the joint design.
    """
    rows = joint[joint["claim_id"].astype(str).isin(PAPER_CLAIMS)]
    if rows.empty:
        raise ValueError("pick_favourable: no joint rows of the paper's claims 1 to 8")
    score = rows.groupby("spec_id").agg(holding=("holds", "sum"), shares=("share_of_cities_holding", "sum"))
    score = score.reset_index().sort_values(["holding", "shares", "spec_id"], ascending=[False, False, True])
    return str(score["spec_id"].iloc[0])


def robustness_table(specifications, choices):
    """Per claim: its pre-registered verdict, how many joint specifications it holds in (with a
    Wilson 95% interval), the choices whose single change flips it, and the favourable reading's
    fresh-city verdict. Columns :data:`ROBUSTNESS_COLUMNS` and ``wording``."""
    t = specifications.assign(claim_id=specifications["claim_id"].astype(str))
    pre = t[t["design"] == "preregistered"].set_index("claim_id")
    oat, joint, fresh = (t[t["design"] == d] for d in ("one_at_a_time", "joint", "favourable_fresh"))
    base = dict(choices.preregistered().readings)
    rows = []
    for claim in pre.index:
        held = bool(pre.loc[claim, "holds"])
        one = oat[oat["claim_id"] == claim]
        flipped = []
        for path in choices.keys:  # the choice a one-at-a-time row changes: its reading differs from base
            mine = one[[not same_reading(v, base[path]) for v in one[path]]]
            if (mine["holds"].astype(bool) != held).any():
                flipped.append(path)
        j = joint[joint["claim_id"] == claim]
        k, n = int(j["holds"].astype(bool).sum()), len(j)
        _, low, high = share_ci(k, n) if n else (np.nan, np.nan, np.nan)
        f = fresh[fresh["claim_id"] == claim]
        verdicts = [held, *one["holds"].astype(bool), *j["holds"].astype(bool)]
        words = counts(j["verdict"])
        rows.append({"claim_id": claim, "holds_preregistered": held, "joint_holding": k, "joint_total": n,
                     "joint_share_ci_low": low, "joint_share_ci_high": high, "flipped_by": ";".join(flipped),
                     "favourable_spec_id": f["spec_id"].iloc[0] if len(f) else "",
                     "holds_favourable_fresh": bool(f["holds"].iloc[0]) if len(f) else np.nan,
                     "verdict_preregistered": pre.loc[claim, "verdict"], "joint_refuted": words[REFUTED],
                     "joint_not_shown": words[NOT_SHOWN],
                     "verdict_favourable_fresh": f["verdict"].iloc[0] if len(f) else "",
                     "wording": wording(verdicts, flipped)})
    return pd.DataFrame(rows, columns=[*ROBUSTNESS_COLUMNS, "wording"])


def wording(verdicts, flipped_by):
    """The pre-registered wording of a claim's robustness from its verdicts in the pre-registered,
    one-at-a-time and joint specifications and the choices whose single change flips it."""
    if all(verdicts):
        return "holds under every reading"
    if not any(verdicts):
        return "fails under every reading"
    if flipped_by:
        return "depends on " + ", ".join(f"`{p}`" for p in flipped_by)
    return "depends on combinations of choices"


def curve_table(specifications, choices):
    """What the figure draws: the joint rows of the paper's claims 1 to 8, ranked by effect
    within each claim (rank 0 smallest), with the readings of each specification."""
    t = specifications.assign(claim_id=specifications["claim_id"].astype(str))
    t = t[(t["design"] == "joint") & t["claim_id"].isin(PAPER_CLAIMS)].copy()
    t["rank"] = t.groupby("claim_id")["value"].rank(method="first").astype(int) - 1
    return t.sort_values(["claim_id", "rank"])[["claim_id", "rank", "spec_id", "value", "ci_low", "ci_high", "holds",
                                                "verdict", *choices.keys]]
