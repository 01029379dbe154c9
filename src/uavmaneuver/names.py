"""The one registry of names: policies, experts, figures, tables, studies, the main scenario.

The workflow's rules, the package, the config checks and the tests all read their names from
here, so a policy or figure is spelt out once. Plain Python, no numpy: building the workflow's DAG
imports this without loading any numerical library.
"""

#: The scenario the paper's figures and claims are measured on.
MAIN_SCENARIO = "paper"

#: Online Q-learners (paper Section III): zero-initialised, and pre-trained on either expert.
LEARNERS = ("rl", "enhanced_plos", "enhanced_los")
ENHANCED = LEARNERS[1:]
#: What the learners are compared with: the paper's heuristic, and our clairvoyant, static and
#: random references.
REFERENCES = ("heuristic", "oracle", "static_best", "random")
POLICIES = LEARNERS + REFERENCES
#: References that plan on the expected-rate table, which only hindsight provides.
CLAIRVOYANT = ("oracle", "static_best")
#: Policies every run needs, because the paper's figures and claims compare them.
REQUIRED_POLICIES = POLICIES[:-1]

#: The expert model each policy assumes ("none": it assumes none).
DEFAULT_EXPERT = {
    "rl": "none",
    "enhanced_plos": "plos",
    "enhanced_los": "los",
    "heuristic": "plos",
    "oracle": "none",
    "static_best": "none",
    "random": "none",
}

#: Learners of the city ensemble: the paper's three and ``enhanced_fitted``, pre-trained on the
#: plos expert with (C, D) fitted to each city's building map (the main pipeline does not run it).
FITTED_LEARNER = "enhanced_fitted"
CITY_LEARNERS = LEARNERS + (FITTED_LEARNER,)
CITY_POLICIES = CITY_LEARNERS + REFERENCES
#: The expert of ``enhanced_fitted``: ``plos`` with its (C, D) fitted to the city.
FITTED_EXPERT = "fitted"
DEFAULT_EXPERT[FITTED_LEARNER] = FITTED_EXPERT
#: Fairness-aware designs (ours): the same Q-learning rewarded with the slot's symmetric rate, from a
#: zero table and pre-trained on the plos expert's symmetric rate, and the clairvoyant plan on the
#: expected symmetric rate. Their streams are keyed by these names, so no other run's draws move.
FAIR_LEARNERS = ("rl_fair", "enhanced_fair")
FAIR_ORACLE = "oracle_fair"
FAIR_POLICIES = FAIR_LEARNERS + (FAIR_ORACLE,)
#: The sum-rate learner each fair learner is compared with (fairness claims F2, F3).
FAIR_COUNTERPART = {"rl_fair": "rl", "enhanced_fair": "enhanced_plos"}
#: The sum-rate designs whose worst user fairness claim F1 judges.
SUM_RATE_DESIGNS = LEARNERS + ("heuristic",)
DEFAULT_EXPERT.update(rl_fair="none", enhanced_fair="plos", oracle_fair="none")
#: Q-network learners (ours: the paper's closing conjecture, docs/preregistration.md, "The paper's
#: extension"): from He-uniform weights, and pre-trained on the plos expert. Flown only where a
#: config's ``policies`` (or ``studies.policies``) names them; the city ensemble flies those the
#: config's ``policies`` names.
NETWORK_LEARNERS = ("dqn", "enhanced_dqn")
DEFAULT_EXPERT.update(dqn="none", enhanced_dqn="plos")
#: Rewards a learner can be given: the paper's sum rate, or the slot's symmetric (max-min) rate.
REWARDS = ("sum_rate", "symmetric_rate")

#: How sentences name each design (a sentence starting with one capitalises its first letter).
DESIGN_WORDS = {"rl": "zero-initialised Q-learning", "enhanced_plos": "the probabilistic-LoS enhanced learner",
                "enhanced_los": "the pure-LoS enhanced learner", "enhanced_fitted": "the city-fitted enhanced learner",
                "heuristic": "the heuristic", "oracle": "the oracle", "static_best": "the best static cell",
                "random": "the random walk", "rl_fair": "fair zero-initialised Q-learning",
                "enhanced_fair": "the fair enhanced learner", "oracle_fair": "the fair oracle",
                "dqn": "the Q-network learner", "enhanced_dqn": "the probabilistic-LoS pre-trained Q-network"}

