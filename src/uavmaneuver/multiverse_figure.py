"""The specification curve of the multiverse (Simonsohn, Simmons and Nelson 2020): per claim, the
joint specifications' effects sorted, with their CIs and coloured by verdict, above an indicator
panel that marks the reading of every choice each specification used."""

import matplotlib.pyplot as plt
import numpy as np


from .multiverse import PAPER_CLAIMS, same_reading
from .plotting_style import STYLE

HOLDS, FAILS = "#009E73", "#D55E00"


def curve_table(specifications, choices):
    """What the figure draws: the joint rows of the paper's claims 1 to 8, ranked by effect
    within each claim (rank 0 smallest), with the readings of each specification."""
    t = specifications.assign(claim_id=specifications["claim_id"].astype(str))
    t = t[(t["design"] == "joint") & t["claim_id"].isin(PAPER_CLAIMS)].copy()
    t["rank"] = t.groupby("claim_id")["value"].rank(method="first").astype(int) - 1
    return t.sort_values(["claim_id", "rank"])[["claim_id", "rank", "spec_id", "value", "ci_low", "ci_high", "holds",
                                                *choices.keys]]


def specification_curve(table, choices):
    """A figure with, for each claim of `table` (:func:`curve_table`), the sorted effects over an
    indicator panel (one row per reading of every choice)."""
    claims = [c for c in PAPER_CLAIMS if c in set(table["claim_id"])]
    readings = [(path, value) for path, values in {**choices.simulation, **choices.analysis}.items() for value in values]
    with plt.rc_context(STYLE):
        fig = plt.figure(figsize=(2.4 * min(len(claims), 4) + 1.6, 4.6 * int(np.ceil(len(claims) / 4))),
                         layout="constrained")
        grid = fig.add_gridspec(2 * int(np.ceil(len(claims) / 4)), min(len(claims), 4),
                                height_ratios=[1, 1.6] * int(np.ceil(len(claims) / 4)))
        for i, claim in enumerate(claims):
            rows = table[table["claim_id"] == claim].sort_values("rank")
            top = fig.add_subplot(grid[2 * (i // 4), i % 4])
            low = fig.add_subplot(grid[2 * (i // 4) + 1, i % 4], sharex=top)
            x = rows["rank"].to_numpy()
            colours = [HOLDS if h else FAILS for h in rows["holds"].astype(bool)]
            top.vlines(x, rows["ci_low"], rows["ci_high"], colors=colours, linewidth=0.8)
            top.scatter(x, rows["value"], c=colours, s=6, zorder=3)
            top.set_title(f"claim {claim}")
            top.tick_params(labelbottom=False)
            for j, (path, value) in enumerate(readings):
                used = [same_reading(v, value) for v in rows[path]]
                low.scatter(x[used], np.full(int(np.sum(used)), j), marker="|", s=12, color="0.2")
            low.set_yticks(range(len(readings)))
            low.set_yticklabels([f"{p.split('.')[-1]}={v}" if i % 4 == 0 else "" for p, v in readings], fontsize=5)
            low.invert_yaxis()
            low.set_xlabel("joint specifications, by effect")
        fig.legend(handles=[plt.Line2D([], [], color=HOLDS, marker="o", ls="", label="holds"),
                            plt.Line2D([], [], color=FAILS, marker="o", ls="", label="fails")],
                   loc="outside upper center", ncols=2, frameon=False)
    return fig



