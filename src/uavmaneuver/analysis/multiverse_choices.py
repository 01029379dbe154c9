"""The multiverse's config: its open choices and their readings, checked, and the specifications
they make (one reading of every choice) under each design.

The ``multiverse`` section lists each open choice by its config key path with its readings, the
pre-registered one first (docs/preregistration.md, "The multiverse"); :mod:`uavmaneuver.analysis.multiverse`
says what the designs are and how the claims are decided under each specification.
"""

import itertools
from dataclasses import dataclass

import numpy as np

from ..core.keypaths import get_key_path, key_path_problem, same_reading, set_key_path, spec_id
from ..core.streams import stream

DESIGNS = ("preregistered", "one_at_a_time", "joint", "favourable_fresh")
#: Analysis-only keys and the key of the claims engine's settings each sets.
ANALYSIS_KEYS = {"claims.convergence_tolerance": "convergence_tolerance",
                 "figures.moving_average_slots": "moving_average_slots",
                 "claims.final_window_slots": "final_window_slots"}
#: Windows the claims engine measures in whole blocks of the stored curves.
WINDOWS = ("figures.moving_average_slots", "claims.final_window_slots")


class MultiverseUnavailable(ValueError):
    """A multiverse section sound in itself that does not fit the config it stands in (a layered
    config changed a value its first readings are): the rest of the workflow runs, and the
    ``multiverse`` target says why it cannot."""


def _whole_slots(value):
    return isinstance(value, int | float) and not isinstance(value, bool) and value > 0 and int(value) == value


@dataclass(frozen=True)
class Specification:
    """One reading of every choice: ``readings`` (key path, value) pairs in config order,
    simulation choices first."""

    design: str
    readings: tuple

    @property
    def spec_id(self):
        return spec_id(self.readings)

    def simulation(self, choices):
        """Readings of the simulation choices (what a city batch depends on)."""
        return tuple((k, v) for k, v in self.readings if k in choices.simulation)

    def analysis(self, choices):
        return tuple((k, v) for k, v in self.readings if k in choices.analysis)


