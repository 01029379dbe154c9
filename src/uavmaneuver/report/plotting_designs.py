"""Figures of every design against the others and of every city's own effects: the performance
profiles over the headline cities (fig9) and each claim's effect city by city (fig10).
Re-exported by :mod:`.plotting`.
"""

import matplotlib.pyplot as plt
import numpy as np

from ..names import DESIGN_SHORT_LABELS as SHORT_LABELS
from ..names import DESIGN_WORDS
from .plotting_style import LAYOUT, LINESTYLES, STYLE, colour, figsize, marker, verdict_colours, verdict_handles
from .plotting_text import cities_scope, count_text, horizon_note, title

#: Points between two markers of a profile line (its markers tell designs of close colours apart).
PROFILE_MARK_EVERY = 10


def _cities_n(table):
    return f"n = {count_text(table.n_cities)} cities \u00d7 {count_text(table.n_seeds)} seeds each"


def fig9_profiles(table, designs, references=("heuristic", "oracle"), horizon_slots=None):
    """Performance profiles: for each reference (one panel each), every design's share of (city,
    seed) runs whose score (its average throughput divided by the reference's in the same run)
    lies strictly above tau, against tau, with its pointwise 95% band (cities, then seeds).

    Parameters
    ----------
    table : DataFrame, ``aggregates/performance_profile.csv``
        ``design, reference, tau, share, ci_low, ci_high, n_cities, n_seeds``.
    designs : sequence of str
        The designs to draw, in legend order (those the table has).
    references : sequence of str
    horizon_slots : int, optional
    """
    designs = [d for d in designs if (table.design == d).any()]
    with plt.rc_context(STYLE):
        fig, axes = plt.subplots(1, len(references), figsize=figsize("fig9_profiles", 0.62), layout=LAYOUT,
                                 sharey=True, squeeze=False)
        for ax, ref in zip(axes[0], references):
            for d in designs:
                curve = table[(table.design == d) & (table.reference == ref)].sort_values("tau")
                ax.fill_between(curve.tau, curve.ci_low, curve.ci_high, color=colour(d), alpha=0.15, linewidth=0)
                ax.plot(curve.tau, curve.share, color=colour(d), linestyle=LINESTYLES.get(d, "-"), linewidth=1.0,
                        marker=marker(d), markersize=3, markevery=PROFILE_MARK_EVERY, label=SHORT_LABELS.get(d, d))
            words = DESIGN_WORDS.get(ref, ref)
            ax.set_xlabel(f"\u03c4, a score: throughput / {words}'s in the same run")
            ax.set_title(f"against {words}")
        axes[0, 0].set_ylabel("share of runs with\nscore above \u03c4")
        axes[0, 0].set_ylim(-0.02, 1.02)
        fig.legend(*axes[0, 0].get_legend_handles_labels(), loc="outside lower center", ncols=6)
        fig.suptitle(title("fig9_profiles", f"Performance profiles, {cities_scope(table)}: the share of (city, seed) "
                           "runs whose score exceeds \u03c4", "95% bands over cities, then seeds", _cities_n(table),
                           horizon_note(horizon_slots)))
    return fig


#: What fig10 draws of ``aggregates/city_effects.csv``, and of each claim's registered rule.
CITY_EFFECT_COLUMNS = ("claim_id", "city", "effect", "ci_low", "ci_high", "verdict", "unit", "n_seeds", "threshold",
                       "band_low", "band_high")


def city_effects_drawn(effects, family, rule):
    """The rows fig10 draws: `family`'s cities of ``aggregates/city_effects.csv`` in its claim
    order, with each claim's registered rule: its ``threshold``, or its band ``band_low,
    band_high`` (claim 1); all empty for a conjunction (its parts decide it).

    Parameters
    ----------
    effects : DataFrame, ``aggregates/city_effects.csv``
    family : str
        The headline family.
    rule : callable
        claim id -> :class:`~uavmaneuver.analysis.claims.Rule`, or None for a conjunction
        (:func:`uavmaneuver.analysis.claims.rule_of` with the run's ``claims`` section).
    """
    rows = effects[effects.family == family].assign(claim_id=lambda t: t.claim_id.astype(str))
    if rows.empty:
        raise ValueError(f"aggregates/city_effects.csv has no rows of the headline family {family!r}")
    rules = {c: rule(c) for c in dict.fromkeys(rows.claim_id)}
    band = {c: r.band if r is not None and r.band is not None else (np.nan, np.nan) for c, r in rules.items()}
    threshold = {c: np.nan if r is None or r.band is not None else r.threshold for c, r in rules.items()}
    return rows.assign(threshold=rows.claim_id.map(threshold), band_low=rows.claim_id.map(lambda c: band[c][0]),
                       band_high=rows.claim_id.map(lambda c: band[c][1]))[list(CITY_EFFECT_COLUMNS)]


def _draw_rule(ax, rows):
    """A claim's registered rule, from its rows of :func:`city_effects_drawn`: its band shaded
    between two lines, or its threshold as a line; nothing for a conjunction."""
    first = rows.iloc[0]
    if np.isfinite(first.band_low):
        ax.axhspan(first.band_low, first.band_high, color="0.88", zorder=0, linewidth=0)
    for bound in (first.band_low, first.band_high, first.threshold):
        if np.isfinite(bound):
            ax.axhline(bound, color="0.35", linewidth=0.8, zorder=1)


def fig10_city_effects(table, horizon_slots=None, ncols=5):
    """Each claim's effect city by city: one panel per claim (table order), its cities sorted by
    effect, each with its 95% interval over its seeds, coloured by the city's verdict, and the
    claim's registered threshold (a line) or band (shaded) where it has one of its own.

    Parameters
    ----------
    table : DataFrame, :func:`city_effects_drawn`
    horizon_slots : int, optional
    ncols : int
    """
    claims = list(dict.fromkeys(table.claim_id))
    nrows = int(np.ceil(len(claims) / ncols))
    with plt.rc_context(STYLE):
        fig, axes = plt.subplots(nrows, ncols, figsize=figsize("fig10_city_effects"), layout=LAYOUT, squeeze=False)
        for ax, claim in zip(axes.flat, claims):
            rows = table[table.claim_id == claim].sort_values("effect", kind="stable")
            x, colours = np.arange(len(rows)), verdict_colours(rows)
            _draw_rule(ax, rows)
            ax.vlines(x, rows.ci_low, rows.ci_high, colors=colours, linewidth=0.7, zorder=2)
            ax.scatter(x, rows.effect, c=colours, s=5, zorder=3)
            ax.set_title(f"claim {claim} ({rows.unit.iloc[0]})", fontsize=7.5)
            ax.tick_params(labelbottom=False, length=2)
            ax.yaxis.set_major_locator(plt.MaxNLocator(3))
        for ax in axes.flat[len(claims):]:
            ax.set_visible(False)
        fig.legend(handles=verdict_handles("marker"), loc="outside lower center", ncols=3,
                   title="x: the cities, sorted by the claim's effect; a city's colour: its own verdict; line: the "
                         "claim's threshold (shaded: its band)", title_fontsize=7.5)
        n = table.assign(n_cities=table.groupby("claim_id").city.transform("nunique"))
        fig.suptitle(title("fig10_city_effects", f"Each claim's effect city by city, {cities_scope(n)}: each city's "
                           "effect and 95% interval over its seeds", _cities_n(n), horizon_note(horizon_slots)))
    return fig
