"""Compiled block draws from the name-keyed streams of :mod:`uavmaneuver.core.streams`.

The compiled loops step SFC64 and numpy's ziggurat themselves, drawing exactly the numbers
``Generator.standard_normal`` and ``Generator.random`` would, in the same order; tests check the
identity. SFC64 needs only 64-bit adds, shifts and rotations, so one step compiles to a few
instructions, and with the states laid out by stream (:func:`~uavmaneuver.core.streams.states`) the
block draws (:func:`standard_normal_block`, :func:`uniform_block`) take one number from each of S
streams in a loop the compiler vectorises. numpy's own fill, one stream and one call at a time,
is several times slower.
"""

import math

import numpy as np
from numba import int64, uint64
from numba.np.random._constants import fi_double, ki_double, wi_double, ziggurat_nor_inv_r, ziggurat_nor_r

from .jit import njit

_TO_UNIT = 1.0 / 9007199254740992.0  # 2^-53
_MANTISSA = uint64(0x000FFFFFFFFFFFFF)


@njit(inline="always")
def _step(state, s):  # pragma: no cover (compiled)
    """One SFC64 step of stream `s` (numpy's sfc64_next)."""
    a, b, c, counter = state[0, s], state[1, s], state[2, s], state[3, s]
    out = a + b + counter
    state[0, s] = b ^ (b >> uint64(11))
    state[1, s] = c + (c << uint64(3))
    state[2, s] = ((c << uint64(24)) | (c >> uint64(40))) + out
    state[3, s] = counter + uint64(1)
    return out


@njit(inline="always")
def _layer(r):  # pragma: no cover (compiled)
    """Ziggurat layer, |x| bits and candidate x of a 64-bit draw (numpy's random_standard_normal)."""
    idx = r & uint64(0xFF)
    r >>= uint64(8)
    rabs = (r >> uint64(1)) & _MANTISSA
    sign = 1.0 - 2.0 * int64(r & uint64(1))  # a product, not a branch: the sign is a coin flip
    return idx, rabs, sign * (int64(rabs) * wi_double[idx])  # 52 bits: exact as int64


@njit(inline="always")
def uniform(state, s):  # pragma: no cover (compiled)
    """The next uniform in [0, 1) of stream `s`: ``Generator.random()``."""
    return int64(_step(state, s) >> uint64(11)) * _TO_UNIT


@njit
def _finish_normal(state, s, r):  # pragma: no cover (compiled)
    """numpy's ziggurat from its first 64-bit draw `r` on: accept, or test the wedge or tail
    with further draws of stream `s`, and start over on rejection."""
    while True:
        idx, rabs, x = _layer(r)
        if rabs < ki_double[idx]:
            return x
        if idx == 0:  # the tail beyond ziggurat_nor_r
            while True:
                xx = -ziggurat_nor_inv_r * math.log1p(-uniform(state, s))
                yy = -math.log1p(-uniform(state, s))
                if yy + yy > xx * xx:
                    return -(ziggurat_nor_r + xx) if (rabs >> uint64(8)) & uint64(1) else ziggurat_nor_r + xx
        elif (fi_double[idx - 1] - fi_double[idx]) * uniform(state, s) + fi_double[idx] < math.exp(-0.5 * x * x):
            return x
        r = _step(state, s)


@njit
def _standard_normals(state, out, first):  # pragma: no cover (compiled)
    """The next standard normal of every stream into `out` (S,); `first` (S,) uint64 is scratch.

    The common case (99.3% of draws) runs for all streams in one vectorised pass; the streams
    whose first draw the ziggurat rejects finish theirs one by one.
    """
    rejected = 0
    for s in range(out.shape[0]):
        first[s] = r = _step(state, s)
        idx, rabs, out[s] = _layer(r)
        rejected += rabs >= ki_double[idx]
    if rejected:
        for s in range(out.shape[0]):
            idx, rabs, _ = _layer(first[s])
            if rabs >= ki_double[idx]:
                out[s] = _finish_normal(state, s, first[s])


@njit(cache=True)
def standard_normal_block(state, n):  # pragma: no cover (compiled)
    """The next `n` standard normals of each of the S streams of `state`, as an (n, S) array."""
    out = np.empty((n, state.shape[1]))
    first = np.empty(state.shape[1], np.uint64)
    for i in range(n):
        _standard_normals(state, out[i], first)
    return out


@njit(cache=True)
def uniform_block(state, n):  # pragma: no cover (compiled)
    """The next `n` uniforms in [0, 1) of each of the S streams of `state`, as an (n, S) array."""
    out = np.empty((n, state.shape[1]))
    for i in range(n):
        for s in range(state.shape[1]):
            out[i, s] = uniform(state, s)
    return out
