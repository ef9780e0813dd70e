# Sourced by deploy/launch/<service>.sh: finds the program and the Fast DDS profile.
# Environment (each also a launch option, taken out before the service sees the rest):
#   GYROCOSIM_BIN_DIR   where the programs are (default: <repo>/build/bin)
#   GYROCOSIM_PROFILE   --dds-profile NAME|FILE, one of
#     local             (default) one host: shared memory + UDP on loopback
#     lan               UDPv4 on every interface, multicast discovery: hosts of one LAN
#     discovery-server  UDPv4 unicast only, no multicast: clients of a Fast DDS discovery
#                       server (deploy/launch/discovery-server.sh) at
#                       GYROCOSIM_DISCOVERY_SERVER (--discovery-server IP:PORT[;IP:PORT...])
#     secure            local with DDS Security: authentication, access control, encryption,
#                       the identity GYROCOSIM_SECURITY_DIR/<service> (--security-dir DIR,
#                       made by deploy/security/make-certs.sh DIR)
#     lan+secure        the same between hosts (local+secure = secure). Not with the
#                       discovery server: Fast DDS 2.9 cannot secure it (README.md, "Security")
#     FILE              the path of an XML file (with a "/" or ending in .xml), as it is.
#   If GYROCOSIM_PROFILE is not set and FASTRTPS_DEFAULT_PROFILES_FILE is, that file is used
#   as it is.
#   GYROCOSIM_STARTUP_RETRY  with a secure profile, a loop member that stalls in start-up
#                       (Fast DDS 2.9.1) is started once more (default 1; 0: never):
#                       gyrocosim_run_retrying_startup below
#   GYROCOSIM_RUNTIME_DIR  where the rendered secure profiles go (default
#                       ${XDG_RUNTIME_DIR:-/tmp}/gyrocosim-<uid>); XML has no variables, so a
#                       service's key and certificate paths are written into a copy of
#                       secure.xml (deploy/security/secure-profile.py), rewritten at each launch.

