"""Figures: one consistent, colour-blind-safe style; plots only what the aggregate tables hold."""

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.patches import Rectangle  # noqa: E402

from .artifacts import atomic_path  # noqa: E402
from .names import STUDIES  # noqa: E402

# Okabe-Ito palette: distinguishable under the common colour-vision deficiencies.
COLOURS = {
    "rl": "#0072B2",
    "enhanced_plos": "#009E73",
    "enhanced_los": "#E69F00",
    "heuristic": "#D55E00",
    "oracle": "#000000",
    "static_best": "#CC79A7",
    "random": "#999999",
}
LABELS = {
    "rl": "RL (zero Q-table)",
    "enhanced_plos": "Enhanced RL, prob.-LoS expert",
    "enhanced_los": "Enhanced RL, LoS expert",
    "heuristic": "Heuristic (prob.-LoS)",
    "oracle": "Oracle (clairvoyant DP)",
    "static_best": "Best static cell",
    "random": "Random walk",
}
USER_COLOURS = ["#56B4E9", "#E69F00", "#009E73", "#CC79A7", "#D55E00", "#0072B2"]
LINESTYLES = {"oracle": "--", "static_best": ":", "heuristic": "-.", "random": ":"}

STYLE = {
    "figure.dpi": 100,
    "savefig.dpi": 150,
    "font.size": 9,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "axes.spines.top": False,
    "axes.spines.right": False,
    "legend.fontsize": 7.5,
    "legend.frameon": False,
}


def save_figure(fig, pdf_path, png_path):
    """Write PDF and PNG atomically without timestamps, so identical inputs give identical bytes."""
    with atomic_path(pdf_path) as tmp:
        fig.savefig(tmp, format="pdf", metadata={"CreationDate": None, "ModDate": None}, bbox_inches="tight")
    with atomic_path(png_path) as tmp:
        fig.savefig(tmp, format="png", metadata={"Software": None}, bbox_inches="tight")
    plt.close(fig)


def _label(policy, n=None):
    text = LABELS.get(policy, policy)
    return f"{text} (n={n})" if n is not None else text


def draw_city(ax, scenario, grid_lines=True):
    """Buildings (shaded by height), optional cell grid, square area."""
    half = scenario.grid.area_m / 2
    heights = scenario.buildings[:, 4] if len(scenario.buildings) else np.array([1.0])
    norm = plt.Normalize(0, max(heights.max(), 1.0))
    for xmin, ymin, xmax, ymax, h in scenario.buildings:
        ax.add_patch(Rectangle((xmin, ymin), xmax - xmin, ymax - ymin, facecolor=plt.cm.Blues(0.3 + 0.4 * norm(h)),
                               edgecolor="#08306B", linewidth=0.5, zorder=1))
    if grid_lines:
        ticks = np.linspace(-half, half, scenario.grid.n + 1)
        ax.vlines(ticks, -half, half, colors="0.85", linewidth=0.3, zorder=0)
        ax.hlines(ticks, -half, half, colors="0.85", linewidth=0.3, zorder=0)
    ax.set_xlim(-half, half)
    ax.set_ylim(-half, half)
    ax.set_aspect("equal")
    ax.grid(False)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")


def fig1_setup(scenario, los_slot):
    """Setup: buildings, grid, user trajectories (start o, end s), UAV start, LoS cells at one slot."""
    with plt.rc_context(STYLE):
        fig, ax = plt.subplots(figsize=(4.6, 4.2))
        draw_city(ax, scenario)
        centres, cell = scenario.grid.centres, scenario.grid.cell_m
        for k in range(scenario.n_users):
            colour = USER_COLOURS[k % len(USER_COLOURS)]
            for c in np.flatnonzero(scenario.los[los_slot, k]):
                ax.add_patch(Rectangle(centres[c] - cell / 2, cell, cell, facecolor=colour, alpha=0.35, linewidth=0, zorder=2))
            path = scenario.users_xy[:, k]
            ax.plot(path[:, 0], path[:, 1], color=colour, linewidth=1.4, zorder=3, label=f"user {k + 1}")
            ax.plot(*path[0], "o", color=colour, markersize=5, zorder=4)
            ax.plot(*path[-1], "s", color=colour, markersize=5, zorder=4)
        ax.plot(*centres[scenario.start_cell], "*", color="black", markersize=11, zorder=5, label="UAV start")
        ax.set_title(f"Setup (shaded: cells in LoS of each user at slot {los_slot})", fontsize=8)
        ax.legend(loc="upper left", bbox_to_anchor=(1.0, 1.0))
    return fig


def fig2_convergence(table, policies):
    """Moving-average throughput vs slot with 95% CI bands."""
    with plt.rc_context(STYLE):
        fig, ax = plt.subplots(figsize=(6.0, 3.6))
        for policy in policies:
            d = table[table.policy == policy]
            if d.empty:
                continue
            ax.plot(d.slot, d.throughput_bps_hz_mean, color=COLOURS[policy], linestyle=LINESTYLES.get(policy, "-"),
                    linewidth=1.2, label=_label(policy, int(d.n_seeds.iloc[0])))
            ax.fill_between(d.slot, d.throughput_bps_hz_ci_low, d.throughput_bps_hz_ci_high, color=COLOURS[policy],
                            alpha=0.2, linewidth=0)
        ax.set_xlabel("slot n")
        ax.set_ylabel("throughput, moving average (bps/Hz)")
        ax.legend(loc="lower right")
    return fig