#: How a sentence names a learner's UAV ("the zero-Q UAV is 12 m from the nearest user").
UAV_WORDS = {"rl": "zero-Q", "enhanced_plos": "probabilistic-LoS enhanced", "enhanced_los": "pure-LoS enhanced"}
#: How the figures' legends and tick labels name each design.
DESIGN_LABELS = {
    "rl": "RL (zero Q-table)",
    "enhanced_plos": "Enhanced RL, prob.-LoS expert",
    "enhanced_los": "Enhanced RL, LoS expert",
    "heuristic": "Heuristic (prob.-LoS)",
    "oracle": "Oracle (clairvoyant DP)",
    "static_best": "Best static cell",
    "random": "Random walk",
    "rl_fair": "Fair RL (zero Q-table)",
    "enhanced_fair": "Fair enhanced RL, prob.-LoS expert",
    "oracle_fair": "Fair oracle (clairvoyant DP)",
    "dqn": "Q-network (He-uniform start)",
    "enhanced_dqn": "Q-network, prob.-LoS pre-trained",
}
#: The same for the half-width figures, where the long ones do not fit at print size.
DESIGN_SHORT_LABELS = {
    "rl": "RL (zero Q)",
    "enhanced_plos": "Enh. RL, p-LoS",
    "enhanced_los": "Enh. RL, LoS",
    "enhanced_fitted": "Enh. RL, fitted",
    "heuristic": "Heuristic",
    "oracle": "Oracle (DP)",
    "static_best": "Best static",
    "random": "Random walk",
    "rl_fair": "Fair RL",
    "enhanced_fair": "Fair enh. RL",
    "oracle_fair": "Fair oracle",
    "dqn": "Q-network",
    "enhanced_dqn": "Enh. Q-network",
}
#: Run keys of the showcase learner under the other learning sets: ``sweep.<set>``.
SWEEP_PREFIX = "sweep."

#: The learning-parameter set of the paper (Section IV) among the swept ones.
PAPER_LEARNING_SET = "paper"

#: Policies drawn in each figure, in drawing order.
CONVERGENCE_POLICIES = ("rl", "enhanced_los", "enhanced_plos", "heuristic", "oracle")
DURATION_POLICIES = CONVERGENCE_POLICIES + ("static_best",)
#: The learner whose visits fig3 maps, and whose learning-parameter sweep fig5 shows.
SHOWCASE_LEARNER = "enhanced_plos"

#: Figures: the target that rebuilds one (`snakemake fig2`) -> its name, which is also the stem
#: of its files, of its script under workflow/scripts/figures/ and of its plotting function.
FIGURES = {
    "fig1": "fig1_setup",
    "fig2": "fig2_convergence",
    "fig2_ensemble": "fig2_ensemble",
    "fig3": "fig3_locations",
    "fig4": "fig4_duration",
    "fig4_ensemble": "fig4_ensemble",
    "fig5": "fig5_learning",
    "fig6": "fig6_regret",
    "study_mismatch": "study_mismatch",
    "study_speed": "study_speed",
    "study_users": "study_users",
    "study_density": "study_density",
    "regime_map": "regime_map",
    "fig7": "fig7_fairness",
    "fig9": "fig9_profiles",
    "fig10": "fig10_city_effects",
    "multiverse": "multiverse",
}
#: Figures of the multiverse: their own target (`snakemake multiverse`), not in the default run.
MULTIVERSE_FIGURES = ("multiverse",)
#: Figures the report names as files beside it instead of drawing them (its 11 pages have no room),
#: the extension's fig8 (report/figure_names.MANEUVER_FIGURES) among them.
REPORT_FILE_FIGURES = ("fig9_profiles", "fig10_city_effects", "fig8_maneuvers")
PAPER_FIGURES = tuple(name for name in FIGURES.values() if name.startswith("fig"))
#: Figures of the city ensemble: the paper's Figs. 2 and 4 over the headline cities, the regime map,
#: the designs' performance profiles and every city's own effects.
CITY_FIGURES = ("fig2_ensemble", "fig4_ensemble", "regime_map", "fig9_profiles", "fig10_city_effects")
STUDY_FIGURES = tuple(name for name in FIGURES.values() if name.startswith("study"))

#: Aggregate tables of the main scenario (results/aggregates/<name>.csv), one rule each.
TABLES = ("convergence", "duration", "regret", "learning", "locations", "occupancy", "regime_map",
          "ensemble_convergence", "ensemble_duration", "fairness", "fairness_illustrative", "decline",
          "decline_mechanism", "interquartile_mean", "probability_of_improvement", "performance_profile")

#: Sensitivity studies and the quantity each varies (axis label of its figure).
STUDIES = {
    "mismatch": "expert (C, D)",
    "speed": "user speed (m per slot)",
    "users": "number of users K",
    "density": "share of blocks built",
}

#: Rendered notebooks (notebooks/<name>.py).
NOTEBOOKS = ("explore_scenario", "read_results")
