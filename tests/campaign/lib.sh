# Sourced by the campaign tests: tests/campaign/<test>.sh BIN_DIR DOMAIN WORK_DIR.
# The integration tests' library (real processes, the test's own domain and work directory,
# nothing left behind on exit), plus the campaign runner and the checks the tests share.
source "$(dirname "${BASH_SOURCE[0]}")/../integration/lib.sh"
CAMPAIGN_TESTS="$REPO/tests/campaign"
TINY="$CAMPAIGN_TESTS/scenarios/tiny.yaml"
PY=/usr/bin/python3   # Debian's: PyYAML, numpy, h5py, matplotlib (deploy/setup.sh)

# two_domains: for a test whose distributed points run two at once, on DOMAIN and DOMAIN + 1
# (point.py, domain_locks): the check on exit covers both (CMakeLists.txt gives it both).
two_domains() {
  on_domain() {
    pgrep -f -- "/gyro-[a-z-]+ .*--domain ($DOMAIN|$((DOMAIN + 1)))( |\$)" || true
  }
  CLEANUP+=(second_domain_clean)
}
second_domain_clean() {
  local left
  left="$(shm_leftovers /dev/null $((DOMAIN + 1)))"
  [ -z "$left" ] && return 0
  echo "FAIL: Fast DDS shared-memory files of domain $((DOMAIN + 1)) left behind: $left" >&2
  rm -f $left
  return 1
}
# The domains' locks in the test's work directory, not /tmp: other tests are not concerned.
export GYROCOSIM_LOCK_DIR="$WORK"

# campaign ARGS...: deploy/campaign/runner.py (what deploy/campaign.sh runs after setup and build).
campaign() { "$PY" "$REPO/deploy/campaign/runner.py" "$@"; }

# write_campaign FILE MODE PARAMETERS_YAML [EXTRA_TOP_LEVEL_YAML]: a campaign over tiny.yaml.
write_campaign() {
  printf 'name: %s\nscenario: %s\nmode: %s\n%sparameters:\n%s\n' \
    "$(basename "$1" .yaml)" "$TINY" "$2" "${4:-}" "$3" > "$1"
}

# same_as_gyro_sim DIR: every completed point's four CSV files equal gyro-sim's run of that
# point's scenario.yaml, byte for byte (gyro-sim is the reference: distributed runs equal it).
same_as_gyro_sim() {
  local p n=0
  for p in "$1"/points/*/; do
    p="${p%/}"
    grep -q '"status": "completed"' "$p/point.json" || continue
    "$BIN/gyro-sim" "$p/scenario.yaml" --out "$p.ref" > "$p.ref.log" 2>&1 || fail "gyro-sim on $p/scenario.yaml: $(cat "$p.ref.log")"
    same_tables "$p.ref" "$p"
    rm -rf "$p.ref" "$p.ref.log"
    n=$((n + 1))
  done
  echo "$n points of $1 equal gyro-sim's runs bit for bit"
}

# statuses DIR: the points' statuses from campaign.csv, in point order, space separated.
statuses() {
  "$PY" -c 'import csv,sys; print(" ".join(r["status"] for r in csv.DictReader(open(sys.argv[1]))))' "$1/campaign.csv"
}
