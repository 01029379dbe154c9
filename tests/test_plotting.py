"""Figures from small synthetic tables (no pipeline): legible at the report's print size (no text
below 7 pt, no two texts overlapping, tick labels included), titles that say what is drawn, its
scope, n and the horizon, no bars on truncated axes, one marker per design, verdict colours, and the
figure-specific fixes (legends, CIs, marks).

Print size: report.tex scales each figure into the box of the macro it is included with
(width and height, aspect ratio kept). plotting_style.PRINT_BOXES and FIGURE_BOX mirror report.tex;
the first test checks that they agree, the others measure every drawn text at that scale.
"""

import io
import re
from pathlib import Path

import matplotlib.colors
import matplotlib.image
import matplotlib.text
import numpy as np
import pandas as pd
import pytest
from matplotlib.container import BarContainer
from matplotlib.patches import Rectangle

from uavmaneuver import names
from uavmaneuver.analysis import claims as claim_text
from uavmaneuver.analysis.aggregate import locations_table, occupancy_table, study_table
from uavmaneuver.physics.geometry import Grid
from uavmaneuver.physics.scenario import Scenario
from uavmaneuver.report import (
    claim_labels,
    plotting,
    plotting_cities,
    plotting_designs,
    plotting_multiverse,
    plotting_sensitivity,
    plotting_studies,
    plotting_style,
    plotting_text,
)
from uavmaneuver.report.figure_names import INFERENCE_FIGURES, MANEUVER_FIGURES

REPORT_TEX = Path(__file__).parents[1] / "paper" / "report.tex"
#: The figures of the default run and the report (the multiverse's come with its own target, its
#: inference's named apart from the name registry).
PLOTTED = [*names.FIGURES.values(), *INFERENCE_FIGURES.values(), *MANEUVER_FIGURES.values()]
N_SEEDS, HORIZON = 5, 60  # main scenario
#: Fig. 4's durations as the default config flies them: on a log axis the last three crowd.
DURATIONS = (100, 250, 500, 1000, 2000, 4000, 7000, 10000)
N_CITIES, CITY_SEEDS = 6, 4  # the headline city ensemble
STUDY_SEEDS, STUDY_HORIZON = 3, 40
SEED_SHOWN = 2
PAPER_C, PAPER_D = 10.0, 0.6
rng = np.random.default_rng(7)


def ci(mean, half=0.3):
    mean = np.asarray(mean, float)
    return {"throughput_bps_hz_mean": mean, "throughput_bps_hz_ci_low": mean - half,
            "throughput_bps_hz_ci_high": mean + half}


def scenario():
    grid = Grid(area_m=100.0, n=10)
    t = np.linspace(0, 1, HORIZON)[:, None]
    users = np.stack([np.hstack([-40 + 80 * t, 0 * t - 30]), np.hstack([0 * t + 20, -40 + 80 * t]),
                      np.hstack([30 - 60 * t, 0 * t + 35])], axis=1)  # (N, K, 2)
    boxes = np.array([[-45, -20, -10, 10, 20.0], [5, 5, 40, 30, 30.0], [-30, 15, -5, 45, 25.0]])
    los = rng.random((HORIZON, 3, grid.n_cells)) < 0.3
    return Scenario(grid=grid, uav_height_m=30.0, start_cell=0, buildings=boxes, users_xy=users, los=los)


def policy_curves(policies, x_name, xs, n):
    rows = [pd.DataFrame({"policy": p, x_name: xs, **ci(5 + i + np.log1p(xs)), "n_seeds": n})
            for i, p in enumerate(policies)]
    return pd.concat(rows, ignore_index=True)


STUDY_POLICIES = ("rl", "enhanced_plos", "heuristic", "oracle")


def study_runs(values, policies, n, n_slots, same=()):
    """(value, policy, run) of synthetic runs: per-seed rates that differ by policy and value; the
    values in `same` share one run (bit-identical), as the mismatch study's cells may."""
    parts, shared = [], None
    for i, v in enumerate(values):
        for j, p in enumerate(policies):
            rate = 5 + j + 0.3 * i + np.random.default_rng(100 * i + j).normal(0, 0.5, (n, n_slots))
            if v in same:
                shared = rate if shared is None else shared
                rate = shared
            parts.append((v, p, {"rate": rate, "seeds": np.arange(n)}))
    return parts


def study(name, values, n=STUDY_SEEDS):
    parts = study_runs(list(values), STUDY_POLICIES, n, STUDY_HORIZON)
    return study_table(name, names.STUDIES[name], parts, versus_policy="heuristic", causal=STUDY_POLICIES[:3])


def learning():
    sets = {"paper": (0.3, 0.9, 0.9), "alpha0.6": (0.6, 0.9, 0.9), "gamma0.5": (0.3, 0.5, 0.9),
            "epsilon0.1": (0.3, 0.9, 0.1)}
    t = pd.DataFrame([(k, *v) for k, v in sets.items()], columns=["learning_set", "alpha", "gamma", "epsilon"])
    return t.assign(**ci(10 + 0.2 * np.arange(len(t))), n_seeds=N_SEEDS)


def regret():
    rows = []
    for ref in ("oracle", "static_best"):
        for i, p in enumerate(q for q in names.POLICIES if q != ref):
            m = -0.3 if (ref, p) == ("static_best", "oracle") else 0.5 + i
            rows.append({"policy": p, "reference": ref, "regret_bps_hz_mean": m, "regret_bps_hz_ci_low": m - 0.2,
                         "regret_bps_hz_ci_high": m + 0.2, "n_seeds": N_SEEDS, "regret_pct_mean": 10.0 * m})
    return pd.DataFrame(rows)


MISMATCH_C, MISMATCH_D = (5.0, 10.0, 15.0, 20.0), (0.2, 0.6, 1.0)
#: Cells whose synthetic runs are one and the same (bit-identical), as in the default run.
IDENTICAL = ("plosC5D0.6", "plosC10D0.6", "plosC10D1")


def mismatch():
    grid = [(c, d) for c in MISMATCH_C for d in MISMATCH_D]
    experts = [f"plosC{c:g}D{d:g}" for c, d in grid]
    parts = study_runs(experts, ["enhanced_plos"], STUDY_SEEDS, HORIZON, same=IDENTICAL)
    table = study_table("mismatch", names.STUDIES["mismatch"], parts, versus_value=f"plosC{PAPER_C:g}D{PAPER_D:g}")
    return table.assign(C=[c for c, _ in grid], D=[d for _, d in grid])


#: The regime map's levels: (built-up share, cities, seeds per city); the headline level has its own n.
LEVELS = ((0.1, 3, 2), (0.3, 3, 2), (0.5, N_CITIES, CITY_SEEDS))
#: Claim ids are string labels: part rows follow their parent.
CLAIM_IDS = ("1", "2", "3", "4", "5", "5a", "5b", "6", "6a", "6b", "7", "8")


