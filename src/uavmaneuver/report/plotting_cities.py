"""Figures of the city ensemble beyond the paper's Figs. 2 and 4: the regime map, the multiverse's
specification curve and every user's rate (fig7). Re-exported by :mod:`.plotting`.

Where a figure colours by verdict it uses :data:`~.plotting_style.VERDICT_COLOURS` through
:func:`~.plotting_style.verdicts` (the table's ``verdict`` column, or its ``holds`` read as
"holds" / "not shown" in a table written before there were three verdicts).
"""

import re
import textwrap

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.lines import Line2D
from matplotlib.patches import Patch, Rectangle

from .plotting_style import (
    LAYOUT,
    SHORT_LABELS,
    STYLE,
    VERDICT_COLOURS,
    colour,
    figsize,
    marker,
    print_box_in,
    verdict_colours,
    verdicts,
)
from .plotting_text import TITLE_WIDTH_SHARE, cities_note, cities_scope, horizon_note, pack_lines, title


def _verdict_handles(kind="patch"):
    """Legend entries for the three verdicts."""
    if kind == "patch":
        return [Patch(facecolor=c, alpha=0.3, edgecolor="none", label=v) for v, c in VERDICT_COLOURS.items()]
    return [Line2D([], [], color=c, marker="o", markersize=4, linestyle="", label=v) for v, c in VERDICT_COLOURS.items()]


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
        fig.legend(handles=_verdict_handles(), loc="outside lower center", ncols=3,
                   title="cell colour: the claim's verdict over the level's cities", title_fontsize=7.5)
        fig.suptitle(title("regime_map", "Where the paper's claims hold: in each cell, the share of the level's n cities "
                           "on which the claim holds by itself (dot, k/n) and its 95% interval (bar), on a scale "
                           "from 0 to 1", horizon_note(horizon_slots)))
    return fig


# --- the multiverse's specification curve ----------------------------------------------------------

#: Short names of the multiverse's choices for the indicator panels (the key path's last part
#: where a choice has none here).
CHOICE_LABELS = {"learning.epsilon_decay_per_slot": "eps. decay", "learning.offgrid_penalty": "off-grid pen.",
                 "channel.los.rician_k_db": "LoS K dB", "channel.shadowing_spread": "shadowing",
                 "scenario.users.speed_m_per_slot": "speed", "pretrain.budget_episodes": "pretrain ep.",
                 "claims.convergence_tolerance": "conv. tol.", "figures.moving_average_slots": "smoothing",
                 "claims.final_window_slots": "final window"}


def _reading_label(path, value):
    """One reading on the indicator axis: its choice's short name and value; a null episode budget
    is the pre-training run to its tolerance."""
    return f"{CHOICE_LABELS.get(path, path.split('.')[-1])} {'to tol.' if value is None else value}"


_NUMBER = r"(-?\d[\d,]*(?:\.\d+)?(?:e[-+]?\d+)?)"


def claim_threshold(definition):
    """Where a claim says its effect lies, read from the rule in its ``definition`` (the claims
    table's column, "...; holds if ...; ..."): "holds if the CI lies in [lo, hi] ..." gives
    (lo, hi), "holds if ... above x" gives (x, inf), "holds if ... below x" gives (-inf, x).

    Raises
    ------
    ValueError naming the definition when it has no such rule.
    """
    found = re.search(r"holds if [^;]*", str(definition))
    rule = found[0] if found else ""
    number = lambda s: float(s.replace(",", ""))  # noqa: E731
    band = re.search(rf"lies in \[{_NUMBER}, {_NUMBER}\]", rule)
    if band:
        return number(band[1]), number(band[2])
    for word, side in (("above", 0), ("below", 1)):
        bound = re.search(rf"\b{word} {_NUMBER}", rule)
        if bound:
            x = number(bound[1])
            return (x, np.inf) if side == 0 else (-np.inf, x)
    raise ValueError(f"claim definition {definition!r}: its rule names no threshold ('lies in [lo, hi]', "
                     "'above x' or 'below x')")


def specification_rows(curve, specifications, claims):
    """The specification curve's rows with what each mark is judged by: ``drawn_claim``, the claim
    or part whose interval the row draws (a conjunctive claim's row carries the interval of one of
    its parts, such as claim 6's the interval of 6a: the part of the same specification whose
    value and interval are the row's own), its ``verdict`` (:func:`~.plotting_style.verdicts`),
    the ``threshold_low, threshold_high`` its rule draws (:func:`claim_threshold` of its
    definition in `claims`), and ``preregistered_value``, the claim's effect under the
    pre-registered specification (empty where the table has none).

    Parameters
    ----------
    curve : DataFrame, :func:`~uavmaneuver.analysis.multiverse.curve_table`
    specifications : DataFrame, the multiverse's ``specifications.csv``
    claims : DataFrame with ``claim_id, definition`` (the headline claims table)
    """
    from ..analysis.claims import PARTS

    every = specifications.assign(claim_id=specifications.claim_id.astype(str))
    prereg = every[every.design == "preregistered"].drop_duplicates("claim_id")
    prereg = dict(zip(prereg.claim_id, prereg.value))
    specs = every[every.design == "joint"]
    specs = specs.assign(verdict=verdicts(specs).to_numpy()).set_index(["spec_id", "claim_id"])
    definitions = dict(zip(claims.claim_id.astype(str), claims.definition))
    drawn, words = [], []
    for r in curve.itertuples(index=False):
        key = str(r.claim_id)
        for part in PARTS.get(key, ()):
            p = specs.loc[(r.spec_id, part)] if (r.spec_id, part) in specs.index else None
            if p is not None and np.allclose([p.value, p.ci_low, p.ci_high], [r.value, r.ci_low, r.ci_high]):
                key = part
                break
        drawn.append(key)
        words.append(specs.loc[(r.spec_id, key)].verdict)
    unknown = sorted(set(drawn) - set(definitions))
    if unknown:
        raise ValueError(f"specification curve: no definition of claims {unknown} in the claims table")
    rules = {c: claim_threshold(definitions[c]) for c in set(drawn)}
    return curve.assign(drawn_claim=drawn, verdict=words, threshold_low=[rules[c][0] for c in drawn],
                        threshold_high=[rules[c][1] for c in drawn],
                        preregistered_value=[prereg.get(str(c), np.nan) for c in curve.claim_id])


