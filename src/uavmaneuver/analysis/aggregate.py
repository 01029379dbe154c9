"""Tidy tables (one row per observation, units in column names) computed from run artifacts.

Every figure and claim reads these tables; nothing here simulates.
"""

import numpy as np
import pandas as pd

from .stats import mean_ci, moving_average, nested_mean_ci_curve


def _ci_columns(values, prefix="throughput_bps_hz"):
    mean, low, high, n = mean_ci(values, axis=0)
    return {f"{prefix}_mean": mean, f"{prefix}_ci_low": low, f"{prefix}_ci_high": high, "n_seeds": n}


def convergence_table(runs, window, stride):
    """Moving-average throughput per slot: mean and 95% CI over seeds, every `stride` slots.

    Parameters
    ----------
    runs : dict policy -> run dict with ``rate`` (S, N)
    """
    frames = []
    for policy, run in runs.items():
        ma = moving_average(run["rate"], window, axis=1)  # (S, N)
        slots = np.arange(0, ma.shape[1], stride)
        if slots[-1] != ma.shape[1] - 1:
            slots = np.append(slots, ma.shape[1] - 1)
        frames.append(pd.DataFrame({"policy": policy, "slot": slots, **_ci_columns(ma[:, slots])}))
    return pd.concat(frames, ignore_index=True)


def duration_table(runs, durations):
    """Average throughput over the first N slots of each run, per policy and N.

    A duration is a prefix of one long run; because epsilon decays per slot, not relative to the
    horizon, the prefix is exactly what a run of length N would have produced.
    """
    rows = []
    for policy, run in runs.items():
        csum = np.cumsum(run["rate"].astype(float), axis=1)
        for n in durations:
            if n > csum.shape[1]:
                raise ValueError(f"figures.durations: {n} exceeds the horizon {csum.shape[1]}")
            rows.append({"policy": policy, "duration_slots": int(n), **_scalar_ci(csum[:, n - 1] / n)})
    return pd.DataFrame(rows)


def _scalar_ci(values, prefix="throughput_bps_hz"):
    mean, low, high, n = mean_ci(values)
    return {f"{prefix}_mean": float(mean), f"{prefix}_ci_low": float(low), f"{prefix}_ci_high": float(high), "n_seeds": int(n)}


def learning_table(runs_by_set, params_by_set):
    """Average throughput over the horizon for each learning-parameter set."""
    rows = []
    for name, run in runs_by_set.items():
        p = params_by_set[name]
        rows.append({"learning_set": name, "alpha": p.alpha, "gamma": p.gamma, "epsilon": p.epsilon,
                     **_scalar_ci(run["rate"].mean(axis=1))})
    return pd.DataFrame(rows)


def regret_table(runs, references=("oracle", "static_best")):
    """Per-seed average-throughput gap to each reference (paired: same channel draws)."""
    rows = []
    for ref in references:
        if ref not in runs:
            continue
        ref_avg = runs[ref]["rate"].mean(axis=1)
        for policy, run in runs.items():
            if policy == ref:
                continue
            gap = ref_avg - run["rate"].mean(axis=1)
            rows.append({"policy": policy, "reference": ref, **_scalar_ci(gap, "regret_bps_hz"),
                         "regret_pct_mean": float(100 * gap.mean() / ref_avg.mean())})
    return pd.DataFrame(rows)


def locations_table(scenario, runs, slots, seed_row):
    """UAV and user positions at chosen slots for one representative seed (row index)."""
    centres = scenario.grid.centres
    rows = []
    for policy, run in runs.items():
        for n in slots:
            if n >= scenario.n_slots:
                raise ValueError(f"figures.location_slots: slot {n} is beyond the horizon {scenario.n_slots}")
            c = int(run["cell"][seed_row, n])
            rows.append({"policy": policy, "slot": int(n), "who": "uav", "index": 0,
                         "x_m": centres[c, 0], "y_m": centres[c, 1], "los_users": int(run["los_users"][seed_row, n])})
    for n in slots:
        for k in range(scenario.n_users):
            x, y = scenario.users_xy[n, k]
            rows.append({"policy": "", "slot": int(n), "who": "user", "index": k, "x_m": x, "y_m": y,
                         "los_users": -1})
    return pd.DataFrame(rows)


