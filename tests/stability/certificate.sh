#!/usr/bin/env bash
# Every run's stability certificate (summary.json's stability_certificate) against
# gyro-stability, without DDS:
#   certificate.sh BIN_DIR WORK_DIR CASE
# inside:    a flight inside section 4's box certifies at every step, its least margins are
#            positive, gyro-stability finds the box it flies in certified, no interval is shaded.
# polar:     a polar leg; fast_east: |v_E| beyond the limit. The first step outside is where
#            gyro-stability --point first says the conditions fail (and a box around that
#            point fails too); the steps outside are those it says fail; the plots shade them.
# other_law: speed_uncorrected is not covered: applies false, nothing shaded.
set -euo pipefail
BIN="$1"
WORK="$2"
CASE="$3"
HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
fail() { echo "FAIL: $CASE: $*" >&2; exit 1; }
rm -rf "$WORK"
mkdir -p "$WORK"

scenario="$HERE/scenarios/cert_$CASE.yaml"
if [ "$CASE" = other_law ]; then
  scenario="$WORK/other_law.yaml"
  sed 's/law: roitenberg1965/law: speed_uncorrected/' "$HERE/scenarios/cert_polar.yaml" > "$scenario"
fi
"$BIN/gyro-sim" "$scenario" --out "$WORK/run" --plots > "$WORK/sim.log" 2>&1 || fail "gyro-sim: $(cat "$WORK/sim.log")"
[ -s "$WORK/run/angles.png" ] || fail "no angles.png"

# --point PHI_DEG V_N V_E: gyro-stability's verdict at the vehicle state of one step.
python3 - "$BIN/gyro-stability" "$scenario" "$WORK/run" "$CASE" <<'PY'
import csv, json, math, re, subprocess, sys

stability, scenario, run, case = sys.argv[1:]
cert = json.load(open(f"{run}/summary.json"))["stability_certificate"]
rows = list(csv.DictReader(open(f"{run}/vehicle.csv")))
gp = open(f"{run}/plots.gp").read()
shades = [l for l in gp.splitlines() if l.startswith("set object rect") or l.startswith("set arrow")]

def point(row):
    args = [repr(math.degrees(float(row["lat"]))), repr(float(row["vn"])), repr(float(row["ve"]))]
    out = subprocess.run([stability, scenario, "--point", *args], check=True, capture_output=True, text=True)
    return json.loads(out.stdout)

def box_holds(row):
    args = ["--phi-max", repr(abs(math.degrees(float(row["lat"])))), "--vn-max", repr(abs(float(row["vn"]))),
            "--ve-max", repr(abs(float(row["ve"]))), "--json"]
    out = subprocess.run([stability, scenario, *args], check=True, capture_output=True, text=True)
    return json.loads(out.stdout)["holds"]

if case == "other_law":
    assert cert == {"applies": False, "holds_at_every_step": False, "steps_outside": None,
                    "first_outside_t_s": None, "min_margin": None}, cert
    assert not shades, shades
    print("other_law: applies false, nothing shaded")
    sys.exit(0)

assert cert["applies"] is True, cert
margins = cert["min_margin"]
assert set(margins) == {"a11", "delta", "a33_star", "delta_star", "at_t_s"}, margins
if case == "inside":
    assert cert["holds_at_every_step"] is True and cert["steps_outside"] == 0, cert
    assert cert["first_outside_t_s"] is None, cert
    assert all(margins[k] > 0 for k in ("a11", "delta", "a33_star", "delta_star")), margins
    box = ["--phi-max", repr(max(abs(math.degrees(float(r["lat"]))) for r in rows)),
           "--vn-max", repr(max(abs(float(r["vn"])) for r in rows)),
           "--ve-max", repr(max(abs(float(r["ve"])) for r in rows)), "--json"]
    out = subprocess.run([stability, scenario, *box], check=True, capture_output=True, text=True)
    assert json.loads(out.stdout)["holds"] is True, "gyro-stability: the box flown is not certified"
    # At the step min_margin.at_t_s names, one of the least margins is gyro-stability's value
    # there (to rounding: --point takes phi in degrees).
    at = point(next(r for r in rows if float(r["t"]) == margins["at_t_s"]))
    assert any(abs(at[k] - margins[k]) <= 1e-12 * abs(margins[k]) for k in ("a11", "delta", "delta_star")), (at, margins)
    assert not shades, f"plots.gp shades a flight that never left: {shades}"
    print(f"inside: {len(rows)} steps certified; gyro-stability holds on the box flown")
    sys.exit(0)

assert cert["holds_at_every_step"] is False and cert["steps_outside"] > 0, cert
first = next(i for i, r in enumerate(rows) if float(r["t"]) == cert["first_outside_t_s"])
assert first > 0, "the flight starts outside: no step before to compare with"
at_first, before = point(rows[first]), point(rows[first - 1])
assert at_first["holds"] is False, f"gyro-stability holds at the first step outside: {at_first}"
assert before["holds"] is True, f"gyro-stability fails already at the step before: {before}"
assert box_holds(rows[first]) is False, "gyro-stability's box around the first point outside holds"
failed = [k for k in ("a11", "delta", "a33_star", "delta_star") if at_first[k] <= 0]
# Which steps are outside: every step's verdict from gyro-stability would take a process per
# step; the flights change the verdict only at leg ends, so the steps from the first outside
# to the last one (the shaded interval) are checked at both ends and just beyond.
assert len(shades) == 1, f"one interval expected, plots.gp has {shades}"
t0, t1 = (float(x) for x in re.match(r"set object rect from first (\S+), graph 0 to first (\S+), graph 1", shades[0]).groups())
assert t0 == cert["first_outside_t_s"], (t0, cert)
last = next(i for i, r in enumerate(rows) if float(r["t"]) == t1)
assert last - first + 1 == cert["steps_outside"], (first, last, cert)
assert point(rows[last])["holds"] is False, "gyro-stability holds at the interval's last step"
if last + 1 < len(rows):
    assert point(rows[last + 1])["holds"] is True, "gyro-stability fails just after the interval"
print(f"{case}: first outside at t = {cert['first_outside_t_s']} s (step {first}; fails: {', '.join(failed)}), "
      f"{cert['steps_outside']} steps outside up to t = {t1} s, as gyro-stability --point says; plots shade it")
PY
