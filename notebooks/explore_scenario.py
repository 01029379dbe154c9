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
# # The main scenario: city, users, LoS and what the expert models believe
#
# The UAV learns where to hover over a grid of cells while three ground users walk through a
# small city. Whether a user sees the UAV (LoS) depends on the buildings, not only on distance,
# and this is what the expert models of the paper average away. This notebook looks at the
# scenario file the pipeline built and compares the true channel with the two expert models.
#
# Settings come from the provenance stored in the pipeline's artifacts, so the notebook matches
# whichever config (`config/config.yaml` or `config/test.yaml`) produced them.

# %%
import os
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from uavmaneuver.core.artifacts import load_npz
from uavmaneuver.names import MAIN_SCENARIO
from uavmaneuver.physics.channel import ExpertModel, SegmentedChannel, expert_rates
from uavmaneuver.physics.scenario import Scenario
from uavmaneuver.report import plotting

# %matplotlib inline
plt.rcParams.update(plotting.STYLE)
# The run's results folder: set by the pipeline; by hand, the paper's run next to this notebook.
RESULTS = Path(os.environ.get("UAVMANEUVER_RESULTS", "../results/paper")).resolve()
SCENARIO_FILE = RESULTS / "scenarios" / f"{MAIN_SCENARIO}.npz"
scenario = Scenario.load(SCENARIO_FILE).first_level()  # the city at the paper's altitude H
scenario_cfg = load_npz(SCENARIO_FILE)[1]["config"]


def run_config(policy, expert):
    """Channel and expert sections stored in the provenance of the run's first seed batch."""
    first = sorted((RESULTS / "runs" / MAIN_SCENARIO / "paper" / policy / expert).glob("seeds*.npz"))[0]
    return load_npz(first)[1]["config"]


plos_cfg, los_cfg = run_config("enhanced_plos", "plos"), run_config("enhanced_los", "los")
channel = SegmentedChannel.from_config(plos_cfg["channel"])
experts = {"prob.-LoS expert": ExpertModel.from_config(plos_cfg["expert"]),
           "LoS expert": ExpertModel.from_config(los_cfg["expert"])}
grid, n, K, N, half = scenario.grid, scenario.grid.n, scenario.n_users, scenario.n_slots, scenario.grid.area_m / 2
print(f"{n}x{n} cells of {grid.cell_m:g} m, UAV at {scenario.uav_height_m:g} m, {K} users, "
      f"horizon {N} slots, root seed {scenario_cfg['root_seed']}")

# %% [markdown]
# ## City and user trajectories
# Shaded boxes are buildings (darker = taller), lines are the users' walks (o start, s end), the
# star is where the UAV starts. The shading on the ground marks the cells from which the UAV is in
# LoS of each user at slot 0.

# %%
fig = plotting.fig1_setup(scenario, los_slot=0)

# %% [markdown]
# ## LoS map of each user at one slot
# A cell is LoS for a user when the straight segment from the user to the UAV above that cell
# clears every building. The maps are far from discs around the user: street canyons open long
# corridors, and a building next to the user hides whole regions even right above it.

# %%
SLOT = 0
fig, axes = plt.subplots(1, K, figsize=(3.2 * K, 3.4), sharey=True, layout="constrained")
for k, ax in enumerate(np.atleast_1d(axes)):
    plotting.draw_city(ax, scenario, grid_lines=False, axis_labels=False)
    ax.set_xlabel("x (m)")
    ax.imshow(scenario.los[SLOT, k].reshape(n, n), origin="lower", extent=(-half, half, -half, half),
              cmap="Greens", vmin=0, vmax=1.5, alpha=0.6, zorder=2)
    ax.plot(*scenario.users_xy[SLOT, k], "o", color=plotting.USER_COLOURS[k], markeredgecolor="k", zorder=4)
    ax.set_title(f"user {k + 1}: {scenario.los[SLOT, k].mean():.0%} of cells LoS (slot {SLOT})")
np.atleast_1d(axes)[0].set_ylabel("y (m)");

# %% [markdown]
# ## How the LoS share changes as the users walk
# The share of cells in LoS of each user, and of cells in LoS of all users at once, per slot.
# The jumps happen when a user passes a crossing or walks along a building: the geometry,
# hence the best hovering cell, keeps changing over the horizon.

