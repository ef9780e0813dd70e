#!/usr/bin/env bash
# gyro-stability on good input: `cli_output.sh BINARY CASE`. Scenarios are written to a temp dir.
set -u
bin=$1
case_name=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL [$case_name]: $*"; exit 1; }

f=$tmp/scenario.yaml
cat > "$f" <<'YAML'
name: stability-cli
gyrosphere: {model: two_rotor, B: 0.70710678118654752, epsilon_deg: 45, kappa: 0.0016}
correction: {law: roitenberg1965, K: 3.6, mu: 0.005, sigma: 0.04}
stability:  {s: 4.0e-5, phi_max_deg: 85, vn_max: 600, ve_max: 600}
YAML
verdict_hold='Section 4 verdict: conditions (2.19) HOLD on |phi| <= 85 deg, |v_N| <= 600 m/s, |v_E| <= 600 m/s'

case $case_name in
  table)
    "$bin" "$f" > "$tmp/out" 2> "$tmp/err" || fail "exit $?: $(cat "$tmp/err")"
    grep -qxF "$verdict_hold" "$tmp/out" || fail "no HOLD verdict: $(cat "$tmp/out")"
    for t in "a11" "Delta*" "Largest phi_m" "Smallest p" "Admissible s" "frozen-time eigenvalues"; do
      grep -qF "$t" "$tmp/out" || fail "table lacks '$t'"
    done ;;
  json)
    "$bin" "$f" --json > "$tmp/out" 2> "$tmp/err" || fail "exit $?: $(cat "$tmp/err")"
    [ "$(wc -l < "$tmp/out")" -eq 1 ] || fail "not one line: $(cat "$tmp/out")"
    python3 - "$tmp/out" <<'PY' || fail "json check: $(cat "$tmp/out")"
import json, sys
d = json.load(open(sys.argv[1]))
keys = {"holds", "min_a11", "min_delta", "a33_star", "min_delta_star", "max_phi_m_deg", "max_vn_m",
        "max_ve_m", "p_min", "s_interval", "max_real_eig"}
assert set(d) == keys, set(d) ^ keys
assert d["holds"] is True
for k in ("min_a11", "min_delta", "a33_star", "min_delta_star", "max_real_eig"):
    assert set(d[k]) == {"value", "at"} and set(d[k]["at"]) == {"phi_deg", "vn", "ve"}, k
assert d["min_delta"]["value"] > 0 and d["max_real_eig"]["value"] < 0
assert d["max_phi_m_deg"] >= 85 and d["max_vn_m"] >= 600 and d["max_ve_m"] >= 600
lo, hi = d["s_interval"]
assert lo < 4e-5 < hi and d["p_min"] > 0
PY
    ;;
  override_fails)
    # A box past the admissible edge: still exit 0, with a FAIL verdict naming the point.
    "$bin" "$f" --phi-max 89.5 --vn-max 600 > "$tmp/out" 2> "$tmp/err" || fail "exit $?: $(cat "$tmp/err")"
    grep -qF 'Section 4 verdict: conditions (2.19) FAIL on |phi| <= 89.5 deg, |v_N| <= 600 m/s' "$tmp/out" \
      || fail "no FAIL verdict: $(cat "$tmp/out")"
    grep -qF 'a11 = -' "$tmp/out" || fail "the failing a11 is not named" ;;
  single_rotor)
    sed -i 's/model: two_rotor, B: 0.70710678118654752, epsilon_deg: 45, kappa: 0.0016/model: single_rotor, B: 0.5/' "$f"
    "$bin" "$f" --json > "$tmp/out" 2> "$tmp/err" || fail "exit $?: $(cat "$tmp/err")"
    python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); assert d["a33_star"] is None and d["min_delta_star"] is None and d["p_min"] is None and d["holds"] is True, d' "$tmp/out" \
      || fail "single rotor json: $(cat "$tmp/out")"
    "$bin" "$f" > "$tmp/out" 2> "$tmp/err" || fail "exit $?"
    grep -qF 'Section 4 verdict: conditions (3.3) HOLD' "$tmp/out" || fail "no (3.3) verdict: $(cat "$tmp/out")" ;;
  png)
    "$bin" "$f" --png "$tmp/map.png" > "$tmp/out" 2> "$tmp/err" || fail "exit $?: $(cat "$tmp/err")"
    [ "$(head -c 8 "$tmp/map.png" | od -An -tx1 | tr -d ' \n')" = "89504e470d0a1a0a" ] || fail "not a PNG" ;;
  no_png_unless_asked)
    (cd "$tmp" && "$bin" "$f" > out 2> err) || fail "exit $?"
    [ -z "$(find "$tmp" -name '*.png')" ] || fail "a PNG was written without --png" ;;
  deterministic)
    "$bin" "$f" --json > "$tmp/a" && "$bin" "$f" --json > "$tmp/b" || fail "exit $?"
    cmp -s "$tmp/a" "$tmp/b" || fail "two runs differ" ;;
  point)
    # One point per call, as every run's certificate evaluates each step: inside the box, a
    # polar point flying north (Delta fails) and one flying east beyond ~5652 m/s (Delta* fails).
    for p in "0 0 0:true" "86 600 0:false" "86 -600 0:true" "0 0 6000:false"; do
      # shellcheck disable=SC2086
      "$bin" "$f" --point ${p%%:*} > "$tmp/out" 2> "$tmp/err" || fail "--point ${p%%:*}: exit $?: $(cat "$tmp/err")"
      python3 - "$tmp/out" "${p##*:}" <<'PY' || fail "--point ${p%%:*}: $(cat "$tmp/out")"
import json, sys
d = json.load(open(sys.argv[1]))
assert set(d) == {"holds", "a11", "delta", "a33_star", "delta_star"}, d
assert d["holds"] is (sys.argv[2] == "true"), d
assert d["holds"] == all(d[k] > 0 for k in ("a11", "delta", "a33_star", "delta_star")), d
PY
    done ;;
  *) echo "unknown case $case_name"; exit 1 ;;
esac
echo "ok [$case_name]"
