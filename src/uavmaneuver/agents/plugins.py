"""Bring your own agent: a learner written against a small numpy protocol, run by the pipeline
on the same seeds and channel draws as every built-in policy, or on the Gymnasium vector env.

The protocol (:class:`Agent`) is batched over seeds, like the vector environment and like the
pipeline's simulate jobs: one agent object holds the S seeds of a batch, one flight each, and is
called once per slot with every seed's cell and reward. It needs numpy only.

Where the agent's module must be: an entry ``module.path:ClassName`` is imported by name, with the
workflow's root folder (the one holding the Snakefile, where ``snakemake`` runs) first on the
module path, as every job has it; so ``examples/my_agent.py`` there is ``examples.my_agent``. A
module anywhere else must be importable on its own: an installed package, or its folder on
``PYTHONPATH``, which Snakemake's jobs inherit. The workflow imports every entry before it plans
a job (:func:`check_entry`), so a module it cannot find stops the run with that rule.
"""

import functools
import importlib
import inspect
from typing import Protocol

import numpy as np

from ..core.streams import stream
from ..physics.geometry import N_ACTIONS


class Agent(Protocol):
    """What a plug-in agent implements (a class; nothing to inherit).

    ``Agent(n_cells, n_actions, rngs, **params)`` builds the agent for S seeds: `n_cells` counts
    the UAV's states, the grid's cells times the altitude levels (with the paper's one level, the
    cells), `n_actions` the moves of the scenario's maneuver set
    (:mod:`uavmaneuver.physics.maneuvers`; the paper's five by default); `rngs` is a list
    of S numpy Generators, one per seed, from the pipeline's name-keyed streams (the agent's only
    source of randomness, so runs are reproducible and independent of batching), and `params`
    are the agent's own settings from the config.

    One agent object flies one episode per seed: N calls of :meth:`act`, one per slot.
    """

    def act(self, cells, rewards):
        """Choose every seed's next action.

        Parameters
        ----------
        cells : ndarray of int64, shape (S,)
            The UAV's state per seed at this slot, in ``0 .. n_cells - 1`` (read-only): its cell,
            or with several levels ``level * C + cell`` for a grid of C cells.
        rewards : ndarray of float64, shape (S,), or None
            Reward of the previous action (bps/Hz): the sum rate measured now at `cells`, minus
            ``learning.offgrid_penalty`` if that action tried to leave the grid or the levels. None on the first
            slot, where there is no previous action.

        An agent whose ``act`` also takes a ``symmetric_rates`` argument is given, as
        ``symmetric_rates`` (S,) float64, the slot's symmetric rate measured at `cells` (bps/Hz,
        :func:`~uavmaneuver.physics.noma.symmetric_rate`, no penalty): the reward of the fair learners.

        Returns
        -------
        actions : ndarray of int, shape (S,)
            In ``0 .. n_actions - 1``, the maneuver set's order (for ``four``, the paper's: hover,
            left, right, forward, backward).
            The action returned on the last slot is not flown.
        """

    # Optional: ``final_tables() -> ndarray, shape (S, C, A)``, e.g. the learned Q-tables, which
    # :meth:`PluginPolicy.final_tables` passes on.


def load_agent(entry):
    """The agent class named by `entry`, ``"module.path:ClassName"``; raises a ValueError naming
    the entry if it cannot be imported, is missing, is not a class or has no ``act``."""
    module_name, sep, attr = str(entry).partition(":")
    if not sep or not module_name or not attr:
        raise ValueError(f"agent entry {entry!r}: expected 'module.path:ClassName'")
    try:
        module = importlib.import_module(module_name)
    except ModuleNotFoundError as err:
        raise ValueError(f"agent entry {entry!r}: cannot import {module_name!r}: {err}; a plug-in's module is "
                         f"imported from the workflow's root folder (the one with the Snakefile: examples/my_agent.py "
                         f"is examples.my_agent) or from PYTHONPATH") from err
    except Exception as err:  # the user's module: any error in it means the entry is unusable
        raise ValueError(f"agent entry {entry!r}: cannot import {module_name!r}: {err}") from err
    try:
        obj = functools.reduce(getattr, attr.split("."), module)
    except AttributeError:
        raise ValueError(f"agent entry {entry!r}: module {module_name!r} has no attribute {attr!r}") from None
    if not inspect.isclass(obj):
        raise ValueError(f"agent entry {entry!r}: {attr} is a {type(obj).__name__}, not a class")
    if not callable(getattr(obj, "act", None)):
        raise ValueError(f"agent entry {entry!r}: class {attr} has no act(cells, rewards) method")
    return obj


def check_entry(entry, params=None):
    """:func:`load_agent`, and check that the class accepts ``(n_cells, n_actions, rngs, **params)``,
    without building it: cheap enough to run on every config before any job starts."""
    agent_class = load_agent(entry)
    try:
        inspect.signature(agent_class).bind(0, N_ACTIONS, [], **(params or {}))
    except TypeError as err:
        raise ValueError(f"agent entry {entry!r}: {agent_class.__name__}(n_cells, n_actions, rngs, "
                         f"**params) with params {sorted(params or {})}: {err}") from None
    return agent_class


def agent_streams(root_seed, scenario_name, policy_key, seeds):
    """The agent's generators, one per seed: the streams (scenario, policy_key, seed) that
    :func:`~uavmaneuver.agents.policies.simulate` hands every policy."""
    return [stream(root_seed, scenario_name, policy_key, int(s)) for s in seeds]


class PluginError(RuntimeError):
    """A plug-in agent failed while flying: the message names the policy, its seeds and the slot."""


