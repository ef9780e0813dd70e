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

# gyro-monitor's page (deploy/monitor): Debian's npm only when there is no npm at all (a
# machine with node from elsewhere has its own).
command -v npm > /dev/null || missing+=(npm)

if [ ${#missing[@]} -gt 0 ]; then
  echo "setup.sh: installing missing packages: ${missing[*]}"
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# The page's npm packages (uPlot; puppeteer-core for the browser tests, which drive Debian's
# chromium: nothing downloads a browser) from the committed package-lock.json, only when
# node_modules is missing or older than the lock (npm ci writes node_modules/.package-lock.json).
monitor="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/monitor"
if [ ! -f "$monitor/node_modules/.package-lock.json" ] ||
   [ "$monitor/package-lock.json" -nt "$monitor/node_modules/.package-lock.json" ]; then
  echo "setup.sh: npm ci in $monitor"
  (cd "$monitor" && PUPPETEER_SKIP_DOWNLOAD=1 npm ci --no-audit --no-fund --loglevel=error) ||
    { echo "setup.sh: npm ci in $monitor failed (above)" >&2; exit 1; }
fi
