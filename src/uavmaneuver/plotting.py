"""Figures: one consistent, colour-blind-safe style; plots only what the aggregate tables hold.

Every figure is drawn at the size it prints at in the report (plotting_style.FIGURE_BOX) and
states its number of seeds n and its horizon. Points with CI whiskers where differences are
small; bars only for quantities measured from zero (regret).
"""

import textwrap

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from matplotlib.lines import Line2D
from matplotlib.patches import Rectangle

from .names import PAPER_LEARNING_SET, STUDIES
from .plotting_style import (  # noqa: F401  (re-exported: notebooks use plotting.<name>)
    COLOURS, LABELS, LAYOUT, LINESTYLES, SHORT_LABELS, STYLE, UAV_MARKERS, USER_COLOURS, building_patch, colour,
    draw_city, ensemble_title, figsize, label, learning_labels, n_text, run_note, save_figure, seeds_per_curve,
    seeds_title,
)


def fig1_setup(scenario, los_slot, horizon_slots=None, n_seeds=None):
    """Setup: buildings, grid, user paths (start o, end s), UAV start, LoS cells at one slot."""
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
        fig.legend(handles=handles, loc="outside right upper")
        ax.set_title(f"City and user paths of every run\n({run_note(n_seeds, horizon_slots)})")
    return fig


def _convergence(name, table, policies, title):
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
        ax.set_ylabel("throughput, moving avg. (bps/Hz)")
        ax.set_title(title)
        fig.legend(loc="outside lower center", ncols=2)
    return fig


def fig2_convergence(table, policies, horizon_slots=None):
    """Moving-average throughput vs slot on the illustrative city, mean and 95% CI over seeds."""
    return _convergence("fig2_convergence", table, policies, seeds_title(table[table.policy.isin(policies)],
                                                                          horizon_slots))


def fig2_ensemble(table, policies, horizon_slots=None):
    """Fig. 2 over a city ensemble: mean and 95% CI over cities, then seeds within them."""
    return _convergence("fig2_ensemble", table, policies, ensemble_title(table[table.policy.isin(policies)],
                                                                          horizon_slots))


def locations_drawn(locations, occupancy, occupancy_policy, representative_seed):
    """What fig3 draws, one table: the positions at the chosen slots (of the representative seed)
    and the occupancy share per cell (who = "occupancy", index = cell)."""
    occ = occupancy.rename(columns={"cell": "index"}).assign(policy=occupancy_policy, who="occupancy")
    return pd.concat([locations.assign(seed=representative_seed), occ], ignore_index=True)


