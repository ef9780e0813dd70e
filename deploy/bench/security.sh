#!/usr/bin/env bash
# What each DDS Security protection costs the lockstep step (issue 18), measured:
#   deploy/bench/security.sh [--steps N] [--reps R] [--domain D] [--variants A,B,...] [--work DIR]
# Runs the bench voyage (tests/bench/scenarios/voyage-3h.yaml cut to N steps, default
# 20,000) distributed, once per variant and repetition, the variants alternated within each
# repetition (their order reversed every other one, so that a drift of this shared machine's
# speed weighs on all alike): `plain` (the local profile, no security) and governances made
# by deploy/security/make-certs.sh with other protection kinds (below). Each run is timed by
# the plant's own clock (GYROCOSIM_STEP_TIMES) and its tables must equal gyro-sim's. Fast DDS
# 2.9.1's secure start-up stall (deploy/security/startup-failure.ere) is retried once, said.
# Prints one JSON object: per variant the median over the repetitions of the step p50, p99
# and mean (us) and the ratio of its p50 to plain's (medians of per-repetition ratios).
# Domain D (default 196). GYROCOSIM_BIN_DIR: the programs (default build/bin).
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
source "$repo/deploy/launch/roles.sh"
source "$repo/deploy/launch/shm.sh"
die() { echo "bench/security.sh: $*" >&2; exit 1; }

# name = rtps,metadata,data,discovery,liveliness protection kinds (make-certs.sh's options).
declare -A kinds=(
  [all]=SIGN,ENCRYPT,ENCRYPT,ENCRYPT,ENCRYPT          # what the project shipped before (session 8)
  [rtps-sign]=SIGN,NONE,ENCRYPT,ENCRYPT,ENCRYPT       # + a MAC over every RTPS message
  [metadata-encrypt]=NONE,ENCRYPT,ENCRYPT,ENCRYPT,ENCRYPT  # + every submessage encrypted
  [metadata-sign]=NONE,SIGN,ENCRYPT,ENCRYPT,ENCRYPT   # + every submessage signed
  [chosen]=NONE,NONE,ENCRYPT,ENCRYPT,ENCRYPT          # make-certs.sh's default
  [no-discovery]=NONE,NONE,ENCRYPT,NONE,NONE          # endpoint discovery and liveliness in clear
  # data SIGN (integrity without confidentiality) fails in Fast DDS 2.9.1: every reader logs
  # "Error decoding encoded payload" and discovery never completes; not a candidate.
  [auth-only]=NONE,NONE,NONE,NONE,NONE                # authentication and access control only
  [rtps-encrypt]=ENCRYPT,NONE,NONE,ENCRYPT,ENCRYPT     # every RTPS message encrypted, once
)
steps=20000 reps=3 domain=196 variants="plain,all,rtps-sign,metadata-encrypt,metadata-sign,chosen,no-discovery,auth-only" work=""
while [ $# -gt 0 ]; do
  case "$1" in
    --steps) steps="$2"; shift 2 ;;
    --reps) reps="$2"; shift 2 ;;
    --domain) domain="$2"; shift 2 ;;
    --variants) variants="$2"; shift 2 ;;
    --work) work="$2"; shift 2 ;;
    *) die "unknown argument $1 (usage: see the head of this file)" ;;
  esac
done
[[ "$steps" =~ ^[0-9]+$ ]] && [ "$steps" -ge 100 ] || die "--steps $steps: expected an integer >= 100"
[[ "$reps" =~ ^[0-9]+$ ]] && [ "$reps" -ge 1 ] || die "--reps $reps: expected an integer >= 1"
IFS=, read -ra names <<< "$variants"
for v in "${names[@]}"; do
  [ "$v" = plain ] || [ -n "${kinds[$v]:-}" ] || die "unknown variant '$v' (plain ${!kinds[*]})"
done
bin="${GYROCOSIM_BIN_DIR:-$repo/build/bin}"
for s in sim "${GYROCOSIM_ROLES[@]}"; do [ -x "$bin/gyro-$s" ] || die "$bin/gyro-$s not built"; done
export GYROCOSIM_BIN_DIR="$bin"
work="${work:-$(mktemp -d /tmp/gyro-bench-security.XXXXXX)}"
mkdir -p "$work"
shm_file="$work/shm-files"
: > "$shm_file"
pids=()
cleanup() {
  local p
  for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null || true; done
  local left
  left="$(shm_leftovers "$shm_file" "$domain" | sort -u)"
  [ -z "$left" ] || rm -f $left
}
trap cleanup EXIT

