"""Channel realisations for a batch of seeds, served in chunks of slots.

Every seed owns a stream keyed by (scenario, "channel", seed), shared by all policies: policies are
then compared on the same fading and shadowing (common random numbers), which makes paired
differences across seeds far less noisy, and a seed's draws do not depend on the batch it is in.
"""

from dataclasses import dataclass

import numpy as np

from .streams import stream


@dataclass
class Chunk:
    """Slots ``slot0 .. slot0 + T - 1`` of the environment.

    mean_snr, los : (T, K, C)  SNR without fading/shadowing given each link's state; LoS flags
    factor_los, factor_nlos : (T, K, S)  shadowing x fading per seed if the link were LoS / NLoS
    """

    slot0: int
    mean_snr: np.ndarray
    los: np.ndarray
    factor_los: np.ndarray
    factor_nlos: np.ndarray

    @property
    def n_slots(self):
        return self.mean_snr.shape[0]

    def rate(self, t, cells):
        """Measured sum rate (bps/Hz) of every seed at slot ``slot0 + t`` with the UAV at `cells` (S,)."""
        los = np.take(self.los[t], cells, axis=1)  # (K, S)
        snr = np.take(self.mean_snr[t], cells, axis=1) * np.where(los, self.factor_los[t], self.factor_nlos[t])
        return np.log2(1.0 + snr.sum(axis=0))


class Environment:
    """The true segmented channel over a scenario for seeds `seeds`.

    The mean SNR of every (slot, user, cell) link is computed once here and shared by every run
    that uses this environment; only shadowing and fading are drawn per chunk.
    """

    def __init__(self, scenario, channel, seeds, root_seed, scenario_name, chunk_slots=512):
        self.scenario = scenario
        self.channel = channel
        self.seeds = np.asarray(seeds, dtype=int)
        self.root_seed = root_seed
        self.scenario_name = scenario_name
        self.chunk_slots = int(chunk_slots)
        self.mean_snr = np.empty(scenario.los.shape)  # (N, K, C)
        for lo in range(0, scenario.n_slots, self.chunk_slots):
            slots = np.arange(lo, min(lo + self.chunk_slots, scenario.n_slots))
            self.mean_snr[slots] = channel.mean_snr(scenario.los[slots], scenario.distances(slots))

    def chunks(self):
        """Yield :class:`Chunk` objects covering the horizon in order."""
        sc, ch = self.scenario, self.channel
        gens = [stream(self.root_seed, self.scenario_name, "channel", int(s)) for s in self.seeds]
        z = np.empty((len(gens), self.chunk_slots, sc.n_users, 3))
        for slot0 in range(0, sc.n_slots, self.chunk_slots):
            stop = min(slot0 + self.chunk_slots, sc.n_slots)
            for i, g in enumerate(gens):  # each seed's stream in order: batching cannot change it
                g.standard_normal(out=z[i, : stop - slot0])
            zt = np.moveaxis(z[:, : stop - slot0], 0, -1)  # (T, K, 3, S) view
            yield Chunk(
                slot0,
                self.mean_snr[slot0:stop],
                sc.los[slot0:stop],
                np.ascontiguousarray(ch.los.random_factor(zt[:, :, 0], zt[:, :, 1], zt[:, :, 2])),
                np.ascontiguousarray(ch.nlos.random_factor(zt[:, :, 0], zt[:, :, 1], zt[:, :, 2])),
            )
