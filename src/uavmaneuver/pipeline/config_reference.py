"""The config's key reference, generated from the schema's descriptions (the one place a key is
described: its meaning, unit and source) and the values of ``config/config.yaml``.

``python -m uavmaneuver.pipeline.config_reference`` prints the reference; ``... update`` rewrites it in
``config/README.md`` between the markers ``<!-- config-reference:start -->`` and
``<!-- config-reference:end -->``. A test checks that the committed reference is what this
module generates, so the README, the schema and the default config cannot drift apart.
Standard library and PyYAML only.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any, Iterator, Mapping

import yaml

START, END = "<!-- config-reference:start -->", "<!-- config-reference:end -->"
#: Label of one entry of a mapping of named entries (an expert, a city family, a learning set).
NAME = "<name>"


def _resolve(schema: Mapping, node: Mapping) -> Mapping:
    """`node` with its ``$ref`` followed; its own keywords (a description beside the reference)
    win over the referenced definition's."""
    while "$ref" in node:
        own = {k: v for k, v in node.items() if k != "$ref"}
        node = {**schema["$defs"][node["$ref"].rsplit("/", 1)[-1]], **own}
    return node


def _structured(schema: Mapping, node: Mapping | None) -> Mapping | None:
    """The object schema under `node` whose keys are documented one by one (an object with
    ``properties``, possibly one alternative of an ``anyOf``), or None for a leaf."""
    if not isinstance(node, Mapping):
        return None
    node = _resolve(schema, node)
    for option in [node, *node.get("anyOf", [])]:
        option = _resolve(schema, option)
        if "properties" in option:
            return option
    return None


def _named_entries(schema: Mapping, node: Mapping) -> Mapping | None:
    """The schema of one entry of a mapping of named entries (experts, city families), if
    `node` is such a mapping."""
    node = _resolve(schema, node)
    return _structured(schema, node.get("additionalProperties"))


def _list_entries(schema: Mapping, node: Mapping) -> Mapping | None:
    """The schema of one entry of a list of mappings (plug-ins), if `node` is such a list."""
    node = _resolve(schema, node)
    return _structured(schema, node.get("items")) if "array" in str(node.get("type")) else None


def leaves(schema: Mapping, node: Mapping, path: tuple[str, ...] = ()) -> Iterator[tuple[tuple[str, ...], Mapping]]:
    """Every documented key under `node`, as (key path, its schema node), in schema order.

    A key path's components are config keys, ``<name>`` for any entry of a mapping of named
    entries (``experts.<name>.kind``) and ``[]`` appended for an entry of a list of mappings
    (``plugins[].name``, after the row of ``plugins`` itself). A mapping with keys of its own
    is documented through its keys."""
    node = _resolve(schema, node)
    inner, named, listed = _structured(schema, node), _named_entries(schema, node), _list_entries(schema, node)
    if listed is not None:
        yield path, node
        for key, sub in listed["properties"].items():
            yield from leaves(schema, sub, (*path[:-1], path[-1] + "[]", key))
        return
    if inner is None and named is None:
        yield path, node
        return
    for key, sub in (inner or {}).get("properties", {}).items():
        yield from leaves(schema, sub, (*path, key))
    if named is not None:
        yield from leaves(schema, named, (*path, NAME))


def config_values(config: Any, path: tuple[str, ...]) -> list[tuple[str, Any]]:
    """The values `config` gives the key `path`: one ``("", value)`` for a plain key path, one
    ``(entry, value)`` per named entry that sets it below a ``<name>``; empty if none does."""
    if not path:
        return [("", config)]
    head, rest = path[0], path[1:]
    if not isinstance(config, Mapping):
        return []
    if head == NAME:
        return [(f"{name}{'.' + sub if sub else ''}", v) for name, entry in config.items() if entry is not None
                for sub, v in config_values(entry, rest)]
    key = head.removesuffix("[]")
    if key not in config or head.endswith("[]"):
        return []
    return config_values(config[key], rest)


