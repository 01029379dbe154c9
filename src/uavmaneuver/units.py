"""Decibel conversions: the single place where dB becomes linear scale."""

import numpy as np

_LN10_OVER_10 = np.log(10.0) / 10.0


def db_to_linear(value_db):
    """Power ratio in dB -> linear (works on scalars and arrays); exp is ~2x faster than 10**x."""
    return np.exp(np.asarray(value_db, dtype=float) * _LN10_OVER_10)


def dbm_to_watt(value_dbm):
    """Power in dBm -> watt."""
    return db_to_linear(value_dbm) * 1e-3
