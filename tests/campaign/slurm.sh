#!/usr/bin/env bash
# The Slurm engine on a real one-node Slurm cluster started here from Debian's packages
# (munge, slurmctld, slurmd, slurm-client; deploy/setup.sh installs them): munged with a key
# of its own, slurmctld and slurmd in the foreground (no systemd), with a slurm.conf written
# into the work directory (ports from the test's domain). Skipped (exit 77) only when the
# daemons cannot start, saying why.
#  1. A distributed campaign of 3 points as one job array at most 2 at once: every point
#     completes in a task of that array, its tables equal gyro-sim's on its scenario (the
#     distributed test compares concurrency 1 and 2 with gyro-sim: so all agree).
#  2. The runner SIGKILLed once its job array is submitted: the job goes on; --resume
#     --engine slurm waits for that job instead of submitting another, and finds every
#     point completed.
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
two_domains

skip() { echo "SKIP: $*" >&2; exit 77; }
for p in munged munge unmunge slurmctld slurmd sbatch squeue sinfo scancel; do
  command -v "$p" > /dev/null || skip "$p is not installed (deploy/setup.sh installs munge, slurmctld, slurmd, slurm-client)"
done

S="$WORK/slurm"
mkdir -p "$S/munge" "$S/state" "$S/spool" "$S/log"
chmod 700 "$S/munge"
dd if=/dev/urandom of="$S/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$S/munge/munge.key"
user="$(id -un)"
host="$(hostname -s)"
cpus="$(nproc)"
cat > "$S/slurm.conf" <<CONF
ClusterName=gyrocampaign
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$((20000 + 2 * DOMAIN))
SlurmdPort=$((20001 + 2 * DOMAIN))
SlurmUser=$user
SlurmdUser=$user
AuthType=auth/munge
AuthInfo=socket=$S/munge/munge.sock
CredType=cred/munge
StateSaveLocation=$S/state
SlurmdSpoolDir=$S/spool
SlurmctldPidFile=$S/slurmctld.pid
SlurmdPidFile=$S/slurmd.pid
SlurmctldLogFile=$S/log/slurmctld.log
SlurmdLogFile=$S/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/builtin
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
ReturnToService=2
SlurmdParameters=config_overrides
MailProg=/bin/true
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus State=UNKNOWN
PartitionName=campaign Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$S/slurm.conf"

# daemon NAME COMMAND...: started in the background, its pid in DAEMON[NAME], stopped on exit.
declare -A DAEMON
daemon() {
  local name="$1"
  shift
  "$@" > "$S/log/$name.out" 2>&1 &
  DAEMON[$name]=$!   # not in ALL_PIDS: stopped by stop_daemons, a running daemon is no leftover
}
stop_daemons() {
  local n
  squeue -h -o %i 2>/dev/null | xargs -r scancel 2>/dev/null || true
  for n in slurmd slurmctld munged; do
    [ -n "${DAEMON[$n]:-}" ] && stop_pids "${DAEMON[$n]}"
  done
  return 0
}
CLEANUP+=(stop_daemons)
# started NAME TEST: TEST passes within 30 s while the daemon runs, else skip saying why.
started() {
  local name="$1" t
  shift
  for t in $(seq 150); do
    "$@" > /dev/null 2>&1 && return 0
    exited "${DAEMON[$name]}" && skip "$name could not start: $(tail -n 5 "$S/log/$name.out")"
    sleep 0.2
  done
  skip "$name did not come up within 30 s: $(tail -n 5 "$S/log/$name.out")"
}
daemon munged munged -F -f --key-file="$S/munge/munge.key" --socket="$S/munge/munge.sock" \
  --pid-file="$S/munge/munged.pid" --seed-file="$S/munge/seed" --log-file="$S/log/munged.log"
started munged bash -c "munge -S '$S/munge/munge.sock' -n | unmunge -S '$S/munge/munge.sock'"
daemon slurmctld slurmctld -D -f "$S/slurm.conf"
started slurmctld scontrol ping
daemon slurmd slurmd -D -f "$S/slurm.conf"
started slurmd bash -c '[ "$(sinfo -h -o %t)" = idle ]'
SECONDS=0
echo "one-node Slurm cluster up: $(sinfo -h -o '%P %D %t %c cpus')"

# 1. A distributed campaign through a job array.
file="$WORK/slurm-dist.yaml"
write_campaign "$file" distributed "  vehicle.instruments.speed_bias: {values: [-0.5, 0, 0.5]}"
campaign "$file" --out "$WORK/c" --engine slurm --concurrency 2 --domain "$DOMAIN" > "$WORK/c.log" 2>&1 ||
  fail "the Slurm campaign: $(cat "$WORK/c.log"; tail -n 20 "$S/log/"*.log)"
grep -q -- "--array=0-2%2" "$WORK/c.log" || fail "no job array 0-2%2: $(cat "$WORK/c.log")"
[ "$(statuses "$WORK/c")" = "completed completed completed" ] || fail "statuses: $(statuses "$WORK/c")"
job="$(cat "$WORK/c/slurm/jobs")"
tasks="$(cat "$WORK"/c/points/*/point.json | sed -n 's/.*"slurm_task": "\([0-9_]*\)".*/\1/p' | sort | tr '\n' ' ')"
[ "$tasks" = "${job}_0 ${job}_1 ${job}_2 " ] || fail "the points ran in tasks '$tasks', expected the 3 of job $job"
same_as_gyro_sim "$WORK/c"
echo "($SECONDS s)"

# 2. The runner killed after submitting; resume waits for its job.
file="$WORK/slurm-local.yaml"
write_campaign "$file" local "  vehicle.start.lat_deg: {values: [10, 20, 30]}"
"$PY" "$REPO/deploy/campaign/runner.py" "$file" --out "$WORK/k" --engine slurm --concurrency 1 > "$WORK/k.log" 2>&1 &
runner=$!
ALL_PIDS+=($runner)
for t in $(seq 300); do [ -s "$WORK/k/slurm/jobs" ] && break; sleep 0.1; done
[ -s "$WORK/k/slurm/jobs" ] || fail "the runner submitted no job: $(cat "$WORK/k.log")"
kill -KILL "$runner"
wait "$runner" 2>/dev/null || true
campaign --resume "$WORK/k" --engine slurm --concurrency 1 > "$WORK/k.resume.log" 2>&1 || fail "resume: $(cat "$WORK/k.resume.log")"
[ "$(statuses "$WORK/k")" = "completed completed completed" ] || fail "after resume: $(statuses "$WORK/k")"
[ "$(wc -l < "$WORK/k/slurm/jobs")" -eq 1 ] || fail "resume submitted another job: $(cat "$WORK/k/slurm/jobs")"
grep -E -q "still active: waiting for it|3 completed \(verified\)" "$WORK/k.resume.log" || fail "resume: $(cat "$WORK/k.resume.log")"
echo "runner killed after sbatch: resume $(grep -oE 'still active: waiting for it|3 completed \(verified\)' "$WORK/k.resume.log"), no second job"
same_as_gyro_sim "$WORK/k"
echo "($SECONDS s)"
