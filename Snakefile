# uavmaneuver: reproduce "Online Maneuver Design for UAV-Enabled NOMA Systems via Reinforcement
# Learning" end to end. `snakemake -j2` builds every figure and the claims table; see README.md.
from snakemake.utils import min_version

min_version("9.0")


# The paper's setup is the base; `--configfile my.yaml` layers a (partial) config over it key by
# key, and `--config key=value` overrides last (see README.md, "Changing the scenario").
configfile: "config/config.yaml"


include: "workflow/rules/common.smk"
include: "workflow/rules/scenario.smk"
include: "workflow/rules/pretrain.smk"
include: "workflow/rules/simulate.smk"
include: "workflow/rules/cities.smk"
include: "workflow/rules/aggregate.smk"
include: "workflow/rules/decline_common.smk"
include: "workflow/rules/decline.smk"
include: "workflow/rules/figures.smk"
include: "workflow/rules/claims.smk"
include: "workflow/rules/notebooks.smk"
include: "workflow/rules/maneuvers.smk"
include: "workflow/rules/paper.smk"


# The multiverse is defined for a config whose values are its first (pre-registered) readings; a
# config that overrides one of them runs everything else, and `snakemake multiverse` says why not.
if multiverse_unavailable() is None:

    include: "workflow/rules/multiverse_common.smk"
    include: "workflow/rules/multiverse.smk"


rule all:
    default_target: True
    input:
        ALL_FIGURES,
        CLAIMS_OUTPUTS,
        results("aggregates/fairness_illustrative.csv"),
        DESIGN_TABLES,
        DECLINE_OUTPUTS,
        NOTEBOOK_OUTPUTS,


check_targets()
