"""How the report writes a number, an interval, a config value and its unit.

Every number a table or sentence prints passes through :func:`format_number`, so that the claims
tables, the macros and the prose round alike; the config is flattened to key paths
(:func:`flatten_config`) for the report's setup table. Pure functions, no Snakemake.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from decimal import ROUND_HALF_UP, Decimal
from typing import Any

import numpy as np

__all__ = ["ci_text", "flatten_config", "format_number", "unit_of", "value_text"]

# Key-name suffix -> unit, following the project's "units in names" rule.
_UNIT_SUFFIXES = (
    ("_dbm", "dBm"), ("_dbi", "dBi"), ("_db", "dB"), ("_mps", "m/s"),
    ("_m_s", "m/s"), ("_km", "km"), ("_m", "m"), ("_s", "s"), ("_ms", "ms"),
    ("_hz", "Hz"), ("_mhz", "MHz"), ("_ghz", "GHz"), ("_deg", "deg"),
    ("_rad", "rad"), ("_w", "W"), ("_mw", "mW"), ("_bps_hz", "bps/Hz"),
    ("_slots", "slots"),
)


def format_number(value: Any, digits: int = 3) -> str:
    """Format a number for the text with ``digits`` significant figures.

    Integers print in full; floats are rounded to significant figures and never
    use exponent notation between 1e-4 and 1e6, so that the report reads
    ``0.0123`` rather than ``1.23e-02``. Missing values print as ``n/a``.

    Parameters
    ----------
    value : Any
        int, float, numpy scalar, or anything else (printed with ``str``).
    digits : int
        Significant figures for non-integers.

    Returns
    -------
    str
    """
    if value is None:
        return "n/a"
    if isinstance(value, (bool, np.bool_)):
        return "true" if value else "false"
    if isinstance(value, (int, np.integer)):
        return str(int(value))
    if isinstance(value, (float, np.floating)):
        return _format_float(float(value), digits)
    return str(value)


def _format_float(x: float, digits: int) -> str:
    """:func:`format_number` of a float: ``n/a``, ``inf``, an integer, a rounded decimal or exponent form."""
    if math.isnan(x):
        return "n/a"
    if math.isinf(x):
        return "inf" if x > 0 else "-inf"
    if x == 0:
        return "0"
    if x.is_integer() and abs(x) < 1e15:
        return str(int(x))
    magnitude = math.floor(math.log10(abs(x)))
    if -4 <= magnitude < 6:
        decimals = max(digits - 1 - magnitude, 0)
        # Half away from zero on the shortest decimal repr, as a reader expects.
        quantum = Decimal(1).scaleb(-decimals)
        text = f"{Decimal(repr(x)).quantize(quantum, rounding=ROUND_HALF_UP):f}"
        return text.rstrip("0").rstrip(".") if "." in text else text
    return f"{x:.{digits - 1}e}"


def ci_text(low: Any, high: Any) -> str:
    """An interval as every table and sentence writes it: ``"[0.12, 0.34]"``."""
    return f"[{format_number(low)}, {format_number(high)}]"


def value_ci_text(value: Any, low: Any, high: Any) -> str:
    """A value with its interval, as the sentences write it: ``"0.23 [0.12, 0.34]"``."""
    return f"{format_number(value)} {ci_text(low, high)}"


def flatten_config(config: Mapping[str, Any], prefix: str = "") -> list[tuple[str, Any]]:
    """Flatten a nested config into ``(dotted.key.path, value)`` pairs.

    Lists of dictionaries (for example building boxes) become one summary
    value, so the table stays one screen per section whatever the schema.

    Parameters
    ----------
    config : Mapping
        Nested dicts of scalars and lists.
    prefix : str
        Path of ``config`` itself; empty at the top.

    Returns
    -------
    list of (str, Any)
        In the mapping's own order (YAML order), depth first.
    """
    pairs: list[tuple[str, Any]] = []
    for key, value in config.items():
        path = f"{prefix}.{key}" if prefix else str(key)
        if isinstance(value, Mapping):
            if value:
                pairs.extend(flatten_config(value, path))
            else:
                pairs.append((path, "{}"))
        else:
            pairs.append((path, value))
    return pairs


def unit_of(path: str) -> str:
    """The unit a config key's name carries (``scenario.uav_height_m`` -> ``m``), "" when none; the
    longest suffix that matches wins (``_bps_hz`` before ``_hz``)."""
    leaf = path.rsplit(".", 1)[-1].lower()
    for suffix, unit in sorted(_UNIT_SUFFIXES, key=lambda s: -len(s[0])):
        if leaf.endswith(suffix) and len(leaf) > len(suffix):
            return unit
    return ""


def value_text(value: Any, max_items: int = 6, max_chars: int = 48) -> str:
    """A config value for one table cell: long strings cut, lists shortened to `max_items`, lists
    of mappings counted, so that the setup table stays short whatever the schema."""
    if isinstance(value, str):
        return value if len(value) <= max_chars else value[: max_chars - 3] + "..."
    if isinstance(value, (list, tuple)):
        if any(isinstance(v, (Mapping, list, tuple)) for v in value):
            return f"({len(value)} entries)"
        shown = ", ".join(format_number(v, 4) for v in value[:max_items])
        more = f", ... ({len(value)} items)" if len(value) > max_items else ""
        return f"[{shown}{more}]"
    if value is None:
        return "null"
    return format_number(value, 4)
