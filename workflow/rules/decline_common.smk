# The late decline's settings, checked before any job, and the helpers of its rules
# (workflow/rules/decline.smk).

from uavmaneuver.analysis import decline, multiverse
from uavmaneuver.ensembles.specification import CitySpec

DECLINE = config["decline"]
DECLINE_HEADLINE = CITIES["headline"]
DECLINE_CONFIG = conf.city_config(config, DECLINE_HEADLINE, fairness=False)
# Each variant's readings, without the learning sweep: its runs draw their own streams, so
# leaving them out changes no other run and saves their simulation.
DECLINE_VARIANTS = {
    name: [
        *map(list, readings.items()),
        ["learning_sweep", {names.PAPER_LEARNING_SET: {}}],
    ]
    for name, readings in DECLINE["variants"].items()
}
DECLINE_CHUNKS = multiverse.city_chunks(0, DECLINE["cities"], CITIES["cities_per_job"])
DECLINE_OUTPUTS = [
    results(f"aggregates/{t}.csv")
    for t in ("decline", "decline_mechanism", "decline_predictions")
]


def check_decline():
    """Bad input stops the run before any job, naming the key."""
    if not 1 <= DECLINE["cities"] < CITIES["count"]:
        raise ValueError(
            f"decline.cities ({DECLINE['cities']}) must lie in 1..cities.count - 1 "
            f"({CITIES['count'] - 1}): the other headline cities pick each design's slot"
        )
    for policy in DECLINE["policies"]:
        if policy not in names.CITY_POLICIES:
            raise ValueError(
                f"decline.policies: unknown policy {policy!r}; allowed: {', '.join(names.CITY_POLICIES)}"
            )
    needed = [p for p in ("oracle", *decline.TESTED) if p not in DECLINE["policies"]]
    if needed:
        raise ValueError(f"decline.policies: the registered test needs {needed} too")
    for name, readings in DECLINE_VARIANTS.items():
        try:
            CitySpec.from_config(DECLINE_CONFIG, DECLINE_HEADLINE, readings)
        except ValueError as err:
            raise ValueError(f"decline.variants.{name}: {err}") from None


check_decline()


def decline_headline_batch(w):
    """The headline's batch of the same cities, whose runs the variants take where their inputs
    agree (the exploration floor changes no reference design's run)."""
    same = results(f"cities/{DECLINE_HEADLINE}/cities{w.first}-{w.last}.npz")
    return [same] if same in city_batches(DECLINE_HEADLINE) else []
