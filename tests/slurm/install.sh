#!/usr/bin/env bash
# Install what tests/test_slurm.py needs to start its one-node SLURM cluster:
# the SLURM daemons and client tools (slurm-wlm) and the munge
# authentication daemon.  Debian/Ubuntu only; must run as root (or with
# passwordless sudo).  Safe to call repeatedly: when everything is already
# on PATH it exits without touching the package manager.
#
#   bash tests/slurm/install.sh
set -euo pipefail

need=(slurmctld slurmd sbatch srun squeue sinfo scancel scontrol munged munge unmunge)
missing=()
for tool in "${need[@]}"; do
    if ! PATH="$PATH:/usr/sbin:/sbin" command -v "$tool" >/dev/null 2>&1; then
        missing+=("$tool")
    fi
done
if [ "${#missing[@]}" -eq 0 ]; then
    echo "slurm test prerequisites already installed ($(slurmd -V 2>/dev/null || echo slurmd))"
    exit 0
fi
echo "missing: ${missing[*]}; installing slurm-wlm and munge"

if [ "$(id -u)" -eq 0 ]; then
    SUDO=()
elif command -v sudo >/dev/null 2>&1; then
    SUDO=(sudo -n)
else
    echo "error: need root (or sudo) to install packages" >&2
    exit 1
fi
if ! command -v apt-get >/dev/null 2>&1; then
    echo "error: apt-get not found; install SLURM (slurmctld, slurmd, client tools) and munge by hand" >&2
    exit 1
fi

export DEBIAN_FRONTEND=noninteractive
# Wait for a concurrent apt/dpkg run to release its lock instead of failing at once.
APT_WAIT=(-o DPkg::Lock::Timeout=300)
"${SUDO[@]}" apt-get "${APT_WAIT[@]}" update -qq
# slurm-wlm pulls in slurmctld, slurmd and slurm-client; munge provides the
# munged daemon and the munge/unmunge clients.  The packages' service units
# are never started here: the test runs its own daemons.
"${SUDO[@]}" apt-get "${APT_WAIT[@]}" install -y -qq --no-install-recommends slurm-wlm munge

for tool in "${need[@]}"; do
    if ! PATH="$PATH:/usr/sbin:/sbin" command -v "$tool" >/dev/null 2>&1; then
        echo "error: $tool still missing after installation" >&2
        exit 1
    fi
done
echo "installed: $(slurmd -V 2>/dev/null || echo slurm), $(munged --version 2>/dev/null | head -n1 || echo munge)"
