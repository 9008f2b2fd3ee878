#!/usr/bin/env bash
# End-to-end checks of the command line: every bundled scenario runs and passes
# check-run --newton; bad input exits 2 and writes nothing; determinism; sharded sweeps and merge;
# list and validate.
set -u
SLUNG=$1 SCEN=$2 CHECK=$3 TMP=$4
fail=0
bad() { echo "FAIL: $*"; fail=1; }
rm -rf "$TMP" && mkdir -p "$TMP"
# check-run is the contract's own checker: in CI (CI set, as .ci/run does) its absence is a
# failure; elsewhere the test is skipped with a message.
if [ ! -f "$CHECK" ]; then
  if [ -n "${CI:-}" ]; then echo "FAIL: check-run not found at $CHECK (CI=$CI)"; exit 1; fi
  echo "check-run not found at $CHECK: skipping"; exit 77
fi

n=0
for f in "$SCEN"/*.yaml; do
  name=$(basename "$f" .yaml)
  "$SLUNG" run "$f" --out "$TMP/$name" > "$TMP/$name.stdout" 2> "$TMP/$name.stderr"; code=$?
  if [ $code -ne 0 ]; then
    bad "$name: slung run exited $code"; cat "$TMP/$name.stderr"; continue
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

# Sharded sweep: three shards (as a Slurm job array runs them) merged equal the unsharded sweep
# (per_run ignoring wall_time_s, and the tallies); bad --shard and a missing shard exit 2.
PY=/usr/bin/python3
[ -x "$PY" ] || PY=python3
SW=(ch8_recovery --seeds 5 --first-seed 11 --set 'wind.mean=[-3,0,0]')
"$SLUNG" sweep "${SW[@]}" --jobs 2 --out "$TMP/sweep_whole" > /dev/null || bad "unsharded sweep"
for i in 1 2 3; do
  "$SLUNG" sweep "${SW[@]}" --jobs 1 --shard $i/3 --out "$TMP/sweep_shard_$i" > /dev/null || bad "sweep --shard $i/3"
done
"$SLUNG" merge "$TMP/sweep_shard_3" "$TMP/sweep_shard_1" "$TMP/sweep_shard_2" \
  --out "$TMP/sweep_merged" > /dev/null || bad "merge of 3 shards exited $?"
out=$("$PY" - "$TMP/sweep_whole/sweep.json" "$TMP/sweep_merged/sweep.json" \
  "$TMP"/sweep_shard_{1,2,3}/sweep.json <<'PYEOF'
import json, sys
w, m = (json.load(open(f)) for f in sys.argv[1:3])
shards = [json.load(open(f)) for f in sys.argv[3:]]
def runs(j): return [{k: v for k, v in e.items() if k != "wall_time_s"} for e in j["per_run"]]
err = []
if len(runs(w)) != 5 or runs(w) != runs(m): err.append("per_run differs")
for k in ("scenario", "runs", "successes", "success_rate", "success_rate_ci95", "overrides", "shard"):
    if w[k] != m[k]: err.append(f"{k}: {w[k]} vs {m[k]}")
if w["shard"] != {"index": 1, "count": 1, "seeds_total": 5, "first_seed": 11}: err.append(f"shard {w['shard']}")
if w["overrides"] != ["wind.mean=[-3,0,0]"]: err.append(f"overrides {w['overrides']}")
if [s["shard"]["index"] for s in shards] != [1, 2, 3] or [len(s["per_run"]) for s in shards] != [1, 2, 2]:
    err.append("shard sizes")
if abs(m["wall_time_s"] - sum(s["wall_time_s"] for s in shards)) > 1e-9: err.append("wall_time_s")
print("; ".join(err))
PYEOF
) || bad "comparing the merged sweep: python failed"
[ -z "$out" ] || bad "merged sweep differs from the unsharded one: $out"
msg=$("$SLUNG" sweep "${SW[@]}" --shard 4/3 --out "$TMP/sweep_bad" 2>&1); code=$?
[ $code -eq 2 ] || bad "--shard 4/3 exited $code, expected 2"
[ "$msg" = "slung: sweep: --shard 4/3: the shard I must be from 1 to 3 (got 4)" ] || bad "--shard 4/3 message: $msg"
[ ! -e "$TMP/sweep_bad" ] || bad "--shard 4/3 created the output folder"
for s in 0/3 1/0 3 x/3; do
  "$SLUNG" sweep "${SW[@]}" --shard $s --out "$TMP/sweep_bad" > /dev/null 2>&1; code=$?
  [ $code -eq 2 ] || bad "--shard $s exited $code, expected 2"
done
[ ! -e "$TMP/sweep_bad" ] || bad "a bad --shard created the output folder"
msg=$("$SLUNG" merge "$TMP/sweep_shard_1" "$TMP/sweep_shard_2" --out "$TMP/merge_bad" 2>&1); code=$?
[ $code -eq 2 ] || bad "merge with a missing shard exited $code, expected 2"
[ "$msg" = "slung: merge: missing shards 3/3 (have 1/3, 2/3)" ] || bad "missing shard message: $msg"
msg=$("$SLUNG" merge "$TMP/sweep_shard_1" "$TMP/sweep_shard_2" "$TMP/sweep_shard_2" "$TMP/sweep_shard_3" \
  --out "$TMP/merge_bad" 2>&1); code=$?
[ $code -eq 2 ] || bad "merge with a shard twice exited $code, expected 2"
[ "$msg" = "slung: merge: shard 2/3 given twice ($TMP/sweep_shard_2, $TMP/sweep_shard_2)" ] || bad "shard twice message: $msg"
"$SLUNG" merge "$TMP/sweep_shard_1" "$TMP/sweep_whole" --out "$TMP/merge_bad" > /dev/null 2>&1
[ $? -eq 2 ] || bad "merge of a shard with an unsharded sweep should exit 2"
[ ! -e "$TMP/merge_bad" ] || bad "a refused merge created the output folder"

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
