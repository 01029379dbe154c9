"""Figures from small synthetic tables (no pipeline): legible at the report's print size, state
n and the horizon, no bars on truncated axes, and the figure-specific fixes (legends, CIs, marks).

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

from uavmaneuver import names, plotting, plotting_style
from uavmaneuver.aggregate import locations_table, occupancy_table
from uavmaneuver.geometry import Grid
from uavmaneuver.scenario import Scenario

REPORT_TEX = Path(__file__).parents[1] / "paper" / "report.tex"
#: The figures of the default run and the report (the multiverse's come with its own target).
PLOTTED = list(names.FIGURES.values())
N_SEEDS, HORIZON = 5, 60  # main scenario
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


def study(name, values, n=STUDY_SEEDS):
    t = policy_curves(["rl", "enhanced_plos", "heuristic", "oracle"], "value", np.asarray(values, float), n)
    return t.assign(study=name, parameter=names.STUDIES[name])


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


def mismatch():
    C, D = np.meshgrid([5.0, 10.0, 15.0, 20.0], [0.2, 0.6, 1.0])
    t = pd.DataFrame({"C": C.ravel(), "D": D.ravel()})
    return t.assign(study="mismatch", parameter=names.STUDIES["mismatch"], policy="enhanced_plos",
                    value=[f"plosC{c:g}D{d:g}" for c, d in zip(t.C, t.D)],
                    **ci(10.7 + 0.05 * rng.standard_normal(len(t)), 0.28), n_seeds=STUDY_SEEDS)


#: The regime map's levels: (built-up share, cities, seeds per city); the headline level has its own n.
LEVELS = ((0.1, 3, 2), (0.3, 3, 2), (0.5, N_CITIES, CITY_SEEDS))
#: Claim ids are string labels: part rows follow their parent.
CLAIM_IDS = ("1", "2", "3", "4", "5", "5a", "5b", "6", "6a", "6b", "7", "8")


def regime_table():
    rows = []
    for a, n_cities, n_seeds in LEVELS:
        for i, c in enumerate(CLAIM_IDS):
            k = (i + int(10 * a)) % (n_cities + 1)
            rows.append({"built_share": a, "claim_id": c, "claim": f"Claim {c}, whose text is long enough to wrap "
                         "onto a second line of the label.", "share_of_cities_holding": k / n_cities,
                         "share_ci_low": 0.0, "share_ci_high": 1.0, "holds": k == n_cities, "n_cities": n_cities,
                         "n_seeds": n_seeds})
    return pd.DataFrame(rows)


def ensemble_curves(x_name, xs, policies):
    return policy_curves(policies, x_name, xs, CITY_SEEDS).assign(n_cities=N_CITIES)


def locations_inputs(sc):
    runs = {p: {"cell": rng.integers(0, sc.grid.n_cells, (N_SEEDS, HORIZON)),
                "los_users": rng.integers(0, 3, (N_SEEDS, HORIZON))} for p in names.LEARNERS}
    return locations_table(sc, runs, [30, 45, 52, 59], SEED_SHOWN), occupancy_table(sc, runs["enhanced_plos"], 30)


FAIR_DESIGNS = list(names.CITY_POLICIES + names.FAIR_POLICIES)


def fairness_table():
    """The fairness table's design totals (uavmaneuver.fairness.TABLE_COLUMNS) for every design."""
    rows = []
    for p in FAIR_DESIGNS:
        for metric, centre in (("sum_rate", 9.0), ("worst_user_rate", 1.5), ("jain_index", 0.8)):
            v = centre + rng.normal(0, 0.1 * centre)
            rows.append({"policy": p, "metric": metric, "user": -1, "value": v, "ci_low": v - 0.05 * centre,
                         "ci_high": v + 0.05 * centre, "unit": "", "n_cities": N_CITIES, "n_seeds": CITY_SEEDS})
    return pd.DataFrame(rows)


MV_SPECS, MV_CITIES, MV_SEEDS = 64, 8, 8  # the multiverse's joint design


