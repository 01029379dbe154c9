"""Fig. 8 (the paper's extension): every design under the paper's four moves and under ``full``
at several altitudes, and how high one flight flies. Re-exported by :mod:`.plotting`."""

import matplotlib.pyplot as plt

from ..names import DESIGN_SHORT_LABELS as SHORT_LABELS
from .plotting_style import LAYOUT, LINESTYLES, STYLE, colour, figsize, marker
from .plotting_text import cities_note, horizon_note, title

#: How each maneuver set is drawn: (legend words, marker fill, vertical offset of its point).
SET_STYLE = {"four": ("four moves, one altitude", "none", -0.17),
             "full": ("full: 27 moves, several altitudes", "full", 0.17)}
#: fig8's right panel: the designs whose altitude it draws (those the table has), in this order.
ALTITUDE_DESIGNS = ("oracle", "rl", "enhanced_plos", "dqn", "enhanced_dqn", "heuristic")
#: Blocks of the altitude panel's trailing running mean (its raw per-block means flicker with
#: exploration; the first blocks average those there are).
ALTITUDE_SMOOTH_BLOCKS = 20


def _points(ax, designs, value, column):
    """Each design's point and 95% CI under each set, one row per design (first at the top), the
    sets side by side; `column` the quantity's name."""
    for name, (_, fill, offset) in SET_STYLE.items():
        rows = value[value.set == name].set_index("design")
        for i, d in enumerate(designs):
            if d not in rows.index:
                continue
            r = rows.loc[d]
            err = [[r[column] - r[f"{column}_ci_low"]], [r[f"{column}_ci_high"] - r[column]]]
            ax.errorbar(r[column], i + offset, xerr=err, fmt=marker(d), color=colour(d), markersize=4,
                        markerfacecolor=colour(d) if fill == "full" else "white", capsize=2, linewidth=0.8)
    ax.set_yticks(range(len(designs)), [SHORT_LABELS.get(d, d) for d in designs])
    ax.set_ylim(len(designs) - 0.5, -0.5)


def fig8_maneuvers(designs, altitude, horizon_slots=None):
    """Three panels: average throughput and regret against the set's own oracle of every design
    under each maneuver set (open: four, filled: full; 95% CI over cities, then seeds), and one
    seed's altitude over the flight with full (a trailing mean over blocks).

    Parameters
    ----------
    designs : DataFrame, ``maneuvers/designs.csv``
    altitude : DataFrame, ``maneuvers/altitude.csv`` (one city and seed)
    horizon_slots : int, optional
    """
    order = list(dict.fromkeys(designs.design))
    with plt.rc_context(STYLE):
        fig, axes = plt.subplots(1, 3, figsize=figsize("fig8_maneuvers", 0.62), layout=LAYOUT,
                                 width_ratios=(1, 1, 1.1))
        _points(axes[0], order, designs, "throughput")
        axes[0].set_xlabel("average throughput, bps/Hz")
        axes[0].set_title("throughput")
        _points(axes[1], order, designs[designs.design != "oracle"], "regret")
        axes[1].tick_params(labelleft=False)
        axes[1].axvline(0.0, color="0.6", linewidth=0.6)
        axes[1].set_xlabel("oracle - design, bps/Hz")
        axes[1].set_title("regret against its set's oracle")
        for d in [d for d in ALTITUDE_DESIGNS if (altitude.design == d).any()]:
            rows = altitude[altitude.design == d].sort_values("slot")
            smooth = rows.altitude_m.rolling(ALTITUDE_SMOOTH_BLOCKS, min_periods=1).mean()
            axes[2].plot(rows.slot, smooth, color=colour(d), linestyle=LINESTYLES.get(d, "-"), linewidth=0.9,
                         label=SHORT_LABELS.get(d, d))
        axes[2].set_xlabel("slot")
        axes[2].set_ylabel("altitude, m")
        axes[2].set_title(f"full: city {int(altitude.city.iloc[0])}, seed {int(altitude.seed.iloc[0])}")
        axes[2].legend(loc="best")
        handles = [plt.Line2D([], [], marker="o", linestyle="none", color="0.3",
                              markerfacecolor="white" if fill == "none" else "0.3", label=words)
                   for words, fill, _ in SET_STYLE.values()]
        fig.legend(handles=handles, loc="outside lower center", ncols=2)
        first = designs.iloc[0]
        fig.suptitle(title("fig8_maneuvers", f"The paper's extension on the first {int(first.n_cities)} headline "
                           "cities: four moves at one altitude against 27 moves at several", *cities_note(designs),
                           horizon_note(horizon_slots), f"altitude: mean over the last {ALTITUDE_SMOOTH_BLOCKS} blocks"))
    return fig
