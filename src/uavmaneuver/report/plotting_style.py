"""The figures' shared style: palette, markers, verdict colours, print sizes, the city
map, saving (their texts, titles and tick labels: :mod:`.plotting_text`).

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
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.patches import Patch, Rectangle  # noqa: E402

from ..analysis.verdicts import HOLDS, NOT_SHOWN, REFUTED  # noqa: E402
from ..core.artifacts import atomic_path  # noqa: E402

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
    "enhanced_fitted": "#332288",  # indigo, from Paul Tol's colour-blind-safe palette
    "dqn": "#88CCEE",  # cyan and
    "enhanced_dqn": "#117733",  # green, from Paul Tol's palette too
}
PLUGIN_COLOUR = "#882255"  # wine, from Paul Tol's colour-blind-safe palette
#: One colour per user in fig1 (its paths and LoS cells), Okabe-Ito without its blues, which
#: the buildings' blue shades would swallow, and without its yellow, faint on white; fig3 draws
#: users as numbered open circles instead, so that they cannot be mistaken for the learners' UAVs.
USER_COLOURS = ["#D55E00", "#009E73", "#CC79A7", "#E69F00", "#000000"]
LINESTYLES = {"oracle": "--", "static_best": ":", "heuristic": "-.", "random": ":"}
#: One marker per design, used by every figure that draws designs as points (fig3's UAVs, the
#: points of figs. 4 and 7 and of the studies), so that designs of close colours (a learner and
#: its fair twin) are told apart by shape too. fig3 draws its users as open circles; the only
#: circle here is the random walk's (filled), which fig3 does not draw.
MARKERS = {
    "rl": "^",
    "enhanced_plos": "D",
    "enhanced_los": "v",
    "enhanced_fitted": "P",
    "heuristic": "s",
    "oracle": "*",
    "static_best": "X",
    "random": "o",
    "rl_fair": "<",
    "enhanced_fair": ">",
    "oracle_fair": "p",
    "dqn": "h",
    "enhanced_dqn": "H",
}
PLUGIN_MARKER = "d"
#: fig3's UAV markers: the learners' entries of MARKERS.
UAV_MARKERS = {p: MARKERS[p] for p in ("rl", "enhanced_plos", "enhanced_los")}
#: The three verdicts a claims table gives (its ``verdict`` column) and their colours: the claim
#: holds (its interval lies where the claim says), is refuted (its interval lies wholly where the
#: claim says it should not) or is not shown (neither).
VERDICT_COLOURS = {HOLDS: "#009E73", REFUTED: "#D55E00", NOT_SHOWN: "#8C8C8C"}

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

#: report.tex's page margin, mm (\usepackage[margin=20mm]{geometry} on A4).
MARGIN_MM = 18
TEXT_WIDTH_IN = (210 - 2 * MARGIN_MM) / 25.4
TEXT_HEIGHT_IN = (297 - 2 * MARGIN_MM) / 25.4
#: report.tex's figure macros: (share of \textwidth, share of \textheight) of the box a figure is
#: scaled into. fighalf: the full \linewidth of one of \figpair's 0.485\linewidth minipages.
PRINT_BOXES = {"figfull": (0.8, 0.28), "figwide": (1.0, 0.5), "fighalf": (0.485, 0.28), "figpage": (1.0, 0.7)}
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
    "fig9_profiles": "figwide",
    "fig10_city_effects": "figpage",
    "multiverse": "figpage",
    "decision_sensitivity": "figwide",
    "fig8_maneuvers": "figwide",
}


def print_box_in(name):
    """(width, height) in inches of the box report.tex scales figure `name` into."""
    w, h = PRINT_BOXES[FIGURE_BOX[name]]
    return w * TEXT_WIDTH_IN, h * TEXT_HEIGHT_IN


#: The margin :func:`save_figure` leaves around a figure's drawing, inches.
PAD_IN = 0.02


def figsize(name, height_share=1.0):
    """A figure size that fills the print box's width and `height_share` of its height, inches,
    less the margin :func:`save_figure` adds on each side (so that the saved figure is never wider
    than its box, which would shrink its text below its nominal size)."""
    w, h = print_box_in(name)
    return w - 2 * PAD_IN, h * height_share - 2 * PAD_IN


def save_figure(fig, pdf_path, png_path):
    """Write PDF and PNG atomically without timestamps, so identical inputs give identical bytes.

    The PNG's resolution is the style's ``savefig.dpi``, passed explicitly: the figure functions
    apply STYLE only while drawing, and savefig outside that context would use the default."""
    with atomic_path(pdf_path) as tmp:
        fig.savefig(tmp, format="pdf", metadata={"CreationDate": None, "ModDate": None}, bbox_inches="tight",
                    pad_inches=PAD_IN)
    with atomic_path(png_path) as tmp:
        fig.savefig(tmp, format="png", dpi=STYLE["savefig.dpi"], metadata={"Software": None}, bbox_inches="tight",
                    pad_inches=PAD_IN)
    plt.close(fig)


def colour(policy):
    """A policy's colour; plug-in agents, which the palette cannot know, share one of their own."""
    return COLOURS.get(policy, PLUGIN_COLOUR)


def marker(policy):
    """A policy's marker (:data:`MARKERS`); plug-in agents share one of their own."""
    return MARKERS.get(policy, PLUGIN_MARKER)


def verdicts(table):
    """The verdict word of every row of a claims table (:data:`VERDICT_COLOURS`' keys).

    From its ``verdict`` column where it has one; a table without one (written before verdicts
    had three values) is read from ``holds``: True is "holds", anything else "not shown", since
    ``holds`` alone cannot tell a refuted claim from an undecided one.

    Parameters
    ----------
    table : DataFrame with ``verdict`` or ``holds`` (bools, or "True"/"False" read back from CSV)

    Returns
    -------
    Series of str, index of `table`
    """
    from ..analysis.verdicts import parse_flag

    if "verdict" in table:
        words = table["verdict"].astype(str)
        unknown = sorted(set(words) - set(VERDICT_COLOURS))
        if unknown:
            raise ValueError(f"verdict column: unknown verdicts {unknown}; allowed: {', '.join(VERDICT_COLOURS)}")
        return words
    return table["holds"].map(lambda h: HOLDS if parse_flag(h) is True else NOT_SHOWN)


def verdict_colours(table):
    """The colour of every row's verdict (:func:`verdicts`), a list."""
    return [VERDICT_COLOURS[v] for v in verdicts(table)]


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


def verdict_handles(kind="patch"):
    """Legend entries for the three verdicts: shaded patches (``kind="patch"``) or coloured points."""
    if kind == "patch":
        return [Patch(facecolor=c, alpha=0.3, edgecolor="none", label=v) for v, c in VERDICT_COLOURS.items()]
    return [Line2D([], [], color=c, marker="o", markersize=4, linestyle="", label=v) for v, c in VERDICT_COLOURS.items()]
