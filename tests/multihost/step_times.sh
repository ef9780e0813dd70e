#!/usr/bin/env bash
# The step time (wall_s / steps from summary.json) of the same scenario on one host, on
# one host with DDS Security, and across network namespaces with the discovery server, and
# the time around the run (launch to last exit, minus wall_s: start-up and shutdown):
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

now() { date +%s.%N; }
# measure CONFIG OUT_DIR BEGIN: checks the run, records its step time and overhead.
measure() {
  local config="$1" out="$2" begin="$3" end overhead
  end="$(now)"
  same_tables "$WORK/reference" "$out"
  completed "$out"
  overhead="$(python3 -c "import json,sys; print('%.2f' % (float(sys.argv[2]) - float(sys.argv[1])
              - json.load(open(sys.argv[3]))['wall_s']))" "$begin" "$end" "$out/summary.json")"
  echo "$config $(step_time "$out") $overhead" | tee -a "$results"
}

for i in $(seq "$repeats"); do
  out="$WORK/local-$i"
  begin="$(now)"
  cosim "$out" "$(new_run_id)" GYROCOSIM_PROFILE=local
  wait_for 600 "${COSIM_NAMES[@]}"
  cosim_ok "$out"
  measure one-host "$out" "$begin"

  out="$WORK/secure-$i"
  begin="$(now)"
  cosim "$out" "$(new_run_id)" GYROCOSIM_PROFILE=secure GYROCOSIM_SECURITY_DIR="$WORK/certs"
  wait_for 600 "${COSIM_NAMES[@]}"
  cosim_ok "$out"
  measure one-host-secure "$out" "$begin"

  out="$WORK/namespaces-$i"
  begin="$(now)"
  netns_run "$out"
  measure namespaces-discovery-server "$out" "$begin"
done

python3 - "$results" "$WORK/step_times.json" "$SCENARIO" <<'PY'
import json, statistics, sys
runs, around = {}, {}
for line in open(sys.argv[1]):
    config, ms, overhead = line.split()
    runs.setdefault(config, []).append(float(ms))
    around.setdefault(config, []).append(float(overhead))
report = {"scenario": sys.argv[3], "step_ms": "wall_s / steps", "around_s": "launch to last exit - wall_s",
          "median_step_ms": {c: statistics.median(v) for c, v in runs.items()},
          "median_around_s": {c: statistics.median(v) for c, v in around.items()},
          "runs_step_ms": runs, "runs_around_s": around}
json.dump(report, open(sys.argv[2], "w"), indent=2)
for c, v in runs.items():
    print("%-28s median %.3f ms/step (runs %s); start-up + shutdown median %.1f s" % (
        c, statistics.median(v), ", ".join("%.3f" % x for x in v), statistics.median(around[c])))
PY
