# ---
# jupyter:
#   jupytext:
#     formats: py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
#   kernelspec:
#     display_name: Python 3
#     language: python
#     name: python3
# ---

# %% [markdown]
# # Reading the results
#
# The figures are drawn from tidy tables in `results/<run>/aggregates/`; this notebook reads those
# tables back, then opens one run of the enhanced learner (Q-learning pre-trained on the
# probabilistic-LoS expert) to see what a single flight looks like and what policy it ends with.
# Nothing is simulated here: every number comes from the pipeline's outputs.

# %%
import os
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.collections import LineCollection
from matplotlib.colors import ListedColormap

from uavmaneuver.analysis.stats import moving_average
from uavmaneuver.core.artifacts import load_npz, load_runs, read_table
from uavmaneuver.names import MAIN_SCENARIO
from uavmaneuver.physics.maneuvers import maneuver_steps
from uavmaneuver.physics.scenario import Scenario
from uavmaneuver.report import plotting

# %matplotlib inline
plt.rcParams.update(plotting.STYLE)
# The run's results folder: set by the pipeline; by hand, the paper's run next to this notebook.
RESULTS = Path(os.environ.get("UAVMANEUVER_RESULTS", "../results/paper")).resolve()
convergence = read_table(RESULTS / "aggregates" / "convergence.csv")
duration = read_table(RESULTS / "aggregates" / "duration.csv")

# %% [markdown]
# ## Convergence
# Moving average of the measured sum rate per slot, mean over seeds with a 95% t-interval
# (the band). This is the paper's convergence figure, redrawn from the CSV with the package's
# colours and labels, so it should match `results/<run>/figures/fig2_convergence.png`. Sudden dips of
# the heuristic are slots where the average model's best cell leaves the users in NLoS (see the
# `explore_scenario` notebook); the learners, which react to measured rates, do not follow it there.

# %%
fig = plotting.fig2_convergence(convergence, list(convergence.policy.unique()))

# %% [markdown]
# ## Throughput against flight duration
# Average throughput over the first N slots of each run (mean over seeds, bps/Hz). Short flights
# favour the references that never explore; the learners catch up as N grows.

# %%
table = duration.pivot(index="policy", columns="duration_slots", values="throughput_bps_hz_mean")
table.rename(index=plotting.LABELS).round(2)

# %% [markdown]
# ## One flight of the enhanced learner
# The run files hold, per seed, the UAV's cell, the measured rate and the number of users in LoS
# at every slot, plus the final Q-table. We pick seed 0 and read its provenance for the settings.

# %%
SEED = 0
files = sorted((RESULTS / "runs" / MAIN_SCENARIO / "paper" / "enhanced_plos" / "plos").glob("seeds*.npz"))
runs = load_runs(files)
row = int(np.flatnonzero(runs["seeds"] == SEED)[0])
flown = Scenario.load(RESULTS / "scenarios" / f"{MAIN_SCENARIO}.npz")
scenario = flown.first_level()  # the city at the paper's altitude H (the run may fly more levels)
meta = load_npz(files[0])[1]["config"]
print("learning:", meta["learning"])
print("expert:", meta["expert"])
cells, rate, los_users = runs["cell"][row], runs["rate"][row], runs["los_users"][row]
N, centres = len(rate), scenario.grid.centres

# %% [markdown]
# ### Where the UAV flew
# The path runs from purple (early) to yellow (late); the users' walks are the grey lines.
# Early on the path wanders (exploration is high), later it settles near a few cells.

# %%
xy = centres[cells]
fig, ax = plt.subplots(figsize=(5.2, 4.4))
plotting.draw_city(ax, scenario, grid_lines=False)
for k in range(scenario.n_users):
    ax.plot(*scenario.users_xy[:, k].T, color="0.5", linewidth=1, zorder=2)
time_cmap = ListedColormap(plt.cm.plasma(np.linspace(0.3, 0.9, 256)))  # readable on white and blue
segments = LineCollection(np.stack([xy[:-1], xy[1:]], axis=1), cmap=time_cmap, linewidth=1.5, zorder=3)
segments.set_array(np.arange(N - 1))
ax.add_collection(segments)
ax.plot(*xy[0], "*", color="k", markersize=10, zorder=4, label="start")
ax.plot(*xy[-1], "o", color="r", markersize=6, zorder=4, label="end")
fig.colorbar(segments, ax=ax, label="slot n")
ax.legend(loc="lower left", bbox_to_anchor=(0, 1.0), ncol=2)
ax.set_title(f"seed {SEED}", loc="right");

# %% [markdown]
# ### Users in LoS and throughput over time
# The sum rate is high only when the UAV hovers where several users are in LoS, so the two panels
# move together. Thin lines are per slot; thick lines a trailing moving average.

# %%
window = max(10, N // 100)
fig, axes = plt.subplots(2, 1, figsize=(7, 4.4), sharex=True)
for ax, y, label in ((axes[0], los_users, "users in LoS"), (axes[1], rate, "throughput (bps/Hz)")):
    ax.plot(y, color=plotting.COLOURS["enhanced_plos"], linewidth=0.4, alpha=0.4)
    ax.plot(moving_average(y, window), color=plotting.COLOURS["enhanced_plos"], linewidth=1.4,
            label=f"moving average, {window} slots")
    ax.set_ylabel(label)
axes[0].set_yticks(range(scenario.n_users + 1))
axes[1].set_xlabel("slot n")
axes[1].legend(loc="lower right");

# %% [markdown]
# ### The learned greedy policy
# The arrow in each cell is the action with the largest final Q-value (a dot means hover); the
# background is that largest Q-value. Cells the UAV rarely visited keep what pre-training on
# the expert model put there, so the arrows far from the users still follow the model's smooth
# picture, while those near where the UAV spent its time reflect measured rates. Users are shown
# at their final positions.

# %%
q = next(a["q_final"][list(a["seeds"]).index(SEED)] for a in (load_npz(f)[0] for f in files) if SEED in a["seeds"])
best = q[:scenario.grid.n_cells].argmax(axis=1)  # at the first level (the paper's one)
n, half = scenario.grid.n, scenario.grid.area_m / 2
step = maneuver_steps(flown.maneuvers)[1][best, :2] * scenario.grid.cell_m * 0.45  # the move's x and y
moving = best != 0  # action 0 is hover in every maneuver set
fig, ax = plt.subplots(figsize=(5.2, 4.4))
im = ax.imshow(q[:scenario.grid.n_cells].max(axis=1).reshape(n, n), origin="lower", extent=(-half, half, -half, half), cmap="Greys")
for b in scenario.buildings:
    ax.add_patch(plt.Rectangle(b[:2], b[2] - b[0], b[3] - b[1], fill=False, edgecolor="#0072B2", linewidth=0.6))
ax.quiver(*centres[moving].T, *step[moving].T, angles="xy", scale_units="xy", scale=1, width=0.005,
          color=plotting.COLOURS["enhanced_plos"])
ax.plot(*centres[~moving].T, "o", color="#D55E00", markersize=3, label="hover")
ax.plot(*scenario.users_xy[-1].T, "s", color="w", markeredgecolor="k", markersize=5, label="users (last slot)")
ax.grid(False)
ax.legend(loc="lower left", bbox_to_anchor=(0, 1.0), ncol=2)
fig.colorbar(im, ax=ax, label="max Q (bps/Hz, discounted)")
print(f"greedy policy hovers in {(~moving).sum()} of {len(best)} cells")
