"""Figures: one consistent, colour-blind-safe style; plots only what the aggregate tables hold.

Every figure is drawn at the size it prints at in the report (plotting_style.FIGURE_BOX) and its
title says what it draws, on what (the illustrative city, or how many cities), over how many seeds
and over which horizon, all read from its table. Points with CI whiskers where differences are
small; bars only for quantities measured from zero (regret). This module draws the illustrative
city's figures and their twins over the headline cities; the other modules ``plotting_*`` the rest,
re-exported here, so that every figure is ``plotting.<name>``.
"""

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from matplotlib.lines import Line2D
from matplotlib.patches import Rectangle

from ..names import DESIGN_LABELS as LABELS  # noqa: F401  (re-exported: notebooks use plotting.LABELS)
from ..names import DESIGN_SHORT_LABELS as SHORT_LABELS
from ..names import PAPER_LEARNING_SET
from .plotting_cities import fig7_fairness, regime_map, regime_map_cells  # noqa: F401
from .plotting_designs import city_effects_drawn, fig9_profiles, fig10_city_effects  # noqa: F401
from .plotting_maneuvers import fig8_maneuvers  # noqa: F401
from .plotting_multiverse import CHOICE_LABELS, specification_curve, specification_rows  # noqa: F401
from .plotting_sensitivity import decision_sensitivity  # noqa: F401
from .plotting_studies import mismatch_cells, study_density, study_mismatch, study_speed, study_users  # noqa: F401
from .plotting_style import (  # noqa: F401  (re-exported: notebooks use plotting.<name>)
    COLOURS,
    LAYOUT,
    LINESTYLES,
    MARKERS,
    STYLE,
    UAV_MARKERS,
    USER_COLOURS,
    VERDICT_COLOURS,
    building_patch,
    colour,
    draw_city,
    figsize,
    marker,
    save_figure,
    verdicts,
)
from .plotting_text import (  # noqa: F401
    cities_note, cities_scope, compact_count, errorbar_lines, horizon_note, label, learning_labels, n_text,
    seeds_note, seeds_per_curve, thin_tick_labels, ticks_at, title,
)


def fig1_setup(scenario, los_slot, horizon_slots=None, n_seeds=None):
    """Setup of the illustrative city: buildings, grid, user paths (start o, end s), UAV start,
    LoS cells at one slot; the title says how many seeds fly it and over which horizon."""
    horizon_slots = scenario.n_slots if horizon_slots is None else horizon_slots
    with plt.rc_context(STYLE):
        fig, ax = plt.subplots(figsize=figsize("fig1_setup"), layout=LAYOUT)
        draw_city(ax, scenario)
        centres, cell = scenario.grid.centres, scenario.grid.cell_m
        handles = []
        for k in range(scenario.n_users):
            colour = USER_COLOURS[k % len(USER_COLOURS)]
            for c in np.flatnonzero(scenario.los[los_slot, k]):
                ax.add_patch(Rectangle(centres[c] - cell / 2, cell, cell, facecolor=colour, alpha=0.35, linewidth=0,
                                       zorder=2))
            path = scenario.users_xy[:, k]
            handles += ax.plot(path[:, 0], path[:, 1], color=colour, linewidth=1.4, zorder=3, label=f"user {k + 1}")
            ax.plot(*path[0], "o", color=colour, markersize=5, zorder=4)
            ax.plot(*path[-1], "s", color=colour, markersize=5, zorder=4)
        ax.plot(*centres[scenario.start_cell], "*", color="black", markersize=10, zorder=5)
        marker = dict(linestyle="none", color="0.35", markersize=5)
        handles += [
            Line2D([], [], marker="o", label="user start", **marker),
            Line2D([], [], marker="s", label="user end", **marker),
            Line2D([], [], marker="*", linestyle="none", color="black", markersize=9, label="UAV start"),
            building_patch(label="building"),
            Rectangle((0, 0), 1, 1, facecolor=USER_COLOURS[0], alpha=0.35, linewidth=0,
                      label=f"cell in LoS of a user\nat slot {los_slot}\n(in the user's colour)"),
        ]
        ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.03, 1), borderaxespad=0)
        runs = f"flown by its runs: {n_text(n_seeds)}" if n_seeds is not None else ""
        fig.suptitle(title("fig1_setup", f"The illustrative city: buildings, users' paths over the horizon, cells "
                           f"in LoS at slot {los_slot}", runs, horizon_note(horizon_slots)))
    return fig