def occupancy_table(scenario, run, first_slot):
    """Share of (seed, slot) pairs the UAV spends over each cell from `first_slot` on."""
    cells = run["cell"][:, first_slot:].ravel()
    counts = np.bincount(cells, minlength=scenario.grid.n_cells)
    centres = scenario.grid.centres
    return pd.DataFrame({"cell": np.arange(scenario.grid.n_cells), "x_m": centres[:, 0], "y_m": centres[:, 1],
                         "share": counts / max(cells.size, 1)})


#: Columns of a study table's paired comparison (:func:`study_table`).
PAIRED_COLUMNS = ("paired_against", "paired_gain_bps_hz_mean", "paired_gain_bps_hz_ci_low",
                  "paired_gain_bps_hz_ci_high")


def study_table(study, parameter, values_runs, versus_policy=None, versus_value=None, causal=None):
    """Average throughput per (parameter value, policy) of a sensitivity study, with paired
    comparisons and the runs that are bit-identical.

    Every policy of a study runs on the same seeds and channel draws (common random numbers), so a
    comparison is the paired difference: per seed, this row's average throughput minus that of
    the row it is compared with, mean and t-based 95% CI over seeds (as the means). Against
    ``versus_policy``, each of the `causal` policies is compared with that policy at the same
    value (the heuristic, in the policy studies); against ``versus_value``, every row with the
    same policy's row at that value (the paper's expert, in the mismatch study). Rows without a
    comparison (the reference itself, clairvoyant policies) leave those columns empty.

    Parameters
    ----------
    values_runs : list of (value, policy, run dict); ``run["rate"]`` (S, N) bps/Hz per seed and
        slot, ``run["seeds"]`` (S,); a run may pool several layouts (artifacts.load_runs)
    versus_policy, versus_value : the comparison, at most one of them
    causal : policies compared against ``versus_policy`` (default: every other one)

    Returns
    -------
    DataFrame with ``study, parameter, value, policy``, ``throughput_bps_hz_{mean,ci_low,ci_high}``,
    ``n_seeds``, ``horizon_slots`` (the runs' slots), :data:`PAIRED_COLUMNS` and ``identical_to``:
    the first value (in table order) of the same policy whose runs are bit-identical to this row's,
    every slot of every seed; its own value where it is that first one, or where no other value's
    runs are (rows of one policy with the same ``identical_to`` flew the same flights).
    """
    if versus_policy is not None and versus_value is not None:
        raise ValueError("study_table: compare against a policy or a value, not both")
    runs = {(str(value), policy): run for value, policy, run in values_runs}
    rows = []
    for value, policy, run in values_runs:
        row = {"study": study, "parameter": parameter, "value": value, "policy": policy,
               **_scalar_ci(run["rate"].mean(axis=1)), "horizon_slots": int(run["rate"].shape[1])}
        ref = None
        if versus_policy is not None and policy != versus_policy and (causal is None or policy in causal):
            ref = (str(value), versus_policy)
        elif versus_value is not None and str(value) != str(versus_value):
            ref = (str(versus_value), policy)
        row.update(dict.fromkeys(PAIRED_COLUMNS, np.nan))
        if ref is not None and ref in runs:
            row.update(_paired_gain(run, runs[ref], f"{study} at {value}, {policy} against {ref[1]} at {ref[0]}"),
                       paired_against=ref[1] if versus_policy is not None else ref[0])
        rows.append(row)
    table = pd.DataFrame(rows)
    return table.assign(identical_to=_identical_runs([(str(v), p, r["rate"]) for v, p, r in values_runs]))


def _paired_gain(run, reference, what):
    """Mean and t-based 95% CI over seeds of the per-seed difference of average throughputs."""
    if not np.array_equal(run["seeds"], reference["seeds"]):
        raise ValueError(f"study table: {what}: the runs' seeds differ, so they cannot be paired")
    mean, low, high, _ = mean_ci(run["rate"].mean(axis=1) - reference["rate"].mean(axis=1))
    return {"paired_gain_bps_hz_mean": float(mean), "paired_gain_bps_hz_ci_low": float(low),
            "paired_gain_bps_hz_ci_high": float(high)}


def _identical_runs(rates):
    """For each (value, policy, rate (S, N)): the first value of the same policy whose rate array
    is bit-identical to this one (its own value where it is that first one)."""
    first = {}
    for value, policy, rate in rates:
        first.setdefault((policy, rate.shape, rate.tobytes()), value)
    return [first[(policy, rate.shape, rate.tobytes())] for _, policy, rate in rates]