def regime_table(verdict=True):
    """Regime-map rows, with a ``verdict`` column (three words) or, as tables written before it had
    one, ``holds`` only."""
    rows = []
    for a, n_cities, n_seeds in LEVELS:
        for i, c in enumerate(CLAIM_IDS):
            k = (i + int(10 * a)) % (n_cities + 1)
            share = k / n_cities
            word = "holds" if k == n_cities else "refuted" if k == 0 else "not shown"
            rows.append({"built_share": a, "claim_id": c, "claim": f"Claim {c}, whose text is long enough to wrap "
                         "onto a second line of the label.", "share_of_cities_holding": share,
                         "share_ci_low": max(0.0, share - 0.3), "share_ci_high": min(1.0, share + 0.2),
                         "holds": k == n_cities, "n_cities": n_cities, "n_seeds": n_seeds,
                         **({"verdict": word} if verdict else {})})
    return pd.DataFrame(rows)


def ensemble_curves(x_name, xs, policies):
    return policy_curves(policies, x_name, xs, CITY_SEEDS).assign(n_cities=N_CITIES)


def locations_inputs(sc):
    runs = {p: {"cell": rng.integers(0, sc.grid.n_cells, (N_SEEDS, HORIZON)),
                "los_users": rng.integers(0, 3, (N_SEEDS, HORIZON))} for p in names.LEARNERS}
    return locations_table(sc, runs, [30, 45, 52, 59], SEED_SHOWN), occupancy_table(sc, runs["enhanced_plos"], 30)


FAIR_DESIGNS = list(names.CITY_POLICIES + names.FAIR_POLICIES)


def fairness_table():
    """The fairness table's design totals (uavmaneuver.analysis.fairness.TABLE_COLUMNS) for every design."""
    rows = []
    for p in FAIR_DESIGNS:
        for metric, centre in (("sum_rate", 9.0), ("worst_user_rate", 1.5), ("jain_index", 0.8)):
            v = centre + rng.normal(0, 0.1 * centre)
            rows.append({"policy": p, "metric": metric, "user": -1, "value": v, "ci_low": v - 0.05 * centre,
                         "ci_high": v + 0.05 * centre, "unit": "", "n_cities": N_CITIES, "n_seeds": CITY_SEEDS})
    return pd.DataFrame(rows)


def profile_table():
    """Performance profiles of every design against both references, as
    aggregates/performance_profile.csv holds them (101 thresholds, shares falling from 1 to 0)."""
    rows = []
    for ref in ("heuristic", "oracle"):
        taus = np.linspace(0.5, 1.3, 101)
        for i, d in enumerate(FAIR_DESIGNS):
            share = 1 / (1 + np.exp((taus - 0.7 - 0.04 * i) / 0.05))
            share[-1] = 0.0
            rows.append(pd.DataFrame({"design": d, "reference": ref, "tau": taus, "share": share,
                                      "ci_low": np.clip(share - 0.1, 0, 1), "ci_high": np.clip(share + 0.1, 0, 1),
                                      "n_cities": N_CITIES, "n_seeds": CITY_SEEDS}))
    return pd.concat(rows, ignore_index=True)


#: The claim rows of aggregates/city_effects.csv as the default run has them (1-21 with the parts).
EFFECT_CLAIMS = ("1", "2", "3", "4", "5", "5a", "5b", "6", "6a", "6b", "7", "8", *map(str, range(9, 22)))
CLAIMS_CFG = {"rl_convergence_band_slots": [2000, 6000], "fair_equal_share_below": 0.5, "fair_sum_rate_loss_below": 0.1}


def city_effects_table(family="dense_urban_40m"):
    """aggregates/city_effects.csv for the headline family (and a map level, which fig10 leaves out):
    every claim row's effect per city with its interval and verdict, in the claims' units."""
    g = np.random.default_rng(21)
    rows = []
    for fam, n in ((family, N_CITIES), ("built0.3", 2)):
        for c in EFFECT_CLAIMS:
            scale = {"1": 4000.0, "2": 1500.0, "3": 1500.0, "4": 0.3}.get(c, 1.0)
            effect = g.normal(0.2 * scale, scale, n)
            half = np.abs(g.normal(0.5 * scale, 0.2 * scale, n))
            word = np.where(effect - half > 0, "holds", np.where(effect + half < 0, "refuted", "not shown"))
            rows.append(pd.DataFrame({"city": np.arange(n), "claim_id": c, "effect": effect, "ci_low": effect - half,
                                      "ci_high": effect + half, "verdict": word, "unit": claim_text.unit(c),
                                      "n_seeds": CITY_SEEDS, "family": fam}))
    return pd.concat(rows, ignore_index=True)


MV_SPECS, MV_CITIES, MV_SEEDS = 64, 8, 8  # the multiverse's joint design
#: Band of claim 1 in the synthetic claims table.
BAND = (2000.0, 6000.0)


def claim_definitions():
    """A headline claims table's ``claim_id, definition`` for the paper's claims and their parts,
    each definition ending in its rule as the claims engine words it (claims.TEXT)."""
    ids = [c for c in claim_text.TEXT if c[0].isdigit() and claim_text.source(c) == "paper"]
    rules = [claim_text.TEXT[c][3].format(lo=int(BAND[0]), hi=int(BAND[1]), short=100, long=10000) for c in ids]
    return pd.DataFrame({"claim_id": ids, "definition": [f"a measure; pooled: 95% CI; {r}" for r in rules]})


def specifications_table():
    """A ``specifications.csv`` of the default config's choices: the pre-registered reading and 64
    joint specifications with random readings, every paper claim and part; a conjunctive claim
    carries one part's interval (claim 6 that of 6a, claim 5 that of 5a) and its own verdict, which
    is the conjunction's (6 never holds, since 6b never does)."""
    from uavmaneuver.analysis.multiverse import Choices
    from uavmaneuver.pipeline.validation import layered_config

    rng = np.random.default_rng(11)  # the same table at every call
    choices = Choices.from_config(layered_config())
    every = {**choices.simulation, **choices.analysis}
    picks = {path: [values[i] for i in rng.integers(0, len(values), MV_SPECS)] for path, values in every.items()}
    rows = []
    for design, n in (("joint", MV_SPECS), ("preregistered", 1)):
        readings = picks if design == "joint" else {path: [values[0]] for path, values in every.items()}
        ids = [f"s{i}" for i in range(n)] if design == "joint" else ["pre"]
        parts = {}
        for claim in ("1", "2", "3", "4", "5a", "5b", "6a", "6b", "7", "8"):
            centre = {"1": 4000.0, "4": 0.5}.get(claim, 0.0)
            value = centre + rng.normal(0, 1, n) * (2000 if claim == "1" else 0.3 if claim == "4" else 1)
            half = np.abs(rng.normal(0, 0.5, n)) * (1000 if claim == "1" else 0.2 if claim == "4" else 1)
            parts[claim] = (value, value - half, value + half)
        parts["6b"] = (parts["6b"][0] - 10, parts["6b"][1] - 10, parts["6b"][2] - 10)  # 6b never holds
        parts["5"], parts["6"] = parts["5a"], parts["6a"]
        words = {}
        for claim, (value, low, high) in parts.items():  # the parts first, then the claims they decide
            rule = claim_threshold_of(claim)
            holds, refuted = (low > rule[0]) & (high < rule[1]), (high < rule[0]) | (low > rule[1])
            words[claim] = np.where(holds, "holds", np.where(refuted, "refuted", "not shown"))
            if claim in ("5", "6"):  # a conjunction: holds if both parts do, refuted if one is
                both = [words[claim + "a"], words[claim + "b"]]
                words[claim] = np.where((both[0] == "holds") & (both[1] == "holds"), "holds",
                                        np.where((both[0] == "refuted") | (both[1] == "refuted"), "refuted", "not shown"))
            rows.append(pd.DataFrame({"spec_id": ids, "design": design, **readings, "claim_id": claim, "source": "paper",
                                      "value": value, "ci_low": low, "ci_high": high, "holds": words[claim] == "holds",
                                      "verdict": words[claim], "n_cities": MV_CITIES, "n_seeds": MV_SEEDS,
                                      "share_of_cities_holding": 0.5}))
    return pd.concat(rows, ignore_index=True), choices


