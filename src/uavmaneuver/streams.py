"""Random streams derived from names, so results never depend on job order or batching."""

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
    return np.random.Generator(np.random.PCG64(np.random.SeedSequence(root_seed, spawn_key=key)))
