"""The paper's extension as a study: the headline family's cities flown with the paper's
maneuvers and with the 27 moves of ``full`` at several altitude levels (``snakemake maneuvers``).

docs/preregistration.md ("The paper's extension") fixes what is compared: ``four`` at the one
level H (the paper's design space) against ``full`` at the ``maneuvers.altitudes_m`` levels, on
the headline family's first ``maneuvers.cities`` cities and first ``maneuvers.seeds`` seeds, with
the headline's streams, channel, learning and pre-training settings and horizon. Both sets fly
every design of the city ensemble, the plug-ins and the Q-network designs ``maneuvers.networks``; the learning
sweep (claim 8's) and the fair designs are left out: no claim of the study reads them, and each
would cost a pre-training per set. A city's two specifications share its build and whatever
else agrees (:func:`~uavmaneuver.ensembles.ensemble.run_specs`).
"""

import copy

from ..names import NETWORK_LEARNERS, PAPER_LEARNING_SET
from ..pipeline.configuration import check_maneuvers, study_config
from .specification import CitySpec

#: The two maneuver sets the study compares, in table order: the paper's, then the extension's.
SETS = ("four", "full")


def maneuver_specs(config):
    """{set name: CitySpec} of the study, in :data:`SETS` order, from the pipeline's config or from
    what a batch job depends on (:func:`~uavmaneuver.pipeline.configuration.study_config`)."""
    check_maneuvers(config)
    section = config["maneuvers"]
    base = study_config(config) if "map" in config["cities"] else config
    family = next(iter(base["cities"]["families"]))
    specs = {}
    for name in SETS:
        cfg = copy.deepcopy(base)
        levels = None if name == "four" else list(section["altitudes_m"])
        cfg["scenario"].update(maneuvers=name, altitudes_m=levels)
        cfg["policies"] = [p for p in cfg["policies"] if p not in NETWORK_LEARNERS]
        cfg["policies"] += list(section["networks"])
        cfg["learning_sweep"] = {PAPER_LEARNING_SET: cfg["learning_sweep"].get(PAPER_LEARNING_SET) or {}}
        specs[name] = CitySpec.from_config(cfg, family)
    return specs