scenario="$work/voyage-$steps.yaml"
python3 "$repo/tests/bench/bench_report.py" scenario "$repo/tests/bench/scenarios/voyage-3h.yaml" "$steps" "$scenario"
"$bin/gyro-sim" "$scenario" --out "$work/reference" > "$work/reference.log" 2>&1 || die "gyro-sim failed: $(cat "$work/reference.log")"
for v in "${names[@]}"; do
  [ "$v" = plain ] && continue
  IFS=, read -r rtps metadata data discovery liveliness <<< "${kinds[$v]}"
  "$repo/deploy/security/make-certs.sh" "$work/certs-$v" --force --rtps-protection "$rtps" \
    --metadata-protection "$metadata" --data-protection "$data" --discovery-protection "$discovery" \
    --liveliness-protection "$liveliness" > "$work/certs-$v.log" 2>&1 || die "make-certs.sh ($v): $(cat "$work/certs-$v.log")"
done

# one_run DIR VARIANT: the four services through their launch scripts; 0 if every one
# exited 0, 3 if it failed in the secure start-up stall, 1 otherwise.
one_run() {
  local dir="$1" v="$2" s p c rc=0 env=(GYROCOSIM_PROFILE=local)
  [ "$v" = plain ] || env=(GYROCOSIM_PROFILE=secure GYROCOSIM_SECURITY_DIR="$work/certs-$v")
  rm -rf "$dir"
  mkdir -p "$dir/logs"
  local run_id
  run_id="$(od -An -N8 -tu8 /dev/urandom | tr -d ' ')"
  local -A pid=()
  for s in "${GYROCOSIM_ROLES[@]}"; do
    local extra=()
    [ "$s" = logger ] && extra=(--out "$dir/run")
    env "${env[@]}" GYROCOSIM_STEP_TIMES="$dir/step-times.txt" \
      "$repo/deploy/launch/$s.sh" "$scenario" --domain "$domain" --run-id "$run_id" "${extra[@]}" \
      > "$dir/logs/$s.log" 2>&1 &
    pid[$s]=$!
    pids+=($!)
  done
  sleep 0.5
  shm_track "$shm_file" "${pid[@]}"
  for s in "${GYROCOSIM_ROLES[@]}"; do
    c=0
    wait "${pid[$s]}" || c=$?
    [ "$c" -eq 0 ] || rc=1
  done
  pids=()
  if [ "$rc" -ne 0 ]; then
    grep -qEf "$repo/deploy/security/startup-failure.ere" "$dir"/logs/*.log && return 3
    return 1
  fi
  for f in truth measurements torques vehicle; do
    cmp -s "$work/reference/$f.csv" "$dir/run/$f.csv" || die "$v: $f.csv differs from gyro-sim's ($dir)"
  done
  python3 "$repo/tests/bench/bench_report.py" step-times "$dir/step-times.txt" "gyro-plant GYROCOSIM_STEP_TIMES" \
    "$dir.steps.json"
  rm -rf "$dir/run"/*.csv "$dir/run/run.h5" "$dir/step-times.txt"
}

for r in $(seq 1 "$reps"); do
  order=("${names[@]}")
  if [ $((r % 2)) = 0 ]; then
    order=()
    for ((i = ${#names[@]} - 1; i >= 0; i--)); do order+=("${names[$i]}"); done
  fi
  for v in "${order[@]}"; do
    c=0
    one_run "$work/$v.$r" "$v" || c=$?
    if [ "$c" = 3 ]; then
      echo "bench/security.sh: NOTE: $v run $r stalled in the secure start-up (Fast DDS 2.9.1); starting it once more" >&2
      echo "$v.$r" >> "$work/retries.txt"
      c=0
      one_run "$work/$v.$r" "$v" || c=$?
    fi
    [ "$c" = 0 ] || { tail -n 3 "$work/$v.$r"/logs/*.log >&2; die "the $v run $r failed ($work/$v.$r)"; }
    echo "bench/security.sh: $v run $r: step p50 $(python3 -c 'import json,sys; print(round(json.load(open(sys.argv[1]))["p50_us"],1))' "$work/$v.$r.steps.json") us" >&2
  done
done

python3 - "$work" "$steps" "$reps" "$variants" <<'PY'
import json, os, statistics, sys
work, steps, reps, names = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), sys.argv[4].split(",")
load = lambda v, r: json.load(open(os.path.join(work, f"{v}.{r}.steps.json")))
retries = open(os.path.join(work, "retries.txt")).read().split() if os.path.exists(os.path.join(work, "retries.txt")) else []
out = {"steps": steps, "reps": reps, "loadavg": float(open("/proc/loadavg").read().split()[0]),
       "startup_retries": retries, "variants": {}}
for v in names:
    runs = [load(v, r) for r in range(1, reps + 1)]
    entry = {k: statistics.median(x[k] for x in runs) for k in ("p50_us", "p90_us", "p99_us", "mean_us")}
    entry["p50_us_each"] = [x["p50_us"] for x in runs]
    if "plain" in names:
        entry["over_plain_p50"] = statistics.median(load(v, r)["p50_us"] / load("plain", r)["p50_us"] for r in range(1, reps + 1))
    out["variants"][v] = entry
print(json.dumps(out, indent=2))
PY
