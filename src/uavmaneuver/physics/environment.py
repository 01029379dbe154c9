"""Channel realisations for a batch of seeds, served in chunks of slots.

Every seed owns a stream keyed by (scenario, "channel", seed), shared by all policies: policies are
then compared on the same fading and shadowing (common random numbers), which makes paired
differences across seeds far less noisy, and a seed's draws do not depend on the batch it is in.
Each (slot, user) takes three standard normals (shadowing, fading I and Q) whatever the link's
state, so the cells a policy visits cannot shift the stream either.
"""

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from ..core.draws import standard_normal_block
from ..core.jit import njit
from ..core.streams import states, stream
from .channel import rician_gain


@dataclass
class Chunk:
    """Slots ``slot0 .. slot0 + T - 1`` of the environment.

    mean_snr, los : (T, K, L * C)  SNR without fading/shadowing given each link's state; LoS flags, per
        (slot, user, state): a state is (cell, level), level-major; with one level, the cell
    normals : (T, K, 3, S)  every seed's standard normals per (slot, user): shadowing, fading I, Q
    shadowing : (2, T, K, S)  log-normal shadowing if the link were NLoS (0) / LoS (1)
    coefficients : (2, 3)  :meth:`~uavmaneuver.physics.channel.SegmentedChannel.factor_coefficients`
    """

    slot0: int
    mean_snr: np.ndarray
    los: np.ndarray
    normals: np.ndarray
    shadowing: np.ndarray
    coefficients: np.ndarray

    @property
    def n_slots(self):
        return self.mean_snr.shape[0]

    @cached_property
    def factors(self):
        """Shadowing x fading of every (slot, user, seed) if the link were NLoS / LoS: (2, T, K, S)."""
        amplitude, scatter = (self.coefficients[:, j, None, None, None] for j in (1, 2))
        return self.shadowing * rician_gain(self.normals[:, :, 1], self.normals[:, :, 2], amplitude, scatter)

    def user_snr(self, t, cells):
        """Every user's received SNR (K, S) and LoS flag (K, S) at slot ``slot0 + t`` with the UAV
        of every seed at `cells` (S,)."""
        los = np.take(self.los[t], cells, axis=1)  # (K, S)
        return np.take(self.mean_snr[t], cells, axis=1) * np.where(los, self.factors[1, t], self.factors[0, t]), los

    def measure(self, t, cells):
        """Measured sum rate (bps/Hz) and number of users in LoS of every seed at slot ``slot0 + t``
        with the UAV at `cells` (S,)."""
        snr, los = self.user_snr(t, cells)
        return np.log2(1.0 + snr.sum(axis=0)), los.sum(axis=0)


class Environment:
    """The true segmented channel over a scenario for seeds `seeds`.

    The mean SNR of every (slot, user, cell) link is computed once here and shared by every run
    that uses this environment; only shadowing and fading are drawn, chunk by chunk.
    """

    def __init__(self, scenario, channel, seeds, root_seed, scenario_name, chunk_slots=512):
        self.scenario = scenario
        self.channel = channel
        self.seeds = np.asarray(seeds, dtype=int)
        self.root_seed = root_seed
        self.scenario_name = scenario_name
        self.chunk_slots = int(chunk_slots)
        self.mean_snr = np.empty(scenario.los.shape)  # (N, K, L * C)
        for lo in range(0, scenario.n_slots, self.chunk_slots):
            slots = np.arange(lo, min(lo + self.chunk_slots, scenario.n_slots))
            self.mean_snr[slots] = channel.mean_snr(scenario.los[slots], scenario.distances(slots))

    def chunks(self):
        """Yield :class:`Chunk` objects covering the horizon in order."""
        sc = self.scenario
        streams = states(stream(self.root_seed, self.scenario_name, "channel", int(s)) for s in self.seeds)
        coefficients = self.channel.factor_coefficients()
        for slot0 in range(0, sc.n_slots, self.chunk_slots):
            stop = min(slot0 + self.chunk_slots, sc.n_slots)
            # each stream in its own order (slot, user, normal): batching cannot change it
            normals = standard_normal_block(streams, (stop - slot0) * sc.n_users * 3).reshape(
                stop - slot0, sc.n_users, 3, len(self.seeds))
            shadowing = np.exp(coefficients[:, 0, None, None, None] * normals[:, :, 0])  # vectorised in numpy
            yield Chunk(slot0, self.mean_snr[slot0:stop], sc.los[slot0:stop], normals, shadowing, coefficients)


@njit(inline="always")
def fading(coefficients, los, z_real, z_imag):  # pragma: no cover (compiled)
    """Rician power gain of a link in state `los` (0 or 1) from its two fading normals; the
    compiled twin of :func:`~uavmaneuver.physics.channel.rician_gain`."""
    re, im = coefficients[los, 1] + coefficients[los, 2] * z_real, coefficients[los, 2] * z_imag
    return re * re + im * im
