"""Every claim row's registered rule (:func:`uavmaneuver.analysis.claims.rule_of`) is the one
its claim function decides with: applied to the committed tables' intervals, it gives each row's
``holds`` flag, and a conjunction holds exactly when its parts do."""

from pathlib import Path

import pandas as pd
import pytest
import yaml

from uavmaneuver.analysis.claims import PARTS, Rule, rule_of

ROOT = Path(__file__).resolve().parents[1]


def _claims_cfg(name):
    cfg = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())["claims"]
    if name == "test":
        cfg.update(yaml.safe_load((ROOT / "config" / "test.yaml").read_text()).get("claims", {}))
    return cfg


@pytest.mark.parametrize("name", ["paper", "test"])
def test_each_row_holds_exactly_when_its_rule_says(name):
    table = pd.read_csv(ROOT / "expected" / f"{name}.csv", dtype={"claim_id": str})
    cfg = _claims_cfg(name)
    holds = dict(zip(table["claim_id"], table["holds"].astype(str) == "True"))
    for r in table.itertuples():
        rule = rule_of(r.claim_id, cfg)
        if rule is None:
            assert holds[r.claim_id] == all(holds[p] for p in PARTS[r.claim_id]), r.claim_id
            continue
        held, refuted = bool(rule.holds(r.ci_low, r.ci_high)), bool(rule.refuted(r.ci_low, r.ci_high))
        assert held == holds[r.claim_id], (r.claim_id, rule, r.ci_low, r.ci_high)
        if refuted:  # the deciding pair's own interval on the wrong side refutes the row
            assert r.verdict == "refuted", (r.claim_id, rule)


def test_rules_read_their_config_keys():
    cfg = {"rl_convergence_band_slots": [3000, 5000], "fair_equal_share_below": 0.7,
           "fair_sum_rate_loss_below": 0.2}
    assert rule_of("1", cfg) == Rule(band=(3000.0, 5000.0))
    assert rule_of("4", cfg) == Rule(0.5)
    assert rule_of("F1", cfg) == Rule(0.7, "below") and rule_of("F3", cfg) == Rule(0.2, "below")
    assert rule_of("5", cfg) is None and rule_of("7", cfg) == Rule()
