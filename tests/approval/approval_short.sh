#!/usr/bin/env bash
# deploy/approval.sh --short (one point per test, the ship's) for both laws, gyro-sim runs in
# parallel: the corrected law passes every test; the uncorrected one fails the residual error
# at 20 kn north with the classical speed deviation atan(v_N / (R U cos phi + v_E)) of MODEL.md,
# sign included, and fails the manoeuvres; the files are there and the plots are PNGs.
# Usage: approval_short.sh BIN_DIR WORK_DIR
set -euo pipefail
BIN="$1" WORK="$2"
REPO="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
rm -rf "$WORK" && mkdir -p "$WORK"
fail() { echo "FAIL: $*" >&2; exit 1; }
for law in roitenberg1965 speed_uncorrected; do
  GYROCOSIM_BIN_DIR="$BIN" "$REPO/deploy/approval.sh" --short --runner direct --law "$law" --out "$WORK/$law" \
    > "$WORK/$law.log" 2>&1 || fail "approval.sh --law $law: $(tail -5 "$WORK/$law.log")"
done
/usr/bin/python3 - "$WORK" <<'PY' || fail "the reports (above)"
import json, math, os, sys
work = sys.argv[1]
R, U = 6.371e6, 7.292115e-5
for law in ("roitenberg1965", "speed_uncorrected"):
    d = os.path.join(work, law)
    rep = json.load(open(os.path.join(d, "approval.json")))
    md = open(os.path.join(d, "approval.md")).read()
    assert len(rep["tests"]) == 7, rep
    for name in ("static", "residual-ship", "speed-ship", "turn-ship"):
        with open(os.path.join(d, "plots", name + ".png"), "rb") as f:
            assert f.read(8) == b"\x89PNG\r\n\x1a\n", name
    by = {r["test"]: r for r in rep["tests"]}
    for r in rep["tests"]:
        assert ("| pass |" if r["pass"] else "**FAIL**") in md
    # TP 3668 6.2.3: readings every 30 min from switch-on; from 10 deg this gyrosphere is within
    # 0.7 deg by the second reading (30 min), so the first trio in the band is 30, 60, 90 min: 1.5 h.
    assert by["settling time"]["measured"] == 1.5, by["settling time"]
    if law == "roitenberg1965":
        assert rep["failed"] == 0, [r for r in rep["tests"] if not r["pass"]]
        assert by["residual steady-state error (ship)"]["measured"] < 1e-6, by
    else:
        res = by["residual steady-state error (ship)"]
        # 20 kn north at 60 deg: v_N = 10.29 m/s, R U cos(phi) = 232 m/s: 2.54 deg at the start.
        v = 20 * 1852 / 3600
        first = math.degrees(math.atan(v / (R * U * math.cos(math.radians(60)))))
        assert abs(first - 2.536) < 0.001, first
        assert res["signed_deg"] > 0 and abs(res["signed_deg"] - res["classical_deg"]) < 0.005 * res["classical_deg"], res
        assert not res["pass"] and not by["180-degree turn (ship)"]["pass"] and not by["rapid change of speed (ship)"]["pass"]
        assert by["settling time"]["pass"] and by["settle point error"]["pass"]  # at rest v = 0: the same law
print("approval short: both laws as expected")
PY