@dataclass(frozen=True)
class Choices:
    """The ``multiverse`` section, checked: ``simulation`` and ``analysis`` map key path ->
    readings (tuple, pre-registered first)."""

    simulation: dict
    analysis: dict
    joint: dict
    favourable: dict

    @classmethod
    def parse(cls, section):
        """The choices of a ``multiverse`` section as they stand (checked by :meth:`from_config`)."""
        for key in ("choices", "analysis", "joint", "favourable"):
            if key not in (section or {}):
                raise ValueError(f"multiverse.{key} is missing (docs/preregistration.md, 'The multiverse')")
        simulation = {k: tuple(v) for k, v in section["choices"].items() if v is not None}
        analysis = {k: tuple(v) for k, v in section["analysis"].items() if v is not None}
        return cls(simulation, analysis, dict(section["joint"]), dict(section["favourable"]))

    @classmethod
    def from_config(cls, config, schema=None):
        """The pipeline config's choices, checked: the section in itself (:meth:`check`, with the
        config `schema` if given), then against the config (:meth:`check_fit`). One-line errors
        naming the key; :class:`MultiverseUnavailable` if only the second check fails."""
        parsed = cls.parse(config.get("multiverse"))
        parsed.check(schema)
        parsed.check_fit(config)
        return parsed

    def check(self, schema=None):
        """Raise a ValueError naming the key for a section wrong whatever config it stands in: a
        choice with fewer than two readings or one reading twice (:func:`same_reading`: 10 and 10.0
        are one), an analysis-only key other than :data:`ANALYSIS_KEYS`, an analysis key among the
        simulation choices, a key listed in both, a window that is not a positive whole number of
        slots, more joint samples than combinations; with `schema`, a key path the config schema
        does not know (a typo, with the closest keys)."""
        for group, readings in (("choices", self.simulation), ("analysis", self.analysis)):
            for path, values in readings.items():
                where = f"multiverse.{group}.{path}"
                twice = [(a, b) for i, a in enumerate(values) for b in values[i + 1:] if same_reading(a, b)]
                if len(values) < 2 or twice:
                    also = f" ({twice[0][0]!r} and {twice[0][1]!r} are one reading)" if twice else ""
                    raise ValueError(f"{where}: need at least two distinct readings, got {list(values)}{also}")
                if group == "analysis" and path not in ANALYSIS_KEYS:
                    raise ValueError(f"{where}: not an analysis-only key; the claims are recomputed from the "
                                     f"stored curves under these {len(ANALYSIS_KEYS)} keys only: "
                                     f"{', '.join(ANALYSIS_KEYS)} (any other key changes what is simulated: "
                                     "list it under multiverse.choices)")
                if group == "choices" and path.split(".")[0] in ("claims", "figures", "multiverse"):
                    raise ValueError(f"{where}: an analysis key belongs under multiverse.analysis")
                if schema is not None and (problem := key_path_problem(schema, path)) is not None:
                    raise ValueError(f"{where}: {problem}")
                if path in WINDOWS and not all(_whole_slots(v) for v in values):
                    raise ValueError(f"{where}: readings {list(values)} must be positive whole numbers of slots")
        overlap = set(self.simulation) & set(self.analysis)
        if overlap:
            raise ValueError(f"multiverse: {sorted(overlap)} listed both as choices and as analysis")
        combinations = int(np.prod([len(v) for v in self.simulation.values()]))
        if self.joint["samples"] > combinations:
            raise ValueError(f"multiverse.joint.samples ({self.joint['samples']}) exceeds the {combinations} "
                             "combinations of the simulation choices")

    def check_fit(self, config):
        """Raise :class:`MultiverseUnavailable` naming the key where a sound section does not fit
        `config`: a key path this config lacks, a first (pre-registered) reading that is not the
        config's value, a window that is not a multiple of ``cities.block_slots``."""
        block = int(config["cities"].get("block_slots", 10))
        for group, readings in (("choices", self.simulation), ("analysis", self.analysis)):
            for path, values in readings.items():
                where = f"multiverse.{group}.{path}"
                try:
                    set_key_path(config, path, values[0])
                except ValueError as err:
                    raise MultiverseUnavailable(f"{where}: {err}") from None
                current = get_key_path(config, path)
                if not same_reading(values[0], current):
                    raise MultiverseUnavailable(f"{where}: the first (pre-registered) reading {values[0]!r} "
                                                f"differs from the config's {path} = {current!r}")
                bad = [v for v in values if path in WINDOWS and v % block]
                if bad:
                    raise MultiverseUnavailable(f"{where}: readings {bad} must be positive multiples of "
                                                f"cities.block_slots ({block}), the resolution of the stored curves")

    @property
    def keys(self):
        return (*self.simulation, *self.analysis)

    @property
    def readings(self):
        """Every choice, key path -> readings: the simulation choices, then the analysis-only ones."""
        return {**self.simulation, **self.analysis}

    def preregistered(self):
        return Specification("preregistered", tuple((k, v[0]) for k, v in self.readings.items()))

    def one_at_a_time(self):
        """Every non-pre-registered reading of every choice, the others pre-registered."""
        base = dict(self.preregistered().readings)
        return [Specification("one_at_a_time", tuple({**base, path: value}.items()))
                for path, values in self.readings.items() for value in values[1:]]

    def joint_sample(self, root_seed):
        """``joint.samples`` combinations of the simulation choices drawn without replacement
        from all of them (in the order of :func:`itertools.product` over the choices in config
        order) with stream ``(root_seed, "multiverse", "joint")``; then, for each in drawn order,
        one reading of every analysis-only choice from the same stream."""
        rng = stream(root_seed, "multiverse", "joint")
        combinations = list(itertools.product(*self.simulation.values()))
        picked = rng.choice(len(combinations), size=int(self.joint["samples"]), replace=False)
        specs = []
        for i in picked.tolist():
            analysis = [values[int(rng.integers(len(values)))] for values in self.analysis.values()]
            readings = (*zip(self.simulation, combinations[i]), *zip(self.analysis, analysis))
            specs.append(Specification("joint", tuple(readings)))
        return specs


def specification(design, readings):
    """A :class:`Specification` from JSON-like readings ([key path, value] pairs)."""
    return Specification(design, tuple((str(k), v) for k, v in readings))
