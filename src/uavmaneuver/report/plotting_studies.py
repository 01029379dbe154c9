"""Figures of the sensitivity studies: each says in its title what it plots, over how many seeds
and slots (from its table: ``n_seeds``, ``horizon_slots``), and in a note under it everything the
study changes beside its own parameter (``changes``, from :func:`uavmaneuver.ensembles.studies.changes_phrase`).
Re-exported by :mod:`.plotting`.
"""

import string

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.patches import Rectangle

from ..names import STUDIES
from .plotting_style import LAYOUT, STYLE, colour, figsize, marker, print_box_in
from .plotting_text import (
    TITLE_WIDTH_SHARE,
    errorbar_lines,
    horizon_note,
    n_text,
    pack_lines,
    thin_tick_labels,
    ticks_at,
    title,
)

#: The study figures' names for their study, at the head of their titles.
STUDY_TITLES = {"speed": "Speed study", "users": "Users study", "density": "Density study",
                "mismatch": "Mismatch study"}


def _horizon(table, horizon_slots):
    """The horizon the table's runs flew (its ``horizon_slots``), else the one given."""
    if "horizon_slots" in table and table.horizon_slots.notna().all():
        return int(table.horizon_slots.max())
    return horizon_slots


def _note(fig, name, changes):
    """The study's changes under the figure, wrapped to its width, at the smallest print size."""
    if changes:
        text = pack_lines([changes], TITLE_WIDTH_SHARE * print_box_in(name)[0], size=7)
        fig.supxlabel(text, fontsize=7, ha="left", x=0.01)


def _paired_panel(ax, table, x):
    """Each causal learner's paired gain over the reference at each value, with its 95% CI."""
    paired = table.dropna(subset=["paired_gain_bps_hz_mean"])
    for policy in dict.fromkeys(paired.policy):
        d = paired[paired.policy == policy].sort_values(x)
        mean = d.paired_gain_bps_hz_mean
        ax.errorbar(d[x], mean, yerr=[mean - d.paired_gain_bps_hz_ci_low, d.paired_gain_bps_hz_ci_high - mean],
                    color=colour(policy), marker=marker(policy), markersize=3.5, capsize=2, linewidth=1.1)
    ax.axhline(0, color="black", linewidth=0.7)
    against = paired.paired_against.iloc[0] if len(paired) else "the reference"
    ax.set_title(f"paired gain over {against}", fontsize=7.5)
    ax.set_ylabel("gain")


def _study(name, study, table, horizon_slots, changes, unit="seeds"):
    """Average throughput vs a study parameter, one line per policy, over each learner's paired
    gain against the reference (where the table has it); ticks at the values studied."""
    paired = "paired_gain_bps_hz_mean" in table and table.paired_gain_bps_hz_mean.notna().any()
    with plt.rc_context(STYLE):
        fig, axes = plt.subplots(2 if paired else 1, 1, figsize=figsize(name), layout=LAYOUT, sharex=True,
                                 squeeze=False, gridspec_kw={"height_ratios": [1.2, 1] if paired else [1]})
        top, bottom = axes[0, 0], axes[-1, 0]
        errorbar_lines(top, table, "value", table.policy.unique(), short=True)
        top.set_ylabel("throughput")
        if paired:
            _paired_panel(bottom, table, "value")
        ticks_at(bottom, table.value.unique())
        bottom.set_xlabel(STUDIES[study])
        fig.suptitle(title(name, f"{STUDY_TITLES[study]}: {n_text(table.n_seeds, unit)}, "
                           f"{horizon_note(_horizon(table, horizon_slots))}", "mean and 95% CI in bps/Hz"))
        fig.legend(*top.get_legend_handles_labels(), loc="outside right center", ncols=1)
        fig.align_ylabels(axes[:, 0])
        _note(fig, name, changes)
        thin_tick_labels(fig, bottom)
    return fig


def study_speed(table, horizon_slots=None, changes=""):
    return _study("study_speed", "speed", table, horizon_slots, changes)


def study_users(table, horizon_slots=None, changes=""):
    return _study("study_users", "users", table, horizon_slots, changes)


def study_density(table, horizon_slots=None, layouts=1, changes=""):
    """With several layouts per density a point pools them, and n counts (seed, layout) runs."""
    unit = "seeds" if layouts == 1 else f"runs ({layouts} layouts \u00d7 seeds)"
    return _study("study_density", "density", table, horizon_slots, changes, unit=unit)


