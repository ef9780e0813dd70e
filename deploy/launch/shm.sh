# Sourced by deploy/run.sh and tests/integration: which Fast DDS shared-memory files
# (/dev/shm/fastrtps_*, sem.fastrtps_*) belong to one run, so that it cleans and checks
# only its own even while other runs use other domains. A run's files are those its
# processes mapped or opened (sampled with shm_track while they run) plus the port files
# of its domain (port numbers 7400 + 250 * domain + 0..249).

# shm_track FILE PID...: appends the /dev/shm files these processes use to FILE.
shm_track() {
  local file="$1" pid
  shift
  for pid in "$@"; do
    awk '$6 ~ /^\/dev\/shm\// {print $6}' "/proc/$pid/maps" 2>/dev/null
    find "/proc/$pid/fd" -maxdepth 1 -type l -printf '%l\n' 2>/dev/null | grep '^/dev/shm/'
  done >> "$file" || true
  sort -u -o "$file" "$file"
}

# shm_in_use: every /dev/shm file that any process maps or holds open.
shm_in_use() {
  {
    cat /proc/[0-9]*/maps 2>/dev/null | awk '$6 ~ /^\/dev\/shm\// {print $6}'
    find /proc/[0-9]*/fd -maxdepth 1 -type l -printf '%l\n' 2>/dev/null | grep '^/dev/shm/'
  } | sort -u
}

# shm_domain_files DOMAIN: the port files of that domain that exist.
shm_domain_files() {
  local lo=$((7400 + 250 * $1)) hi=$((7400 + 250 * $1 + 249)) f n
  for f in /dev/shm/fastrtps_port* /dev/shm/sem.fastrtps_port*; do
    [ -e "$f" ] || continue
    n="${f##*fastrtps_port}"
    n="${n%%[!0-9]*}"
    if [ -n "$n" ] && [ "$n" -ge "$lo" ] && [ "$n" -le "$hi" ]; then echo "$f"; fi
  done
}

# shm_leftovers TRACKFILE DOMAIN: the run's files that still exist and nobody uses.
shm_leftovers() {
  local track="$1" domain="$2" in_use f
  in_use="$(shm_in_use)"
  { [ -f "$track" ] && cat "$track"; shm_domain_files "$domain"; } | sort -u | while read -r f; do
    # A segment's lock file <name>_el goes with it.
    for f in "$f" "${f}_el"; do
      if [ -e "$f" ] && ! grep -qxF "$f" <<< "$in_use"; then echo "$f"; fi
    done
  done | sort -u
}
