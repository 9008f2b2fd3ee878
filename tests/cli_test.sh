#!/usr/bin/env bash
# End-to-end checks of the command line: every bundled scenario runs and passes
# check-run --newton; bad input exits 2 and writes nothing; determinism; list and validate.
set -u
SLUNG=$1 SCEN=$2 CHECK=$3 TMP=$4
fail=0
bad() { echo "FAIL: $*"; fail=1; }
rm -rf "$TMP" && mkdir -p "$TMP"
if [ ! -f "$CHECK" ]; then echo "check-run not found at $CHECK: skipping"; exit 77; fi

n=0
for f in "$SCEN"/*.yaml; do
  name=$(basename "$f" .yaml)
  if ! "$SLUNG" run "$f" --out "$TMP/$name" > "$TMP/$name.stdout" 2> "$TMP/$name.stderr"; then
    bad "$name: slung run exited $?"; cat "$TMP/$name.stderr"; continue
  fi
  out=$(python3 "$CHECK" "$TMP/$name" --newton) || bad "$name: $out"
  grep -q '"status": "ok"' "$TMP/$name/summary.json" || bad "$name: status not ok"
  [ -z "$(ls "$TMP/$name" | grep tmp)" ] || bad "$name: temporary files left behind"
  n=$((n + 1))
done
[ "$n" -ge 4 ] || bad "expected at least 4 bundled scenarios, ran $n"

# Determinism through the CLI, with turbulence on.
for k in a b; do
  "$SLUNG" run ch3_step --seed 7 --set wind.dryden.enabled=true --set 'wind.dryden.sigma=[1,1,0.5]' \
    --out "$TMP/det_$k" > /dev/null || bad "determinism run $k"
done
cmp -s "$TMP/det_a/log.csv" "$TMP/det_b/log.csv" || bad "same seed gave different log.csv"
"$SLUNG" run ch3_step --seed 8 --set wind.dryden.enabled=true --set 'wind.dryden.sigma=[1,1,0.5]' \
  --out "$TMP/det_c" > /dev/null
cmp -s "$TMP/det_a/log.csv" "$TMP/det_c/log.csv" && bad "different seeds gave the same log.csv"

# Bad input: exit 2, one line naming file:line and key, nothing written.
printf 'uav:\n  mass: -1\nload: {mass: 0.25, length: 4.2}\n' > "$TMP/bad.yaml"
msg=$("$SLUNG" run "$TMP/bad.yaml" --out "$TMP/bad_out" 2>&1); code=$?
[ $code -eq 2 ] || bad "bad input exited $code, expected 2"
[ "$msg" = "$TMP/bad.yaml:2: key 'uav.mass': must be > 0 (got -1)" ] || bad "bad input message: $msg"
[ ! -e "$TMP/bad_out" ] || bad "bad input created the output folder"
"$SLUNG" run ch3_step --set uav.mas=2 --out "$TMP/bad_out2" > /dev/null 2>&1; code=$?
[ $code -eq 2 ] || bad "unknown --set key exited $code"
[ ! -e "$TMP/bad_out2" ] || bad "unknown --set key created the output folder"
# An unknown controller.type: exit 2, one FILE: key line listing the registered types.
msg=$("$SLUNG" run ch3_step --set controller.type=pid --out "$TMP/bad_out3" 2>&1); code=$?
[ $code -eq 2 ] || bad "unknown controller.type exited $code"
case "$msg" in
  *"key 'controller.type': unknown controller 'pid' for a single_lift scenario (registered: none, backstepping)"*) ;;
  *) bad "unknown controller.type message: $msg" ;;
esac
[ ! -e "$TMP/bad_out3" ] || bad "unknown controller.type created the output folder"
"$SLUNG" run "$TMP/missing.yaml" > /dev/null 2>&1; [ $? -eq 2 ] || bad "missing file should exit 2"
"$SLUNG" run > /dev/null 2>&1; [ $? -eq 2 ] || bad "missing argument should exit 2"

# A run that goes non-finite / breaks the model: exit 1 and summary.json says failed.
"$SLUNG" run ch3_step --set controller.type=none --set 'controller.open_loop_force=[0,0,30]' \
  --set uav.autopilot.mode=ideal \
  --set load.initial.theta_deg=30 --out "$TMP/failed" > /dev/null 2>&1; code=$?
[ $code -eq 1 ] || bad "a failing run exited $code, expected 1"
grep -q '"status": "failed"' "$TMP/failed/summary.json" || bad "failed run summary lacks status failed"

# validate, list, help.
"$SLUNG" validate ch3_step_damped > /dev/null || bad "validate of a bundled scenario failed"
"$SLUNG" validate "$TMP/bad.yaml" > /dev/null 2>&1; [ $? -eq 2 ] || bad "validate of bad input should exit 2"
lines=$("$SLUNG" list | grep -c '^ch3_')
[ "$lines" -ge 4 ] || bad "list shows $lines ch3 scenarios"
"$SLUNG" run --help > /dev/null || bad "run --help"
for t in none backstepping cancel_constraint kinematic path_following passivity net_recovery; do
  "$SLUNG" controllers | grep -q "^$t " || bad "controllers does not list $t"
done
"$SLUNG" --help > /dev/null || bad "--help"

if [ $fail -eq 0 ]; then echo "cli_end_to_end: $n scenarios checked, all ok"; fi
exit $fail
