"""The figures' shared style: palette, labels, print sizes, the run note, the city map, saving.

Print sizes: ``paper/report.tex`` scales each figure into a box (its ``\\figfull``, ``\\figwide``
and ``\\fighalf`` macros: a width and a height, aspect ratio kept). :data:`PRINT_BOXES` mirrors
those macros and :data:`FIGURE_BOX` says which one each figure goes into; the figures are drawn
at that size, so their text prints at its nominal size. ``tests/test_plotting.py`` checks that
the two agree with report.tex and that every text prints at :data:`MIN_PRINT_PT` or more.
"""

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.patches import Rectangle  # noqa: E402

from .artifacts import atomic_path  # noqa: E402

# Okabe-Ito palette: distinguishable under the common colour-vision deficiencies.
COLOURS = {
    "rl": "#0072B2",
    "enhanced_plos": "#009E73",
    "enhanced_los": "#E69F00",
    "heuristic": "#D55E00",
    "oracle": "#000000",
    "static_best": "#CC79A7",
    "random": "#999999",
    "rl_fair": "#56B4E9",
    "enhanced_fair": "#44AA99",
    "oracle_fair": "#666666",
}
PLUGIN_COLOUR = "#882255"  # wine, from Paul Tol's colour-blind-safe palette
LABELS = {
    "rl": "RL (zero Q-table)",
    "enhanced_plos": "Enhanced RL, prob.-LoS expert",
    "enhanced_los": "Enhanced RL, LoS expert",
    "heuristic": "Heuristic (prob.-LoS)",
    "oracle": "Oracle (clairvoyant DP)",
    "static_best": "Best static cell",
    "random": "Random walk",
    "rl_fair": "Fair RL (zero Q-table)",
    "enhanced_fair": "Fair enhanced RL, prob.-LoS expert",
    "oracle_fair": "Fair oracle (clairvoyant DP)",
}
#: Labels for the half-width figures, where the long ones do not fit at print size.
SHORT_LABELS = {
    "rl": "RL (zero Q)",
    "enhanced_plos": "Enh. RL, p-LoS",
    "enhanced_los": "Enh. RL, LoS",
    "enhanced_fitted": "Enh. RL, fitted",
    "heuristic": "Heuristic",
    "oracle": "Oracle (DP)",
    "static_best": "Best static",
    "random": "Random walk",
    "rl_fair": "Fair RL",
    "enhanced_fair": "Fair enh. RL",
    "oracle_fair": "Fair oracle",
}
#: One colour per user in fig1 (its paths and LoS cells), Okabe-Ito without its blues, which
#: the buildings' blue shades would swallow, and without its yellow, faint on white; fig3 draws
#: users as numbered open circles instead, so that they cannot be mistaken for the learners' UAVs.
USER_COLOURS = ["#D55E00", "#009E73", "#CC79A7", "#E69F00", "#000000"]
LINESTYLES = {"oracle": "--", "static_best": ":", "heuristic": "-.", "random": ":"}
#: UAV markers of the learners in fig3 (users: open circles).
UAV_MARKERS = {"rl": "^", "enhanced_plos": "D", "enhanced_los": "v"}

#: Smallest text size at print size, points.
MIN_PRINT_PT = 7.0
STYLE = {
    "figure.dpi": 100,
    "savefig.dpi": 200,
    "font.size": 8,
    "axes.titlesize": 8,
    "axes.labelsize": 8,
    "xtick.labelsize": 7.5,
    "ytick.labelsize": 7.5,
    "legend.fontsize": 7.5,
    "figure.titlesize": 8,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "axes.spines.top": False,
    "axes.spines.right": False,
    "legend.frameon": False,
}
#: Every figure function lays out with this (not part of STYLE: notebooks apply STYLE globally and
#: lay out their own figures).
LAYOUT = "constrained"

# A4 with 25 mm margins (report.tex: \usepackage[margin=25mm]{geometry}), inches.
TEXT_WIDTH_IN = (210 - 2 * 25) / 25.4
TEXT_HEIGHT_IN = (297 - 2 * 25) / 25.4
#: report.tex's figure macros: (share of \textwidth, share of \textheight) of the box a figure is
#: scaled into. fighalf: the full \linewidth of one of \figpair's 0.485\linewidth minipages.
PRINT_BOXES = {"figfull": (0.8, 0.32), "figwide": (1.0, 0.5), "fighalf": (0.485, 0.28), "figpage": (1.0, 0.7)}
#: The macro report.tex includes each figure with.
FIGURE_BOX = {
    "fig1_setup": "figfull",
    "fig2_convergence": "fighalf",
    "fig3_locations": "figwide",
    "fig4_duration": "fighalf",
    "fig5_learning": "fighalf",
    "fig6_regret": "fighalf",
    "study_mismatch": "fighalf",
    "study_speed": "fighalf",
    "study_users": "fighalf",
    "study_density": "fighalf",
    "regime_map": "figwide",
    "fig2_ensemble": "fighalf",
    "fig4_ensemble": "fighalf",
    "fig7_fairness": "figfull",
    "multiverse": "figpage",
}


def print_box_in(name):
    """(width, height) in inches of the box report.tex scales figure `name` into."""
    w, h = PRINT_BOXES[FIGURE_BOX[name]]
    return w * TEXT_WIDTH_IN, h * TEXT_HEIGHT_IN