def specification_curve_inputs():
    """A curve table (:func:`~uavmaneuver.multiverse.curve_table`) of the default config's choices:
    every paper claim under 64 joint specifications with random readings and effects."""
    from uavmaneuver.multiverse import PAPER_CLAIMS, Choices
    from uavmaneuver.validation import layered_config

    choices = Choices.from_config(layered_config())
    every = {**choices.simulation, **choices.analysis}
    picks = {path: [values[i] for i in rng.integers(0, len(values), MV_SPECS)] for path, values in every.items()}
    rows = []
    for claim in PAPER_CLAIMS:
        value = np.sort(rng.normal(0, 1, MV_SPECS))
        rows.append(pd.DataFrame({"claim_id": claim, "rank": np.arange(MV_SPECS), "spec_id": [f"s{i}" for i in range(MV_SPECS)],
                                  "value": value, "ci_low": value - 0.5, "ci_high": value + 0.5, "holds": value > 0.5,
                                  **picks}))
    return pd.concat(rows, ignore_index=True), choices


def build(name):
    sc = scenario()
    main = {"horizon_slots": HORIZON}
    studies = {"horizon_slots": STUDY_HORIZON}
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
        t = policy_curves(names.DURATION_POLICIES, "duration_slots", np.array([10, 20, 40, 60]), N_SEEDS)
        return plotting.fig4_duration(t, names.DURATION_POLICIES, **main)
    if name == "fig4_ensemble":
        t = ensemble_curves("duration_slots", np.array([10, 20, 40, 60]), names.DURATION_POLICIES)
        return plotting.fig4_ensemble(t, names.DURATION_POLICIES, **main)
    if name == "fig5_learning":
        return plotting.fig5_learning(learning(), **main)
    if name == "fig6_regret":
        return plotting.fig6_regret(regret(), **main)
    if name == "study_mismatch":
        return plotting.study_mismatch(mismatch(), paper_C=PAPER_C, paper_D=PAPER_D, **main)
    if name == "study_speed":
        return plotting.study_speed(study("speed", [0, 0.02, 0.05, 0.1]), **studies)
    if name == "study_users":
        return plotting.study_users(study("users", [1, 2, 3, 4, 5, 6]), **studies)
    if name == "study_density":
        return plotting.study_density(study("density", [0.25, 0.5, 1.0], n=2 * STUDY_SEEDS), layouts=2, **studies)
    if name == "regime_map":
        return plotting.regime_map(regime_table(), **main)
    if name == "fig7_fairness":
        return plotting.fig7_fairness(fairness_table(), FAIR_DESIGNS, **main)
    if name == "multiverse":
        table, choices = specification_curve_inputs()
        return plotting.specification_curve(table, choices, n_cities=MV_CITIES, n_seeds=MV_SEEDS, **main)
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
    macros, used = report_boxes()
    assert used == plotting_style.FIGURE_BOX
    assert set(PLOTTED) == set(used)
    for macro, share in plotting_style.PRINT_BOXES.items():
        assert macros[macro] == pytest.approx(list(share)), macro
    assert "margin=25mm" in REPORT_TEX.read_text() and "a4paper" in REPORT_TEX.read_text()


@pytest.mark.parametrize("name", PLOTTED)
def test_text_at_least_7pt_at_print_size(figures, name):
    _, drawn, (w, h) = figures[name]
    box_w, box_h = plotting_style.print_box_in(name)
    scale = min(box_w / w, box_h / h)
    small = sorted({(round(size * scale, 2), text) for _, text, size in drawn if size * scale < 7.0})
    assert not small, f"{name}: {w:.2f} x {h:.2f} in printed at {scale:.2f}: text below 7 pt: {small[:5]}"


@pytest.mark.parametrize("name", PLOTTED)
def test_states_n_and_horizon(figures, name):
    _, drawn, _ = figures[name]
    text = " ".join(t for _, t, _ in drawn)
    n, horizon = (N_SEEDS, HORIZON) if name.startswith("fig") else (STUDY_SEEDS, STUDY_HORIZON)
    if name in ("study_mismatch", "regime_map"):
        horizon = HORIZON  # flown on the main scenario's horizon
    if name == "study_density":
        n = 2 * STUDY_SEEDS  # seeds x layouts, from the table's n_seeds
    if name in names.CITY_FIGURES or name == "fig7_fairness":
        n = rf"{N_CITIES} cities \u00d7 {CITY_SEEDS} seeds"
    if name == "multiverse":
        n, horizon = rf"{MV_CITIES} cities \u00d7 {MV_SEEDS} seeds", HORIZON
    if name == "regime_map":  # each level's own n, under its share
        n = "|".join(rf"{a:g}\n{c} \u00d7 {s}\b" for a, c, s in LEVELS)
        assert len(re.findall(n, "\n".join(t for _, t, _ in drawn))) == len(LEVELS), text[:300]
    else:
        assert re.search(rf"\bn = {n}\b", text), f"{name} does not state n = {n}: {text[:300]}"
    assert re.search(rf"\bhorizon {horizon} slots\b", text), f"{name} does not state the horizon {horizon}"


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