def fig3_locations(scenario, locations, occupancy, occupancy_policy, representative_seed=None, n_seeds=None,
                   horizon_slots=None, occupancy_from_slot=None):
    """UAV positions of each learner at chosen slots (one panel per slot, one seed) and the
    occupancy of one learner over all seeds."""
    slots = sorted(locations.slot.unique())
    ncols = 3
    nrows = -(-(len(slots) + 1) // ncols)
    last = nrows * ncols - 1  # the occupancy map: last cell, so its colour bar shifts no column
    used = set(range(len(slots))) | {last}
    legend_cell = len(slots) if len(slots) < last else None  # else the legend goes below
    width, height = figsize("fig3_locations")
    height = min(height, 2.3 * nrows + 0.35 + (0 if legend_cell is not None else 0.45))
    with plt.rc_context(STYLE):
        fig, axes = plt.subplots(nrows, ncols, figsize=(width, height), sharex=True, sharey=True, squeeze=False,
                                 layout="compressed")  # for equal-aspect panels
        flat = axes.ravel()
        for ax, n in zip(flat, slots):
            draw_city(ax, scenario, grid_lines=False, axis_labels=False)
            d = locations[locations.slot == n]
            for _, u in d[d.who == "user"].iterrows():
                ax.plot(u.x_m, u.y_m, "o", markerfacecolor="white", markeredgecolor="black", markersize=5, zorder=4)
                ax.annotate(f"{int(u['index']) + 1}", (u.x_m, u.y_m), xytext=(3, 3), textcoords="offset points",
                            fontsize=7, zorder=6)
            for _, u in d[d.who == "uav"].iterrows():
                ax.plot(u.x_m, u.y_m, UAV_MARKERS.get(u.policy, "X"), color=COLOURS.get(u.policy, "k"), markersize=6,
                        markeredgecolor="black", markeredgewidth=0.5, zorder=5)
            ax.set_title(f"slot {n}")
        ax = flat[last]
        half = scenario.grid.area_m / 2
        share = occupancy.share.to_numpy().reshape(scenario.grid.n, scenario.grid.n)
        im = ax.imshow(share, origin="lower", extent=(-half, half, -half, half), cmap="viridis")
        for xmin, ymin, xmax, ymax, _ in scenario.buildings:
            ax.add_patch(Rectangle((xmin, ymin), xmax - xmin, ymax - ymin, fill=False, edgecolor="white", linewidth=0.4))
        since = f", slots \u2265 {occupancy_from_slot}" if occupancy_from_slot is not None else ""
        ax.set_title(f"time share per cell, {SHORT_LABELS.get(occupancy_policy, occupancy_policy)}\n"
                     f"(all {n_text(n_seeds) if n_seeds is not None else 'seeds'}{since})", fontsize=7)
        ax.grid(False)
        fig.colorbar(im, ax=ax, label="share of seed-slots")
        for i, ax in enumerate(flat):
            if i not in used:
                ax.axis("off")
                continue
            if i + ncols not in used:  # nothing drawn below: this panel carries the x axis
                ax.xaxis.set_tick_params(labelbottom=True)
                ax.set_xlabel("x (m)")
            if i % ncols == 0:
                ax.set_ylabel("y (m)")
        handles = [Line2D([], [], marker="o", linestyle="none", markerfacecolor="white", markeredgecolor="black",
                          markersize=5, label="user (its number)")]
        handles += [Line2D([], [], marker=UAV_MARKERS[p], linestyle="none", color=colour(p), markeredgecolor="black",
                           markeredgewidth=0.5, markersize=6, label=f"UAV, {label(p, short=True)}")
                    for p in locations[locations.who == "uav"].policy.unique()]
        handles.append(building_patch(label="building"))
        if legend_cell is not None:
            flat[legend_cell].legend(handles=handles, loc="center").set_in_layout(False)  # fits the cell
        else:
            fig.legend(handles=handles, loc="outside lower center", ncols=3)
        seed = f"seed {representative_seed}" if representative_seed is not None else "one seed"
        of = f" of {n_text(n_seeds)}" if n_seeds is not None else ""
        horizon = f", horizon {horizon_slots} slots" if horizon_slots is not None else ""
        fig.suptitle(f"The learners' UAVs and the users at selected slots: {seed}{of}{horizon}")
    return fig


def _errorbar_lines(ax, table, x, policies, short=False):
    """One line with 95% CI whiskers per policy, mean throughput against column `x`."""
    per_curve = seeds_per_curve(table, policies)
    for policy in policies:
        d = table[table.policy == policy].sort_values(x)
        if d.empty:
            continue
        mean = d.throughput_bps_hz_mean
        yerr = [mean - d.throughput_bps_hz_ci_low, d.throughput_bps_hz_ci_high - mean]
        ax.errorbar(d[x], d.throughput_bps_hz_mean, yerr=yerr, color=colour(policy), marker="o",
                    markersize=3, capsize=2, linewidth=1.1, linestyle=LINESTYLES.get(policy, "-"),
                    label=label(policy, per_curve and per_curve[policy], short=short))
    ax.set_ylabel("average throughput (bps/Hz)")


def _duration(name, table, policies, title):
    """Average throughput vs flight duration N with 95% CI whiskers, one line per policy."""
    with plt.rc_context(STYLE):
        fig, ax = plt.subplots(figsize=figsize(name), layout=LAYOUT)
        _errorbar_lines(ax, table, "duration_slots", policies, short=True)
        ax.set_xscale("log")
        durations = sorted(table.duration_slots.unique())
        ax.set_xticks(durations, [f"{n:g}" for n in durations])  # the durations flown, not powers of ten
        ax.minorticks_off()
        ax.set_xlabel("flight duration N (slots): the first N slots of each run")
        ax.set_title(title)
        fig.legend(loc="outside lower center", ncols=2)
    return fig


def fig4_duration(table, policies, horizon_slots=None):
    """Average throughput vs flight duration N on the illustrative city, mean and 95% CI over seeds."""
    return _duration("fig4_duration", table, policies, seeds_title(table[table.policy.isin(policies)],
                                                                     horizon_slots))


def fig4_ensemble(table, policies, horizon_slots=None):
    """Fig. 4 over a city ensemble: mean and 95% CI over cities, then seeds within them."""
    return _duration("fig4_ensemble", table, policies, ensemble_title(table[table.policy.isin(policies)],
                                                                       horizon_slots))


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
        fig.suptitle(f"Enhanced RL, prob.-LoS expert\n{run_note(t.n_seeds, horizon_slots)}")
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
        fig.suptitle(run_note(table.n_seeds, horizon_slots))
    return fig


def _study(name, table, xlabel, horizon_slots, xscale="linear", unit="seeds"):
    """Average throughput vs a study parameter, one line per policy."""
    with plt.rc_context(STYLE):
        fig, ax = plt.subplots(figsize=figsize(name), layout=LAYOUT)
        _errorbar_lines(ax, table, "value", table.policy.unique(), short=True)
        ax.set_xscale(xscale)
        ax.set_xlabel(xlabel)
        fig.suptitle(f"Mean and 95% CI\n{run_note(table.n_seeds, horizon_slots, unit)}")
        fig.legend(loc="outside lower center", ncols=2)
    return fig


def study_speed(table, horizon_slots=None):
    return _study("study_speed", table, STUDIES["speed"], horizon_slots)


def study_users(table, horizon_slots=None):
    return _study("study_users", table, STUDIES["users"], horizon_slots)


def study_density(table, horizon_slots=None, layouts=1):
    """With several layouts per density a point pools them, and n counts (seed, layout) runs."""
    unit = "seeds" if layouts == 1 else f"runs ({layouts} layouts \u00d7 seeds)"
    return _study("study_density", table, STUDIES["density"], horizon_slots, unit=unit)


def mismatch_cells(table, paper_C=None, paper_D=None):
    """What the mismatch heat map draws: each (C, D) cell's mean, CI and CI half-width, and
    whether it is the paper's expert."""
    half = (table.throughput_bps_hz_ci_high - table.throughput_bps_hz_ci_low) / 2
    paper = np.isclose(table.C, np.nan if paper_C is None else paper_C) & np.isclose(
        table.D, np.nan if paper_D is None else paper_D)
    return table.assign(throughput_bps_hz_ci_half=half, paper=paper)


def study_mismatch(table, horizon_slots=None, paper_C=None, paper_D=None):
    """Enhanced RL throughput over the expert's (C, D) grid: each cell annotated mean ± CI
    half-width; the colour scale spans the lowest to the highest CI bound, so that colour
    differences are never larger than the uncertainty; the paper's (C, D) outlined."""
    cells = mismatch_cells(table, paper_C, paper_D)
    mean = cells.pivot(index="D", columns="C", values="throughput_bps_hz_mean").sort_index()
    half = cells.pivot(index="D", columns="C", values="throughput_bps_hz_ci_half").loc[mean.index, mean.columns]
    norm = plt.Normalize(cells.throughput_bps_hz_ci_low.min(), cells.throughput_bps_hz_ci_high.max())
    cmap = plt.get_cmap("viridis")
    with plt.rc_context(STYLE):
        fig, ax = plt.subplots(figsize=figsize("study_mismatch", 0.9), layout=LAYOUT)
        im = ax.imshow(mean.to_numpy(), origin="lower", aspect="auto", cmap=cmap, norm=norm)
        ax.set_xticks(range(mean.shape[1]), [f"{c:g}" for c in mean.columns])
        ax.set_yticks(range(mean.shape[0]), [f"{d:g}" for d in mean.index])
        for i in range(mean.shape[0]):
            for j in range(mean.shape[1]):
                r, g, b, _ = cmap(norm(mean.iat[i, j]))
                ink = "black" if 0.299 * r + 0.587 * g + 0.114 * b > 0.5 else "white"
                ax.text(j, i, f"{mean.iat[i, j]:.2f}\n\u00b1{half.iat[i, j]:.2f}", ha="center", va="center",
                        fontsize=7, color=ink)
        marked = ""
        if None not in (paper_C, paper_D):
            marked = f"\nthe paper's C = {paper_C:g}, D = {paper_D:g} is not on this grid"
        for row in cells[cells.paper].itertuples():
            j, i = list(mean.columns).index(row.C), list(mean.index).index(row.D)
            ax.add_patch(Rectangle((j - 0.46, i - 0.46), 0.92, 0.92, fill=False, edgecolor="#D55E00", linewidth=2.2))
            marked = f"\noutlined: the paper's C = {row.C:g}, D = {row.D:g}"
        ax.set_xlabel("expert C")
        ax.set_ylabel("expert D")
        ax.grid(False)
        fig.colorbar(im, ax=ax, label="avg. throughput (bps/Hz)")
        fig.suptitle(f"Enhanced RL: mean \u00b1 95% CI half-width\n{run_note(cells.n_seeds, horizon_slots)}{marked}")
    return fig


# --- the city ensemble -------------------------------------------------------------------------


def regime_map_cells(table):
    """What the regime map draws, one row per (claim, level): the level's cities ``n_cities`` and
    seeds per city, the cities holding ``k_cities`` and their share, and the level's verdict.
    Claim ids are labels ("5a" follows "5"), kept in the table's order."""
    t = table.assign(claim_id=table.claim_id.astype(str))
    k = np.rint(t.share_of_cities_holding * t.n_cities).astype(int)
    cells = t.assign(k_cities=k, holds=t.holds.astype(str) == "True")
    return cells[["claim_id", "claim", "built_share", "n_cities", "n_seeds", "k_cities", "share_of_cities_holding",
                  "holds"]]


def regime_map(table, horizon_slots=None, wrap=50):
    """Where each of the paper's claims holds: a claims x built-up-share grid coloured by the
    share of the level's cities on which the claim holds, each cell reading k/n, each level's
    cities x seeds under its share, and outlined where the claim holds over the level's cities
    (the pooled verdict the claims table gives). Row labels: the claim id and its text in at
    most two lines of `wrap` characters (the claims table has the rest)."""
    cells = regime_map_cells(table)
    claims = list(dict.fromkeys(cells.claim_id))
    shares = sorted(cells.built_share.unique())
    grid = cells.set_index(["claim_id", "built_share"])
    text = dict(zip(cells.claim_id, cells.claim))
    cmap, norm = plt.get_cmap("cividis"), plt.Normalize(0, 1)
    with plt.rc_context(STYLE):
        fig, ax = plt.subplots(figsize=figsize("regime_map", min(1.0, 0.25 + 0.06 * len(claims))), layout=LAYOUT)
        share = np.array([[grid.share_of_cities_holding.get((c, a), np.nan) for a in shares] for c in claims])
        im = ax.imshow(share, cmap=cmap, norm=norm, aspect="auto")
        for i, c in enumerate(claims):
            for j, a in enumerate(shares):
                if (c, a) not in grid.index:
                    continue
                cell = grid.loc[(c, a)]
                r, g, b, _ = cmap(norm(cell.share_of_cities_holding))
                ink = "black" if 0.299 * r + 0.587 * g + 0.114 * b > 0.5 else "white"
                ax.text(j, i, f"{cell.k_cities}/{cell.n_cities}", ha="center", va="center", fontsize=7.5, color=ink)
                if cell.holds:
                    ax.add_patch(Rectangle((j - 0.45, i - 0.45), 0.9, 0.9, fill=False, edgecolor="#D55E00",
                                           linewidth=2))
        levels = cells.drop_duplicates("built_share").set_index("built_share")
        ax.set_xticks(range(len(shares)), [f"{a:g}\n{levels.n_cities[a]} \u00d7 {levels.n_seeds[a]}" for a in shares])
        ax.set_yticks(range(len(claims)), ["\n".join(textwrap.wrap(f"{c}: {text[c]}", wrap, max_lines=2, placeholder=" \u2026"))
                                           for c in claims])
        ax.tick_params(length=0)
        ax.grid(False)
        for spine in ax.spines.values():
            spine.set_visible(False)
        ax.set_xlabel("built-up share \u03b1; under it, cities \u00d7 seeds per city")
        fig.colorbar(im, ax=ax, label="share of the level's cities\non which the claim holds", shrink=0.8, aspect=30)
        horizon = f", horizon {int(horizon_slots)} slots" if horizon_slots is not None else ""
        ax.set_title(f"k/n: the claim holds on k of the level's n cities{horizon}\n"
                     "outlined: it holds over the level's cities (the claims table's verdict)", loc="left")
    return fig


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


def specification_curve(table, choices, n_cities=None, n_seeds=None, horizon_slots=None):
    """The multiverse's specification curve: for each claim of `table`
    (:func:`~uavmaneuver.multiverse.curve_table`), the joint specifications' effects sorted with
    their CIs, coloured by verdict, over an indicator panel (one row per reading of every choice,
    a mark where a specification used it). Drawn for a full report page (four claims per row);
    the legend's title says on how many cities and seeds each specification ran."""
    from .multiverse import PAPER_CLAIMS, same_reading

    holds_colour, fails_colour = "#009E73", "#D55E00"
    claims = [c for c in PAPER_CLAIMS if c in set(table["claim_id"])]
    readings = [(path, value) for path, values in choices.readings.items() for value in values]
    ncols, nrows = min(len(claims), 4), int(np.ceil(len(claims) / 4))
    with plt.rc_context(STYLE):
        fig = plt.figure(figsize=figsize("multiverse"), layout="constrained")
        grid = fig.add_gridspec(2 * nrows, ncols, height_ratios=[1, 0.12 * len(readings)] * nrows)
        for i, claim in enumerate(claims):
            rows = table[table["claim_id"] == claim].sort_values("rank")
            top = fig.add_subplot(grid[2 * (i // 4), i % 4])
            low = fig.add_subplot(grid[2 * (i // 4) + 1, i % 4], sharex=top)
            x = rows["rank"].to_numpy()
            colours = [holds_colour if h else fails_colour for h in rows["holds"].astype(bool)]
            top.vlines(x, rows["ci_low"], rows["ci_high"], colors=colours, linewidth=0.6)
            top.scatter(x, rows["value"], c=colours, s=3, zorder=3)
            top.set_title(f"claim {claim}")
            top.tick_params(labelbottom=False)
            for j, (path, value) in enumerate(readings):
                used = [same_reading(v, value) for v in rows[path]]
                low.scatter(x[used], np.full(int(np.sum(used)), j), marker="s", s=2.5, color="0.2", linewidths=0)
            low.set_yticks(range(len(readings)))
            low.set_yticklabels([_reading_label(p, v) if i % 4 == 0 else "" for p, v in readings], fontsize=7)
            low.set_ylim(len(readings) - 0.5, -0.5)
            low.xaxis.get_major_locator().set_params(integer=True)
        fig.supxlabel("joint specifications, ranked by the claim's effect", fontsize=8)
        n = f"n = {n_cities} cities \u00d7 {n_seeds} seeds each" if n_cities is not None else ""
        note = ", ".join(s for s in (n, run_note(None, horizon_slots)) if s)
        fig.legend(handles=[plt.Line2D([], [], color=holds_colour, marker="o", ls="", label="holds"),
                            plt.Line2D([], [], color=fails_colour, marker="o", ls="", label="fails")],
                   loc="outside upper center", ncols=2, frameon=False,
                   title=f"{table['spec_id'].nunique()} joint specifications ({note})" if note else None)
    return fig


def fig7_fairness(table, policies, horizon_slots=None):
    """What each design gives its worst user: the worst user's average rate against the average sum
    rate (one point per design, 95% nested CIs over cities and seeds as whiskers), and Jain's index
    of the users' average rates; the legend sits below both panels, clear of the points."""
    def metric(name):
        return table[(table.metric == name) & (table.user == -1)].set_index("policy").reindex(policies)

    total, worst, jain = metric("sum_rate"), metric("worst_user_rate"), metric("jain_index")
    with plt.rc_context(STYLE):
        fig, (left, right) = plt.subplots(1, 2, figsize=figsize("fig7_fairness"), layout=LAYOUT,
                                          gridspec_kw={"width_ratios": [1.4, 1]})
        for p in policies:
            left.errorbar(total.value[p], worst.value[p], marker="o", markersize=4, capsize=2, linewidth=0.8,
                          xerr=[[total.value[p] - total.ci_low[p]], [total.ci_high[p] - total.value[p]]],
                          yerr=[[worst.value[p] - worst.ci_low[p]], [worst.ci_high[p] - worst.value[p]]],
                          color=colour(p), label=SHORT_LABELS.get(p, p))
        left.set_xlabel("average sum rate (bps/Hz)")
        left.set_ylabel("worst user's average rate (bps/Hz)")
        y = np.arange(len(policies))
        right.errorbar(jain.value, y, xerr=[jain.value - jain.ci_low, jain.ci_high - jain.value], fmt="none",
                       ecolor="k", capsize=2, linewidth=0.8)
        right.scatter(jain.value, y, c=[colour(p) for p in policies], s=16, zorder=3)
        right.set_yticks(y, [SHORT_LABELS.get(p, p) for p in policies])
        right.invert_yaxis()
        right.set_xlabel("Jain's index of the users' averages")
        fig.legend(*left.get_legend_handles_labels(), loc="outside lower center", ncols=4)
        fig.suptitle(ensemble_title(table, horizon_slots))
    return fig
