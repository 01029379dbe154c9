"""Figures of the city ensemble beyond the paper's Figs. 2 and 4: the regime map and
every user's rate (fig7); the multiverse's specification curve is :mod:`.plotting_multiverse`'s.
Re-exported by :mod:`.plotting`.

Where a figure colours by verdict it uses :data:`~.plotting_style.VERDICT_COLOURS` through
:func:`~.plotting_style.verdicts` (the table's ``verdict`` column, or its ``holds`` read as
"holds" / "not shown" in a table written before there were three verdicts).
"""

import textwrap

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.patches import Rectangle

from ..names import DESIGN_SHORT_LABELS as SHORT_LABELS
from .plotting_style import (
    LAYOUT,
    STYLE,
    VERDICT_COLOURS,
    colour,
    figsize,
    marker,
    verdict_handles,
    verdicts,
)
from .plotting_text import cities_note, cities_scope, horizon_note, title


# --- the regime map ------------------------------------------------------------------------------


def regime_map_cells(table):
    """What the regime map draws, one row per (claim, level): the level's cities ``n_cities`` and
    seeds per city, the cities holding ``k_cities``, their share with its interval, and the
    claim's verdict over the level's cities (:func:`~.plotting_style.verdicts`). Claim ids are
    labels ("5a" follows "5"), kept in the table's order."""
    t = table.assign(claim_id=table.claim_id.astype(str))
    k = np.rint(t.share_of_cities_holding * t.n_cities).astype(int)
    cells = t.assign(k_cities=k, verdict=verdicts(t).to_numpy())
    return cells[["claim_id", "claim", "built_share", "n_cities", "n_seeds", "k_cities", "share_of_cities_holding",
                  "share_ci_low", "share_ci_high", "verdict"]]


#: Where a cell's share scale runs, as offsets from the cell's centre (the cell spans -0.5 to 0.5).
_SCALE = (-0.36, 0.36)


def _share_x(column, share):
    """x of a share (0 to 1) on column `column`'s scale."""
    return column + _SCALE[0] + (_SCALE[1] - _SCALE[0]) * np.asarray(share, float)


def regime_map(table, horizon_slots=None, wrap=50):
    """Where each of the paper's claims holds, a claims x built-up-share grid: in each cell the
    share of the level's cities on which the claim holds by itself (dot, reading k/n) with its
    95% interval (bar) on a 0 to 1 scale, and the cell tinted by the claim's verdict over the
    level's cities (the pooled verdict the claims table gives); each level labelled with its
    cities n and seeds per city. Row labels: the claim id and its text in at most two lines of
    `wrap` characters (the claims table has the rest)."""
    cells = regime_map_cells(table)
    claims = list(dict.fromkeys(cells.claim_id))
    shares = sorted(cells.built_share.unique())
    grid = cells.set_index(["claim_id", "built_share"])
    text = dict(zip(cells.claim_id, cells.claim))
    with plt.rc_context(STYLE):
        fig, ax = plt.subplots(figsize=figsize("regime_map", min(1.0, 0.3 + 0.06 * len(claims))), layout=LAYOUT)
        for j in range(len(shares)):  # the share scale's 0, 0.5 and 1 of every column
            for s, style in ((0, "-"), (0.5, ":"), (1, "-")):
                ax.axvline(_share_x(j, s), color="0.75", linewidth=0.5, linestyle=style, zorder=0)
        for i, c in enumerate(claims):
            for j, a in enumerate(shares):
                if (c, a) not in grid.index:
                    continue
                cell = grid.loc[(c, a)]
                ax.add_patch(Rectangle((j - 0.48, i - 0.46), 0.96, 0.92, facecolor=VERDICT_COLOURS[cell.verdict],
                                       alpha=0.3, edgecolor="none", zorder=-1))
                ax.plot(_share_x(j, [cell.share_ci_low, cell.share_ci_high]), [i + 0.17] * 2, color="black",
                        linewidth=2, solid_capstyle="butt")
                ax.plot(_share_x(j, cell.share_of_cities_holding), i + 0.17, "o", color="black", markersize=3.5)
                ax.text(j, i - 0.13, f"{cell.k_cities}/{cell.n_cities}", ha="center", va="center", fontsize=7)
        levels = cells.drop_duplicates("built_share").set_index("built_share")
        ax.set_xticks(range(len(shares)), [f"{a:g}\nn = {levels.n_cities[a]}\n{levels.n_seeds[a]} seeds"
                                           for a in shares])
        ax.set_yticks(range(len(claims)), ["\n".join(textwrap.wrap(f"{c}: {text[c]}", wrap, max_lines=2,
                                                                   placeholder=" \u2026")) for c in claims])
        ax.set_xlim(-0.5, len(shares) - 0.5)
        ax.set_ylim(len(claims) - 0.5, -0.5)
        top = ax.secondary_xaxis("top")
        top.set_xticks([x for j in range(len(shares)) for x in _share_x(j, [0, 1])], ["0", "1"] * len(shares),
                       fontsize=7)
        top.tick_params(length=2, pad=1)
        ax.tick_params(length=0)
        ax.grid(False)
        for spine in [*ax.spines.values(), *top.spines.values()]:
            spine.set_visible(False)
        ax.set_xlabel("built-up share \u03b1 (under it: n cities, seeds per city)")
        fig.legend(handles=verdict_handles(), loc="outside lower center", ncols=3,
                   title="cell colour: the claim's verdict over the level's cities", title_fontsize=7.5)
        fig.suptitle(title("regime_map", "Where the paper's claims hold: in each cell, the share of the level's n cities "
                           "on which the claim holds by itself (dot, k/n) and its 95% interval (bar), on a scale "
                           "from 0 to 1", horizon_note(horizon_slots)))
    return fig


