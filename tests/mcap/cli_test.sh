#!/usr/bin/env bash
# `slung run --mcap` and `slung convert`: the two give the same file; bad input is a one-line
# exit-2 error that writes nothing; a failed write (file size limit: EFBIG) leaves no run.mcap
# and no temporary.
set -u
SLUNG=$1 TMP=$2
fail=0
bad() { echo "FAIL: $*"; fail=1; }
rm -rf "$TMP" && mkdir -p "$TMP"

"$SLUNG" run ch3_step --set sim.duration=5 --mcap --out "$TMP/r" > /dev/null || bad "run --mcap exited $?"
[ -s "$TMP/r/run.mcap" ] || bad "no run.mcap"
[ -z "$(ls "$TMP/r" | grep tmp)" ] || bad "temporary files left behind"
"$SLUNG" convert "$TMP/r" --to mcap --out "$TMP/conv.mcap" > /dev/null || bad "convert exited $?"
cmp -s "$TMP/r/run.mcap" "$TMP/conv.mcap" || bad "convert and run --mcap differ"
"$SLUNG" run ch3_step --set sim.duration=5 --mcap --out "$TMP/r2" > /dev/null
# Two runs differ only in summary.json's wall_time_s (attached to the file): with r's summary
# the second run's folder converts to r's bytes.
cp "$TMP/r/summary.json" "$TMP/r2/summary.json"
"$SLUNG" convert "$TMP/r2" --to mcap --out "$TMP/r2.mcap" > /dev/null
cmp -s "$TMP/r/run.mcap" "$TMP/r2.mcap" || bad "two runs of one seed gave different messages"
"$SLUNG" convert "$TMP/r" --to mcap --compression lz4 --out "$TMP/lz4.mcap" > /dev/null ||
  bad "convert lz4 exited $?"

# Bad input: exit 2, one line, nothing written.
expect2() {  # expect2 NAME EXPECTED-SUBSTRING COMMAND...
  local name=$1 want=$2
  shift 2
  local msg code
  msg=$("$@" 2>&1 > /dev/null); code=$?
  [ $code -eq 2 ] || bad "$name: exit $code, expected 2 ($msg)"
  [ "$(printf '%s\n' "$msg" | wc -l)" -eq 1 ] || bad "$name: message is not one line: $msg"
  case "$msg" in *"$want"*) ;; *) bad "$name: message '$msg' lacks '$want'" ;; esac
}
mkdir -p "$TMP/empty"
expect2 "not a run folder" "no log.csv" "$SLUNG" convert "$TMP/empty" --to mcap
expect2 "no such folder" "not a folder" "$SLUNG" convert "$TMP/nowhere" --to mcap
expect2 "a file, not a folder" "not a folder" "$SLUNG" convert "$TMP/conv.mcap" --to mcap
expect2 "unknown format" "--to" "$SLUNG" convert "$TMP/r" --to bag
[ ! -e "$TMP/empty/run.mcap" ] || bad "convert of an empty folder wrote run.mcap"
# A log cut in the middle of a row, and one cut at a row boundary.
mkdir -p "$TMP/cut" "$TMP/cutrow"
cp "$TMP/r/summary.json" "$TMP/r/scenario.yaml" "$TMP/cut/"
cp "$TMP/r/summary.json" "$TMP/r/scenario.yaml" "$TMP/cutrow/"
head -c 300000 "$TMP/r/log.csv" > "$TMP/cut/log.csv"
head -n 200 "$TMP/r/log.csv" > "$TMP/cutrow/log.csv"
expect2 "log cut mid-row" "fields, the header has" "$SLUNG" convert "$TMP/cut" --to mcap
expect2 "log cut at a row" "truncated" "$SLUNG" convert "$TMP/cutrow" --to mcap
head -n 1 "$TMP/r/log.csv" > "$TMP/cutrow/log.csv"
expect2 "header only" "no rows" "$SLUNG" convert "$TMP/cutrow" --to mcap
printf 'not json' > "$TMP/cut/summary.json"
head -n 200 "$TMP/r/log.csv" > "$TMP/cut/log.csv"
expect2 "bad summary.json" "summary.json" "$SLUNG" convert "$TMP/cut" --to mcap
for d in cut cutrow empty; do
  [ -z "$(ls "$TMP/$d" | grep mcap)" ] || bad "$d: an mcap file was left"
done

# A write that fails part-way (the file size limit makes write() fail with EFBIG; SIGXFSZ is
# ignored so that the error reaches slung): exit 1, a message naming the file, nothing left.
rm -f "$TMP/r/run.mcap"
msg=$(bash -c 'trap "" XFSZ; ulimit -f 512; exec "$0" convert "$1" --to mcap' "$SLUNG" "$TMP/r" 2>&1); code=$?
[ $code -eq 1 ] || bad "failed write: exit $code, expected 1 ($msg)"
case "$msg" in *"cannot write"*"run.mcap"*) ;; *) bad "failed write message: $msg" ;; esac
[ ! -e "$TMP/r/run.mcap" ] && [ ! -e "$TMP/r/run.mcap.tmp" ] || bad "failed write left a file"
# The same during a run: the streamed run.mcap fails; no run.mcap is left.
msg=$(bash -c 'trap "" XFSZ; ulimit -f 1024; exec "$0" run ch3_step --mcap --out "$1"' "$SLUNG" "$TMP/full" 2>&1); code=$?
[ $code -ne 0 ] || bad "a run whose writes fail exited 0"
[ -z "$(ls "$TMP/full" 2>/dev/null | grep -E 'mcap|tmp')" ] || bad "a failed run left $(ls "$TMP/full")"

[ $fail -eq 0 ] && echo "mcap cli: all checks passed"
exit $fail