def claim_threshold_of(claim):
    return {"1": BAND, "4": (0.5, np.inf)}.get(claim.rstrip("ab"), (0.0, np.inf))


def specification_curve_inputs():
    """The specification curve's rows (plotting.specification_rows of curve_table) and choices."""
    from uavmaneuver.analysis.multiverse import curve_table

    specs, choices = specifications_table()
    rows = plotting.specification_rows(curve_table(specs, choices), specs,
                                       lambda claim: claim_text.rule_of(claim, CLAIMS_CFG))
    return rows, choices


PAPER_IDS = [str(i) for i in range(1, 9)]


def sensitivity_table():
    """A decision-sensitivity table of every choice of the default config for claims 1 to 8 (one
    claim whose effect does not vary: no shares) and one of ours, which the figure leaves out."""
    from uavmaneuver.analysis.multiverse_inference import RESIDUAL

    choices = [*layered_multiverse()["choices"], *layered_multiverse()["analysis"], RESIDUAL]
    shares = np.random.default_rng(11).dirichlet(np.ones(len(choices)), size=len(PAPER_IDS) + 1)
    shares[2] = np.nan
    return pd.DataFrame([{"claim_id": c, "choice": k, "variance_share": v} for c, row in zip([*PAPER_IDS, "9"], shares)
                         for k, v in zip(choices, row)])


def layered_multiverse():
    from uavmaneuver.pipeline.validation import layered_config

    return layered_config()["multiverse"]


