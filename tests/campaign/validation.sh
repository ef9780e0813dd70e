#!/usr/bin/env bash
# The campaign file is validated before anything runs: each bad file below is refused with
# exit 1 and a message naming the file, the line, the key and what is allowed (checked
# exactly), and no campaign directory is left. Every point's scenario is checked by the
# scenario's own reader before the first point runs (a point out of range names the point,
# the scenario's line and where the campaign file sets the value). The same file always
# gives the same points (grid order, random and lhs draws from the seed), lhs puts one
# draw in each stratum of each parameter, and a point's scenario is the base one but for
# its values. No DDS.
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"

# refused NAME EXPECTED_MESSAGE_PART CAMPAIGN_TEXT: the runner exits 1 saying it.
refused() {
  local name="$1" expected="$2" file="$WORK/$1.yaml" code=0
  printf '%s\n' "$3" > "$file"
  campaign "$file" --out "$WORK/$name.out" > "$WORK/$name.log" 2>&1 || code=$?
  [ "$code" -eq 1 ] || fail "$name: exit $code, expected 1: $(cat "$WORK/$name.log")"
  grep -qF -- "$expected" "$WORK/$name.log" || fail "$name: expected '$expected', got: $(cat "$WORK/$name.log")"
  [ ! -e "$WORK/$name.out" ] || fail "$name: the refused campaign left $WORK/$name.out"
  echo "refused $name: $(grep -F -- "$expected" "$WORK/$name.log")"
}

base="name: v
scenario: $TINY"
refused unknown_key "unknown_key.yaml:3: colour: unknown key (known keys here: name, scenario, mode, seed, design, samples, parameters, metrics)" \
  "$base
colour: red
parameters: {vehicle.start.lat_deg: {values: [10]}}"
refused bad_mode "bad_mode.yaml:3: mode: value 'remote' is not allowed (allowed: distributed, local)" \
  "$base
mode: remote
parameters: {vehicle.start.lat_deg: {values: [10]}}"
refused no_parameters "no_parameters.yaml:1: parameters: missing required key" "$base"
refused not_in_scenario "not_in_scenario.yaml:4: parameters.vehicle.start.altitude: not a scalar key of the base scenario $TINY: 'vehicle.start.altitude' is not in it (keys there: lat_deg, lon_deg)" \
  "$base
parameters:
  vehicle.start.altitude: {values: [10]}"
refused a_section "a_section.yaml:3: parameters.vehicle.start: not a scalar key of the base scenario $TINY: 'vehicle.start' is a section, not a single value" \
  "$base
parameters: {vehicle.start: {values: [10]}}"
refused leg_index "leg_index.yaml:3: parameters.vehicle.legs.2.speed: not a scalar key of the base scenario $TINY: 'vehicle.legs' is a list of 2: '2' is not an index in [0, 1]" \
  "$base
parameters: {vehicle.legs.2.speed: {values: [10]}}"
refused grid_uniform "grid_uniform.yaml:4: parameters.vehicle.start.lat_deg.uniform: a grid takes values or linspace (uniform and normal: design random or lhs)" \
  "$base
parameters:
  vehicle.start.lat_deg: {uniform: [0, 10]}"
refused no_samples "no_samples.yaml:3: samples: missing: design lhs needs samples (an integer in [1, 100000])" \
  "$base
design: lhs
parameters: {vehicle.start.lat_deg: {uniform: [0, 10]}}"
refused zero_samples "zero_samples.yaml:4: samples: value '0' is not allowed (allowed: an integer in [1, 100000])" \
  "$base
design: random
samples: 0
parameters: {vehicle.start.lat_deg: {uniform: [0, 10]}}"
refused grid_samples "grid_samples.yaml:3: samples: applies to design random and lhs only (grid runs every combination)" \
  "$base
samples: 3
parameters: {vehicle.start.lat_deg: {values: [10]}}"
refused linspace_two "linspace_two.yaml:3: parameters.vehicle.start.lat_deg.linspace: needs [first, last, count] (got 2 values)" \
  "$base
parameters: {vehicle.start.lat_deg: {linspace: [0, 10]}}"
refused uniform_order "uniform_order.yaml:5: parameters.vehicle.start.lat_deg.uniform[1]: value 1.0 is out of range (allowed > low, 5.0)" \
  "$base
