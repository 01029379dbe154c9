"""The multiverse: the claims decided under every pre-registered reading of the paper's open choices.

The ``multiverse`` config section lists each open choice by its config key path with its
readings, the pre-registered one first (config/README.md, "The multiverse"). A specification is
one reading of every choice. Three designs: *one at a time* (every other reading of one choice on
the headline ensemble), *joint* (a seeded sample of full combinations on cities of their own) and
*favourable_fresh* (the joint specification under which most of the paper's claims hold, on fresh
cities). Simulation choices change what is simulated; analysis-only choices only the claims
computed from the stored per-seed curves. Specifications change no random stream (their cities,
walks, channel and exploration draws are keyed by the same names), so they are paired; every
specification's claims use the headline's bootstrap stream, so the pre-registered specification
gives the headline's table number for number (its numbered claims: the fairness claims F1-F3 are
decided on the headline's fair runs, which no specification runs). The choices, readings and designs were committed
(commit f667654) before any multiverse run.

Specifications are named by a hash of their readings (:func:`~uavmaneuver.core.keypaths.spec_id`)
rather than by ``snakemake.utils.Paramspace`` patterns: Paramspace makes one job per combination
with one wildcard per parameter, while here a job runs every specification sharing a city build
(many combinations), and a name of six to nine ``key~value`` parts would not fit a table cell.
"""

import itertools
from dataclasses import dataclass

import numpy as np
import pandas as pd

from ..core.keypaths import get_key_path, key_path_problem, same_reading, set_key_path, spec_id
from ..core.streams import stream
from .stats import share_ci
from .verdicts import NOT_SHOWN, REFUTED, counts

DESIGNS = ("preregistered", "one_at_a_time", "joint", "favourable_fresh")
#: Columns of ``specifications.csv`` after the one per choice.
CLAIM_COLUMNS = ("claim_id", "source", "value", "ci_low", "ci_high", "holds", "verdict", "n_cities", "n_seeds",
                 "share_of_cities_holding")
ROBUSTNESS_COLUMNS = ("claim_id", "holds_preregistered", "joint_holding", "joint_total", "joint_share_ci_low",
                      "joint_share_ci_high", "flipped_by", "favourable_spec_id", "holds_favourable_fresh",
                      "verdict_preregistered", "joint_refuted", "joint_not_shown", "verdict_favourable_fresh")
#: The paper's claims a favourable reading is picked by.
PAPER_CLAIMS = tuple(str(i) for i in range(1, 9))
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
                raise ValueError(f"multiverse.{key} is missing (config/README.md, 'The multiverse')")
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


def claims_settings(config, spec, choices):
    """The claims engine's settings under `spec`'s analysis readings: the ``claims`` section
    plus ``moving_average_slots``, as the headline's claims rule passes them."""
    out = {**config["claims"], "moving_average_slots": config["figures"]["moving_average_slots"]}
    for path, value in spec.analysis(choices):
        out[ANALYSIS_KEYS[path]] = value
    return out


def city_groups(specs, choices):
    """Specifications grouped by their readings of ``scenario.*`` choices (what changes a city's
    build): {group name: [spec, ...]}, the group named ``g-`` and a hash of those readings."""
    groups = {}
    for spec in specs:
        builds = tuple((k, v) for k, v in spec.simulation(choices) if k.startswith("scenario."))
        groups.setdefault("g" + spec_id(builds)[4:], []).append(spec)
    return groups


def specification_rows(spec, table, choices):
    """`table` (the claims engine's) as rows of ``specifications.csv`` for `spec`."""
    rows = table[list(CLAIM_COLUMNS)].copy()
    rows["claim_id"] = rows["claim_id"].astype(str)
    readings = dict(spec.readings)
    front = pd.DataFrame({"spec_id": spec.spec_id, "design": spec.design,
                          **{k: [readings[k]] * len(rows) for k in choices.keys}}, index=rows.index)
    return pd.concat([front, rows], axis=1)


def pick_favourable(joint):
    """The joint specification under which most of the paper's claims 1 to 8 hold; ties go to
    the larger sum of their shares of cities holding, then to the first spec_id in sort order.

    Parameters
    ----------
    joint : DataFrame
        ``specifications.csv`` rows of the joint design.
    """
    rows = joint[joint["claim_id"].astype(str).isin(PAPER_CLAIMS)]
    if rows.empty:
        raise ValueError("pick_favourable: no joint rows of the paper's claims 1 to 8")
    score = rows.groupby("spec_id").agg(holding=("holds", "sum"), shares=("share_of_cities_holding", "sum"))
    score = score.reset_index().sort_values(["holding", "shares", "spec_id"], ascending=[False, False, True])
    return str(score["spec_id"].iloc[0])


