# Sourced by tests/security/*.sh (BIN_DIR DOMAIN WORK_DIR): tests/multihost/lib.sh (processes,
# clean-up, reference, comparisons) plus the secure co-simulation and the intruder.
source "$(dirname "${BASH_SOURCE[0]}")/../multihost/lib.sh"

INTRUDER="$TESTS_BIN/gyro-intruder"
[ -x "$INTRUDER" ] || fail "$INTRUDER not built"
PROFILES="$REPO/deploy/profiles"
RENDER="$REPO/deploy/security/secure-profile.py"

# The real deployment's security material, and the gyro-sim reference with its steps and dt.
CERTS="$WORK/certs"
make_certs "$CERTS"
# SECURE_PACE=F (set before sourcing): the scenario paced at F x real time, so that an
# intruder started once the run is under way (under_way) has seconds of it to attack.
if [ -n "${SECURE_PACE:-}" ]; then
  sed "s/pace: fast/pace: $SECURE_PACE/" "$SCENARIO" > "$WORK/paced.yaml"
  grep -q "pace: $SECURE_PACE," "$WORK/paced.yaml" || fail "could not pace $SCENARIO"
  SCENARIO="$WORK/paced.yaml"
fi
reference "$WORK/reference"
STEPS="$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['steps'])" "$WORK/reference/summary.json")"
DT_NS="$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['configuration']['cosim']['dt_ns'])" \
         "$WORK/reference/summary.json")"

# secure_cosim OUT_DIR RUN_ID: the four services under the secure profile, with the identities
# of CERTS, started through their launch scripts.
secure_cosim() {
  cosim "$1" "$2" GYROCOSIM_PROFILE=secure GYROCOSIM_SECURITY_DIR="$CERTS"
}

# under_way OUT_DIR: returns once the logger of the cosim writing OUT_DIR has recorded
# 100 steps (the secure handshakes among the services are over); returns 1 if a service
# of it stopped before.
under_way() {
  local t n
  for t in $(seq 600); do
    [ -f "$1/truth.csv" ] && [ "$(wc -l < "$1/truth.csv")" -gt 100 ] && return 0
    for n in "${COSIM_NAMES[@]}"; do exited "${PID[$n]}" && return 1; done
    sleep 0.1
  done
  fail "the run writing $1 had not recorded 100 steps after 60 s"
}

# secure_start OUT_DIR RUN_ID: secure_cosim, returning once it is under way; sets
# SECURE_OUT to the directory of the run that is. Fast DDS 2.9.1's secure discovery now
# and then leaves two services unmatched past the 30 s peer timeout when CI runs other
# tests alongside (about once in 30-50 secure start-ups there; not in 30 concurrent ones
# by hand), or one participant never discovered by another (its authentication never
# completed; seen once under ctest -j2): the run then fails in start-up, each service
# naming what it still waited for or whom it never saw (before the intruder, in the tests
# that start it later). That one failure is said and retried once, same run id (its
# services are gone), in OUT_DIR-retry; a second one, or any other failure, fails the test.
# The services' messages for it: deploy/security/startup-failure.ere (bench.sh retries alike).
secure_start() {
  SECURE_OUT="$1"
  secure_cosim "$SECURE_OUT" "$2"
  under_way "$SECURE_OUT" && return 0
  wait_for 60 "${COSIM_NAMES[@]}"
  tail -n 5 "$SECURE_OUT"/logs/*.log >&2
  grep -qEf "$REPO/deploy/security/startup-failure.ere" "$SECURE_OUT"/logs/*.log ||
    fail "the secure run writing $SECURE_OUT stopped before it was under way"
  echo "NOTE: the secure services did not all discover and match each other within the peer timeout" \
       "(Fast DDS 2.9.1 secure discovery, see tests/security/lib.sh); starting the secure run once more" >&2
  SECURE_OUT="$1-retry"
  secure_cosim "$SECURE_OUT" "$2"
  under_way "$SECURE_OUT" && return 0
  tail -n 5 "$SECURE_OUT"/logs/*.log >&2
  fail "the secure run writing $SECURE_OUT stopped before it was under way (the second start)"
}

# render OUT_FILE ARGS...: a secure profile (secure.xml) for a participant of the tests,
# with the identity files that ARGS name (secure-profile.py options).
render() {
  local out="$1"
  shift
  python3 "$RENDER" --base "$PROFILES/secure.xml" --secure "$PROFILES/secure.xml" --out "$out" "$@" ||
    fail "rendering $out failed"
}

# intruder_start PROFILE_FILE RUN_ID: gyro-intruder on this domain with that Fast DDS profile,
# forging torques of the run RUN_ID; returns once it is on the domain (or refused).
intruder_start() {
  local profile="$1" run_id="$2" t
  start intruder "$WORK/intruder.out" env FASTRTPS_DEFAULT_PROFILES_FILE="$profile" "$INTRUDER" \
    --domain "$DOMAIN" --run-id "$run_id" --steps "$STEPS" --dt-ns "$DT_NS" --duration 200
  for t in $(seq 100); do
    grep -q '^readers_refused=\|^participant=refused' "$WORK/intruder.out" && return 0
    exited "${PID[intruder]}" && fail "the intruder died: $(cat "$WORK/intruder.out")"
    sleep 0.1
  done
  fail "the intruder did not come up within 10 s: $(cat "$WORK/intruder.out")"
}

# intruder_stop: stops it (SIGTERM: it reports and leaves) and reads its report into REPORT.
declare -A REPORT
intruder_stop() {
  local line
  exited "${PID[intruder]}" && fail "the intruder stopped before the end of the run: $(cat "$WORK/intruder.out")"
  kill -TERM "${PID[intruder]}"
  wait_for 30 intruder
  [ "${CODE[intruder]}" -eq 0 ] || fail "the intruder exited with ${CODE[intruder]}: $(cat "$WORK/intruder.out")"
  REPORT=()
  while IFS='=' read -r key value; do
    [[ "$key" =~ ^[a-z_]+$ ]] && REPORT[$key]="$value"
  done < <(grep -E '^[a-z_]+=' "$WORK/intruder.out")
  line="$(for k in "${!REPORT[@]}"; do printf '%s=%s ' "$k" "${REPORT[$k]}"; done)"
  echo "intruder: $line"
}

# expect KEY OP VALUE: asserts on the intruder's report (OP: = or -ge or -eq).
expect() {
  local key="$1" op="$2" value="$3" got="${REPORT[$1]:-}"
  [ -n "$got" ] || fail "the intruder did not report $key: $(cat "$WORK/intruder.out")"
  case "$op" in
    =) [ "$got" = "$value" ] ;;
    *) [ "$got" "$op" "$value" ] ;;
  esac || fail "intruder: expected $key $op $value, got $key=$got"
}

# unchanged OUT_DIR: the run completed and equals gyro-sim bit for bit (no forged torque got in).
unchanged() {
  cosim_ok "$1"
  completed "$1"
  same_tables "$WORK/reference" "$1"
}