# --- every user's rate -----------------------------------------------------------------------------


def fig7_fairness(table, policies, horizon_slots=None):
    """What each design gives its worst user: the worst user's average rate against the average sum
    rate (one point per design, 95% nested CIs over cities and seeds as whiskers), and Jain's index
    of the users' average rates; each design in its own colour and marker
    (:data:`~.plotting_style.MARKERS`); the legend sits below both panels, clear of the points."""
    def metric(name):
        return table[(table.metric == name) & (table.user == -1)].set_index("policy").reindex(policies)

    total, worst, jain = metric("sum_rate"), metric("worst_user_rate"), metric("jain_index")
    with plt.rc_context(STYLE):
        fig, (left, right) = plt.subplots(1, 2, figsize=figsize("fig7_fairness"), layout=LAYOUT,
                                          gridspec_kw={"width_ratios": [1.4, 1]})
        for p in policies:
            left.errorbar(total.value[p], worst.value[p], marker=marker(p), markersize=5, capsize=2, linewidth=0.8,
                          xerr=[[total.value[p] - total.ci_low[p]], [total.ci_high[p] - total.value[p]]],
                          yerr=[[worst.value[p] - worst.ci_low[p]], [worst.ci_high[p] - worst.value[p]]],
                          color=colour(p), markeredgecolor="black", markeredgewidth=0.4, label=SHORT_LABELS.get(p, p))
        left.set_xlabel("average sum rate (bps/Hz)")
        left.set_ylabel("worst user's average\nrate (bps/Hz)")
        y = np.arange(len(policies))
        right.errorbar(jain.value, y, xerr=[jain.value - jain.ci_low, jain.ci_high - jain.value], fmt="none",
                       ecolor="k", capsize=2, linewidth=0.8)
        for yi, p in zip(y, policies):
            right.plot(jain.value[p], yi, marker=marker(p), color=colour(p), markersize=5, markeredgecolor="black",
                       markeredgewidth=0.4, linestyle="", zorder=3)
        right.set_yticks(y, [SHORT_LABELS.get(p, p) for p in policies])
        right.invert_yaxis()
        right.set_xlabel("Jain's index of the users' averages")
        fig.legend(*left.get_legend_handles_labels(), loc="outside lower center", ncols=4)
        fig.suptitle(title("fig7_fairness", f"{cities_scope(total)}: each design's worst user against its sum rate, "
                           "and Jain's index", *cities_note(total), horizon_note(horizon_slots)))
    return fig
