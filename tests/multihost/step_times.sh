#!/usr/bin/env bash
# The step time (wall_s / steps from summary.json) of the same scenario on one host, on
# one host with DDS Security, and across network namespaces with the discovery server:
#   tests/multihost/step_times.sh BIN_DIR DOMAIN WORK_DIR
#   REPEATS=N (default 3) runs of each; GYROCOSIM_TEST_SCENARIO=FILE (default
#   tests/multihost/scenarios/cross_hosts.yaml). Needs root for the namespaces.
# Prints each run and the median of each configuration; writes WORK_DIR/step_times.json.
# Every run is also checked against gyro-sim, bit for bit. A measurement, not a test:
# times depend on the machine and its load.
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
source "$(dirname "${BASH_SOURCE[0]}")/netns.sh"
repeats="${REPEATS:-3}"
[[ "$repeats" =~ ^[1-9][0-9]*$ ]] || fail "REPEATS=$repeats: expected a positive integer"

reference "$WORK/reference"
make_certs "$WORK/certs"
netns_setup
results="$WORK/results.txt"
: > "$results"

measure() {
  local config="$1" out="$2"
  same_tables "$WORK/reference" "$out"
  completed "$out"
  echo "$config $(step_time "$out")" | tee -a "$results"
}

for i in $(seq "$repeats"); do
  out="$WORK/local-$i"
  cosim "$out" "$(new_run_id)" GYROCOSIM_PROFILE=local
  wait_for 600 "${COSIM_NAMES[@]}"
  cosim_ok "$out"
  measure one-host "$out"

  out="$WORK/secure-$i"
  cosim "$out" "$(new_run_id)" GYROCOSIM_PROFILE=secure GYROCOSIM_SECURITY_DIR="$WORK/certs"
  wait_for 600 "${COSIM_NAMES[@]}"
  cosim_ok "$out"
  measure one-host-secure "$out"

  out="$WORK/namespaces-$i"
  netns_run "$out"
  measure namespaces-discovery-server "$out"
done

python3 - "$results" "$WORK/step_times.json" "$SCENARIO" <<'PY'
import json, statistics, sys
runs = {}
for line in open(sys.argv[1]):
    config, ms = line.split()
    runs.setdefault(config, []).append(float(ms))
report = {"scenario": sys.argv[3], "unit": "ms per step (wall_s / steps)",
          "median": {c: statistics.median(v) for c, v in runs.items()}, "runs": runs}
json.dump(report, open(sys.argv[2], "w"), indent=2)
for c, v in runs.items():
    print("%-30s median %.3f ms/step  (runs: %s)" % (c, statistics.median(v), ", ".join("%.3f" % x for x in v)))
PY