def _mark_threshold(ax, rows):
    """The threshold(s) the panel's marks are judged against: a line at a one-sided bound, a
    shaded band between two."""
    for low, high in rows[["threshold_low", "threshold_high"]].drop_duplicates().itertuples(index=False):
        if np.isfinite(low) and np.isfinite(high):
            ax.axhspan(low, high, color="0.85", zorder=0, linewidth=0)
        for bound in (low, high):
            if np.isfinite(bound):
                ax.axhline(bound, color="0.35", linewidth=0.8, zorder=1)


def _curve_panel(top, rows):
    """One claim's effects, sorted, with their CIs coloured by their verdicts, its threshold and
    the pre-registered specification's effect."""
    x = rows["rank"].to_numpy()
    colours = verdict_colours(rows)
    _mark_threshold(top, rows)
    if "preregistered_value" in rows and rows.preregistered_value.notna().any():
        top.axhline(rows.preregistered_value.dropna().iloc[0], color="black", linewidth=0.9, linestyle="--", zorder=2)
    top.vlines(x, rows["ci_low"], rows["ci_high"], colors=colours, linewidth=0.7, zorder=3)
    top.scatter(x, rows["value"], c=colours, s=4, zorder=4)
    drawn = sorted(set(rows["drawn_claim"]) - set(rows["claim_id"].astype(str)))
    top.set_title(f"claim {rows['claim_id'].iloc[0]}" + (f" (its part {', '.join(drawn)})" if drawn else ""))
    top.tick_params(labelbottom=False)


def _indicator_panel(low, rows, shown, first_column):
    """A mark at each alternative reading each specification used (none: the pre-registered
    reading of that choice), the choices' groups of rows separated by lines."""
    from ..analysis.multiverse import same_reading

    x = rows["rank"].to_numpy()
    for j, (path, value) in enumerate(shown):
        used = np.array([same_reading(v, value) for v in rows[path]])
        low.scatter(x[used], np.full(int(used.sum()), j), marker="s", s=4, color="0.15", linewidths=0)
        if j and shown[j - 1][0] != path:
            low.axhline(j - 0.5, color="0.6", linewidth=0.6)
    low.set_yticks(range(len(shown)), [_reading_label(p, v) if first_column else "" for p, v in shown], fontsize=7)
    low.set_ylim(len(shown) - 0.5, -0.5)
    low.grid(axis="y", alpha=0.15)
    low.xaxis.get_major_locator().set_params(integer=True)


def specification_curve(table, choices, n_cities=None, n_seeds=None, horizon_slots=None):
    """The multiverse's specification curve: for each claim of `table` (rows of
    :func:`specification_rows`), the joint specifications' effects sorted with their CIs, each
    coloured by the verdict of the interval it draws, the threshold that verdict is judged
    against (a line, or a shaded band) and the pre-registered specification's effect (dashed);
    below, an indicator panel: one row per alternative reading of every choice, a mark where a
    specification used it, none where it used the pre-registered reading. Drawn for a full
    report page (four claims per row).
    """
    from ..analysis.multiverse import PAPER_CLAIMS

    claims = [c for c in PAPER_CLAIMS if c in set(table["claim_id"].astype(str))]
    shown = [(path, value) for path, values in choices.readings.items() for value in values[1:]]
    ncols, nrows = min(len(claims), 4), int(np.ceil(len(claims) / 4))
    with plt.rc_context(STYLE):
        fig = plt.figure(figsize=figsize("multiverse"), layout="constrained")
        # each indicator row as high as a 7 pt label needs, the curves the rest
        grid = fig.add_gridspec(2 * nrows, ncols, height_ratios=[1, 0.25 * len(shown)] * nrows)
        for i, claim in enumerate(claims):
            rows = table[table["claim_id"].astype(str) == claim].sort_values("rank")
            top = fig.add_subplot(grid[2 * (i // 4), i % 4])
            low = fig.add_subplot(grid[2 * (i // 4) + 1, i % 4], sharex=top)
            _curve_panel(top, rows)
            _indicator_panel(low, rows, shown, first_column=i % 4 == 0)
            low.tick_params(labelbottom=i // 4 == nrows - 1)  # ranks under the last row only
        fig.supxlabel("joint specifications, ranked by the claim's effect; below, no mark in a choice's rows: "
                      "its pre-registered reading", fontsize=8)
        n = f"n = {n_cities} cities \u00d7 {n_seeds} seeds each" if n_cities is not None else ""
        note = ", ".join(s for s in (n, horizon_note(horizon_slots)) if s)
        handles = [*_verdict_handles("marker"),
                   Line2D([], [], color="black", linestyle="--", label="pre-registered specification"),
                   Line2D([], [], color="0.35", label="threshold (shaded: the band)")]
        heading = (f"{table['spec_id'].nunique()} joint specifications ({note}); a mark's colour: the verdict of its "
                   "interval against the threshold drawn")
        fig.legend(handles=handles, loc="outside upper center", ncols=5, frameon=False,
                   title=pack_lines([heading], TITLE_WIDTH_SHARE * print_box_in("multiverse")[0], size=7.5),
                   title_fontsize=7.5)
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