def checked_actions(actions, n_seeds, name, n_actions=N_ACTIONS):
    """`actions` as an intp array (S,), or a ValueError saying what the agent returned instead:
    NaN, fractional values, floats holding whole numbers, a wrong shape or an action outside
    ``0 .. n_actions - 1``."""
    a = np.asarray(actions)
    if a.shape != (n_seeds,):
        raise ValueError(f"{name}.act must return {n_seeds} integer actions, shape ({n_seeds},); "
                         f"got dtype {a.dtype}, shape {a.shape}")
    if a.dtype.kind == "f":
        if np.isnan(a).any():
            raise ValueError(f"{name}.act returned NaN actions for {int(np.isnan(a).sum())} of {n_seeds} seeds "
                             f"(at positions {np.flatnonzero(np.isnan(a)).tolist()[:5]})")
        if not np.isfinite(a).all() or (a != np.round(a)).any():
            bad = a[~np.isfinite(a) | (a != np.round(a))]
            raise ValueError(f"{name}.act returned non-integer actions (e.g. {bad[0].item()!r}); it must return "
                             f"integers in 0..{n_actions - 1}")
        raise ValueError(f"{name}.act returned whole numbers as {a.dtype}; return integers (e.g. "
                         f"actions.astype(int))")
    if a.dtype.kind not in "iu":
        raise ValueError(f"{name}.act must return {n_seeds} integer actions, shape ({n_seeds},); "
                         f"got dtype {a.dtype}, shape {a.shape}")
    if a.min() < 0 or a.max() >= n_actions:
        raise ValueError(f"{name}.act returned actions {a.min()}..{a.max()}, outside 0..{n_actions - 1}")
    return a.astype(np.intp, copy=False)


class PluginPolicy:
    """A plug-in agent behind the slot-policy interface of :func:`~uavmaneuver.agents.policies.simulate`.

    The agent is built in :meth:`start` from the generators `simulate` derives for the policy key,
    and sees each slot's measured rate plus the penalty of its previous action, as
    :class:`~uavmaneuver.agents.online.OnlineQLearner` does.

    Parameters
    ----------
    agent_class : type
        A class following :class:`Agent`, e.g. from :func:`load_agent`.
    transitions : (ndarray, ndarray), shapes (S, A)
        Next state and off flag per (state, action): ``Scenario.transitions()``; S and A are the
        agent's `n_cells` and `n_actions`.
    offgrid_penalty : float
        bps/Hz subtracted from the reward of a move that tries to leave the grid.
    params : dict, optional
        The agent's keyword arguments.
    name : str, optional
        The policy's name, for errors (default: the class's name).
    seeds : sequence of int, optional
        The seeds it flies, for errors.
    """

    def __init__(self, agent_class, transitions, offgrid_penalty, params=None, *, name=None, seeds=None):
        self.agent_class, self.params = agent_class, dict(params or {})
        self.name, self.seeds = name or agent_class.__name__, seeds
        self.next_cell, off = transitions
        self.penalty = offgrid_penalty * off  # (S, A)

    def start(self, rngs):
        self.agent = self.agent_class(*self.next_cell.shape, list(rngs), **self.params)
        self.prev_penalty = None  # penalty of each seed's previous action; None before the first
        self.symmetric = "symmetric_rates" in inspect.signature(self.agent.act).parameters
        self.slot0 = 0

    def prepare(self, slot0, n_slots):
        self.slot0 = slot0

    def run_chunk(self, chunk, cells, rate_out, cell_out, los_out):
        """Serve every slot of `chunk`; fills rate_out, cell_out, los_out (T, S); returns the next cells."""
        for t in range(chunk.n_slots):
            rate, los_out[t] = chunk.measure(t, cells)
            rate_out[t], cell_out[t] = rate, cells
            rewards = None if self.prev_penalty is None else rate - self.prev_penalty
            cells.setflags(write=False)
            extra = {"symmetric_rates": self._symmetric_rates(chunk, t, cells)} if self.symmetric else {}
            try:
                actions = checked_actions(self.agent.act(cells, rewards, **extra), len(cells),
                                          self.agent_class.__name__, self.next_cell.shape[1])
            except Exception as err:  # the user's code: say where it failed
                raise PluginError(f"plug-in policy {self.name!r}{self._seeds()}, slot {self.slot0 + t}: "
                                  f"{type(err).__name__}: {err}") from err
            self.prev_penalty = self.penalty[cells, actions]
            cells = self.next_cell[cells, actions]
        return cells

    @staticmethod
    def _symmetric_rates(chunk, t, cells):
        from ..physics.noma import symmetric_rate

        return symmetric_rate(chunk.user_snr(t, cells)[0].T)

    def _seeds(self):
        if self.seeds is None or len(self.seeds) == 0:
            return ""
        return f", seeds {self.seeds[0]}-{self.seeds[-1]}" if len(self.seeds) > 1 else f", seed {self.seeds[0]}"

    def final_tables(self):
        """The agent's ``final_tables()``, or None if it has none."""
        final = getattr(self.agent, "final_tables", None)
        return None if final is None else final()


def run_plugin(entry, params, scenario, channel, seeds, *, root_seed, scenario_name, name, offgrid_penalty,
               chunk_slots=512, progress=None):
    """Simulate the plug-in agent `entry` as policy `name` for `seeds`: the arrays a run artifact
    holds, exactly as :func:`uavmaneuver.agents.runs.run_policy` returns them for a built-in policy."""
    from .runs import run_agent

    policy = PluginPolicy(load_agent(entry), scenario.transitions(), offgrid_penalty, params, name=name,
                          seeds=[int(s) for s in seeds])
    return run_agent(policy, name, scenario, channel, seeds, root_seed=root_seed, scenario_name=scenario_name,
                     chunk_slots=chunk_slots, progress=progress)
