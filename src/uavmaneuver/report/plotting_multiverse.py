"""The multiverse's figure: the specification curve of every claim over the joint readings of the
paper's open choices, each interval coloured by its verdict, with indicator panels showing which
reading of each choice a specification uses. Re-exported by :mod:`.plotting`.
"""

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.lines import Line2D

from .plotting_style import STYLE, figsize, print_box_in, verdict_colours, verdict_handles, verdicts
from .plotting_text import TITLE_WIDTH_SHARE, horizon_note, pack_lines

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


def specification_rows(curve, specifications, rule):
    """The specification curve's rows with what each mark is judged by: ``drawn_claim``, the claim
    or part whose interval the row draws (a conjunctive claim's row carries the interval of one of
    its parts, such as claim 6's the interval of 6a: the part of the same specification whose
    value and interval are the row's own), its ``verdict`` (:func:`~.plotting_style.verdicts`),
    the ``threshold_low, threshold_high`` its registered rule draws (:meth:`Rule.bounds
    <uavmaneuver.analysis.claims.Rule.bounds>`), and ``preregistered_value``, the claim's effect
    under the pre-registered specification (empty where the table has none).

    Parameters
    ----------
    curve : DataFrame, :func:`~uavmaneuver.analysis.multiverse.curve_table`
    specifications : DataFrame, the multiverse's ``specifications.csv``
    rule : callable
        claim id -> :class:`~uavmaneuver.analysis.claims.Rule`, or None for a conjunction
        (:func:`uavmaneuver.analysis.claims.rule_of` with the run's ``claims`` section).
    """
    from ..analysis.claims import PARTS

    every = specifications.assign(claim_id=specifications.claim_id.astype(str))
    prereg = every[every.design == "preregistered"].drop_duplicates("claim_id")
    prereg = dict(zip(prereg.claim_id, prereg.value))
    specs = every[every.design == "joint"]
    specs = specs.assign(verdict=verdicts(specs).to_numpy()).set_index(["spec_id", "claim_id"])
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
    rules = {c: rule(c) for c in set(drawn)}
    unruled = sorted(c for c, r in rules.items() if r is None)
    if unruled:
        raise ValueError(f"specification curve: claims {unruled} are conjunctions, decided by their parts, "
                         "and none of their parts' intervals is the one drawn")
    rules = {c: r.bounds() for c, r in rules.items()}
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


#: Heights the specification curve needs, inches: a row of curve panels, an indicator row (one
#: reading) and the legend, titles and axis labels around them.
CURVE_IN, INDICATOR_IN, FRAME_IN = 1.0, 0.14, 1.1


def _height_share(rows, readings):
    """The share of its print box's height the specification curve takes: what `rows` rows of
    panels with `readings` indicator rows each need, at most all of it (the default config's
    choices fill it; a multiverse of few readings leaves the rest of the page to the text)."""
    need = rows * (CURVE_IN + INDICATOR_IN * readings) + FRAME_IN
    return min(1.0, need / print_box_in("multiverse")[1])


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
        fig = plt.figure(figsize=figsize("multiverse", _height_share(nrows, len(shown))), layout="constrained")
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
        handles = [*verdict_handles("marker"),
                   Line2D([], [], color="black", linestyle="--", label="pre-registered specification"),
                   Line2D([], [], color="0.35", label="threshold (shaded: the band)")]
        heading = (f"{table['spec_id'].nunique()} joint specifications ({note}); a mark's colour: the verdict of its "
                   "interval against the threshold drawn")
        fig.legend(handles=handles, loc="outside upper center", ncols=5, frameon=False,
                   title=pack_lines([heading], TITLE_WIDTH_SHARE * print_box_in("multiverse")[0], size=7.5),
                   title_fontsize=7.5)
    return fig
