# Sourced by deploy/run.sh and the tests (tests/lib/common.sh).
# exited PID: true once the process is gone or a zombie (field 3 of /proc/PID/stat). Bash
# builtins only: run.sh calls it every tick and must not steal CPU from the services.
exited() {
  local stat
  { read -r stat < "/proc/$1/stat"; } 2>/dev/null || return 0
  stat="${stat##*) }"
  [ "${stat%% *}" = Z ]
}

# log_tail LOG N: what a failed service's log says last - its last N lines (progress lines
# left out), or, when it died of a fault, its crash report's first line and top frames.
log_tail() {
  if grep -q ': fatal signal [A-Z]* (' "$1" 2>/dev/null; then
    sed -n '/: fatal signal [A-Z]* (/,$p' "$1" | head -n 13
  else
    tail -n "$2" "$1" | tr '\r' '\n' | grep -v '^t = ' | grep . || true
  fi
}