def figsize(name, height_share=1.0):
    """A figure size that fills the print box's width and `height_share` of its height, inches."""
    w, h = print_box_in(name)
    return w, h * height_share


def save_figure(fig, pdf_path, png_path):
    """Write PDF and PNG atomically without timestamps, so identical inputs give identical bytes.

    The PNG's resolution is the style's ``savefig.dpi``, passed explicitly: the figure functions
    apply STYLE only while drawing, and savefig outside that context would use the default."""
    with atomic_path(pdf_path) as tmp:
        fig.savefig(tmp, format="pdf", metadata={"CreationDate": None, "ModDate": None}, bbox_inches="tight",
                    pad_inches=0.02)
    with atomic_path(png_path) as tmp:
        fig.savefig(tmp, format="png", dpi=STYLE["savefig.dpi"], metadata={"Software": None}, bbox_inches="tight",
                    pad_inches=0.02)
    plt.close(fig)


def colour(policy):
    """A policy's colour; plug-in agents, which the palette cannot know, share one of their own."""
    return COLOURS.get(policy, PLUGIN_COLOUR)


def label(policy, n=None, short=False):
    text = (SHORT_LABELS if short else LABELS).get(policy, policy)
    return f"{text} (n={n})" if n is not None else text


def seeds_per_curve(table, policies):
    """n of each curve when they differ (then the legend says it), else None."""
    n = {p: int(table[table.policy == p].n_seeds.iloc[0]) for p in policies if (table.policy == p).any()}
    return n if len(set(n.values())) > 1 else None


def learning_labels(t, paper):
    """'paper: α=0.3, γ=0.9, ε=0.9' for the paper's set; the others name what they change."""
    symbols = {"alpha": "\u03b1", "gamma": "\u03b3", "epsilon": "\u03b5"}
    ref = t[paper].iloc[0] if paper.any() else None
    out = []
    for i, row in t.iterrows():
        keys = [k for k in symbols if ref is None or paper[i] or row[k] != ref[k]]
        text = ", ".join(f"{symbols[k]}={row[k]:g}" for k in keys)
        out.append(f"paper: {text}" if paper[i] else text)
    return out


def count_text(counts):
    """'32', or '8\u201316' when the points rest on different counts."""
    values = sorted({int(v) for v in np.atleast_1d(counts)})
    return f"{values[0]}" if len(values) == 1 else f"{values[0]}\u2013{values[-1]}"


def n_text(n_seeds, unit="seeds"):
    """'n = 32 seeds', or 'n = 8-16 seeds' when the points rest on different numbers."""
    return f"n = {count_text(n_seeds)} {unit}"


def run_note(n_seeds, horizon_slots, unit="seeds"):
    """The line every figure carries: how many seeds and how long a flight."""
    parts = [n_text(n_seeds, unit)] if n_seeds is not None else []
    if horizon_slots is not None:
        parts.append(f"horizon {int(horizon_slots)} slots")
    return ", ".join(parts)


def seeds_title(table, horizon_slots):
    """The title of a figure of one scenario: the CI is over seeds, how many and the horizon."""
    return f"Mean and 95% CI over seeds\n({run_note(table.n_seeds, horizon_slots)})"


def ensemble_title(table, horizon_slots):
    """The title of a figure over a city ensemble: what the CI is over, how many cities and
    seeds per city (from the table's ``n_cities`` and ``n_seeds``), and the horizon."""
    n = f"n = {count_text(table.n_cities)} cities \u00d7 {count_text(table.n_seeds)} seeds each"
    horizon = f",\nhorizon {int(horizon_slots)} slots" if horizon_slots is not None else ""
    return f"Mean and 95% CI over cities, then seeds\n({n}{horizon})"


def draw_city(ax, scenario, grid_lines=True, axis_labels=True):
    """Buildings (shaded by height), optional cell grid, square area."""
    half = scenario.grid.area_m / 2
    heights = scenario.buildings[:, 4] if len(scenario.buildings) else np.array([1.0])
    norm = plt.Normalize(0, max(heights.max(), 1.0))
    for xmin, ymin, xmax, ymax, h in scenario.buildings:
        ax.add_patch(Rectangle((xmin, ymin), xmax - xmin, ymax - ymin, facecolor=building_colour(norm(h)),
                               edgecolor="#08306B", linewidth=0.5, zorder=1))
    if grid_lines:
        ticks = np.linspace(-half, half, scenario.grid.n + 1)
        ax.vlines(ticks, -half, half, colors="0.85", linewidth=0.3, zorder=0)
        ax.hlines(ticks, -half, half, colors="0.85", linewidth=0.3, zorder=0)
    ax.set_xlim(-half, half)
    ax.set_ylim(-half, half)
    ax.set_aspect("equal")
    ax.grid(False)
    if axis_labels:
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)")


def building_colour(height_share):
    """A building's fill: light to mid blue as its height goes from 0 to the tallest's."""
    return plt.cm.Blues(0.3 + 0.4 * height_share)


def building_patch(**kw):
    """Legend proxy for a building."""
    return Rectangle((0, 0), 1, 1, facecolor=building_colour(0.5), edgecolor="#08306B", linewidth=0.5, **kw)