def _convergence(name, table, policies, heading):
    """Moving-average throughput vs slot with 95% CI bands, one curve per policy."""
    per_curve = seeds_per_curve(table, policies)
    with plt.rc_context(STYLE):
        fig, ax = plt.subplots(figsize=figsize(name), layout=LAYOUT)
        for policy in policies:
            d = table[table.policy == policy]
            if d.empty:
                continue
            ax.plot(d.slot, d.throughput_bps_hz_mean, color=colour(policy), linestyle=LINESTYLES.get(policy, "-"),
                    linewidth=1.2, label=label(policy, per_curve and per_curve[policy], short=True))
            ax.fill_between(d.slot, d.throughput_bps_hz_ci_low, d.throughput_bps_hz_ci_high, color=colour(policy),
                            alpha=0.2, linewidth=0)
        ax.set_xlabel("slot n")
        ax.set_ylabel("throughput, moving\naverage (bps/Hz)")
        fig.suptitle(heading)
        fig.legend(loc="outside lower center", ncols=2)
    return fig


def fig2_convergence(table, policies, horizon_slots=None):
    """Moving-average throughput vs slot on the illustrative city, mean and 95% CI over seeds."""
    drawn = table[table.policy.isin(policies)]
    return _convergence("fig2_convergence", table, policies, title(
        "fig2_convergence", "Moving-average throughput, illustrative city", seeds_note(drawn),
        horizon_note(horizon_slots)))


def fig2_ensemble(table, policies, horizon_slots=None):
    """Fig. 2 over a city ensemble: mean and 95% CI over cities, then seeds within them."""
    drawn = table[table.policy.isin(policies)]
    return _convergence("fig2_ensemble", table, policies, title(
        "fig2_ensemble", f"Moving-average throughput, {cities_scope(drawn)}", *cities_note(drawn),
        horizon_note(horizon_slots)))


def locations_drawn(locations, occupancy, occupancy_policy, representative_seed):
    """What fig3 draws, one table: the positions at the chosen slots (of the representative seed)
    and the occupancy share per cell (who = "occupancy", index = cell)."""
    occ = occupancy.rename(columns={"cell": "index"}).assign(policy=occupancy_policy, who="occupancy")
    return pd.concat([locations.assign(seed=representative_seed), occ], ignore_index=True)


def _draw_positions(ax, scenario, at):
    """One slot's panel of fig3: the city, each user as a numbered open circle and each learner's
    UAV in its marker; `at` holds that slot's rows of the locations table (positions in m)."""
    draw_city(ax, scenario, grid_lines=False, axis_labels=False)
    for _, u in at[at.who == "user"].iterrows():
        ax.plot(u.x_m, u.y_m, "o", markerfacecolor="white", markeredgecolor="black", markersize=5, zorder=4)
        ax.annotate(f"{int(u['index']) + 1}", (u.x_m, u.y_m), xytext=(3, 3), textcoords="offset points",
                    fontsize=7, zorder=6)
    for _, u in at[at.who == "uav"].iterrows():
        ax.plot(u.x_m, u.y_m, marker(u.policy), color=colour(u.policy), markersize=6,
                markeredgecolor="black", markeredgewidth=0.5, zorder=5)


def _draw_occupancy(fig, ax, scenario, occupancy, policy, n_seeds, from_slot):
    """fig3's occupancy panel: the share of seed-slots `policy`'s UAV spends in each cell (the
    occupancy table's ``share``, one value per grid cell), buildings outlined, with its colour bar."""
    half = scenario.grid.area_m / 2
    share = occupancy.share.to_numpy().reshape(scenario.grid.n, scenario.grid.n)
    im = ax.imshow(share, origin="lower", extent=(-half, half, -half, half), cmap="viridis")
    for xmin, ymin, xmax, ymax, _ in scenario.buildings:
        ax.add_patch(Rectangle((xmin, ymin), xmax - xmin, ymax - ymin, fill=False, edgecolor="white", linewidth=0.4))
    since = f", slots \u2265 {from_slot}" if from_slot is not None else ""
    ax.set_title(f"time share per cell, {SHORT_LABELS.get(policy, policy)}\n"
                 f"(all {n_text(n_seeds) if n_seeds is not None else 'seeds'}{since})", fontsize=7)
    ax.grid(False)
    fig.colorbar(im, ax=ax, label="share of seed-slots")


