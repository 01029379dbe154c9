"""Write the report's generated LaTeX inputs (setup table, claims table, numbers, paths).

Thin step: reads the injected ``snakemake`` object, calls ``uavmaneuver.tables``.
"""

import os
import sys
import tempfile
from collections.abc import Mapping

import pandas as pd

from uavmaneuver import tables

# Macro name -> candidate config keys (leaf names or dotted path suffixes),
# searched in order; absent keys are left undefined and the report falls back
# to pointing at the setup table.
CONFIG_MACROS = {
    "HorizonSlots": ("horizon_slots", "n_slots", "num_slots"),
    "NUsers": ("n_users", "num_users", "scenario.users"),
    "UavHeightM": ("uav_height_m",),
    "AreaSizeM": ("area_size_m", "area_side_m", "side_m", "area_m"),
    "GridCells": ("grid_cells", "grid_size", "n_cells", "grid_n"),
    "StepM": ("step_m", "displacement_m", "lambda_m", "cell_size_m"),
    "BuildingHeightM": ("building_height_m",),
    "TxPowerDbm": ("tx_power_dbm", "power_dbm"),
    "NoiseDbm": ("noise_dbm",),
    "LearningRate": ("learning.alpha", "learning_rate"),
    "Discount": ("learning.gamma", "discount"),
    "EpsilonInit": ("learning.epsilon", "epsilon0", "epsilon_init", "epsilon_start"),
}


def write_atomic(path: str, text: str) -> None:
    folder = os.path.dirname(path) or "."
    os.makedirs(folder, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=folder, prefix=".tmp-", suffix=".tex")
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            fh.write(text)
        os.replace(tmp, path)
    except BaseException:
        os.unlink(tmp)
        raise


def count_seeds(config: Mapping, claims: pd.DataFrame) -> int:
    seeds = tables.lookup(config, "seeds", "n_seeds")
    if isinstance(seeds, bool):
        seeds = None
    if isinstance(seeds, int):
        return seeds
    if isinstance(seeds, (list, tuple)):
        return len(seeds)
    if isinstance(seeds, Mapping):
        for key in ("n", "count", "n_seeds", "number"):
            if isinstance(seeds.get(key), int):
                return seeds[key]
        if isinstance(seeds.get("list"), (list, tuple)):
            return len(seeds["list"])
    return int(pd.to_numeric(claims["n_seeds"], errors="coerce").max())


def config_macros(config: Mapping) -> dict:
    out = {}
    for name, keys in CONFIG_MACROS.items():
        value = tables.lookup(config, *keys)
        if value is not None and not isinstance(value, Mapping):
            out[name] = value
    # Every scalar leaf as \Cfg<Path>, for prose that quotes a setting.
    for path, value in tables.flatten_config(config):
        if isinstance(value, (Mapping, list, tuple)):
            continue
        name = tables.macro_name("cfg", path)
        if name in out:
            print(f"skipping duplicate macro {name} for {path}", file=sys.stderr)
            continue
        out[name] = value
    return out


def main(sm) -> None:
    config = dict(sm.params.config)
    claims = pd.read_csv(sm.input.claims)
    print(f"{len(claims)} claims from {sm.input.claims}", file=sys.stderr)

    extra = {
        "NSeeds": count_seeds(config, claims),
        "NFigures": len(sm.input.figures),
    }
    extra.update(config_macros(config))
    extra.setdefault("HorizonSlots", "n/a")

    ci_level = tables.lookup(config, "ci_level_pct", "ci_level", "confidence_level")
    if isinstance(ci_level, float) and ci_level < 1:
        ci_level = 100 * ci_level
    extra["CILevelPct"] = ci_level if isinstance(ci_level, (int, float)) else 95

    figures_dir = os.path.relpath(sm.params.figures_dir).replace(os.sep, "/").rstrip("/") + "/"
    write_atomic(sm.output.params, tables.params_to_latex(
        config, skip=sm.params.skip_keys,
        caption=(r"Setup of the run behind this report, generated from its "
                 r"configuration. Units are part of the key names."),
        label="tab:params",
    ))
    write_atomic(sm.output.claims, tables.claims_to_latex(
        claims,
        caption=(r"Claims checked on our scenario: measured value, confidence "
                 r"interval over seeds, number of seeds $n$ and verdict."),
        label="tab:claims",
        ci_level_pct=extra["CILevelPct"],
    ))
    write_atomic(sm.output.numbers, tables.numbers_to_latex(claims, extra))
    write_atomic(sm.output.paths,
                 "% Generated: where the report finds the pipeline's figures.\n"
                 f"\\graphicspath{{{{{figures_dir}}}}}\n")
    for path in sm.output:
        print(f"wrote {path}", file=sys.stderr)


if __name__ == "__main__":
    # Left open until exit so that a traceback also lands in the log.
    sys.stderr = open(snakemake.log[0], "w", encoding="utf-8")  # noqa: F821
    main(snakemake)  # noqa: F821
