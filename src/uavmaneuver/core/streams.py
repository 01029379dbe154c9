"""Random streams derived from names, so results never depend on job order or batching.

Every stream is numpy's SFC64 bit generator seeded by ``SeedSequence(root_seed, spawn_key=names)``.
Compiled loops draw from the same streams without calling back into numpy
(:mod:`uavmaneuver.core.draws`): they hold the states of S streams as the columns of a (4, S) uint64
array (:func:`states`). This module needs numpy only, so naming a stream costs no compiler.
"""

import hashlib

import numpy as np


def name_key(name):
    """A stable 32-bit integer for a name (Python's hash() is salted per process)."""
    return int.from_bytes(hashlib.sha256(str(name).encode()).digest()[:4], "little")


def stream(root_seed, *names):
    """Generator for the stream identified by `names`, e.g. (scenario, "channel", seed_index).

    Integers in `names` are used as they are, strings through :func:`name_key`.
    """
    key = tuple(n if isinstance(n, (int, np.integer)) else name_key(n) for n in names)
    return np.random.Generator(np.random.SFC64(np.random.SeedSequence(root_seed, spawn_key=key)))


def states(generators):
    """The SFC64 states of `generators` as a (4, S) uint64 array, for the compiled draws.

    A copy: compiled draws advance it, not the generators.
    """
    rows = []
    for g in generators:
        if not isinstance(g.bit_generator, np.random.SFC64):
            raise ValueError(f"compiled draws need SFC64 generators (see stream()), got {type(g.bit_generator).__name__}")
        rows.append(g.bit_generator.state["state"]["state"])
    return np.array(rows, dtype=np.uint64).reshape(-1, 4).T.copy()
