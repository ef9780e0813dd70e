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
source "$here/lib.sh"
for s in sim "${GYROCOSIM_ROLES[@]}"; do [ -x "$bin/gyro-$s" ] || die "$bin/gyro-$s not built"; done
export GYROCOSIM_BIN_DIR="$bin"
bench_prepare security
for v in "${names[@]}"; do
  [ "$v" = plain ] && continue
  IFS=, read -r rtps metadata data discovery liveliness <<< "${kinds[$v]}"
  "$repo/deploy/security/make-certs.sh" "$work/certs-$v" --force --rtps-protection "$rtps" \
    --metadata-protection "$metadata" --data-protection "$data" --discovery-protection "$discovery" \
    --liveliness-protection "$liveliness" > "$work/certs-$v.log" 2>&1 || die "make-certs.sh ($v): $(cat "$work/certs-$v.log")"
done

# one_run DIR VARIANT: one run; 0 if it completed, 3 if it failed in the secure start-up
# stall, 1 otherwise.
one_run() {
  local dir="$1" v="$2" env=(GYROCOSIM_PROFILE=local)
  [ "$v" = plain ] || env=(GYROCOSIM_PROFILE=secure GYROCOSIM_SECURITY_DIR="$work/certs-$v")
  rm -rf "$dir"
  mkdir -p "$dir/logs"
  if ! bench_loop "$dir" "$(new_bench_run_id)" "${env[@]}"; then
    pids=()
    grep -qEf "$repo/deploy/security/startup-failure.ere" "$dir"/logs/*.log && return 3
    return 1
  fi
  pids=()
  bench_result "$dir" "$v"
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
    echo "bench/security.sh: $v run $r: step p50 $(bench_p50 "$work/$v.$r") us" >&2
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
