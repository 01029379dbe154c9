"""The multiverse's decision sensitivity as a figure: which choice moves which of the paper's
claims across the joint readings, a claims x choices grid of each choice's share of the variance
of the claim's effect (``multiverse/decision_sensitivity.csv``), the residual last. Every share
is printed in its cell, so the figure is that table too.
"""

import matplotlib.pyplot as plt
import numpy as np

from .plotting_multiverse import CHOICE_LABELS
from .plotting_style import LAYOUT, STYLE, figsize
from .plotting_text import horizon_note, title

NAME = "decision_sensitivity"


def sensitivity_cells(table, claims):
    """The shares drawn: the rows of `table` (``claim_id, choice, variance_share``) of `claims`,
    as a (claims, choices) array, the claims present in `claims`' order and the choices in the
    table's (the residual last, as the table has it)."""
    t = table.assign(claim_id=table.claim_id.astype(str))
    choices = list(dict.fromkeys(t.choice))
    grid = t.pivot(index="claim_id", columns="choice", values="variance_share")
    rows = [c for c in claims if c in grid.index]
    return grid.loc[rows, choices].to_numpy(float), rows, choices


def decision_sensitivity(table, claims, n_specs, n_cities, n_seeds, horizon_slots=None):
    """Each choice's share of the variance of each claim's effect across the joint readings: one row
    per claim of `claims`, one column per choice and the residual; a cell's shade and number are its
    share (a claim whose effect does not vary: no shares, "n/a").

    Parameters
    ----------
    table : DataFrame, ``multiverse/decision_sensitivity.csv``
    claims : dict claim id -> row label (the report's name of the claim), in row order
    n_specs, n_cities, n_seeds : int
        The joint design: specifications, and the cities and seeds each runs on.
    horizon_slots : int, optional
    """
    shares, rows, choices = sensitivity_cells(table, claims)
    with plt.rc_context(STYLE):
        # as low as its rows of 7 pt numbers allow: the report sets it beside the regime map
        fig, ax = plt.subplots(figsize=figsize(NAME, min(1.0, 0.1 + 0.026 * len(rows))), layout=LAYOUT)
        ax.imshow(np.nan_to_num(shares, nan=0.0), cmap="Blues", vmin=0, vmax=1, aspect="auto")
        for (i, j), v in np.ndenumerate(shares):
            ax.text(j, i, "n/a" if np.isnan(v) else f"{v:.2f}", ha="center", va="center", fontsize=7,
                    color="white" if v > 0.6 else "black")
        ax.set_xticks(range(len(choices)), [CHOICE_LABELS.get(c, c.split(".")[-1]) for c in choices], fontsize=7)
        ax.set_yticks(range(len(rows)), [claims[c] for c in rows], fontsize=7)
        ax.tick_params(length=0)
        ax.grid(False)
        for spine in ax.spines.values():
            spine.set_visible(False)
        fig.suptitle(title(NAME, f"Each choice's share of the variance of a claim's effect over the {n_specs} joint "
                                 f"specifications (n = {n_cities} cities \u00d7 {n_seeds} seeds each, "
                                 f"{horizon_note(horizon_slots)})"))
    return fig
