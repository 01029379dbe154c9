"""The multiverse's check: a run's robustness verdicts and counts against the digest committed
under ``expected/<run>-multiverse.csv``.
"""

#: What ``expected/<run>-multiverse.csv`` commits of a run's robustness table: the verdict counts.
DIGEST_COLUMNS = ("claim_id", "holds_preregistered", "joint_holding", "joint_total", "flipped_by",
                  "favourable_spec_id", "holds_favourable_fresh", "verdict_preregistered", "joint_refuted",
                  "joint_not_shown", "verdict_favourable_fresh")


def robustness_digest(robustness):
    """The robustness table's verdicts and counts, one row per claim (no CI: they follow)."""
    return robustness[list(DIGEST_COLUMNS)].assign(claim_id=robustness["claim_id"].astype(str))


def compare_robustness(fresh, expected):
    """('identical' | 'different', one line per claim whose verdicts or counts changed; an expected
    table without a column the digest now has is different, with the column named)."""
    missing = [c for c in DIGEST_COLUMNS if c not in expected.columns]
    if missing:
        return "different", [f"the expected digest lacks {missing}: commit a fresh one (python -m uavmaneuver.report.digest "
                             "update results/<run>)"]
    fresh = robustness_digest(fresh).fillna("").astype(str).set_index("claim_id")
    expected = robustness_digest(expected).fillna("").astype(str).set_index("claim_id")
    if list(fresh.index) != list(expected.index):
        return "different", [f"claim ids {list(fresh.index)} differ from the expected {list(expected.index)}"]
    lines = [f"claim {i}: {c} {expected.loc[i, c]!r} expected, {fresh.loc[i, c]!r} now"
             for i in expected.index for c in expected.columns if fresh.loc[i, c] != expected.loc[i, c]]
    return ("different" if lines else "identical"), lines