def mismatch_cells(table, paper_C=None, paper_D=None):
    """What the mismatch heat map draws: each (C, D) cell's mean, CI and CI half-width, whether it
    is the paper's expert, whether its paired difference with the reference cell excludes 0
    (``paired_apart``) and the letter of its class of bit-identical runs (``identical_tag``:
    cells with the same letter flew bit-identical runs; empty where a cell's runs are its own)."""
    half = (table.throughput_bps_hz_ci_high - table.throughput_bps_hz_ci_low) / 2
    paper = np.isclose(table.C, np.nan if paper_C is None else paper_C) & np.isclose(
        table.D, np.nan if paper_D is None else paper_D)
    low = table.get("paired_gain_bps_hz_ci_low", np.nan * half)
    high = table.get("paired_gain_bps_hz_ci_high", np.nan * half)
    classes = (table.identical_to.astype(str) if "identical_to" in table else table.value.astype(str)).tolist()
    shared = [c for c in dict.fromkeys(classes) if classes.count(c) > 1]  # a class of one is no group
    letters = {c: string.ascii_uppercase[i % 26] for i, c in enumerate(shared)}
    return table.assign(throughput_bps_hz_ci_half=half, paper=paper, paired_apart=(low > 0) | (high < 0),
                        identical_tag=[letters.get(c, "") for c in classes])


def study_mismatch(table, horizon_slots=None, paper_C=None, paper_D=None, changes=""):
    """Enhanced RL throughput over the expert's (C, D) grid: each cell annotated mean ± CI
    half-width, a star where its paired difference with the outlined reference cell (the paper's
    expert) excludes 0, and "= A" (a letter) shared by the cells whose runs are bit-identical; the colour
    scale spans the lowest to the highest CI bound, so that colour differences are never larger
    than the uncertainty."""
    cells = mismatch_cells(table, paper_C, paper_D)
    grid = {col: cells.pivot(index="D", columns="C", values=col).sort_index()
            for col in ("throughput_bps_hz_mean", "throughput_bps_hz_ci_half", "paired_apart", "identical_tag")}
    mean = grid["throughput_bps_hz_mean"]
    norm = plt.Normalize(cells.throughput_bps_hz_ci_low.min(), cells.throughput_bps_hz_ci_high.max())
    cmap = plt.get_cmap("viridis")
    with plt.rc_context(STYLE):
        fig, ax = plt.subplots(figsize=figsize("study_mismatch", 0.95), layout=LAYOUT)
        im = ax.imshow(mean.to_numpy(), origin="lower", aspect="auto", cmap=cmap, norm=norm)
        ax.set_xticks(range(mean.shape[1]), [f"{c:g}" for c in mean.columns])
        ax.set_yticks(range(mean.shape[0]), [f"{d:g}" for d in mean.index])
        for i, d in enumerate(mean.index):
            for j, c in enumerate(mean.columns):
                r, g, b, _ = cmap(norm(mean.iat[i, j]))
                ink = "black" if 0.299 * r + 0.587 * g + 0.114 * b > 0.5 else "white"
                star = "*" if bool(grid["paired_apart"].loc[d, c]) else ""
                tag = f"\n= {grid['identical_tag'].loc[d, c]}" if grid["identical_tag"].loc[d, c] else ""
                ax.text(j, i, f"{mean.iat[i, j]:.2f}{star}\n\u00b1{grid['throughput_bps_hz_ci_half'].iat[i, j]:.2f}{tag}",
                        ha="center", va="center", fontsize=7, color=ink)
        notes = []
        for row in cells[cells.paper].itertuples():
            j, i = list(mean.columns).index(row.C), list(mean.index).index(row.D)
            ax.add_patch(Rectangle((j - 0.46, i - 0.46), 0.92, 0.92, fill=False, edgecolor="#D55E00", linewidth=2.2))
            notes.append(f"outlined: the paper's C = {row.C:g}, D = {row.D:g}")
        if not cells.paper.any() and None not in (paper_C, paper_D):
            notes.append(f"the paper's C = {paper_C:g}, D = {paper_D:g} is not on this grid")
        if cells.paired_apart.any():
            notes.append("*: its paired difference with the outlined cell excludes 0")
        if cells.identical_tag.any():
            notes.append("= A: cells of bit-identical runs")
        ax.set_xlabel("expert C")
        ax.set_ylabel("expert D")
        ax.grid(False)
        fig.colorbar(im, ax=ax, label="average throughput\n(bps/Hz)")
        fig.suptitle(title("study_mismatch", f"{STUDY_TITLES['mismatch']}: {n_text(cells.n_seeds)}, "
                           f"{horizon_note(_horizon(cells, horizon_slots))}",
                           "enhanced RL, mean \u00b1 95% CI half-width (bps/Hz)"))
        legend = "; ".join(notes)
        _note(fig, "study_mismatch", f"{changes} {legend[:1].upper()}{legend[1:]}." if notes else changes)
    return fig