# %%
share = scenario.los.mean(axis=2)  # (N, K)
fig, ax = plt.subplots(figsize=(6.5, 2.8))
for k in range(K):
    ax.plot(share[:, k], color=plotting.USER_COLOURS[k], label=f"user {k + 1}")
ax.plot(scenario.los.all(axis=1).mean(axis=1), color="k", linestyle="--", label="all users")
ax.set(xlabel="slot n", ylabel="share of cells in LoS", ylim=(0, 1))
ax.legend(loc="upper right", ncol=K + 1);

# %% [markdown]
# ## True mean rate against the experts' predicted rate
# The true map uses the segmented channel with each link's actual LoS state and no fading or
# shadowing; the expert maps are the average gains of paper eq. (2) that the enhanced learners are
# pre-trained on. Star: the true best cell; cross: the cell the map itself would pick.

# %%
snr = channel.mean_snr(scenario.los[SLOT], scenario.distances([SLOT])[0])  # (K, C)
true_sum = np.log2(1 + snr.sum(axis=0))
maps = {f"user {k + 1} alone": np.log2(1 + snr[k]) for k in range(K)}
maps["true sum rate"] = true_sum
maps.update({name: expert_rates(scenario, channel.snr_scale, e, [SLOT])[0] for name, e in experts.items()})
best_true = int(true_sum.argmax())
cols = max(K, 3)
fig, axes = plt.subplots(2, cols, figsize=(3.1 * cols, 4.9), layout="constrained")
for ax in axes.ravel()[len(maps):]:
    ax.set_visible(False)
for ax, (name, rate) in zip(axes.ravel()[:K].tolist() + axes[1, :3].tolist(), maps.items()):
    im = ax.imshow(rate.reshape(n, n), origin="lower", extent=(-half, half, -half, half), cmap="viridis")
    for b in scenario.buildings:
        ax.add_patch(plt.Rectangle(b[:2], b[2] - b[0], b[3] - b[1], fill=False, edgecolor="w", linewidth=0.4))
    ax.plot(*scenario.users_xy[SLOT].T, "o", color="w", markeredgecolor="k", markersize=4)
    ax.plot(*grid.centres[best_true], "*", color="r", markersize=11, markeredgecolor="w")
    ax.plot(*grid.centres[rate.argmax()], "x", color="w", markersize=9, markeredgewidth=2)
    ax.set_title(name)
    ax.grid(False)
    fig.colorbar(im, ax=ax, fraction=0.046, label="bps/Hz")

# %% [markdown]
# ## What trusting a model costs, over a few slots
# For a handful of slots across the horizon: the true mean sum rate at the true best cell and at
# the cell each expert model would choose, as the heuristic does every slot.

# %%
rows = []
for slot in np.unique(np.linspace(0, N - 1, 6).astype(int)):
    snr = channel.mean_snr(scenario.los[slot], scenario.distances([slot])[0])
    truth = np.log2(1 + snr.sum(axis=0))
    row = {"slot": slot, "true best": truth.max(), "LoS users there": int(scenario.los[slot, :, truth.argmax()].sum())}
    for name, e in experts.items():
        pick = expert_rates(scenario, channel.snr_scale, e, [slot])[0].argmax()
        row[f"at {name}'s pick"] = truth[pick]
        row[f"{name}: LoS users"] = int(scenario.los[slot, :, pick].sum())
    rows.append(row)
pd.DataFrame(rows).set_index("slot").round(2)

# %% [markdown]
# ## Conclusion
# Both expert models see only distances, so their rate maps are smooth bowls centred on the users'
# centre of gravity, whereas the true map is patchy: a few cells where several users are in LoS
# at once are much better than their neighbours, and cells close to the users can sit in a
# building's shadow. The cell an average model ranks first is therefore often not the true best
# one: in the table it usually keeps fewer users in LoS, and at some slots it leaves every user in
# NLoS, where the rate collapses. (Both experts tend to pick the same cell, since both rank cells
# by distance alone.) A heuristic that re-solves the average model every
# slot is misled in exactly that way and never corrects itself, because it ignores the rates it
# measures. The enhanced learners use the same model only as a starting point and then update
# their Q-table from measured rates, which is why they can move past the model's choice.
