#!/usr/bin/env bash
# Installs, only when missing, every Debian package gyrocosim needs. Idempotent:
# a second run installs nothing and does not touch apt's lists.
set -euo pipefail

packages=(
  cmake g++ make pkg-config
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools
  libeigen3-dev libsundials-dev libyaml-cpp-dev
  googletest libgtest-dev libbenchmark-dev
  gnuplot-nox iproute2 openssl procps python3
  libhdf5-dev hdf5-tools python3-h5py python3-numpy python3-matplotlib python3-yaml
  libtinyxml2-dev
  munge slurmctld slurmd slurm-client
  libcpp-httplib-dev chromium
)

# One dpkg-query for all packages (a call per package costs a second on a slow VM).
installed="$(dpkg-query -W -f='${Package} ${Status}\n' "${packages[@]}" 2>/dev/null | awk '/ install ok installed$/ {print $1}' || true)"
missing=()
for p in "${packages[@]}"; do
  if ! grep -qx "$p" <<<"$installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "setup.sh: installing missing packages: ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
