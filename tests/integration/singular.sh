#!/usr/bin/env bash
# The gyrosphere reaching a singularity of (1.1) - |beta| -> 90 deg, and eps - delta -> 0 -
# ends the run with a clear error, never a NaN in the files: gyro-sim exits 1 naming the
# guard, its summary says failed; distributed, the plant exits 1 with the same error, the
# others stop because of it (exit 2), and the logger's rows are valid, finite and
# gyro-sim's rows, its summary.json gyro-sim's but for the mode, error and times.
# (deploy/run.sh on the first case: run_script.sh.)
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"

# scenario|the guard's message (an ERE; the value at which it fired is whatever gyro-sim
# found, and the distributed plant must find the very same)
cases=(
  "plant_singular|gyrosphere singular: \|cos\(beta\)\| = [0-9.e+-]+ is below the guard min_cos_beta = 1e-06; \(1\.1\) cannot be solved for the rates"
  "plant_singular_delta|gyrosphere singular: \|sin\(eps - delta\)\| = [0-9.e+-]+ is below the guard min_sin_eps_minus_delta = 1e-06; \(1\.1\) cannot be solved for the rates"
)
for c in "${cases[@]}"; do
  IFS='|' read -r name pattern <<< "$c"
  scenario="$SCENARIOS/$name.yaml"
  local_dir="$WORK/$name-local"
  code=0
  "$BIN/gyro-sim" "$scenario" --out "$local_dir" > "$WORK/$name-local.log" 2>&1 || code=$?
  [ "$code" -eq 1 ] || fail "$name: gyro-sim exited $code, expected 1"
  expected="$(grep -oE -m 1 "$pattern" "$WORK/$name-local.log")" || fail "$name: gyro-sim: $(cat "$WORK/$name-local.log")"
  check_tables "$local_dir" "$local_dir" --status failed

  out="$WORK/$name-dds"
  start_run "$out" "$scenario" "$(new_run_id)"
  wait_all 60
  clean_run_shm
  [ "${CODE[plant]}" -eq 1 ] || fail "$name: the plant exited ${CODE[plant]}, expected 1"
  grep -qF "gyro-plant: $expected" "$out/logs/plant.log" || fail "$name: plant: $(cat "$out/logs/plant.log")"
  for s in trajectory correction logger; do
    [ "${CODE[$s]}" -eq 2 ] || fail "$name: $s exited ${CODE[$s]}, expected 2"
    grep -qF "$expected" "$out/logs/$s.log" || fail "$name: $s does not quote the plant: $(cat "$out/logs/$s.log")"
  done
  check_tables "$out" "$local_dir" --status failed --common-prefix
  # Nothing is lost: the plant's record of the step that failed reached the logger, so
  # the same rows as gyro-sim, which writes a step's rows before it integrates it.
  for f in truth measurements torques vehicle; do
    cmp "$out/$f.csv" "$local_dir/$f.csv" || fail "$name: $f.csv differs from gyro-sim's"
  done
  # And summary.json says the same from both: the rows written, the time reached, alpha.
  python3 - "$local_dir/summary.json" "$out/summary.json" > "$WORK/$name-summaries.log" 2>&1 <<'PY' ||
import json, sys
sim, logger = (json.load(open(path)) for path in sys.argv[1:])
keys = ["status", "steps", "rows", "last_step", "simulated_s", "samples_per_topic", "max_abs_alpha_deg",
        "final_alpha_deg", "t_1e_s", "t_1pct_settle_s", "stability_certificate"]
differ = [f"{k}: gyro-sim {sim[k]!r}, logger {logger[k]!r}" for k in keys if sim[k] != logger[k]]
assert not differ, "; ".join(differ)
assert 0 < sim["rows"] < sim["steps"] + 1, f"rows {sim['rows']} of a run that failed mid-way"
PY
    fail "$name: the summaries differ: $(cat "$WORK/$name-summaries.log")"
  echo "$name: $(grep -m 1 -F "$expected" "$out/logs/plant.log")"
done
