"""How the report names a claim and in which order it lists claims.

Claim ids are string labels ("5", "5a", "F2"); the report prints them as Roman numerals ("V",
"V(a)", "FII") and builds TeX macro names from them (``\\ClaimHoldsVa``), which take letters
only. Every table and sentence lists claims in :func:`uavmaneuver.analysis.claims.sort_key`'s
order (a claim before its parts), through :func:`in_claim_order`.
"""

from __future__ import annotations

import re
from typing import Any

import pandas as pd

from ..analysis.claims import series, sort_key, split_id

__all__ = ["claim_label", "claim_suffix", "in_claim_order", "macro_name", "to_roman"]

_DIGIT_WORDS = ("Zero", "One", "Two", "Three", "Four",
                "Five", "Six", "Seven", "Eight", "Nine")


def to_roman(number: int) -> str:
    """Upper-case Roman numeral of a positive integer.

    TeX control-word names cannot contain digits, so claim 3 becomes the
    suffix ``III`` in ``\\ClaimValueIII``.

    Parameters
    ----------
    number : int
        At least 1.

    Returns
    -------
    str
    """
    number = int(number)
    if number < 1:
        raise ValueError(f"Roman numerals need a positive integer, got {number}")
    out = []
    for value, letters in ((1000, "M"), (900, "CM"), (500, "D"), (400, "CD"),
                           (100, "C"), (90, "XC"), (50, "L"), (40, "XL"),
                           (10, "X"), (9, "IX"), (5, "V"), (4, "IV"), (1, "I")):
        count, number = divmod(number, value)
        out.append(letters * count)
    return "".join(out)


def claim_suffix(claim_id: Any) -> str:
    """Roman numeral of a claim id, with its series and part letters: ``"5"`` -> ``V``, ``"5a"`` -> ``Va``,
    ``"F2"`` -> ``FII``.

    Used in the report's tables and in macro names (``\\ClaimHoldsVa``), which take letters only.

    Parameters
    ----------
    claim_id : str or int
        A claim number with an optional part letter.

    Returns
    -------
    str
    """
    number, part = split_id(claim_id)
    return series(claim_id) + to_roman(number) + part


def claim_label(claim_id: Any) -> str:
    """How the prose names a claim: "V" for 5, "V(a)" for 5a, "FII" for F2."""
    number, part = split_id(claim_id)
    return series(claim_id) + to_roman(number) + (f"({part})" if part else "")


def macro_name(*parts: Any) -> str:
    """Build a TeX control-word name (letters only) from words and numbers.

    Words are split on non-letters and capitalised; digits are spelled out,
    because ``\\newcommand`` accepts letters only.

    Parameters
    ----------
    *parts : Any
        Pieces such as ``"cfg"``, ``"scenario.uav_height_m"``.

    Returns
    -------
    str
        For example ``CfgScenarioUavHeightM``.
    """
    words = []
    for part in parts:
        for token in re.findall(r"[A-Za-z]+|[0-9]", str(part)):
            if token.isdigit():
                words.append(_DIGIT_WORDS[int(token)])
            else:
                words.append(token[:1].upper() + token[1:])
    name = "".join(words)
    if not name:
        raise ValueError(f"no letters in macro name parts {parts!r}")
    return name


def in_claim_order(claims: pd.DataFrame) -> pd.DataFrame:
    """A claims table's rows in table order (a claim before its parts, "5" < "5a" < "10" < "F1"),
    ``claim_id`` as a string, index reset; every rendering lists claims through this.

    Raises
    ------
    ValueError
        When two rows share a claim id (a table would then show one claim twice).
    """
    out = claims.copy()
    out["claim_id"] = out["claim_id"].astype(str)
    if out["claim_id"].duplicated().any():
        raise ValueError("claim_id values must be unique")
    return out.sort_values("claim_id", key=lambda ids: ids.map(sort_key), kind="stable").reset_index(drop=True)
