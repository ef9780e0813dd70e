# Sourced by tests/integration/lib.sh and tests/multihost/lib.sh (so by every test script):
# what their tests share, in one copy. The sourcing library sets REPO, DOMAIN, SHM_TRACK,
# ALL_PIDS (every process the test started) and CLEANUP (commands run on exit, last
# first), and defines on_domain (the gyrocosim processes on the test's domain).
source "$REPO/deploy/launch/proc.sh"   # exited
source "$REPO/deploy/launch/shm.sh"

fail() {
  echo "FAIL: $*" >&2
  exit 1
}

new_run_id() { od -An -N8 -tu8 /dev/urandom | tr -d ' '; }

# stop_pids PID...: TERM, then KILL those still running after 5 s.
stop_pids() {
  local p t left=()
  for p in "$@"; do exited "$p" || left+=("$p"); done
  [ ${#left[@]} -eq 0 ] && return 0
  kill -TERM "${left[@]}" 2>/dev/null || true
  for t in $(seq 50); do
    local any=0
    for p in "${left[@]}"; do exited "$p" || any=1; done
    [ "$any" = 0 ] && return 0
    sleep 0.1
  done
  kill -KILL "${left[@]}" 2>/dev/null || true
}

# On exit: stop what still runs, run CLEANUP, then fail if a process or a Fast DDS
# shared-memory file of this test is left behind.
finish() {
  local status=$? p left=() i files
  for p in "${ALL_PIDS[@]}" $(on_domain); do exited "$p" || left+=("$p"); done
  stop_pids "${left[@]}"
  for p in "${ALL_PIDS[@]}"; do wait "$p" 2>/dev/null || true; done
  for ((i = ${#CLEANUP[@]} - 1; i >= 0; i--)); do eval "${CLEANUP[$i]}" || status=1; done
  for i in $(seq 50); do [ -z "$(on_domain)" ] && break; sleep 0.1; done
  # Only now, with every process of this test gone: a file nobody maps is a leftover.
  files="$(shm_leftovers "$SHM_TRACK" "$DOMAIN")"
  if [ -n "$files" ]; then
    echo "FAIL: Fast DDS shared-memory files left behind:" $files >&2
    rm -f $files
    status=1
  fi
  if [ ${#left[@]} -gt 0 ] && [ "$status" -eq 0 ]; then
    echo "FAIL: processes still running at the end: ${left[*]}" >&2
    status=1
  fi
  [ "$status" -eq 0 ] && echo "PASS: $(basename "$0")"
  exit "$status"
}
trap finish EXIT
trap 'exit 130' INT TERM

# same_tables DIR_A DIR_B: the four CSV files are identical, byte for byte.
same_tables() {
  local f
  for f in truth.csv measurements.csv torques.csv vehicle.csv; do
    [ -s "$1/$f" ] || fail "$1/$f is missing or empty"
    cmp "$1/$f" "$2/$f" || fail "$f differs between $1 and $2"
  done
}
