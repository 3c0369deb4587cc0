#!/usr/bin/env bash
# Install what the SLURM test (tests/test_slurm.py) and scripts/slurm_local.sh need:
# Debian's SLURM daemons + client tools, munge for their authentication, and the
# Snakemake SLURM executor plugin (the `cluster` extra of pyproject.toml).
#
# Idempotent: packages already present are not fetched again.  Never fatal: CI calls this
# before the test suite, and a machine without apt/root (a developer's laptop) must still
# run the rest of the tests; the SLURM test then skips and says why.
set -euo pipefail
cd "$(dirname "$0")/.."

# The plugin version is pinned in pyproject.toml's `cluster` extra; installing the extra
# keeps the pin in one place.
if ! python3 -m pip install --quiet --disable-pip-version-check -e ".[cluster]"; then
    echo "install_slurm: pip could not install the 'cluster' extra" >&2
fi

# Binaries we need, and the Debian package that provides each.
packages=(slurmctld slurmd slurm-client munge)
missing=()
for cmd in slurmctld slurmd sbatch munged; do
    command -v "$cmd" >/dev/null 2>&1 || missing+=("$cmd")
done
if [ "${#missing[@]}" -eq 0 ]; then
    echo "install_slurm: SLURM and munge already installed"
    exit 0
fi

if ! command -v apt-get >/dev/null 2>&1; then
    echo "install_slurm: no apt-get on this machine; SLURM tests will be skipped" >&2
    exit 0
fi
if [ "$(id -u)" -ne 0 ]; then
    echo "install_slurm: not root, cannot apt-get install ${packages[*]}; SLURM tests will be skipped" >&2
    exit 0
fi

# Only refresh the package lists when they are missing (a fresh machine) or the install
# fails with the old ones: `apt-get update` costs time on every CI run otherwise.
# Debian's maintainer scripts try to start services via invoke-rc.d; there is no init here,
# so a policy-rc.d that forbids starting keeps the install from failing or hanging.
export DEBIAN_FRONTEND=noninteractive
policy=/usr/sbin/policy-rc.d
created_policy=0
if [ ! -e "$policy" ]; then
    printf '#!/bin/sh\nexit 101\n' > "$policy"
    chmod +x "$policy"
    created_policy=1
fi
install() {
    apt-get install -y -qq --no-install-recommends "${packages[@]}" >/tmp/install_slurm.apt.log 2>&1
}
status=0
if ! { compgen -G "/var/lib/apt/lists/*_Packages" >/dev/null && install; }; then
    apt-get update -qq >/tmp/install_slurm.apt.log 2>&1 && install || status=$?
fi
if [ "$created_policy" -eq 1 ]; then
    rm -f "$policy"
fi
if [ "$status" -ne 0 ]; then
    echo "install_slurm: apt-get install ${packages[*]} failed (status $status);" \
         "see /tmp/install_slurm.apt.log; SLURM tests will be skipped" >&2
    tail -n 5 /tmp/install_slurm.apt.log >&2 || true
    exit 0
fi
echo "install_slurm: installed ${packages[*]}"
