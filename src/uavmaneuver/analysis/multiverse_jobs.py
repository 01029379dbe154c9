"""How the multiverse's work is cut into jobs and stored: specifications grouped by what
changes a city's build, cities cut into chunks, and the batches of several specifications packed
into one file.
"""

from ..core.keypaths import spec_id


def city_groups(specs, choices):
    """Specifications grouped by their readings of ``scenario.*`` choices (what changes a city's
    build): {group name: [spec, ...]}, the group named ``g-`` and a hash of those readings."""
    groups = {}
    for spec in specs:
        builds = tuple((k, v) for k, v in spec.simulation(choices) if k.startswith("scenario."))
        groups.setdefault("g" + spec_id(builds)[4:], []).append(spec)
    return groups


def city_chunks(first, count, per_job):
    """(first, last) city indices of the jobs over cities first .. first + count - 1."""
    return [(first + lo, first + min(lo + per_job, count) - 1) for lo in range(0, count, per_job)]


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