def value_text(value: Any, limit: int = 48) -> str:
    """A config value as a short YAML flow text; a long list or mapping by its number of entries."""
    if isinstance(value, bool) or value is None:
        return {True: "true", False: "false", None: "null"}[value]
    text = yaml.safe_dump(value, default_flow_style=True, width=10_000).strip().removesuffix("...").strip()
    if len(text) > limit and isinstance(value, (list, dict)):
        return f"{len(value)} entries"
    return text


def _cell(text: str) -> str:
    return " ".join(str(text).split()).replace("|", "\\|")


def section_rows(schema: Mapping, config: Mapping, top: str, plain: bool = False) -> list[tuple[str, str, str]]:
    """The rows (key, value in `config`, description) of the section of top-level key `top`:
    keys relative to `top`, or (`plain`, a key of the "Top level" table) in full."""
    rows = []
    for path, node in leaves(schema, schema["properties"][top], (top,)):
        if "description" not in node:
            raise ValueError(f"workflow/schemas/config.schema.yaml: key {'.'.join(path)} has no description")
        values = config_values(config, path)
        shown = "-" if not values else "; ".join(
            f"`{entry}`: {value_text(v)}" if entry else value_text(v) for entry, v in values)
        key = ".".join(path if plain else path[1:])
        rows.append((key, shown, node["description"]))
    return rows


def _table(rows: list[tuple[str, str, str]]) -> list[str]:
    lines = ["| key | in `config/config.yaml` | meaning, unit and source |", "|---|---|---|"]
    return lines + [f"| `{k}` | {_cell(v)} | {_cell(d)} |" for k, v, d in rows]


def reference(schema: Mapping, config: Mapping) -> str:
    """The key reference as Markdown: the top-level keys that hold no mapping first ("Top
    level"), then one section per mapping, each with the mapping's own description."""
    tops = list(schema["properties"])
    plain = [t for t in tops if next(leaves(schema, schema["properties"][t], (t,)))[0] == (t,)]
    out = ["## Top level", ""]
    out += _table([row for t in plain for row in section_rows(schema, config, t, plain=True)])
    for top in (t for t in tops if t not in plain):
        node = _resolve(schema, schema["properties"][top])
        out += ["", f"## `{top}`", ""]
        if node.get("description"):
            text = _cell(node["description"])
            out += [text[0].upper() + text[1:] + ("" if text.endswith(".") else "."), ""]
        out += _table(section_rows(schema, config, top))
    return "\n".join(out) + "\n"


def with_reference(text: str, block: str) -> str:
    """`text` with the part between the markers replaced by `block`."""
    if START not in text or END not in text:
        raise ValueError(f"the README has no {START} ... {END} markers")
    head, rest = text.split(START, 1)
    return f"{head}{START}\n{block}{END}{rest.split(END, 1)[1]}"


def reference_of(text: str) -> str:
    """The part of `text` between the markers."""
    return text.split(START, 1)[1].split(END, 1)[0].removeprefix("\n")


def main(argv: list[str] | None = None) -> None:
    """Print the key reference, or (``update``) rewrite it in the config README."""
    parser = argparse.ArgumentParser(prog="python -m uavmaneuver.pipeline.config_reference", description=main.__doc__)
    parser.add_argument("action", nargs="?", choices=["print", "update"], default="print")
    parser.add_argument("--root", type=Path, default=Path("."), help="the workflow's root folder")
    args = parser.parse_args(argv)
    schema = yaml.safe_load((args.root / "workflow" / "schemas" / "config.schema.yaml").read_text())
    config = yaml.safe_load((args.root / "config" / "config.yaml").read_text())
    block = reference(schema, config)
    if args.action == "print":
        sys.stdout.write(block)
        return
    readme = args.root / "config" / "README.md"
    readme.write_text(with_reference(readme.read_text(), block))


if __name__ == "__main__":
    main()