def _fig3_handles(policies):
    """fig3's legend: a user, each of `policies`' UAVs in its marker and colour, a building."""
    handles = [Line2D([], [], marker="o", linestyle="none", markerfacecolor="white", markeredgecolor="black",
                      markersize=5, label="user (its number)")]
    handles += [Line2D([], [], marker=marker(p), linestyle="none", color=colour(p), markeredgecolor="black",
                       markeredgewidth=0.5, markersize=6, label=f"UAV, {label(p, short=True)}") for p in policies]
    return handles + [building_patch(label="building")]


def fig3_locations(scenario, locations, occupancy, occupancy_policy, representative_seed=None, n_seeds=None,
                   horizon_slots=None, occupancy_from_slot=None):
    """UAV positions of each learner at chosen slots (one panel per slot, one seed) and the
    occupancy of one learner over all seeds."""
    slots = sorted(locations.slot.unique())
    ncols = min(len(slots) + 1, 5)  # one row of maps where they fit, so the figure takes little of a page
    nrows = -(-(len(slots) + 1) // ncols)
    last = nrows * ncols - 1  # the occupancy map: last cell, so its colour bar shifts no column
    used = set(range(len(slots))) | {last}
    legend_cell = len(slots) if len(slots) < last else None  # else the legend goes below
    width, height = figsize("fig3_locations")
    panel = width / ncols  # square maps: a row is about as tall as a panel is wide
    height = min(height, (panel + 0.3) * nrows + 0.35 + (0 if legend_cell is not None else 0.45))
    with plt.rc_context(STYLE):
        fig, axes = plt.subplots(nrows, ncols, figsize=(width, height), sharex=True, sharey=True, squeeze=False,
                                 layout="compressed")  # for equal-aspect panels
        flat = axes.ravel()
        for ax, n in zip(flat, slots):
            _draw_positions(ax, scenario, locations[locations.slot == n])
            ax.set_title(f"slot {n}")
        _draw_occupancy(fig, flat[last], scenario, occupancy, occupancy_policy, n_seeds, occupancy_from_slot)
        for i, ax in enumerate(flat):
            if i not in used:
                ax.axis("off")
                continue
            if i + ncols not in used:  # nothing drawn below: this panel carries the x axis
                ax.xaxis.set_tick_params(labelbottom=True)
                ax.set_xlabel("x (m)")
            if i % ncols == 0:
                ax.set_ylabel("y (m)")
        handles = _fig3_handles(locations[locations.who == "uav"].policy.unique())
        if legend_cell is not None:
            flat[legend_cell].legend(handles=handles, loc="center").set_in_layout(False)  # fits the cell
        else:
            fig.legend(handles=handles, loc="outside lower center", ncols=3)
        seed = f"seed {representative_seed}" if representative_seed is not None else "one seed"
        of = f" of {n_text(n_seeds)}" if n_seeds is not None else ""
        fig.suptitle(title("fig3_locations", "Illustrative city: the learners' UAVs and the users at selected slots",
                           f"{seed}{of}", horizon_note(horizon_slots)))
    return fig


def _duration(name, table, policies, heading):
    """Average throughput vs flight duration N with 95% CI whiskers, one line per policy; a tick
    at every duration flown (not at powers of ten), labelled where the labels do not collide."""
    with plt.rc_context(STYLE):
        fig, ax = plt.subplots(figsize=figsize(name), layout=LAYOUT)
        errorbar_lines(ax, table, "duration_slots", policies, short=True)
        ax.set_xscale("log")
        ticks_at(ax, table.duration_slots.unique(), compact_count)
        ax.set_xlabel("flight duration N (slots): the first N slots of each run")
        fig.suptitle(heading)
        fig.legend(loc="outside lower center", ncols=2)
        thin_tick_labels(fig, ax)
    return fig


def fig4_duration(table, policies, horizon_slots=None):
    """Average throughput vs flight duration N on the illustrative city, mean and 95% CI over seeds."""
    drawn = table[table.policy.isin(policies)]
    return _duration("fig4_duration", table, policies, title(
        "fig4_duration", "Average throughput vs duration N, illustrative city", seeds_note(drawn),
        horizon_note(horizon_slots)))


def fig4_ensemble(table, policies, horizon_slots=None):
    """Fig. 4 over a city ensemble: mean and 95% CI over cities, then seeds within them."""
    drawn = table[table.policy.isin(policies)]
    return _duration("fig4_ensemble", table, policies, title(
        "fig4_ensemble", f"Average throughput vs N, {cities_scope(drawn)}", *cities_note(drawn),
        horizon_note(horizon_slots)))


def fig5_learning(table, horizon_slots=None):
    """Average throughput of enhanced RL (prob.-LoS expert) per learning-parameter set: points
    with 95% CI whiskers, the paper's set highlighted (filled, with its CI as a band)."""
    t = table.reset_index(drop=True)
    paper = (t.learning_set == PAPER_LEARNING_SET).to_numpy()
    y = np.arange(len(t))
    with plt.rc_context(STYLE):
        fig, ax = plt.subplots(figsize=figsize("fig5_learning", 0.85), layout=LAYOUT)
        colour = COLOURS["enhanced_plos"]
        for row in t[paper].itertuples():
            ax.axvspan(row.throughput_bps_hz_ci_low, row.throughput_bps_hz_ci_high, color=colour, alpha=0.12,
                       linewidth=0)
        for mask, face, name in ((paper, colour, "paper's set"), (~paper, "white", "other sets")):
            d = t[mask]
            ax.errorbar(d.throughput_bps_hz_mean, y[mask],
                        xerr=[d.throughput_bps_hz_mean - d.throughput_bps_hz_ci_low,
                              d.throughput_bps_hz_ci_high - d.throughput_bps_hz_mean],
                        fmt="o", color=colour, markerfacecolor=face, markersize=5, capsize=2, linewidth=1.1,
                        label=name)
        ax.set_yticks(y, learning_labels(t, paper))
        for tick, is_paper in zip(ax.get_yticklabels(), paper):
            tick.set_fontweight("bold" if is_paper else "normal")
        ax.invert_yaxis()
        ax.set_xlabel("average throughput\n(bps/Hz)")
        fig.suptitle(title("fig5_learning", "Enhanced RL (prob.-LoS expert) per learning-parameter "
                           "set, illustrative city", seeds_note(t), horizon_note(horizon_slots)))
        fig.legend(loc="outside lower center", ncols=2)
    return fig


def fig6_regret(table, horizon_slots=None):
    """Average-throughput gap of each policy to the oracle and to the best static cell: bars from
    zero with 95% CI whiskers, one panel per reference, each listing only the policies measured
    against it (a reference has no gap to itself): the same order in both, the other reference last."""
    refs = list(table.reference.unique())
    order = [p for p in dict.fromkeys(table.policy) if p not in refs] + refs
    with plt.rc_context(STYLE):
        fig, axes = plt.subplots(1, len(refs), figsize=figsize("fig6_regret", 0.85), squeeze=False, layout=LAYOUT)
        for ax, ref in zip(axes[0], refs):
            d = table[table.reference == ref].set_index("policy").reindex(order).dropna(subset=["regret_bps_hz_mean"])
            y = np.arange(len(d))
            ax.barh(y, d.regret_bps_hz_mean, height=0.7, color=[colour(p) for p in d.index],
                    xerr=[d.regret_bps_hz_mean - d.regret_bps_hz_ci_low, d.regret_bps_hz_ci_high - d.regret_bps_hz_mean],
                    capsize=2, error_kw={"linewidth": 0.8})
            ax.axvline(0, color="k", linewidth=0.6)
            ax.set_yticks(y, [SHORT_LABELS.get(p, p) for p in d.index])
            ax.set_ylim(len(d) - 0.5, -0.5)  # first policy on top
            ax.set_xlabel("regret (bps/Hz)")
            ax.set_title(f"vs {SHORT_LABELS.get(ref, ref)}")
        fig.suptitle(title("fig6_regret", "Regret against two references, illustrative city",
                           seeds_note(table), horizon_note(horizon_slots)))
    return fig