def maneuver_tables():
    """fig8's inputs: every design under both sets (``maneuvers/designs.csv``) and one flight's
    altitude per block (``maneuvers/altitude.csv``)."""
    designs = ("rl", "enhanced_plos", "heuristic", "oracle", "dqn", "enhanced_dqn")
    rows = []
    for s in ("four", "full"):
        for d in designs:
            t, g = 10 + rng.random(), 0.0 if d == "oracle" else rng.random()
            rows.append({"set": s, "design": d, "throughput": t, "throughput_ci_low": t - 0.2, "throughput_ci_high": t + 0.2,
                         "regret": g, "regret_ci_low": g * 0.8, "regret_ci_high": g * 1.2,
                         "mean_altitude_m": np.nan if s == "four" else 100 + 10 * rng.random(),
                         "n_cities": N_CITIES, "n_seeds": CITY_SEEDS})
    blocks = np.arange(HORIZON // 5) * 5
    altitude = pd.concat([pd.DataFrame({"city": 0, "seed": 0, "design": d, "slot": blocks,
                                        "altitude_m": 100 + 10 * rng.integers(0, 3, len(blocks))}) for d in designs])
    return pd.DataFrame(rows), altitude


def _changes():
    from uavmaneuver.ensembles.studies import changes_phrase
    from uavmaneuver.pipeline.validation import layered_config

    config = layered_config()
    return {s: changes_phrase(config, s) for s in names.STUDIES}


#: What each study changes beside its parameter, as the default config's figures say it.
CHANGES = _changes()


def build(name):
    sc = scenario()
    main = {"horizon_slots": HORIZON}
    if name == "fig1_setup":
        return plotting.fig1_setup(sc, 0, n_seeds=N_SEEDS, **main)
    if name == "fig2_convergence":
        t = policy_curves(names.CONVERGENCE_POLICIES, "slot", np.arange(0, HORIZON, 5), N_SEEDS)
        return plotting.fig2_convergence(t, names.CONVERGENCE_POLICIES, **main)
    if name == "fig2_ensemble":
        t = ensemble_curves("slot", np.arange(4, HORIZON, 5), names.CONVERGENCE_POLICIES)
        return plotting.fig2_ensemble(t, names.CONVERGENCE_POLICIES, **main)
    if name == "fig3_locations":
        loc, occ = locations_inputs(sc)
        return plotting.fig3_locations(sc, loc, occ, names.SHOWCASE_LEARNER, representative_seed=SEED_SHOWN,
                                       n_seeds=N_SEEDS, occupancy_from_slot=30, **main)
    if name == "fig4_duration":
        t = policy_curves(names.DURATION_POLICIES, "duration_slots", np.array(DURATIONS), N_SEEDS)
        return plotting.fig4_duration(t, names.DURATION_POLICIES, **main)
    if name == "fig4_ensemble":
        t = ensemble_curves("duration_slots", np.array(DURATIONS), names.DURATION_POLICIES)
        return plotting.fig4_ensemble(t, names.DURATION_POLICIES, **main)
    if name == "fig5_learning":
        return plotting.fig5_learning(learning(), **main)
    if name == "fig6_regret":
        return plotting.fig6_regret(regret(), **main)
    if name == "study_mismatch":
        return plotting.study_mismatch(mismatch(), paper_C=PAPER_C, paper_D=PAPER_D, changes=CHANGES["mismatch"])
    if name == "study_speed":
        return plotting.study_speed(study("speed", [0, 0.02, 0.05, 0.1]), changes=CHANGES["speed"])
    if name == "study_users":
        return plotting.study_users(study("users", [1, 2, 3, 4, 5, 6]), changes=CHANGES["users"])
    if name == "study_density":
        return plotting.study_density(study("density", [0.25, 0.5, 0.75, 1.0], n=2 * STUDY_SEEDS), layouts=2,
                                      changes=CHANGES["density"])
    if name == "regime_map":
        return plotting.regime_map(regime_table(), **main)
    if name == "fig7_fairness":
        return plotting.fig7_fairness(fairness_table(), FAIR_DESIGNS, **main)
    if name == "fig9_profiles":
        return plotting.fig9_profiles(profile_table(), FAIR_DESIGNS, **main)
    if name == "fig10_city_effects":
        drawn = plotting.city_effects_drawn(city_effects_table(), "dense_urban_40m",
                                            lambda claim: claim_text.rule_of(claim, CLAIMS_CFG))
        return plotting.fig10_city_effects(drawn, **main)
    if name == "multiverse":
        table, choices = specification_curve_inputs()
        return plotting.specification_curve(table, choices, n_cities=MV_CITIES, n_seeds=MV_SEEDS, **main)
    if name == "decision_sensitivity":
        labels = {c: f"claim {claim_labels.claim_label(c)}" for c in PAPER_IDS}
        return plotting_sensitivity.decision_sensitivity(sensitivity_table(), labels, MV_SPECS, MV_CITIES, MV_SEEDS,
                                                         **main)
    if name == "fig8_maneuvers":
        return plotting.fig8_maneuvers(*maneuver_tables(), **main)
    raise KeyError(f"no synthetic inputs for figure {name}: add them to tests/test_plotting.py")


def render(fig):
    """Draw `fig` as save_figure does; return the texts drawn (artist, string, size in pt) and
    the saved size in inches."""
    drawn, original = {}, matplotlib.text.Text.draw

    def recording(self, renderer):
        if self.get_visible() and self.get_text().strip():
            drawn[id(self)] = (self, self.get_text(), self.get_fontsize())
        return original(self, renderer)

    matplotlib.text.Text.draw = recording
    try:
        buf = io.BytesIO()
        fig.savefig(buf, format="png", dpi=100, bbox_inches="tight", pad_inches=0.02)
    finally:
        matplotlib.text.Text.draw = original
    height_px, width_px = matplotlib.image.imread(io.BytesIO(buf.getvalue())).shape[:2]
    return list(drawn.values()), (width_px / 100, height_px / 100)


@pytest.fixture(scope="module")
def figures():
    built = {name: build(name) for name in PLOTTED}
    yield {name: (fig, *render(fig)) for name, fig in built.items()}
    for fig in built.values():
        plotting_style.plt.close(fig)


def report_boxes():
    """figure name -> (width, height) in inches of its box in report.tex, read from its macros."""
    tex = re.sub(r"(?<!\\)%.*", "", REPORT_TEX.read_text())  # without comments
    macros = {}
    for m in re.finditer(r"\\newcommand\{\\(fig\w+)\}\[1\]\{\s*\\includegraphics\[width=([\d.]*)\\linewidth,"
                         r"height=([\d.]+)\\textheight,keepaspectratio\]\{#1\}\}", tex):
        macros[m[1]] = [float(m[2] or 1), float(m[3])]
    pair = re.search(r"\\begin\{minipage\}\[t\]\{([\d.]+)\\linewidth\}\s*\\centering\\fighalf", tex)
    macros["fighalf"][0] *= float(pair[1])
    used = {m[2]: m[1] for m in re.finditer(r"\\(figfull|figwide|figpage)\{(\w+)\}", tex)}
    used |= {m[1]: "fighalf" for m in re.finditer(r"\\figpair\{(\w+)\}", tex)}
    used |= {m[1]: "fighalf" for m in re.finditer(r"\}\{fig:\w+\}\s*\{(\w+)\}", tex)}
    return macros, used


def test_print_boxes_match_report_tex():
    """Every figure is drawn for the box report.tex prints it in; one the report names as a file
    (names.REPORT_FILE_FIGURES) for a box of the report's own, as if it printed it."""
    macros, used = report_boxes()
    drawn = {name: box for name, box in plotting_style.FIGURE_BOX.items() if name not in names.REPORT_FILE_FIGURES}
    assert used == drawn
    assert set(PLOTTED) == set(used) | set(names.REPORT_FILE_FIGURES)
    assert set(names.REPORT_FILE_FIGURES) <= set(plotting_style.FIGURE_BOX)
    for macro, share in plotting_style.PRINT_BOXES.items():
        assert macros[macro] == pytest.approx(list(share)), macro
    assert f"margin={plotting_style.MARGIN_MM}mm" in REPORT_TEX.read_text() and "a4paper" in REPORT_TEX.read_text()


@pytest.mark.parametrize("name", PLOTTED)
def test_text_at_least_7pt_at_print_size(figures, name):
    _, drawn, (w, h) = figures[name]
    box_w, box_h = plotting_style.print_box_in(name)
    scale = min(box_w / w, box_h / h)
    small = sorted({(round(size * scale, 2), text) for _, text, size in drawn if size * scale < 7.0})
    assert not small, f"{name}: {w:.2f} x {h:.2f} in printed at {scale:.2f}: text below 7 pt: {small[:5]}"


@pytest.mark.parametrize("name", PLOTTED)
def test_states_n_and_horizon(figures, name):
    """n and the horizon as the tables hold them: a study's horizon is the slots of its runs (the
    mismatch study's are the main scenario's), the regime map gives each level's own n."""
    _, drawn, _ = figures[name]
    text = " ".join(t for _, t, _ in drawn)
    n, horizon = (N_SEEDS, HORIZON) if name.startswith("fig") else (STUDY_SEEDS, STUDY_HORIZON)
    if name in ("study_mismatch", "regime_map"):
        horizon = HORIZON  # flown on the main scenario's horizon
    if name == "study_density":
        n = 2 * STUDY_SEEDS  # seeds x layouts, from the table's n_seeds
    if name in names.CITY_FIGURES or name in ("fig7_fairness", "fig8_maneuvers"):
        n = rf"{N_CITIES} cities \u00d7 {CITY_SEEDS} seeds"
    if name in ("multiverse", "decision_sensitivity"):
        n, horizon = rf"{MV_CITIES} cities \u00d7 {MV_SEEDS} seeds", HORIZON
    if name == "regime_map":  # each level's own n, under its share
        n = "|".join(rf"{a:g}\nn = {c}\n{s} seeds\b" for a, c, s in LEVELS)
        assert len(re.findall(n, "\n".join(t for _, t, _ in drawn))) == len(LEVELS), text[:300]
    else:
        assert re.search(rf"\bn = {n}\b", text), f"{name} does not state n = {n}: {text[:300]}"
    assert re.search(rf"\bhorizon {horizon} slots\b", text), f"{name} does not state the horizon {horizon}"


def _title(fig):
    return " ".join(t.get_text() for t in [fig._suptitle, *(ax.title for ax in fig.axes)] if t is not None)


@pytest.mark.parametrize("name", PLOTTED)
def test_title_says_what_is_drawn_and_on_what(figures, name):
    """Every title names its scope: the illustrative city, the number of headline cities (from the
    table), a study by name (its note says what else it changes) or the level's cities."""
    fig, drawn, _ = figures[name]
    title = _title(fig).replace("\n", " ")
    scope = {"fig2_ensemble": f"{N_CITIES} headline cities", "fig4_ensemble": f"{N_CITIES} headline cities",
             "fig7_fairness": f"{N_CITIES} headline cities", "regime_map": "level's n cities",
             "fig9_profiles": f"{N_CITIES} headline cities", "fig10_city_effects": f"{N_CITIES} headline cities",
             "multiverse": f"{MV_SPECS} joint specifications",
             "decision_sensitivity": f"{MV_SPECS} joint specifications",
             "fig8_maneuvers": f"first {N_CITIES} headline cities"}
    if name.startswith("study"):
        expected = plotting_studies.STUDY_TITLES[name.removeprefix("study_")]
        note = " ".join(t for _, t, _ in drawn).replace("\n", " ")
        assert CHANGES[name.removeprefix("study_")] in note, f"{name} does not say what it changes"
    else:
        expected = scope.get(name, "illustrative city")
    legend_titles = " ".join(leg.get_title().get_text() for leg in fig.legends)
    assert expected.lower() in (title + " " + legend_titles).lower(), f"{name}: {title!r}"
    assert "of every run" not in title


@pytest.mark.parametrize("name", PLOTTED)
def test_no_bars_on_truncated_axes(figures, name):
    fig = figures[name][0]
    for ax in fig.axes:
        for bars in (c for c in ax.containers if isinstance(c, BarContainer)):
            low, high = ax.get_xlim() if bars.orientation == "horizontal" else ax.get_ylim()
            assert min(low, high) <= 0 <= max(low, high), f"{name}: bars on an axis that does not reach 0"


def test_fig5_points_not_bars(figures):
    fig = figures["fig5_learning"][0]
    assert not any(isinstance(c, BarContainer) for ax in fig.axes for c in ax.containers)
    ax = fig.axes[0]
    bold = [t.get_text() for t in ax.get_yticklabels() if t.get_fontweight() == "bold"]
    assert bold == ["paper: \u03b1=0.3, \u03b3=0.9, \u03b5=0.9"]  # the paper's set is highlighted


def _legend_texts(fig):
    return [t.get_text() for leg in fig.legends + [ax.get_legend() for ax in fig.axes if ax.get_legend()]
            for t in leg.get_texts()]


def test_fig2_legend_outside_the_axes(figures):
    fig = figures["fig2_convergence"][0]
    renderer = fig.canvas.get_renderer()
    (ax,) = fig.axes
    legends = fig.legends + ([ax.get_legend()] if ax.get_legend() else [])
    assert legends
    for legend in legends:
        assert not legend.get_window_extent(renderer).overlaps(ax.get_window_extent(renderer))


def test_fig1_legend_explains_markers(figures):
    texts = " ".join(_legend_texts(figures["fig1_setup"][0]))
    for item in ("user start", "user end", "UAV start", "building", "LoS", "user 1"):
        assert item in texts


def test_fig3_users_distinct_from_uavs_and_seed_stated(figures):
    fig, drawn, _ = figures["fig3_locations"]
    entries = {t.get_text(): h for leg in fig.legends + [a.get_legend() for a in fig.axes if a.get_legend()]
               for t, h in zip(leg.get_texts(), leg.legend_handles)}
    user = [h for text, h in entries.items() if text.startswith("user")]
    uavs = [h for text, h in entries.items() if text.startswith("UAV")]
    assert len(user) == 1 and len(uavs) == len(names.LEARNERS)
    for uav in uavs:
        assert uav.get_marker() != user[0].get_marker()
        assert uav.get_markerfacecolor() != user[0].get_markerfacecolor()
    assert f"seed {SEED_SHOWN}" in " ".join(t for _, t, _ in drawn)


def test_fig3_csv_holds_what_is_drawn():
    loc, occ = locations_inputs(scenario())
    drawn = plotting.locations_drawn(loc, occ, names.SHOWCASE_LEARNER, SEED_SHOWN)
    assert set(drawn.who) == {"uav", "user", "occupancy"}
    assert (drawn[drawn.who != "occupancy"].seed == SEED_SHOWN).all()
    assert drawn[drawn.who == "occupancy"].share.sum() == pytest.approx(1.0)


def test_mismatch_shows_ci_marks_the_paper_and_the_identical_and_paired_cells(figures):
    fig, drawn, _ = figures["study_mismatch"]
    ax = fig.axes[0]
    table = plotting.mismatch_cells(mismatch(), PAPER_C, PAPER_D)
    cells = [t for a, t, _ in drawn if a.axes is ax and "\u00b1" in t]
    assert sorted(cells) == sorted(f"{r.throughput_bps_hz_mean:.2f}{'*' if r.paired_apart else ''}\n"
                                   f"\u00b1{r.throughput_bps_hz_ci_half:.2f}{chr(10) + '= A' if r.identical_tag else ''}"
                                   for r in table.itertuples())
    outlined = [p for p in ax.patches if isinstance(p, Rectangle) and not p.get_fill()]
    centres = [(p.get_x() + p.get_width() / 2, p.get_y() + p.get_height() / 2) for p in outlined]
    assert centres == [pytest.approx((1.0, 1.0))]  # column C = 10, row D = 0.6
    low, high = ax.images[0].norm.vmin, ax.images[0].norm.vmax
    assert low == table.throughput_bps_hz_ci_low.min() and high == table.throughput_bps_hz_ci_high.max()
    assert table.paper.sum() == 1 and table[table.paper].C.item() == PAPER_C
    # the bit-identical cells, found from the runs, share one letter and no other cell has one
    tags = [t.rsplit("= ", 1)[-1] for t in cells if "= " in t]
    assert tags == ["A"] * len(IDENTICAL)
    assert set(table.value[table.identical_tag == "A"]) == set(IDENTICAL)
    # stars: exactly the cells whose paired interval against the paper's cell excludes 0
    paired = table.dropna(subset=["paired_gain_bps_hz_mean"])
    apart = (paired.paired_gain_bps_hz_ci_low > 0) | (paired.paired_gain_bps_hz_ci_high < 0)
    assert set(table.value[table.paired_apart]) == set(paired.value[apart]) and apart.any() and not apart.all()
    assert not table.paired_apart[table.value.isin(IDENTICAL)].any()  # identical runs: a difference of 0


def test_save_figure_is_byte_reproducible(tmp_path):
    out = []
    for i in range(2):
        pdf, png = tmp_path / f"{i}.pdf", tmp_path / f"{i}.png"
        plotting.save_figure(plotting.fig5_learning(learning(), horizon_slots=HORIZON), pdf, png)
        out.append((pdf.read_bytes(), png.read_bytes()))
    assert out[0] == out[1]


def test_style_leaves_layout_to_the_figure():
    """Notebooks apply STYLE globally and call tight_layout on their own figures: STYLE must not
    switch a layout engine on, or each such call warns (and the warning text, which names a
    temporary file, would make the rendered notebook differ between runs)."""
    import warnings

    with plotting_style.plt.rc_context(plotting.STYLE), warnings.catch_warnings():
        warnings.simplefilter("error")
        fig, _ = plotting_style.plt.subplots()
        fig.tight_layout()
        plotting_style.plt.close(fig)


def test_save_figure_writes_the_png_at_the_styles_dpi(tmp_path):
    from PIL import Image

    fig = plotting.fig5_learning(learning(), horizon_slots=HORIZON)
    width_in = fig.get_figwidth()
    plotting.save_figure(fig, tmp_path / "f.pdf", tmp_path / "f.png")
    dpi = plotting_style.STYLE["savefig.dpi"]
    assert dpi > plotting_style.STYLE["figure.dpi"]
    with Image.open(tmp_path / "f.png") as png:
        assert png.info["dpi"] == pytest.approx((dpi, dpi), abs=0.01)
        assert 0.9 * width_in * dpi < png.width <= width_in * dpi + 1  # cropped to the drawing, at most a little


def test_fig6_lists_only_the_policies_measured_against_each_reference(figures):
    fig = figures["fig6_regret"][0]
    table = regret()
    for ax in fig.axes:
        ref = next(r for r in table.reference.unique() if ax.get_title() == f"vs {plotting.SHORT_LABELS[r]}")
        rows = [t.get_text() for t in ax.get_yticklabels()]
        refs = list(table.reference.unique())
        expected = [p for p in dict.fromkeys(table.policy) if p not in refs] + [r for r in refs if r != ref]
        assert rows == [plotting.SHORT_LABELS[p] for p in expected]  # the same order, the other reference last;
        # no row for the reference itself, none without a bar
        bars = [c for c in ax.containers if isinstance(c, BarContainer)]
        assert len(bars) == 1 and len(bars[0]) == len(rows)


def _overlaps(fig, artists):
    renderer = fig.canvas.get_renderer()
    boxes = [(a.get_text(), a.get_window_extent(renderer)) for a in artists]
    return [(t, u) for i, (t, b) in enumerate(boxes) for u, c in boxes[i + 1:] if b.overlaps(c)]


def _tick_labels(fig, drawn):
    """Every tick label the figure shows: drawn when it was saved (a tick outside the view limits
    or a blanked label is not), of any axis, secondary axes included."""
    shown = {id(a) for a, _, _ in drawn}
    axes = [*fig.axes, *(child for ax in fig.axes for child in ax.child_axes)]
    return [t for ax in axes for axis in (ax.xaxis, ax.yaxis) for t in axis.get_ticklabels() if id(t) in shown]


@pytest.mark.parametrize("name", PLOTTED)
def test_no_tick_label_overlaps_another_text(figures, name):
    """No two tick labels overlap (in the same axis or across panels), nor a tick label any other
    text drawn: Fig. 4's durations as the default config flies them included."""
    fig, drawn, _ = figures[name]
    ticks = _tick_labels(fig, drawn)
    assert ticks, name
    assert not _overlaps(fig, ticks), name
    renderer = fig.canvas.get_renderer()
    others = [a for a, _, _ in drawn if a not in set(ticks)]
    clashes = [(t.get_text(), o.get_text()) for t in ticks for o in others
               if t.get_window_extent(renderer).overlaps(o.get_window_extent(renderer))]
    assert not clashes, f"{name}: {clashes[:5]}"


@pytest.mark.parametrize("name", PLOTTED)
def test_no_two_texts_overlap(figures, name):
    fig, drawn, _ = figures[name]
    clashes = _overlaps(fig, [a for a, _, _ in drawn])
    assert not clashes, f"{name}: {clashes[:5]}"


def test_fig4_durations_are_compact_and_the_longest_is_always_labelled(figures):
    ax = figures["fig4_ensemble"][0].axes[0]
    shown = [t.get_text() for t in ax.get_xticklabels() if t.get_visible()]
    assert shown[0] == "100" and shown[-1] == "10k" and "1k" in shown
    assert list(ax.get_xticks()) == list(DURATIONS)  # a tick at every duration flown, labelled or not


def test_thin_tick_labels_blanks_colliding_labels_but_keeps_the_last():
    with plotting_style.plt.rc_context(plotting.STYLE):
        fig, ax = plotting_style.plt.subplots(figsize=(1.2, 1.0))
        ax.set_xscale("log")
        plotting_text.ticks_at(ax, [100, 4000, 7000, 10000], lambda v: f"{v:,.0f} slots")
        plotting_text.thin_tick_labels(fig, ax)
    visible = [t.get_text() for t in ax.get_xticklabels() if t.get_visible()]
    assert visible[-1] == "10,000 slots" and len(visible) < 4
    assert not _overlaps(fig, [t for t in ax.get_xticklabels() if t.get_visible()])
    plotting_style.plt.close(fig)


def test_regime_map_shows_each_cells_share_with_its_interval_and_the_verdict(figures):
    fig, drawn, _ = figures["regime_map"]
    ax = fig.axes[0]
    table = regime_table()
    cells = sorted(t for a, t, _ in drawn if a.axes is ax and re.fullmatch(r"\d+/\d+", t))
    k = np.rint(table.share_of_cities_holding * table.n_cities).astype(int)
    assert cells == sorted(f"{i}/{n}" for i, n in zip(k, table.n_cities))
    rows = [t.get_text().split(":")[0] for t in ax.get_yticklabels()]
    assert rows == list(CLAIM_IDS)  # string labels in the table's order ("5a" after "5", "10" would follow "8")
    shares = sorted(table.built_share.unique())
    scale = plotting_cities._share_x
    bars = {(round(line.get_ydata()[0] - 0.17), round(float(np.mean(line.get_xdata())))): line.get_xdata()
            for line in ax.lines if len(line.get_xdata()) == 2 and line.get_linewidth() == 2}
    dots = {(round(line.get_ydata()[0] - 0.17), round(line.get_xdata()[0])): line.get_xdata()[0]
            for line in ax.lines if line.get_marker() == "o"}
    for r in table.itertuples():
        cell = (CLAIM_IDS.index(r.claim_id), shares.index(r.built_share))
        np.testing.assert_allclose(bars[cell], scale(cell[1], [r.share_ci_low, r.share_ci_high]))
        assert dots[cell] == pytest.approx(scale(cell[1], r.share_of_cities_holding))
    tints = [p for p in ax.patches if isinstance(p, Rectangle) and p.get_fill()]
    assert len(tints) == len(table)
    colours = sorted(matplotlib.colors.to_hex(p.get_facecolor()[:3]) for p in tints)
    assert colours == sorted(plotting.VERDICT_COLOURS[v].lower() for v in table.verdict)


def test_regime_map_reads_verdicts_from_holds_without_a_verdict_column():
    cells = plotting.regime_map_cells(regime_table(verdict=False))
    assert set(cells.verdict) == {"holds", "not shown"}  # holds alone cannot say "refuted"
    assert (cells.verdict == "holds").sum() == regime_table().holds.sum()


def test_regime_map_cells_accept_numeric_and_string_claim_ids():
    numeric = regime_table().query("claim_id.str.isdigit()").assign(claim_id=lambda t: t.claim_id.astype(int))
    cells = plotting.regime_map_cells(numeric)
    assert cells.claim_id.tolist()[:8] == ["1", "2", "3", "4", "5", "6", "7", "8"]
    assert (cells.k_cities == np.rint(numeric.share_of_cities_holding * numeric.n_cities)).all()


def test_verdicts_use_the_verdict_column_or_fall_back_to_holds():
    three = pd.DataFrame({"holds": [True, False, False], "verdict": ["holds", "refuted", "not shown"]})
    assert plotting.verdicts(three).tolist() == ["holds", "refuted", "not shown"]
    assert plotting.verdicts(three.drop(columns="verdict")).tolist() == ["holds", "not shown", "not shown"]
    read_back = pd.DataFrame({"holds": ["True", "False", ""]})  # a CSV round trip with a gap
    assert plotting.verdicts(read_back).tolist() == ["holds", "not shown", "not shown"]
    with pytest.raises(ValueError, match="unknown verdicts.*does not hold"):
        plotting.verdicts(pd.DataFrame({"verdict": ["does not hold"]}))
    assert set(plotting.VERDICT_COLOURS) == {"holds", "refuted", "not shown"}
    assert len(set(plotting.VERDICT_COLOURS.values())) == 3


def _lab(colour):
    """CIE L*a*b* (D65) of an sRGB colour."""
    rgb = np.array(matplotlib.colors.to_rgb(colour))
    linear = np.where(rgb <= 0.04045, rgb / 12.92, ((rgb + 0.055) / 1.055) ** 2.4)
    xyz = np.array([[0.4124, 0.3576, 0.1805], [0.2126, 0.7152, 0.0722], [0.0193, 0.1192, 0.9505]]) @ linear
    t = xyz / [0.95047, 1.0, 1.08883]  # relative to the white point
    f = np.where(t > 0.008856, np.cbrt(t), 7.787 * t + 16 / 116)
    return np.array([116 * f[1] - 16, 500 * (f[0] - f[1]), 200 * (f[1] - f[2])])


def test_fig1_user_colours_stand_out_from_the_buildings_and_are_colour_blind_safe():
    okabe_ito = {"#E69F00", "#56B4E9", "#009E73", "#F0E442", "#0072B2", "#D55E00", "#CC79A7", "#000000"}
    assert set(plotting.USER_COLOURS) <= okabe_ito
    assert len(set(plotting.USER_COLOURS)) == len(plotting.USER_COLOURS)
    shades = [plotting_style.building_colour(h) for h in np.linspace(0, 1, 11)]
    for c in plotting.USER_COLOURS:  # CIE76 colour difference: about 2 is just noticeable
        closest = min(np.linalg.norm(_lab(c) - _lab(s)) for s in shades)
        assert closest > 30, f"{c} is {closest:.0f} from a building shade"


def test_ensemble_figures_say_the_ci_is_over_cities_then_seeds(figures):
    for name in ("fig2_ensemble", "fig4_ensemble"):
        text = " ".join(t for _, t, _ in figures[name][1])
        assert "over cities, then seeds" in text, name


def test_fig4_gives_every_policy_its_own_colour_and_ticks_at_the_durations():
    policies = names.DURATION_POLICIES + ("my_agent",)  # a plug-in, which the palette cannot know
    durations = np.array([10, 25, 40, 60])
    fig = plotting.fig4_ensemble(ensemble_curves("duration_slots", durations, policies), policies,
                                 horizon_slots=HORIZON)
    ax = fig.axes[0]
    colours = [matplotlib.colors.to_hex(bars.lines[0].get_color()) for bars in ax.containers]  # one per policy
    assert len(colours) == len(policies) == len(set(colours))
    assert [t.get_text() for t in ax.get_xticklabels()] == ["10", "25", "40", "60"]
    plotting_style.plt.close(fig)


def test_one_marker_per_design_from_one_registry():
    designs = names.CITY_POLICIES + names.FAIR_POLICIES
    assert set(designs) <= set(plotting.MARKERS)
    assert len({plotting.MARKERS[p] for p in designs}) == len(designs)
    assert plotting_style.marker("my_agent") == plotting_style.PLUGIN_MARKER not in plotting.MARKERS.values()
    assert plotting.UAV_MARKERS == {p: plotting.MARKERS[p] for p in names.LEARNERS}


def _line_markers(ax):
    """policy label -> marker of each errorbar line of `ax`."""
    return {c.get_label(): c.lines[0].get_marker() for c in ax.containers if c.lines[0] is not None}


def test_figures_of_designs_as_points_draw_each_design_with_its_marker(figures):
    """fig7 (eleven designs, each in its colour and marker, the pairs all different), fig4 and the
    studies' lines, fig3's UAVs: the registry's marker of each design."""
    left, right = figures["fig7_fairness"][0].axes
    by_label = {plotting.SHORT_LABELS[p]: p for p in FAIR_DESIGNS}
    markers = _line_markers(left)
    assert markers == {label: plotting.MARKERS[p] for label, p in by_label.items()}
    styles = {(plotting.MARKERS[p], plotting_style.colour(p)) for p in FAIR_DESIGNS}
    assert len(styles) == len(FAIR_DESIGNS)
    points = [line.get_marker() for line in right.lines if line.get_marker() not in ("|", "_", "None", None)]
    assert points == [plotting.MARKERS[p] for p in FAIR_DESIGNS]
    for name, policies in (("fig4_duration", names.DURATION_POLICIES), ("study_users", STUDY_POLICIES)):
        ax = figures[name][0].axes[0]
        assert _line_markers(ax) == {plotting.label(p, short=True): plotting.MARKERS[p] for p in policies}, name
    fig3 = figures["fig3_locations"][0]
    uav = [line for ax in fig3.axes for line in ax.lines if line.get_markerfacecolor() != "white"]
    assert {line.get_marker() for line in uav} == {plotting.MARKERS[p] for p in names.LEARNERS}


def test_study_figures_pair_each_learner_with_the_heuristic(figures):
    """The lower panel draws the table's paired gains (the finding's intervals), over a zero line."""
    fig = figures["study_users"][0]
    top, bottom = fig.axes[:2]
    table = study("users", [1, 2, 3, 4, 5, 6])
    paired = table.dropna(subset=["paired_gain_bps_hz_mean"])
    assert set(paired.policy) == {"rl", "enhanced_plos"} and set(paired.paired_against) == {"heuristic"}
    drawn = sorted(y for c in bottom.containers for y in c.lines[0].get_ydata())
    assert drawn == pytest.approx(sorted(paired.paired_gain_bps_hz_mean))
    assert any(line.get_ydata()[0] == 0 for line in bottom.lines)


def test_each_rules_bounds_are_where_its_claim_says_the_effect_lies():
    """Known answers: claim 1's band, claim 4's 0.5, 0 for the others (the figures draw these); a
    conjunction has no rule of its own (its parts decide it), and a "below" rule bounds from above."""
    for claim in claim_definitions().claim_id:
        rule = claim_text.rule_of(claim, CLAIMS_CFG)
        assert (rule is None) if claim in ("5", "6") else rule.bounds() == claim_threshold_of(claim), claim
    assert claim_text.Rule(0.5, "below").bounds() == (-np.inf, 0.5)


def test_specification_curve_colours_each_mark_by_the_interval_it_draws(figures):
    """Claim 6's panel draws 6a's intervals: each mark is coloured by 6a's verdict (6 itself never
    holds, since 6b never does), against 6a's threshold; claim 1's band is shaded; the
    pre-registered specification's effect is a dashed line."""
    table, _ = specification_curve_inputs()
    six = table[table.claim_id == "6"]
    assert set(six.drawn_claim) == {"6a"} and {"holds", "refuted", "not shown"} <= set(six.verdict)
    specs, _ = specifications_table()
    joint6 = specs[(specs.design == "joint") & (specs.claim_id == "6")]
    assert not joint6.holds.any()
    fig = figures["multiverse"][0]
    panels = {ax.get_title(): ax for ax in fig.axes if ax.get_title()}
    ax6 = panels["claim 6 (its part 6a)"]
    colours = [matplotlib.colors.to_hex(c) for c in ax6.collections[-1].get_facecolors()]
    assert colours == [plotting.VERDICT_COLOURS[v].lower() for v in six.sort_values("rank").verdict]
    assert colours.count(plotting.VERDICT_COLOURS["holds"].lower()) == (six.verdict == "holds").sum() > 0
    lines = [(line.get_linestyle(), line.get_ydata()[0]) for line in ax6.lines]
    assert ("-", 0.0) in lines  # 6a's threshold
    pre = specs[(specs.design == "preregistered") & (specs.claim_id == "6")].value.item()
    assert [y for style, y in lines if style == "--"] == [pytest.approx(pre)]
    band = [p for p in panels["claim 1"].patches if isinstance(p, plotting_style.plt.Polygon) or
            type(p).__name__ == "Rectangle"]
    assert any(np.allclose(sorted({y for _, y in p.get_path().transformed(p.get_patch_transform()).vertices}), BAND)
               for p in band)


def test_specification_curve_indicator_lists_the_alternative_readings(figures):
    """The indicator panel's labels (first column) give every reading but the pre-registered one of
    each choice (no mark: that one); a null pre-training budget reads as run to its tolerance."""
    from uavmaneuver.analysis.multiverse import Choices
    from uavmaneuver.pipeline.validation import layered_config

    choices = Choices.from_config(layered_config())
    every = {**choices.simulation, **choices.analysis}
    first_indicator = figures["multiverse"][0].axes[1]  # after the first claim's curve
    labels = [t.get_text() for t in first_indicator.get_yticklabels()]
    assert labels == [plotting_multiverse._reading_label(p, v) for p, values in every.items() for v in values[1:]]
    assert plotting_multiverse._reading_label("pretrain.budget_episodes", None) == "pretrain ep. to tol."
    assert not any("None" in label for label in labels)


def test_a_title_too_wide_for_its_box_breaks_after_a_comma_before_it_breaks_a_note():
    """'horizon 40 slots' stays on one line (the n-and-horizon test reads it so) when the joined
    title must wrap; a note wider than a line still wraps at spaces."""
    from uavmaneuver.report.plotting_text import pack_lines, text_width_in

    what = "Density study: n = 6 runs (2 layouts \u00d7 seeds), horizon 40 slots"
    width = text_width_in("Density study: n = 6 runs (2 layouts \u00d7 seeds), horizon") + 0.01
    assert pack_lines([what], width).split("\n") == ["Density study: n = 6 runs (2 layouts \u00d7 seeds),",
                                                    "horizon 40 slots"]
    long = pack_lines(["one two three four five six seven eight nine ten"], text_width_in("one two three"))
    assert all(text_width_in(line) <= text_width_in("one two three") for line in long.split("\n"))
    assert long.replace("\n", " ") == "one two three four five six seven eight nine ten"


def test_fig9_draws_each_designs_profile_and_band_from_its_table(figures):
    """One panel per reference; in each, every design's line is its table's share against tau, in
    its colour and marker, over its 95% band."""
    fig = figures["fig9_profiles"][0]
    table = profile_table()
    panels = [ax for ax in fig.axes if ax.get_title()]
    assert [ax.get_title() for ax in panels] == ["against the heuristic", "against the oracle"]
    for ax, ref in zip(panels, ("heuristic", "oracle")):
        lines = {line.get_label(): line for line in ax.lines}
        assert list(lines) == [plotting.SHORT_LABELS[d] for d in FAIR_DESIGNS]
        for d in FAIR_DESIGNS:
            curve = table[(table.design == d) & (table.reference == ref)]
            line = lines[plotting.SHORT_LABELS[d]]
            np.testing.assert_allclose(line.get_xdata(), curve.tau)
            np.testing.assert_allclose(line.get_ydata(), curve.share)
            assert line.get_marker() == plotting.MARKERS[d]
            assert matplotlib.colors.to_hex(line.get_color()) == plotting_style.colour(d).lower()
        bands = ax.collections
        assert len(bands) == len(FAIR_DESIGNS)
        top = bands[0].get_paths()[0].vertices[:, 1]
        first = table[(table.design == FAIR_DESIGNS[0]) & (table.reference == ref)]
        assert top.max() == pytest.approx(first.ci_high.max()) and top.min() == pytest.approx(first.ci_low.min())


def test_fig10_draws_the_headline_cities_sorted_with_each_claims_rule():
    """Only the headline family's cities, one panel per claim in table order, each city's effect
    sorted and coloured by its own verdict; claim 1's band shaded, claim 4's majority line, 0 for
    the others, no line for a conjunction (claims 5 and 6)."""
    drawn = plotting.city_effects_drawn(city_effects_table(), "dense_urban_40m",
                                        lambda claim: claim_text.rule_of(claim, CLAIMS_CFG))
    assert list(drawn.columns) == list(plotting_designs.CITY_EFFECT_COLUMNS)
    assert list(dict.fromkeys(drawn.claim_id)) == list(EFFECT_CLAIMS)
    assert (drawn.groupby("claim_id").size() == N_CITIES).all()  # the map level's two cities left out
    fig = plotting.fig10_city_effects(drawn, horizon_slots=HORIZON)
    panels = {ax.get_title().split(" ")[1]: ax for ax in fig.axes if ax.get_visible() and ax.get_title()}
    assert list(panels) == list(EFFECT_CLAIMS)
    for claim, ax in panels.items():
        rows = drawn[drawn.claim_id == claim].sort_values("effect")
        points = ax.collections[-1]
        np.testing.assert_allclose(points.get_offsets()[:, 1], rows.effect)
        assert [matplotlib.colors.to_hex(c) for c in points.get_facecolors()] == \
               [plotting.VERDICT_COLOURS[v].lower() for v in rows.verdict]
        lines = sorted(line.get_ydata()[0] for line in ax.lines)
        shaded = [p for p in ax.patches if p.get_visible()]
        if claim == "1":
            assert lines == [2000, 6000] and len(shaded) == 1
        elif claim in ("5", "6"):
            assert lines == [] and not shaded
        else:
            assert lines == [0.5 if claim == "4" else 0.0] and not shaded
    plotting_style.plt.close(fig)
    with pytest.raises(ValueError, match="headline family 'elsewhere'"):
        plotting.city_effects_drawn(city_effects_table(), "elsewhere", lambda claim: None)


def test_decision_sensitivity_prints_every_share_of_the_papers_claims_in_its_cell(figures):
    """The figure is its table too: one row per paper claim (ours left out), the residual last, each
    cell's text its share to two decimals, "n/a" for a claim whose effect does not vary."""
    from uavmaneuver.analysis.multiverse_inference import RESIDUAL

    fig = figures["decision_sensitivity"][0]
    (ax,) = fig.axes
    shares, rows, choices = plotting_sensitivity.sensitivity_cells(sensitivity_table(), PAPER_IDS)
    assert rows == PAPER_IDS and choices[-1] == RESIDUAL and shares.shape == (8, len(choices))
    cells = {(round(t.get_position()[1]), round(t.get_position()[0])): t.get_text() for t in ax.texts}
    assert cells == {(i, j): "n/a" if np.isnan(v) else f"{v:.2f}" for (i, j), v in np.ndenumerate(shares)}
    assert [t.get_text() for t in ax.get_yticklabels()] == [f"claim {claim_labels.claim_label(c)}" for c in PAPER_IDS]
    assert ax.get_xticklabels()[-1].get_text() == RESIDUAL
