#!/usr/bin/env bash
# Bad scenario files through the real command lines: gyro-sim, a service (gyro-plant,
# through its launch script) and deploy/run.sh. Each case must exit non-zero with one
# clear message naming the file (and line), the key, the value and what is allowed;
# run.sh must refuse before it starts or writes anything.
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"

base="$SCENARIOS/flight_short.yaml"
# name|OLD=>NEW (applied to flight_short.yaml)|expected message, after "<file>:"
cases=(
  "yaml_syntax|K: 3.6, mu: 0.005=>K: 3.6, mu: [0.005|6: YAML syntax error: illegal flow end"
  "unknown_key|K: 3.6,=>K: 3.6, gain: 2,|6: correction.gain: unknown key (known keys here: K, law, mu, sigma)"
  "wrong_type|K: 3.6=>K: fast|6: correction.K: must be a number (got fast)"
  "missing_key|law: roitenberg1965, K: 3.6,=>law: roitenberg1965,|6: correction.K: missing required key (allowed > 0)"
  "lat_90|lat_deg: 62.0=>lat_deg: 90|8: vehicle.start.lat_deg: value 90 is out of range (allowed (-90, 90))"
  "lat_minus_95|lat_deg: 62.0=>lat_deg: -95|8: vehicle.start.lat_deg: value -95 is out of range (allowed (-90, 90))"
  "leg_crosses_pole|{duration: 40, speed: 250,=>{duration: 40, speed: 90000,|10: vehicle.legs: legs[0]: the leg would take the latitude to 93.88372004 deg (allowed |lat| < 90 deg)"
  "dt_zero|dt: 0.1=>dt: 0|16: cosim.dt: value 0 is out of range (allowed > 0)"
  "dt_negative|dt: 0.1=>dt: -0.1|16: cosim.dt: value -0.1 is out of range (allowed > 0)"
  "duration_zero|duration: 180,=>duration: 0,|16: cosim.duration: value 0 is out of range (allowed > 0)"
  "duration_negative|duration: 180,=>duration: -180,|16: cosim.duration: value -180 is out of range (allowed > 0)"
  "duration_not_whole_steps|duration: 180,=>duration: 180.05,|16: cosim.duration: value 180.05 s is not a whole number of steps of dt = 0.1 s"
  "speed_negative|speed: 400,=>speed: -400,|11: vehicle.legs[1].speed: value -400 is out of range (allowed >= 0)"
  "eps_zero|epsilon_deg: 45=>epsilon_deg: 0|4: gyrosphere.epsilon_deg: value 0 is out of range (allowed (0, 90))"
  "eps_90|epsilon_deg: 45=>epsilon_deg: 90|4: gyrosphere.epsilon_deg: value 90 is out of range (allowed (0, 90))"
  "B_zero|B: 0.70710678118654752=>B: 0|4: gyrosphere.B: value 0 is out of range (allowed > 0)"
  "B_negative|B: 0.70710678118654752=>B: -0.7|4: gyrosphere.B: value -0.7 is out of range (allowed > 0)"
  "K_zero|K: 3.6=>K: 0|6: correction.K: value 0 is out of range (allowed > 0)"
  "K_negative|K: 3.6=>K: -3.6|6: correction.K: value -3.6 is out of range (allowed > 0)"
  "pace_word|pace: fast=>pace: slow|16: cosim.pace: value slow is not allowed (fast, realtime, or a positive real-time factor)"
  "pace_zero|pace: fast=>pace: 0|16: cosim.pace: value 0 is not allowed (fast, realtime, or a positive real-time factor)"
  "pace_negative|pace: fast=>pace: -2|16: cosim.pace: value -2 is not allowed (fast, realtime, or a positive real-time factor)"
)

# expect_refusal NAME WHAT LOG CODE EXPECTED: CODE non-zero and LOG holds EXPECTED once.
expect_refusal() {
  local name="$1" what="$2" log="$3" code="$4" expected="$5"
  [ "$code" -ne 0 ] || fail "$name: $what exited 0: $(cat "$log")"
  grep -qF -- "$expected" "$log" || fail "$name: $what does not say \"$expected\": $(cat "$log")"
}

for c in "${cases[@]}"; do
  IFS='|' read -r name edit expected <<< "$c"
  file="$WORK/$name.yaml"
  edit_scenario "$base" "$file" "$edit"
  message="$file:$expected"

  code=0
  "$BIN/gyro-sim" "$file" --out "$WORK/$name-sim" > "$WORK/$name-sim.log" 2>&1 || code=$?
  expect_refusal "$name" gyro-sim "$WORK/$name-sim.log" "$code" "gyro-sim: configuration error: $message"
  [ ! -e "$WORK/$name-sim" ] || fail "$name: gyro-sim created its output directory"

  code=0
  "$LAUNCH/plant.sh" "$file" --domain "$DOMAIN" > "$WORK/$name-plant.log" 2>&1 || code=$?
  expect_refusal "$name" gyro-plant "$WORK/$name-plant.log" "$code" "gyro-plant: $message"

  code=0
  "$REPO/deploy/run.sh" "$file" --out "$WORK/$name-run" --domain "$DOMAIN" > "$WORK/$name-run.log" 2>&1 || code=$?
  expect_refusal "$name" run.sh "$WORK/$name-run.log" "$code" "$message"
  grep -q "run.sh: the scenario file is not valid: nothing was started" "$WORK/$name-run.log" ||
    fail "$name: run.sh does not say it started nothing: $(cat "$WORK/$name-run.log")"
  [ ! -e "$WORK/$name-run" ] || fail "$name: run.sh created the run directory"
  [ -z "$(on_domain)" ] || fail "$name: processes on the domain: $(on_domain)"
  echo "$name: refused by gyro-sim, gyro-plant and run.sh: $message"
done
