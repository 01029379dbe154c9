"""The CPU-time counters the benchmarks that time whole processes share."""

import os
import resource
from pathlib import Path


def children_cpu_s():
    """CPU seconds of the processes this one has started and waited for (its process tree)."""
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def machine_cpu_s():
    """CPU seconds every processor of the machine has spent so far, idle and I/O wait excluded: what
    a process tree's counter misses, such as jobs started by a cluster's daemons."""
    fields = [int(v) for v in Path("/proc/stat").read_text().split("\n", 1)[0].split()[1:]]
    return (sum(fields) - fields[3] - fields[4]) / os.sysconf("SC_CLK_TCK")