def fig3_locations(scenario, locations, occupancy, occupancy_policy):
    """UAV positions of each learner at chosen slots (one panel per slot) and the UAV's occupancy."""
    slots = sorted(locations.slot.unique())
    with plt.rc_context(STYLE):
        fig, axes = plt.subplots(1, len(slots) + 1, figsize=(2.5 * (len(slots) + 1), 2.9))
        markers = {"rl": "^", "enhanced_plos": "D", "enhanced_los": "v"}
        for ax, n in zip(axes, slots):
            draw_city(ax, scenario, grid_lines=False)
            d = locations[locations.slot == n]
            for _, u in d[d.who == "user"].iterrows():
                ax.plot(u.x_m, u.y_m, "o", color=USER_COLOURS[int(u["index"]) % 6], markersize=5, zorder=4)
            for _, u in d[d.who == "uav"].iterrows():
                ax.plot(u.x_m, u.y_m, markers.get(u.policy, "x"), color=COLOURS.get(u.policy, "k"), markersize=6,
                        markeredgecolor="white", markeredgewidth=0.5, zorder=5, label=_label(u.policy))
            ax.set_title(f"slot {n}", fontsize=8)
        axes[0].legend(loc="upper left", bbox_to_anchor=(0, -0.25), ncol=1)
        ax = axes[-1]
        n_side = scenario.grid.n
        half = scenario.grid.area_m / 2
        share = occupancy.share.to_numpy().reshape(n_side, n_side)
        im = ax.imshow(share, origin="lower", extent=(-half, half, -half, half), cmap="viridis")
        for xmin, ymin, xmax, ymax, _ in scenario.buildings:
            ax.add_patch(Rectangle((xmin, ymin), xmax - xmin, ymax - ymin, fill=False, edgecolor="white", linewidth=0.4))
        ax.set_title(f"occupancy, {LABELS[occupancy_policy]}", fontsize=7)
        ax.grid(False)
        fig.colorbar(im, ax=ax, fraction=0.046, label="share of seed-slots")
        fig.tight_layout()
    return fig


def _errorbar_lines(ax, table, x, policies):
    """One line with 95% CI whiskers per policy, mean throughput against column `x`."""
    for policy in policies:
        d = table[table.policy == policy].sort_values(x)
        if d.empty:
            continue
        yerr = [d.throughput_bps_hz_mean - d.throughput_bps_hz_ci_low, d.throughput_bps_hz_ci_high - d.throughput_bps_hz_mean]
        ax.errorbar(d[x], d.throughput_bps_hz_mean, yerr=yerr, color=COLOURS.get(policy, "k"), marker="o",
                    markersize=3, capsize=2, linewidth=1.1, linestyle=LINESTYLES.get(policy, "-"),
                    label=_label(policy, int(d.n_seeds.iloc[0])))
    ax.set_ylabel("average throughput (bps/Hz)")


def fig4_duration(table, policies):
    """Average throughput vs flight duration N with 95% CI."""
    with plt.rc_context(STYLE):
        fig, ax = plt.subplots(figsize=(5.5, 3.6))
        _errorbar_lines(ax, table, "duration_slots", policies)
        ax.set_xscale("log")
        ax.set_xlabel("flight duration N (slots)")
        ax.legend(loc="lower right")
    return fig


def _bars(ax, labels, mean, low, high, colours):
    x = np.arange(len(labels))
    ax.bar(x, mean, color=colours, yerr=[mean - low, high - mean], capsize=3, width=0.7)
    ax.set_xticks(x, labels, rotation=30, ha="right")


def fig5_learning(table):
    """Average throughput of enhanced RL (prob.-LoS expert) per learning-parameter set."""
    with plt.rc_context(STYLE):
        fig, ax = plt.subplots(figsize=(5.5, 3.4))
        labels = [f"α={a:g}, γ={g:g}, ε={e:g}" for a, g, e in zip(table.alpha, table.gamma, table.epsilon)]
        colours = [COLOURS["enhanced_plos"] if s == "paper" else "#A6D9C7" for s in table.learning_set]
        _bars(ax, labels, table.throughput_bps_hz_mean.to_numpy(), table.throughput_bps_hz_ci_low.to_numpy(),
              table.throughput_bps_hz_ci_high.to_numpy(), colours)
        lo = (table.throughput_bps_hz_ci_low.min())
        hi = (table.throughput_bps_hz_ci_high.max())
        ax.set_ylim(lo - 0.15 * (hi - lo) - 0.05, hi + 0.1 * (hi - lo) + 0.05)
        ax.set_ylabel("average throughput (bps/Hz)")
        ax.set_title(f"Enhanced RL, prob.-LoS expert (n={int(table.n_seeds.iloc[0])} seeds; dark: paper's set)", fontsize=8)
    return fig


