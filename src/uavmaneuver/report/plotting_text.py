"""The figures' texts and shared pieces: labels, the title every figure carries (what it draws,
its scope, n and the horizon, packed to its print width), tick labels that never collide, and the
points-with-whiskers lines the duration and study figures share."""

import matplotlib.pyplot as plt
import numpy as np

from ..names import DESIGN_LABELS, DESIGN_SHORT_LABELS
from .plotting_style import LINESTYLES, STYLE, colour, marker, print_box_in


def label(policy, n=None, short=False):
    """A design's legend label from the name registry (its short form for half-width figures), with its n."""
    text = (DESIGN_SHORT_LABELS if short else DESIGN_LABELS).get(policy, policy)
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


#: Share of its print box's width a title line may take.
TITLE_WIDTH_SHARE = 0.97


def text_width_in(text, size=None):
    """Width in inches of one line of `text` drawn at `size` points (the title's by default), in
    the style's font."""
    from matplotlib.font_manager import FontProperties
    from matplotlib.textpath import TextPath

    size = STYLE["figure.titlesize"] if size is None else size
    with plt.rc_context(STYLE):
        return TextPath((0, 0), text, size=size, prop=FontProperties()).get_extents().width / 72


def _greedy(tokens, width_in, size):
    """`tokens` joined by spaces into lines, each as long as fits `width_in` inches at `size`
    points (a token wider than a line is a line of its own)."""
    lines, current = [], ""
    for token in tokens:
        trial = f"{current} {token}" if current else token
        if current and text_width_in(trial, size) > width_in:
            lines.append(current)
            current = token
        else:
            current = trial
    return [*lines, current]


def pack_lines(parts, width_in, size=None, sep=", "):
    """`parts` joined by `sep` into as few lines as fit `width_in` inches at `size` points (a
    part wider than a line gets a line of its own, wrapped at spaces)."""
    lines, line = [], ""
    for part in (p for p in parts if p):
        joined = f"{line}{sep}{part}" if line else part
        if not line or text_width_in(joined, size) <= width_in:
            line = joined
            continue
        lines.append(line + sep.rstrip())
        line = part
    lines.append(line)
    out = []
    for line in lines:  # wrap what is still too wide: after a separator where one fits, else at spaces
        pieces = line.split(sep.rstrip() + " ")
        words = [w for i, piece in enumerate(pieces)
                 for w in [f"{piece}{sep.rstrip()}" if i < len(pieces) - 1 else piece]]
        for chunk in _greedy(words, width_in, size):
            out += _greedy(chunk.split(" "), width_in, size)
    return "\n".join(out)


def title(name, what, *notes):
    """A figure's title: what it draws and on what (`what`), then its `notes` (the statistic, n,
    the horizon, ...) joined by commas, packed into as few lines as fit figure `name`'s print box."""
    width = TITLE_WIDTH_SHARE * print_box_in(name)[0]
    return pack_lines([what], width) + "\n" + pack_lines(notes, width) if any(notes) else pack_lines([what], width)


def horizon_note(horizon_slots):
    """'horizon 10000 slots', or nothing when the horizon is not known."""
    return f"horizon {int(horizon_slots)} slots" if horizon_slots is not None else ""


def seeds_note(table):
    """'mean and 95% CI over n = 32 seeds': the statistic of a figure of one scenario."""
    return f"mean and 95% CI over {n_text(table.n_seeds)}"


def cities_scope(table):
    """'32 headline cities': the scope of a figure over the headline ensemble."""
    return f"{count_text(table.n_cities)} headline cities"


def cities_note(table):
    """The statistic of a figure over a city ensemble: what the CI is over, then how many
    cities and seeds per city (from the table's ``n_cities`` and ``n_seeds``)."""
    return ("mean and 95% CI over cities, then seeds",
            f"n = {count_text(table.n_cities)} cities \u00d7 {count_text(table.n_seeds)} seeds each")


def compact_count(n):
    """A count short enough for a tick label: '100', '250', '1k', '2.5k', '10k'."""
    n = float(n)
    return f"{n / 1000:g}k" if abs(n) >= 1000 and n % 100 == 0 else f"{n:g}"


def ticks_at(ax, values, formatter=lambda v: f"{v:g}", axis="x"):
    """Major ticks at exactly `values` (the settings measured, not round numbers), labelled by
    `formatter`, no minor ticks; :func:`thin_tick_labels` then blanks any label that would
    overlap its neighbour."""
    values = sorted(values)
    getattr(ax, f"set_{axis}ticks")(values, [formatter(v) for v in values])
    getattr(ax, f"{axis}axis").set_minor_locator(plt.NullLocator())


def thin_tick_labels(fig, ax, axis="x", pad_px=2.0):
    """Blank the tick labels of `ax`'s `axis` that would overlap a shown neighbour at the figure's
    drawn size: the last label (the longest flight, the largest setting) is always kept, then,
    from the first on, a label is kept when it clears every kept one by `pad_px` pixels. The
    ticks themselves stay."""
    fig.draw_without_rendering()
    renderer = fig.canvas.get_renderer()
    labels = [t for t in getattr(ax, f"get_{axis}ticklabels")() if t.get_visible() and t.get_text()]
    lo, hi = (0, 2) if axis == "x" else (1, 3)

    def span(t):
        e = t.get_window_extent(renderer).extents
        return e[lo] - pad_px / 2, e[hi] + pad_px / 2

    labels.sort(key=lambda t: span(t)[0])
    kept = labels[-1:]  # the last label always shows
    for t in labels[:-1]:
        clear = all(span(t)[1] <= span(k)[0] or span(t)[0] >= span(k)[1] for k in kept)
        t.set_visible(clear)
        if clear:
            kept.append(t)


def errorbar_lines(ax, table, x, policies, short=False):
    """One line of points with 95% CI whiskers per policy, mean throughput against column `x`;
    each policy in its colour, line style and marker."""
    per_curve = seeds_per_curve(table, policies)
    for policy in policies:
        d = table[table.policy == policy].sort_values(x)
        if d.empty:
            continue
        mean = d.throughput_bps_hz_mean
        yerr = [mean - d.throughput_bps_hz_ci_low, d.throughput_bps_hz_ci_high - mean]
        ax.errorbar(d[x], mean, yerr=yerr, color=colour(policy), marker=marker(policy), markersize=3.5,
                    capsize=2, linewidth=1.1, linestyle=LINESTYLES.get(policy, "-"),
                    label=label(policy, per_curve and per_curve[policy], short=short))
    ax.set_ylabel("average throughput\n(bps/Hz)")
