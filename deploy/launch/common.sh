# Sourced by deploy/launch/<service>.sh: finds the program and the Fast DDS profile.
#   GYROCOSIM_BIN_DIR   where the programs are (default: <repo>/build/bin)
#   GYROCOSIM_PROFILE   "local" (default: shared memory + UDP on loopback, one host),
#                       "lan" (UDPv4 on every interface, services on several hosts),
#                       or the path of an XML file. If it is not set and
#                       FASTRTPS_DEFAULT_PROFILES_FILE is, that file is used as it is.
gyrocosim_launch() {
  local service="$1"
  shift
  local here repo bin profile
  here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
  repo="$(cd "$here/../.." && pwd)"
  bin="${GYROCOSIM_BIN_DIR:-$repo/build/bin}/gyro-$service"
  if [ ! -x "$bin" ]; then
    echo "launch/$service.sh: $bin not found: build first (deploy/run.sh builds, or" \
         "cmake -S $repo -B $repo/build -DCMAKE_BUILD_TYPE=Release && cmake --build $repo/build -j2)" >&2
    exit 1
  fi
  if [ -n "${GYROCOSIM_PROFILE:-}" ] || [ -z "${FASTRTPS_DEFAULT_PROFILES_FILE:-}" ]; then
    profile="${GYROCOSIM_PROFILE:-local}"
    case "$profile" in
      */*|*.xml) ;;
      *) profile="$repo/deploy/profiles/$profile.xml" ;;
    esac
    if [ ! -r "$profile" ]; then
      echo "launch/$service.sh: Fast DDS profile $profile not found (GYROCOSIM_PROFILE=local, lan or a file)" >&2
      exit 1
    fi
    export FASTRTPS_DEFAULT_PROFILES_FILE="$profile"
  fi
  exec "$bin" "$@"
}
