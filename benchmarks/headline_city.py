"""The command line the benchmarks that time one headline city share, and the city's specification."""

import argparse

from uavmaneuver.ensembles.specification import CitySpec
from uavmaneuver.pipeline.configuration import city_config
from uavmaneuver.pipeline.validation import layered_config


def headline_city(description):
    """Parse ``--config``, ``--city``, ``--seeds`` and ``--repeats``; return the arguments, the
    headline family's name, the seeds and its :class:`~uavmaneuver.ensembles.specification.CitySpec`."""
    parser = argparse.ArgumentParser(description=description)
    parser.add_argument("--config", action="append", default=[], help="config files layered over config/config.yaml")
    parser.add_argument("--city", type=int, default=0)
    parser.add_argument("--seeds", type=int, default=16)
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    config = layered_config(*args.config)
    family = config["cities"]["headline"]
    return args, family, list(range(args.seeds)), CitySpec.from_config(city_config(config, family), family)
