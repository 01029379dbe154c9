# Figures, one rule each (`snakemake -j2 fig2`): plots only, from the aggregate tables. Each writes
# its PDF, its PNG (in `snakemake --report`) and the CSV of exactly what it draws.

from uavmaneuver.ensembles.studies import changes_phrase

ALL_FIGURES = figure_files(
    t
    for t in names.FIGURES
    if (STUDIES["in_all"] or not t.startswith("study"))
    and t not in names.MULTIVERSE_FIGURES
)


rule fig1:
    input:
        scenario=MAIN_SCENARIO_FILE,
    output:
        **figure_outputs("fig1"),
    log:
        logs("figures/fig1_setup.log"),
    localrule: True
    params:
        code=code("figures/fig1_setup.py"),
        los_slot=FIG["los_region_slot"],
        horizon_slots=config["horizon_slots"],
        n_seeds=config["seeds"],
    script:
        "../scripts/figures/fig1_setup.py"


rule fig2:
    input:
        table=results("aggregates/convergence.csv"),
    output:
        **figure_outputs("fig2"),
    log:
        logs("figures/fig2_convergence.log"),
    localrule: True
    params:
        code=code("figures/fig2_convergence.py"),
        policies=CONVERGENCE_POLICIES,
        horizon_slots=config["horizon_slots"],
    script:
        "../scripts/figures/fig2_convergence.py"


# Fig. 2 over the headline cities (mean and CI over cities, then seeds).
rule fig2_ensemble:
    input:
        table=results("aggregates/ensemble_convergence.csv"),
    output:
        **figure_outputs("fig2_ensemble"),
    log:
        logs("figures/fig2_ensemble.log"),
    localrule: True
    params:
        code=code("figures/fig2_ensemble.py"),
        policies=CONVERGENCE_POLICIES,
        horizon_slots=config["horizon_slots"],
    script:
        "../scripts/figures/fig2_ensemble.py"


rule fig3:
    input:
        table=results("aggregates/locations.csv"),
        occupancy=results("aggregates/occupancy.csv"),
        scenario=MAIN_SCENARIO_FILE,
    output:
        **figure_outputs("fig3"),
    log:
        logs("figures/fig3_locations.log"),
    localrule: True
    params:
        code=code("figures/fig3_locations.py"),
        occupancy_policy=names.SHOWCASE_LEARNER,
        horizon_slots=config["horizon_slots"],
        n_seeds=config["seeds"],
        representative_seed=FIG["representative_seed"],
        occupancy_from_slot=FIG["occupancy_from_slot"],
    script:
        "../scripts/figures/fig3_locations.py"


rule fig4:
    input:
        table=results("aggregates/duration.csv"),
    output:
        **figure_outputs("fig4"),
    log:
        logs("figures/fig4_duration.log"),
    localrule: True
    params:
        code=code("figures/fig4_duration.py"),
        policies=DURATION_POLICIES,
        horizon_slots=config["horizon_slots"],
    script:
        "../scripts/figures/fig4_duration.py"


# Fig. 4 over the headline cities (mean and CI over cities, then seeds).
rule fig4_ensemble:
    input:
        table=results("aggregates/ensemble_duration.csv"),
    output:
        **figure_outputs("fig4_ensemble"),
    log:
        logs("figures/fig4_ensemble.log"),
    localrule: True
    params:
        code=code("figures/fig4_ensemble.py"),
        policies=DURATION_POLICIES,
        horizon_slots=config["horizon_slots"],
    script:
        "../scripts/figures/fig4_ensemble.py"


rule fig5:
    input:
        table=results("aggregates/learning.csv"),
    output:
        **figure_outputs("fig5"),
    log:
        logs("figures/fig5_learning.log"),
    localrule: True
    params:
        code=code("figures/fig5_learning.py"),
        horizon_slots=config["horizon_slots"],
    script:
        "../scripts/figures/fig5_learning.py"


rule fig6:
    input:
        table=results("aggregates/regret.csv"),
    output:
        **figure_outputs("fig6"),
    log:
        logs("figures/fig6_regret.log"),
    localrule: True
    params:
        code=code("figures/fig6_regret.py"),
        horizon_slots=config["horizon_slots"],
    script:
        "../scripts/figures/fig6_regret.py"


rule study_mismatch:
    input:
        table=results("aggregates/study_mismatch.csv"),
    output:
        **figure_outputs("study_mismatch"),
    log:
        logs("figures/study_mismatch.log"),
    localrule: True
    params:
        code=code("figures/study_mismatch.py"),
        paper_C=config["experts"]["plos"].get("C"),
        paper_D=config["experts"]["plos"].get("D"),
        changes=changes_phrase(config, "mismatch"),
    script:
        "../scripts/figures/study_mismatch.py"


rule study_speed:
    input:
        table=results("aggregates/study_speed.csv"),
    output:
        **figure_outputs("study_speed"),
    log:
        logs("figures/study_speed.log"),
    localrule: True
    params:
        code=code("figures/study_speed.py"),
        changes=changes_phrase(config, "speed"),
    script:
        "../scripts/figures/study_speed.py"


rule study_users:
    input:
        table=results("aggregates/study_users.csv"),
    output:
        **figure_outputs("study_users"),
    log:
        logs("figures/study_users.log"),
    localrule: True
    params:
        code=code("figures/study_users.py"),
        changes=changes_phrase(config, "users"),
    script:
        "../scripts/figures/study_users.py"


rule study_density:
    input:
        table=results("aggregates/study_density.csv"),
    output:
        **figure_outputs("study_density"),
    log:
        logs("figures/study_density.log"),
    localrule: True
    params:
        code=code("figures/study_density.py"),
        changes=changes_phrase(config, "density"),
        layouts=STUDIES["density"]["layouts"],
    script:
        "../scripts/figures/study_density.py"


rule regime_map:
    input:
        table=results("aggregates/regime_map.csv"),
    output:
        **figure_outputs("regime_map"),
    log:
        logs("figures/regime_map.log"),
    localrule: True
    params:
        code=code("figures/regime_map.py"),
        horizon_slots=config["horizon_slots"],
    script:
        "../scripts/figures/regime_map.py"


rule studies:
    input:
        figure_files(f for f in names.FIGURES if f.startswith("study")),


rule fig7:
    input:
        table=results("aggregates/fairness.csv"),
    output:
        **figure_outputs("fig7"),
    log:
        logs("figures/fig7_fairness.log"),
    localrule: True
    params:
        code=code("figures/fig7_fairness.py"),
        policies=FAIR_TABLE_POLICIES,
        horizon_slots=config["horizon_slots"],
    script:
        "../scripts/figures/fig7_fairness.py"


# Every design's performance profile over the headline cities (ours).
rule fig9:
    input:
        table=results("aggregates/performance_profile.csv"),
    output:
        **figure_outputs("fig9"),
    log:
        logs("figures/fig9_profiles.log"),
    localrule: True
    params:
        code=code("figures/fig9_profiles.py"),
        horizon_slots=config["horizon_slots"],
    script:
        "../scripts/figures/fig9_profiles.py"


# Each claim's effect city by city over the headline cities (ours).
rule fig10:
    input:
        table=results("aggregates/city_effects.csv"),
    output:
        **figure_outputs("fig10"),
    log:
        logs("figures/fig10_city_effects.log"),
    localrule: True
    params:
        code=code("figures/fig10_city_effects.py"),
        headline=CITIES["headline"],
        claims=config["claims"],
        horizon_slots=config["horizon_slots"],
    script:
        "../scripts/figures/fig10_city_effects.py"