def test_mismatch_shows_ci_and_marks_the_paper(figures):
    fig, drawn, _ = figures["study_mismatch"]
    ax = fig.axes[0]
    cells = [t for a, t, _ in drawn if a.axes is ax and "\u00b1" in t]
    assert len(cells) == 12 and all("\u00b10.28" in t for t in cells)
    outlined = [p for p in ax.patches if isinstance(p, Rectangle) and not p.get_fill()]
    centres = [(p.get_x() + p.get_width() / 2, p.get_y() + p.get_height() / 2) for p in outlined]
    assert centres == [pytest.approx((1.0, 1.0))]  # column C = 10, row D = 0.6
    low, high = ax.images[0].norm.vmin, ax.images[0].norm.vmax
    assert high - low >= 2 * 0.28  # the colour range spans at least one whole CI
    table = plotting.mismatch_cells(mismatch(), PAPER_C, PAPER_D)
    assert table.throughput_bps_hz_ci_half.to_numpy() == pytest.approx(0.28)
    assert table.paper.sum() == 1 and table[table.paper].C.item() == PAPER_C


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


def test_regime_map_reads_k_of_n_per_cell_with_each_levels_n(figures):
    fig, drawn, _ = figures["regime_map"]
    ax = fig.axes[0]
    table = regime_table()
    cells = sorted(t for a, t, _ in drawn if a.axes is ax and re.fullmatch(r"\d+/\d+", t))
    k = np.rint(table.share_of_cities_holding * table.n_cities).astype(int)
    assert cells == sorted(f"{i}/{n}" for i, n in zip(k, table.n_cities))
    rows = [t.get_text().split(":")[0] for t in ax.get_yticklabels()]
    assert rows == list(CLAIM_IDS)  # string labels in the table's order ("5a" after "5", "10" would follow "8")
    outlined = [p for p in ax.patches if isinstance(p, Rectangle) and not p.get_fill()]
    assert len(outlined) == table.holds.sum() > 0
    image = ax.images[0]
    assert (image.norm.vmin, image.norm.vmax) == (0, 1)  # colour is the share itself


def test_regime_map_has_no_suptitle_and_no_overlapping_texts(figures):
    fig, drawn, _ = figures["regime_map"]
    assert fig._suptitle is None
    assert not _overlaps(fig, [a for a, _, _ in drawn])


def test_regime_map_cells_accept_numeric_and_string_claim_ids():
    numeric = regime_table().query("claim_id.str.isdigit()").assign(claim_id=lambda t: t.claim_id.astype(int))
    cells = plotting.regime_map_cells(numeric)
    assert cells.claim_id.tolist()[:8] == ["1", "2", "3", "4", "5", "6", "7", "8"]
    assert (cells.k_cities == np.rint(numeric.share_of_cities_holding * numeric.n_cities)).all()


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


def test_specification_curve_names_every_reading_and_the_budget_run_to_tolerance(figures):
    """The indicator panel's labels (first column) give every reading of every choice, a null
    pre-training budget as run to its tolerance rather than as "None"."""
    from uavmaneuver.multiverse import Choices
    from uavmaneuver.validation import layered_config

    choices = Choices.from_config(layered_config())
    every = {**choices.simulation, **choices.analysis}
    first_indicator = figures["multiverse"][0].axes[1]  # after the first claim's curve
    labels = [t.get_text() for t in first_indicator.get_yticklabels()]
    assert len(labels) == sum(len(values) for values in every.values())
    assert "pretrain ep. to tol." in labels and not any("None" in label for label in labels), labels
