# Sourced by deploy/run.sh and the tests (tests/lib/common.sh).
# exited PID: true once the process is gone or a zombie (field 3 of /proc/PID/stat). Bash
# builtins only: run.sh calls it every tick and must not steal CPU from the services.
exited() {
  local stat
  { read -r stat < "/proc/$1/stat"; } 2>/dev/null || return 0
  stat="${stat##*) }"
  [ "${stat%% *}" = Z ]
}