def setup_table(scenario, los_slot):
    """What fig1 draws, one row per item: buildings, user starts and ends, the cells in LoS of
    each user at `los_slot`, the UAV's start."""
    sc = scenario
    k = np.arange(sc.n_users)
    los_user, los_cell = np.nonzero(sc.los[los_slot])  # (user, cell) pairs in LoS
    return pd.concat([
        pd.DataFrame({"item": "building", "x_m": sc.buildings[:, 0], "y_m": sc.buildings[:, 1],
                      "x2_m": sc.buildings[:, 2], "y2_m": sc.buildings[:, 3], "value": sc.buildings[:, 4]}),
        pd.DataFrame({"item": "user_start", "x_m": sc.users_xy[0, :, 0], "y_m": sc.users_xy[0, :, 1], "value": k}),
        pd.DataFrame({"item": "user_end", "x_m": sc.users_xy[-1, :, 0], "y_m": sc.users_xy[-1, :, 1], "value": k}),
        pd.DataFrame({"item": "los_cell_user", "x_m": sc.grid.centres[los_cell, 0],
                      "y_m": sc.grid.centres[los_cell, 1], "value": los_user}),
        pd.DataFrame({"item": "uav_start", "x_m": [sc.grid.centres[sc.start_cell, 0]],
                      "y_m": [sc.grid.centres[sc.start_cell, 1]], "value": [0]}),
    ], ignore_index=True)


# --- the city ensemble -------------------------------------------------------------------------


def _nested_columns(values, resamples, rng, prefix="throughput_bps_hz"):
    """Mean and nested (cities, then seeds) 95% CI at every point of (B, S, points) `values`."""
    mean, low, high = nested_mean_ci_curve(values, resamples=resamples, rng=rng)
    return {f"{prefix}_mean": mean, f"{prefix}_ci_low": low, f"{prefix}_ci_high": high,
            "n_cities": values.shape[0], "n_seeds": values.shape[1]}


def ensemble_convergence_table(summaries, policies, window_slots, stride_slots, block_slots, resamples, rng):
    """Moving-average throughput against the slot over a city ensemble: mean and 95% CI over
    cities, then seeds within them, every `stride_slots` slots (rounded up to whole blocks).

    A trailing moving average over ``window_slots`` (a multiple of the block) taken at a block's
    last slot is the mean of the window's blocks, so the curve is exact at those slots.

    Parameters
    ----------
    summaries : dict with ``blocks__<policy>`` (B, S, N / block) for every policy, bps/Hz
    policies : sequence of str
    window_slots, stride_slots, block_slots : int
    resamples : int
        Bootstrap resamples of every point's CI.
    rng : numpy.random.Generator
        One generator for the whole table, drawn policy after policy.

    Returns
    -------
    DataFrame with ``policy, slot, throughput_bps_hz_{mean,ci_low,ci_high}, n_cities, n_seeds``
    (``n_seeds`` per city)
    """
    if window_slots % block_slots:
        raise ValueError(f"figures.moving_average_slots ({window_slots}) must be a multiple of "
                         f"cities.block_slots ({block_slots})")
    window, stride = window_slots // block_slots, -(-stride_slots // block_slots)
    frames = []
    for policy in policies:
        ma = moving_average(summaries[f"blocks__{policy}"], window, axis=-1)  # (B, S, blocks)
        points = np.arange(stride - 1, ma.shape[-1], stride)
        if points[-1] != ma.shape[-1] - 1:
            points = np.append(points, ma.shape[-1] - 1)
        frames.append(pd.DataFrame({"policy": policy, "slot": (points + 1) * block_slots - 1,
                                    **_nested_columns(ma[..., points], resamples, rng)}))
    return pd.concat(frames, ignore_index=True)


def ensemble_duration_table(summaries, policies, resamples, rng):
    """Average throughput over the first N slots over a city ensemble, per policy and N: mean and
    95% CI over cities, then seeds within them.

    Parameters
    ----------
    summaries : dict with ``prefix__<policy>`` (B, S, D) for every policy, bps/Hz, and
        ``durations`` (D,), the flight durations N of the prefixes, slots
    resamples, rng : as in :func:`ensemble_convergence_table`
    """
    frames = [pd.DataFrame({"policy": policy, "duration_slots": np.asarray(summaries["durations"], dtype=np.int64),
                            **_nested_columns(summaries[f"prefix__{policy}"], resamples, rng)})
              for policy in policies]
    return pd.concat(frames, ignore_index=True)
