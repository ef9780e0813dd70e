#!/usr/bin/env bash
# gyro-stability on bad input: one case per call, `bad_input.sh BINARY CASE`. Each case writes its
# scenario into a private temp dir, runs the binary and checks the exit code and the message.
set -u
bin=$1
case_name=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# The section-4 example; each case changes one line of it.
write_scenario() {  # write_scenario FILE [SED-EXPRESSION]
  cat > "$1" <<'YAML'
name: stability-bad-input
earth:      {rotation_rate: 7.292115e-5, radius: 6.371e6}
gyrosphere: {model: two_rotor, B: 0.70710678118654752, epsilon_deg: 45, kappa: 0.0016}
correction: {law: roitenberg1965, K: 3.6, mu: 0.005, sigma: 0.04}
stability:  {s: 4.0e-5, phi_max_deg: 85, vn_max: 600, ve_max: 600}
YAML
  if [ $# -ge 2 ]; then sed -i "$2" "$1"; fi
}

# expect CODE TEXT... -- ARGS: run, require exit CODE and every TEXT in stderr.
expect() {
  local code=$1; shift
  local texts=()
  while [ "$1" != "--" ]; do texts+=("$1"); shift; done
  shift
  "$bin" "$@" > "$tmp/out" 2> "$tmp/err"
  local rc=$?
  if [ "$rc" -ne "$code" ]; then
    echo "FAIL [$case_name]: exit $rc, expected $code; stderr:"; cat "$tmp/err"; exit 1
  fi
  for t in "${texts[@]}"; do
    if ! grep -qF -- "$t" "$tmp/err"; then
      echo "FAIL [$case_name]: stderr lacks '$t':"; cat "$tmp/err"; exit 1
    fi
  done
  if [ -s "$tmp/out" ]; then
    echo "FAIL [$case_name]: an error must not print a result on stdout:"; cat "$tmp/out"; exit 1
  fi
  echo "ok [$case_name]: exit $rc: $(head -n 1 "$tmp/err")"
}

f=$tmp/scenario.yaml
case $case_name in
  missing_key)      write_scenario "$f" 's/K: 3.6, //'
                    expect 1 "$f" "correction" "K" -- "$f" ;;
  missing_section)  write_scenario "$f" '/^stability:/d'
                    expect 1 "$f" "stability" "missing" -- "$f" ;;
  nonpositive_K)    write_scenario "$f" 's/K: 3.6/K: 0/'
                    expect 1 "$f" "K" -- "$f" ;;
  nonpositive_B)    write_scenario "$f" 's/B: 0.70710678118654752/B: -0.7/'
                    expect 1 "$f" "B" -- "$f" ;;
  s_outside_26)     write_scenario "$f" 's/s: 4.0e-5/s: 2.0e-5/'
                    expect 1 "$f" "stability.s = 2e-05" "(2.6)" "2.25e-05" -- "$f" ;;
  kappa_outside_27) write_scenario "$f" 's/kappa: 0.0016/kappa: 0.001/'
                    expect 1 "$f" "gyrosphere.kappa = 0.001" "(2.7)" "0.00144" -- "$f" ;;
  other_law)        write_scenario "$f" 's/law: roitenberg1965/law: speed_uncorrected/'
                    expect 1 "$f" "correction.law = speed_uncorrected" -- "$f" ;;
  missing_file)     expect 1 "$tmp/nope.yaml" "cannot open" -- "$tmp/nope.yaml" ;;
  not_yaml)         printf 'name: [unclosed\n' > "$f"
                    expect 1 "$f" -- "$f" ;;
  no_args)          expect 1 "usage error" "SCENARIO.yaml" -- ;;
  unknown_option)   write_scenario "$f"
                    expect 1 "usage error" "--frobnicate" -- "$f" --frobnicate ;;
  phi_out_of_range) write_scenario "$f"
                    expect 1 "usage error" "--phi-max 90" "[0, 90)" -- "$f" --phi-max 90 ;;
  vn_not_a_number)  write_scenario "$f"
                    expect 1 "usage error" "--vn-max 6o0" -- "$f" --vn-max 6o0 ;;
  ve_negative)      write_scenario "$f"
                    expect 1 "usage error" "--ve-max -1" -- "$f" --ve-max -1 ;;
  missing_value)    write_scenario "$f"
                    expect 1 "usage error" "--png: missing value" -- "$f" --png ;;
  two_scenarios)    write_scenario "$f"
                    expect 1 "usage error" "only one scenario" -- "$f" "$f" ;;
  point_phi_90)     write_scenario "$f"
                    expect 1 "usage error" "--point 90" "(-90, 90)" -- "$f" --point 90 0 0 ;;
  point_missing_value) write_scenario "$f"
                    expect 1 "usage error" "--point: missing value" -- "$f" --point 10 0 ;;
  point_not_a_number) write_scenario "$f"
                    expect 1 "usage error" "--point 6o0" -- "$f" --point 10 6o0 0 ;;
  point_with_box)   write_scenario "$f"
                    expect 1 "usage error" "--point" "no box" -- "$f" --point 10 0 0 --vn-max 100 ;;
  *) echo "unknown case $case_name"; exit 1 ;;
esac