design: random
samples: 2
parameters: {vehicle.start.lat_deg: {uniform: [5, 1]}}"
refused normal_std "normal_std.yaml:5: parameters.vehicle.start.lat_deg.normal.std: value 0.0 is out of range (allowed > 0)" \
  "$base
design: random
samples: 2
parameters: {vehicle.start.lat_deg: {normal: {mean: 5, std: 0}}}"
refused repeated_value "repeated_value.yaml:3: parameters.vehicle.start.lat_deg.values[1]: value '10' is listed twice" \
  "$base
parameters: {vehicle.start.lat_deg: {values: [10, 10]}}"
refused twice "twice.yaml:5: parameters.vehicle.start.lat_deg: given twice (first at line 4)" \
  "$base
parameters:
  vehicle.start.lat_deg: {values: [10]}
  vehicle.start.lat_deg: {values: [20]}"
refused metric_column "metric_column.yaml:4: metrics.m.column: value 'psi' is not allowed (allowed: alpha, beta, gamma, delta)" \
  "$base
parameters: {vehicle.start.lat_deg: {values: [10]}}
metrics: {m: {column: psi, reduce: rms}}"
refused metric_window "metric_window.yaml:4: metrics.m.from: a window does not apply to reduce: final" \
  "$base
parameters: {vehicle.start.lat_deg: {values: [10]}}
metrics: {m: {column: beta, reduce: final, from: 10}}"
refused metric_builtin "metric_builtin.yaml:4: metrics.t_1e_s: is a built-in metric" \
  "$base
parameters: {vehicle.start.lat_deg: {values: [10]}}
metrics: {t_1e_s: {column: beta, reduce: max_abs}}"
refused no_scenario "no_scenario.yaml:2: scenario: base scenario $WORK/nowhere.yaml not found (a path relative to this file)" \
  "name: v
scenario: nowhere.yaml
parameters: {vehicle.start.lat_deg: {values: [10]}}"
refused not_yaml "not_yaml.yaml:5: not valid YAML (expected ',' or '}', but got '<stream end>'; while parsing a flow mapping at line 3)" \
  "$base