# gyrocosim_profile_setup SERVICE: resolves GYROCOSIM_PROFILE (and the variables above) into
# FASTRTPS_DEFAULT_PROFILES_FILE and, for the discovery server, ROS_DISCOVERY_SERVER.
# SERVICE also names its identity, the certificate directory under the security dir.
# Exits with a message naming what is wrong.
gyrocosim_profile_setup() {
  local identity="$1" who="launch/$1.sh"
  local repo name base secure=0 file
  repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
  if [ -z "${GYROCOSIM_PROFILE:-}" ] && [ -n "${FASTRTPS_DEFAULT_PROFILES_FILE:-}" ]; then
    return 0
  fi
  name="${GYROCOSIM_PROFILE:-local}"
  case "$name" in
    */*|*.xml)
      [ -r "$name" ] || { echo "$who: Fast DDS profile $name not found" >&2; exit 1; }
      export FASTRTPS_DEFAULT_PROFILES_FILE="$name"
      return 0 ;;
    secure) base=local; secure=1 ;;
    local|lan|discovery-server) base="$name" ;;
    local+secure|lan+secure) base="${name%+secure}"; secure=1 ;;
    discovery-server+secure)
      # Blocked in Debian's Fast DDS 2.9.1: with security the server's GUID prefix is derived
      # from its certificate, but 2.9 clients only know the well-known prefix of
      # ROS_DISCOVERY_SERVER (secure discovery servers came in Fast DDS 2.10).
      echo "$who: profile $name is not supported by Fast DDS 2.9 (a secure discovery server" \
           "needs Fast DDS >= 2.10): use lan+secure between hosts" >&2
      exit 1 ;;
    *)
      echo "$who: unknown profile '$name' (GYROCOSIM_PROFILE or --dds-profile): expected local, lan," \
           "discovery-server, secure, lan+secure or the path of an XML file" >&2
      exit 1 ;;
  esac
  file="$repo/deploy/profiles/$base.xml"
  # secure.xml is local.xml with the security block: the secure profile on one host.
  [ "$secure" = 1 ] && [ "$base" = local ] && file="$repo/deploy/profiles/secure.xml"
  [ -r "$file" ] || { echo "$who: Fast DDS profile $file not found" >&2; exit 1; }

  if [ "$base" = discovery-server ]; then
    local servers="${GYROCOSIM_DISCOVERY_SERVER:-}" entry
    if [ -z "$servers" ]; then
      echo "$who: profile $name needs the discovery server's address: GYROCOSIM_DISCOVERY_SERVER=IP:PORT" \
           "or --discovery-server IP:PORT (several: IP:PORT;IP:PORT, the n-th is server id n)" >&2
      exit 1
    fi
    local -a entries
    IFS=";" read -ra entries <<< "$servers"
    for entry in "${entries[@]}"; do
      # IPv4 or host name, optional port; an empty entry keeps a server id free (Fast DDS syntax).
      if [ -n "$entry" ] && ! [[ "$entry" =~ ^[A-Za-z0-9.-]+(:[0-9]{1,5})?$ ]]; then
        echo "$who: discovery server '$entry' in '$servers': expected IP:PORT (e.g. 10.0.0.5:11811)" >&2
        exit 1
      fi
    done
    # The Fast DDS 2.9 variable that makes every participant of a SIMPLE profile a client of
    # these servers (see discovery-server.xml).
    export ROS_DISCOVERY_SERVER="$servers"
  else
    # A value left in the environment (ROS 2 setups set it) would turn these profiles'
    # participants into clients of a server that is not there.
    unset ROS_DISCOVERY_SERVER
  fi

  if [ "$secure" = 1 ]; then
    local dir="${GYROCOSIM_SECURITY_DIR:-}" runtime out sum
    if [ -z "$dir" ]; then
      echo "$who: profile $name needs the security material: make it with deploy/security/make-certs.sh DIR," \
           "then set GYROCOSIM_SECURITY_DIR=DIR or pass --security-dir DIR" >&2
      exit 1
    fi
    [ -d "$dir" ] || { echo "$who: security directory $dir (GYROCOSIM_SECURITY_DIR) not found" >&2; exit 1; }
    dir="$(cd "$dir" && pwd)"
    runtime="${GYROCOSIM_RUNTIME_DIR:-${XDG_RUNTIME_DIR:-/tmp}/gyrocosim-$(id -u)}"
    mkdir -p -m 0700 "$runtime" || { echo "$who: cannot create $runtime (GYROCOSIM_RUNTIME_DIR)" >&2; exit 1; }
    # One file per identity, transport and security directory: concurrent launches with
    # other settings never overwrite each other's profile.
    sum="$(printf '%s' "$dir" | cksum | cut -d' ' -f1)"
    out="$runtime/$identity-$base-secure-$sum.xml"
    python3 "$repo/deploy/security/secure-profile.py" --base "$file" --secure "$repo/deploy/profiles/secure.xml" \
      --security-dir "$dir" --identity "$identity" --out "$out" ||
      { echo "$who: could not render the secure profile (above)" >&2; exit 1; }
    file="$out"
  fi
  export FASTRTPS_DEFAULT_PROFILES_FILE="$file"
}

# gyrocosim_launch_options ARGS...: takes the launch options out of ARGS into the variables
# above; what is left is in GYROCOSIM_ARGS (an array), for the service.
gyrocosim_launch_options() {
  GYROCOSIM_ARGS=()
  while [ $# -gt 0 ]; do
    case "$1" in
      --dds-profile|--discovery-server|--security-dir)
        [ $# -ge 2 ] || { echo "launch: $1 needs a value" >&2; exit 1; }
        gyrocosim_set_option "$1" "$2"
        shift 2 ;;
      --dds-profile=*|--discovery-server=*|--security-dir=*)
        gyrocosim_set_option "${1%%=*}" "${1#*=}"
        shift ;;
      *) GYROCOSIM_ARGS+=("$1"); shift ;;
    esac
  done
}

gyrocosim_set_option() {
  case "$1" in
    --dds-profile) export GYROCOSIM_PROFILE="$2" ;;
    --discovery-server) export GYROCOSIM_DISCOVERY_SERVER="$2" ;;
    --security-dir) export GYROCOSIM_SECURITY_DIR="$2" ;;
  esac
}

gyrocosim_launch() {
  local service="$1"
  shift
  local here repo bin
  here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
  repo="$(cd "$here/../.." && pwd)"
  bin="${GYROCOSIM_BIN_DIR:-$repo/build/bin}/gyro-$service"
  if [ ! -x "$bin" ]; then
    echo "launch/$service.sh: $bin not found: build first (deploy/run.sh builds, or" \
         "cmake -S $repo -B $repo/build -DCMAKE_BUILD_TYPE=Release && cmake --build $repo/build -j2)" >&2
    exit 1
  fi
  gyrocosim_launch_options "$@"
  gyrocosim_profile_setup "$service"
  case "${GYROCOSIM_PROFILE:-}" in
    *secure) gyrocosim_is_role "$service" && [ "${GYROCOSIM_STARTUP_RETRY:-1}" != 0 ] &&
               gyrocosim_run_retrying_startup "$service" "$bin" ;;
  esac
  exec "$bin" "${GYROCOSIM_ARGS[@]}"
}

gyrocosim_is_role() {
  local r
  source "$(dirname "${BASH_SOURCE[0]}")/roles.sh"
  for r in "${GYROCOSIM_ROLES[@]}"; do [ "$r" = "$1" ] && return 0; done
  return 1
}

# gyrocosim_run_retrying_startup SERVICE PROGRAM: runs PROGRAM with GYROCOSIM_ARGS and exits
# with its code; once, if it stopped in start-up the way Fast DDS 2.9.1's secure discovery
# now and then stalls (two services never match, or one never discovers another, within
# cosim.peer_timeout: deploy/security/startup-failure.ere), says so and starts it again.
# Every member of the run does the same at about the same moment (the first to time out
# fails, the others stop on its FAILED at once), so they meet again; a user or a systemd
# unit never has to start a secure run twice. GYROCOSIM_STARTUP_RETRY=0 turns it off.
# The program's stderr goes through tee (kept to read its last words); SIGINT, SIGTERM and
# SIGHUP are passed on to it, so that it stops as if it had been exec'ed; if this script is
# killed, the kernel sends it SIGTERM (setpriv --pdeathsig, util-linux).
gyrocosim_run_retrying_startup() {
  local service="$1" bin="$2" ere attempt code child words
  ere="$(cd "$(dirname "${BASH_SOURCE[0]}")/../security" && pwd)/startup-failure.ere"
  words="$(mktemp "${TMPDIR:-/tmp}/gyrocosim-$service-stderr.XXXXXX")"
  for attempt in 1 2; do
    : > "$words"
    # --pdeathsig: should this script be killed (SIGKILL, which it cannot pass on), the
    # program gets SIGTERM from the kernel instead of running on without it.
    setpriv --pdeathsig TERM -- "$bin" "${GYROCOSIM_ARGS[@]}" 2> >(tee -a "$words" >&2) &
    child=$!
    trap 'kill -INT "$child" 2>/dev/null' INT
    trap 'kill -TERM "$child" 2>/dev/null' TERM
    trap 'kill -HUP "$child" 2>/dev/null' HUP
    # wait returns early (> 128) when a trapped signal arrives: wait again until it exits.
    while :; do
      code=0
      wait "$child" || code=$?
      kill -0 "$child" 2>/dev/null || break
    done
    trap - INT TERM HUP
    wait  # tee, so that every word is in $words
    if [ "$attempt" = 1 ] && { [ "$code" = 1 ] || [ "$code" = 2 ]; } && grep -qEf "$ere" "$words"; then
      echo "launch/$service.sh: NOTE: the secure start-up stalled (Fast DDS 2.9.1's secure discovery left" \
           "services unmatched within the peer timeout, above): starting gyro-$service once more" \
           "in ${GYROCOSIM_STARTUP_RETRY_DELAY:-4} s" >&2
      # Not before the other members' first instances are gone: a new instance would take
      # their last words (FAILED, STOPPED) for the failure of the new run and stop again.
      # They leave within about a second of the first failure (the way out, README).
      sleep "${GYROCOSIM_STARTUP_RETRY_DELAY:-4}"
      continue
    fi
    break
  done
  rm -f "$words"
  exit "$code"
}
