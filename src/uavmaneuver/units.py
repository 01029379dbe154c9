"""Decibel conversions: the single place where dB becomes linear scale."""

import numpy as np


def db_to_linear(value_db):
    """Power ratio in dB -> linear (works on scalars and arrays)."""
    return np.power(10.0, np.asarray(value_db, dtype=float) / 10.0)


def dbm_to_watt(value_dbm):
    """Power in dBm -> watt."""
    return db_to_linear(value_dbm) * 1e-3