def fig6_regret(table):
    """Average-throughput gap of each policy to the oracle and to the best static cell."""
    refs = list(table.reference.unique())
    with plt.rc_context(STYLE):
        fig, axes = plt.subplots(1, len(refs), figsize=(4.0 * len(refs), 3.4), squeeze=False)
        for ax, ref in zip(axes[0], refs):
            d = table[table.reference == ref]
            _bars(ax, [LABELS.get(p, p) for p in d.policy], d.regret_bps_hz_mean.to_numpy(),
                  d.regret_bps_hz_ci_low.to_numpy(), d.regret_bps_hz_ci_high.to_numpy(),
                  [COLOURS.get(p, "k") for p in d.policy])
            ax.axhline(0, color="k", linewidth=0.6)
            ax.set_ylabel("regret (bps/Hz)")
            ax.set_title(f"against {LABELS[ref]} (n={int(d.n_seeds.iloc[0])} seeds)", fontsize=8)
        fig.tight_layout()
    return fig


def _study(table, xlabel, xscale="linear"):
    """Average throughput vs a study parameter, one line per policy."""
    with plt.rc_context(STYLE):
        fig, ax = plt.subplots(figsize=(5.0, 3.4))
        _errorbar_lines(ax, table, "value", table.policy.unique())
        ax.set_xscale(xscale)
        ax.set_xlabel(xlabel)
        ax.legend(loc="best")
    return fig


def study_speed(table):
    return _study(table, STUDIES["speed"])


def study_users(table):
    return _study(table, STUDIES["users"])


def study_density(table):
    return _study(table, STUDIES["density"])


def study_mismatch(table):
    """Enhanced RL throughput over the expert's (C, D) grid, with the paper's values marked."""
    grid = table.pivot(index="D", columns="C", values="throughput_bps_hz_mean").sort_index()
    with plt.rc_context(STYLE):
        fig, ax = plt.subplots(figsize=(4.6, 3.4))
        im = ax.imshow(grid.to_numpy(), origin="lower", aspect="auto", cmap="viridis")
        ax.set_xticks(range(grid.shape[1]), [f"{c:g}" for c in grid.columns])
        ax.set_yticks(range(grid.shape[0]), [f"{d:g}" for d in grid.index])
        for i in range(grid.shape[0]):
            for j in range(grid.shape[1]):
                ax.text(j, i, f"{grid.iat[i, j]:.2f}", ha="center", va="center", fontsize=7, color="white")
        ax.set_xlabel("expert C")
        ax.set_ylabel("expert D")
        ax.grid(False)
        fig.colorbar(im, ax=ax, label="average throughput (bps/Hz)")
        ax.set_title(f"Enhanced RL under expert mismatch (n={int(table.n_seeds.iloc[0])} seeds)", fontsize=8)
    return fig


# --- the city ensemble -------------------------------------------------------------------------


def regime_map(table, cities):
    """Where each of the paper's claims holds: the share of cities holding it (Wilson 95% CI)
    against the built-up share, and the heuristic claim's per-city effect against how often the
    heuristic's target sees no user in LoS."""
    claims = sorted(table.claim_id.unique())
    with plt.rc_context(STYLE):
        fig, axes = plt.subplots(1, 3, figsize=(7.2, 2.8), gridspec_kw={"width_ratios": [1, 1, 1]})
        markers = "osD^vP*X"
        for ax, group in zip(axes[:2], (claims[:4], claims[4:])):
            for cid, marker in zip(group, markers):
                d = table[table.claim_id == cid].sort_values("built_share")
                err = [d.share_of_cities_holding - d.share_ci_low, d.share_ci_high - d.share_of_cities_holding]
                ax.errorbar(d.built_share, d.share_of_cities_holding, yerr=err, marker=marker, capsize=2,
                            linewidth=1, markersize=4, label=f"claim {cid}")
            ax.set_ylim(-0.05, 1.05)
            ax.set_xlabel("built-up share alpha")
            ax.legend(loc="best", fontsize=7)
        axes[0].set_ylabel("share of cities holding")
        n_cities, n_seeds = int(table.n_cities.min()), int(table.n_seeds.min())
        axes[0].set_title(f">= {n_cities} cities x {n_seeds} seeds per level", fontsize=8)
        five = cities[cities.claim_id == 5]
        colour = np.where(five.holds.astype(str) == "True", COLOURS["enhanced_plos"], COLOURS["heuristic"])
        axes[2].scatter(five.heuristic_no_los_share, five.effect, c=colour, s=10)
        axes[2].axhline(0, color="k", linewidth=0.6)
        axes[2].set_xlabel("slots without LoS at the heuristic's target")
        axes[2].set_ylabel("claim 5: worst RL - heuristic (bps/Hz)")
        axes[2].set_title("one point per city (green: holds)", fontsize=8)
        fig.tight_layout()
    return fig