parameters: {vehicle.start.lat_deg: {values: [10]
"
# Valid campaign files whose points are not valid scenarios: checked before any runs.
refused point_range "point 0001: $WORK/point_range.out/points/0001/scenario.yaml:9: vehicle.start.lat_deg: value 95 is out of range" \
  "$base
mode: local
parameters:
  vehicle.start.lat_deg: {values: [10, 95]}"
grep -qF "($WORK/point_range.yaml:5 sets vehicle.start.lat_deg = 95)" "$WORK/point_range.log" ||
  fail "point_range: the campaign file's line is not named: $(cat "$WORK/point_range.log")"
refused point_type "point 0000: $WORK/point_type.out/points/0000/scenario.yaml:12: vehicle.legs[1].duration: must be a number (got long) ($WORK/point_type.yaml:4 sets vehicle.legs.1.duration = \"long\")" \
  "$base
parameters:
  vehicle.legs.1.duration: {values: [long]}"

# Usage errors: exit 1 (as every program).
code=0; campaign --retry-failed > "$WORK/usage.log" 2>&1 || code=$?
[ "$code" -eq 1 ] && grep -q -- "--retry-failed needs --resume DIR" "$WORK/usage.log" || fail "--retry-failed alone: exit $code: $(cat "$WORK/usage.log")"
code=0; campaign "$WORK/unknown_key.yaml" --concurrency 0 > "$WORK/usage.log" 2>&1 || code=$?
[ "$code" -eq 1 ] && grep -q -- "--concurrency 0: allowed an integer in \[1, 1024\]" "$WORK/usage.log" || fail "--concurrency 0: exit $code: $(cat "$WORK/usage.log")"
code=0; campaign "$WORK/unknown_key.yaml" --fast > "$WORK/usage.log" 2>&1 || code=$?
[ "$code" -eq 1 ] && grep -q -- "unrecognized arguments: --fast" "$WORK/usage.log" || fail "--fast: exit $code: $(cat "$WORK/usage.log")"
code=0; campaign --resume "$WORK" > "$WORK/usage.log" 2>&1 || code=$?
[ "$code" -eq 1 ] && grep -q "no plan.json there" "$WORK/usage.log" || fail "--resume of no campaign: exit $code: $(cat "$WORK/usage.log")"

# A campaign killed before its points were validated (no plan.json) is made again in place.
write_campaign "$WORK/again.yaml" local "  vehicle.start.lat_deg: {values: [10]}"
mkdir -p "$WORK/again/points/0000"
cp "$WORK/again.yaml" "$WORK/again/campaign.yaml"
campaign "$WORK/again.yaml" --out "$WORK/again" > "$WORK/again.log" 2>&1 || fail "again: $(cat "$WORK/again.log")"
grep -q "a campaign killed before its points were validated: made again" "$WORK/again.log" || fail "again: $(cat "$WORK/again.log")"
[ "$(statuses "$WORK/again")" = completed ] || fail "again: $(statuses "$WORK/again")"

# The points: deterministic, lhs stratified, each scenario the base one with its values.
"$PY" - "$REPO" "$TINY" "$WORK" <<'PY' || fail "the points' expansion (above)"
import os, sys, yaml
repo, tiny, work = sys.argv[1:]
sys.path.insert(0, os.path.join(repo, "deploy", "campaign"))
import campaign_file as cf

def load(name, text):
    path = os.path.join(work, name)
    open(path, "w").write(f"name: {name[:-5]}\nscenario: {tiny}\n" + text)
    return cf.load(path)

grid = load("g.yaml", "parameters:\n  vehicle.start.lat_deg: {linspace: [0, 70, 8]}\n"
                      "  correction.law: {values: [roitenberg1965, speed_uncorrected]}\n")
assert [p.values["vehicle.start.lat_deg"] for p in grid.points[::2]] == [0, 10, 20, 30, 40, 50, 60, 70]
assert [p.values["correction.law"] for p in grid.points[:2]] == ["roitenberg1965", "speed_uncorrected"]
assert [p.id for p in grid.points[:2]] == ["0000", "0001"] and len(grid.points) == 16

lhs_text = ("design: lhs\nseed: 7\nsamples: 10\nparameters:\n  gyrosphere.initial.alpha_deg: {uniform: [-5, 5]}\n"
            "  vehicle.instruments.speed_bias: {normal: {mean: 0, std: 0.2}}\n  vehicle.legs.1.speed: {values: [300, 400]}\n")
a, b = load("l1.yaml", lhs_text), load("l2.yaml", lhs_text)
assert [p.values for p in a.points] == [p.values for p in b.points], "the same file gave other points"
other = load("l3.yaml", lhs_text.replace("seed: 7", "seed: 8"))
assert [p.values for p in a.points] != [p.values for p in other.points], "another seed gave the same points"
strata = sorted(int((p.values["gyrosphere.initial.alpha_deg"] + 5) / 10 * 10) for p in a.points)
assert strata == list(range(10)), f"lhs: alpha's strata {strata}"
from statistics import NormalDist
q = sorted(int(NormalDist(0, 0.2).cdf(p.values["vehicle.instruments.speed_bias"]) * 10) for p in a.points)
assert q == list(range(10)), f"lhs: the normal's strata {q}"
assert sorted(p.values["vehicle.legs.1.speed"] for p in a.points) == [300] * 5 + [400] * 5

rnd = load("r.yaml", "design: random\nseed: 1\nsamples: 50\nparameters:\n  vehicle.start.lat_deg: {uniform: [0, 70]}\n")
lat = [p.values["vehicle.start.lat_deg"] for p in rnd.points]
assert all(0 <= v < 70 for v in lat) and len(set(lat)) == 50

# A point's scenario: the base text but for the values (the rest parsed equal, comments kept).
p = a.points[3]
text = a.point_scenario(p)
base, point = yaml.safe_load(open(tiny)), yaml.safe_load(text)
base["gyrosphere"]["initial"]["alpha_deg"] = p.values["gyrosphere.initial.alpha_deg"]
base["vehicle"]["instruments"]["speed_bias"] = p.values["vehicle.instruments.speed_bias"]
base["vehicle"]["legs"][1]["speed"] = p.values["vehicle.legs.1.speed"]
assert point == base, (point, base)
assert "# Campaign tests: 30 s" in text and text.startswith("# campaign l1, point 0003: ")
assert float(cf.yaml_scalar(p.values["gyrosphere.initial.alpha_deg"])) == p.values["gyrosphere.initial.alpha_deg"]
print("expansion: grid order, lhs strata, seeds, point scenarios as expected")
PY