def robustness_table(specifications, choices):
    """Per claim: its pre-registered verdict, how many joint specifications it holds in (with a
    Wilson 95% interval), the choices whose single change flips it, and the favourable reading's
    fresh-city verdict. Columns :data:`ROBUSTNESS_COLUMNS` and ``wording``."""
    t = specifications.assign(claim_id=specifications["claim_id"].astype(str))
    pre = t[t["design"] == "preregistered"].set_index("claim_id")
    oat, joint, fresh = (t[t["design"] == d] for d in ("one_at_a_time", "joint", "favourable_fresh"))
    base = dict(choices.preregistered().readings)
    rows = []
    for claim in pre.index:
        held = bool(pre.loc[claim, "holds"])
        one = oat[oat["claim_id"] == claim]
        flipped = []
        for path in choices.keys:  # the choice a one-at-a-time row changes: its reading differs from base
            mine = one[[not same_reading(v, base[path]) for v in one[path]]]
            if (mine["holds"].astype(bool) != held).any():
                flipped.append(path)
        j = joint[joint["claim_id"] == claim]
        k, n = int(j["holds"].astype(bool).sum()), len(j)
        _, low, high = share_ci(k, n) if n else (np.nan, np.nan, np.nan)
        f = fresh[fresh["claim_id"] == claim]
        verdicts = [held, *one["holds"].astype(bool), *j["holds"].astype(bool)]
        words = counts(j["verdict"])
        rows.append({"claim_id": claim, "holds_preregistered": held, "joint_holding": k, "joint_total": n,
                     "joint_share_ci_low": low, "joint_share_ci_high": high, "flipped_by": ";".join(flipped),
                     "favourable_spec_id": f["spec_id"].iloc[0] if len(f) else "",
                     "holds_favourable_fresh": bool(f["holds"].iloc[0]) if len(f) else np.nan,
                     "verdict_preregistered": pre.loc[claim, "verdict"], "joint_refuted": words[REFUTED],
                     "joint_not_shown": words[NOT_SHOWN],
                     "verdict_favourable_fresh": f["verdict"].iloc[0] if len(f) else "",
                     "wording": wording(verdicts, flipped)})
    return pd.DataFrame(rows, columns=[*ROBUSTNESS_COLUMNS, "wording"])


def specification_table(specs, summaries, choices, config, rng_of):
    """``specifications.csv`` rows of `specs`, each decided by the one claims engine.

    Parameters
    ----------
    specs : list of Specification
    summaries : callable(spec) -> merged city summaries of the spec's batches
    choices : Choices
    config : dict
        With ``claims``, ``figures`` (``moving_average_slots``, ``durations``) and
        ``cities.block_slots``.
    rng_of : callable() -> numpy.random.Generator
        A fresh bootstrap stream for each specification: the headline's, so every specification
        resamples cities and seeds alike and the pre-registered one gives the headline's table.
    """
    from .ensemble_claims import evaluate_ensemble_claims

    frames = []
    for spec in specs:
        batch = summaries(spec)
        table = evaluate_ensemble_claims(batch, [int(n) for n in batch["durations"]], int(batch["block_slots"]),
                                         claims_settings(config, spec, choices), rng_of())
        frames.append(specification_rows(spec, table, choices))
    return pd.concat(frames, ignore_index=True)


def pack(batches):
    """{spec_id: run_cities dict} as one dict of arrays for one file: ``<key>@<spec_id>``."""
    return {f"{key}@{sid}": value for sid, batch in batches.items() for key, value in batch.items()}


def unpack(arrays):
    """Inverse of :func:`pack`: {spec_id: {key: array}}."""
    out = {}
    for name, value in arrays.items():
        key, _, sid = name.rpartition("@")
        out.setdefault(sid, {})[key] = value
    return out


def city_chunks(first, count, per_job):
    """(first, last) city indices of the jobs over cities first .. first + count - 1."""
    return [(first + lo, first + min(lo + per_job, count) - 1) for lo in range(0, count, per_job)]


def wording(verdicts, flipped_by):
    """The pre-registered wording of a claim's robustness from its verdicts in the pre-registered,
    one-at-a-time and joint specifications and the choices whose single change flips it."""
    if all(verdicts):
        return "holds under every reading"
    if not any(verdicts):
        return "fails under every reading"
    if flipped_by:
        return "depends on " + ", ".join(f"`{p}`" for p in flipped_by)
    return "depends on combinations of choices"


def curve_table(specifications, choices):
    """What the figure draws: the joint rows of the paper's claims 1 to 8, ranked by effect
    within each claim (rank 0 smallest), with the readings of each specification."""
    t = specifications.assign(claim_id=specifications["claim_id"].astype(str))
    t = t[(t["design"] == "joint") & t["claim_id"].isin(PAPER_CLAIMS)].copy()
    t["rank"] = t.groupby("claim_id")["value"].rank(method="first").astype(int) - 1
    return t.sort_values(["claim_id", "rank"])[["claim_id", "rank", "spec_id", "value", "ci_low", "ci_high", "holds",
                                                "verdict", *choices.keys]]


#: What ``expected/<run>-multiverse.csv`` commits of a run's robustness table: the verdict counts.
DIGEST_COLUMNS = ("claim_id", "holds_preregistered", "joint_holding", "joint_total", "flipped_by",
                  "favourable_spec_id", "holds_favourable_fresh", "verdict_preregistered", "joint_refuted",
                  "joint_not_shown", "verdict_favourable_fresh")


def robustness_digest(robustness):
    """The robustness table's verdicts and counts, one row per claim (no CI: they follow)."""
    return robustness[list(DIGEST_COLUMNS)].assign(claim_id=robustness["claim_id"].astype(str))


def compare_robustness(fresh, expected):
    """('identical' | 'different', one line per claim whose verdicts or counts changed; an expected
    table without a column the digest now has is different, with the column named)."""
    missing = [c for c in DIGEST_COLUMNS if c not in expected.columns]
    if missing:
        return "different", [f"the expected digest lacks {missing}: commit a fresh one (python -m uavmaneuver.report.digest "
                             "update results/<run>)"]
    fresh = robustness_digest(fresh).fillna("").astype(str).set_index("claim_id")
    expected = robustness_digest(expected).fillna("").astype(str).set_index("claim_id")
    if list(fresh.index) != list(expected.index):
        return "different", [f"claim ids {list(fresh.index)} differ from the expected {list(expected.index)}"]
    lines = [f"claim {i}: {c} {expected.loc[i, c]!r} expected, {fresh.loc[i, c]!r} now"
             for i in expected.index for c in expected.columns if fresh.loc[i, c] != expected.loc[i, c]]
    return ("different" if lines else "identical"), lines
