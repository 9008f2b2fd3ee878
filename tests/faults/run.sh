#!/usr/bin/env bash
# Fault injection for slung's command line (issue 13): what slung does, and what it leaves on
# disk, when
#   1. the disk is full: (a) a small tmpfs, where one can be mounted (root, or an unprivileged
#      user namespace); (b) always, a write-failure shim (write_fail.so, LD_PRELOAD) that makes
#      the writes to chosen files fail with ENOSPC after a number of bytes;
#   2. `run` gets SIGINT / SIGTERM;
#   3. `sweep` gets SIGINT / SIGTERM, and is then finished with `sweep --resume`;
#   4. two slungs use one output folder; a run holding a folder is killed with SIGKILL;
#   5. a thread cannot be created (thread_fail.so, LD_PRELOAD).
# Every check prints "FAIL: ..." when it does not hold; at the end a table, one line per fault
# (fault | exit code | what is left on disk), then "fault suite: N checks passed" (exit 0) or
# the number of failed checks (exit 1).
#
# usage: run.sh SLUNG TMPDIR [WRITE_SHIM THREAD_SHIM CHECK_RUN]
#   WRITE_SHIM, THREAD_SHIM  the shims (ctest passes the ones CMake built); not given or
#                            missing: built here with cc into TMPDIR
#   CHECK_RUN                shared/tools/check-run (default /work/shared/tools/check-run);
#                            missing: its checks are skipped with a message, unless CI is set
set -u
PY=/usr/bin/python3
[ -x "$PY" ] || PY=python3
HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
SELF="$HERE/$(basename "${BASH_SOURCE[0]}")"
CHECKPY="$HERE/check.py"

# ---------------------------------------------------------------------------------------------
# Results go to a file ($RES) so that the tmpfs part, run in its own mount namespace by a second
# bash, reports into the same tally: "PASS what", "FAIL what", "ROW fault|code|left", "SKIP why".
pass() { echo "PASS $*" >> "$RES"; }
bad() {
  echo "FAIL: $*"
  echo "FAIL $*" >> "$RES"
}
row() { echo "ROW $1|$2|$3" >> "$RES"; }
skip() {
  echo "SKIP: $*"
  echo "SKIP $*" >> "$RES"
}
# ck WHAT DETAILS COMMAND...: COMMAND true passes WHAT, else fails it with DETAILS.
ck() {
  local what=$1 why=$2
  shift 2
  if "$@"; then pass "$what"; else bad "$what${why:+: $why}"; fi
}

# sl O [VAR=VALUE...] -- ARGS...: runs slung (with the environment VAR=VALUE...), stdout to O.out,
# stderr to O.err; the exit code in RC.
sl() {
  local o=$1
  shift
  local envs=()
  while [ $# -gt 0 ] && [ "$1" != "--" ]; do
    envs+=("$1")
    shift
  done
  shift
  env ${envs[@]+"${envs[@]}"} "$SLUNG" "$@" > "$o.out" 2> "$o.err"
  RC=$?
}
lines() { awk 'END { print NR }' "$1"; }
# Lines of a stderr file but the sweep's occasional progress line ("sweep: D/N runs", every 10 s
# when stderr is not a terminal: a slow build, such as the sanitizers', prints some).
errlines() { awk '!/^sweep: [0-9]+\/[0-9]+ runs$/ { n++ } END { print n + 0 }' "$1"; }
# The first 400 characters of a file, on one line (for messages).
show() { head -c 400 "$1" | tr '\n' '|'; }
code_says() {
  if [ "$1" -ge 128 ]; then echo "exit $1 (killed by signal $(($1 - 128)): a crash)"; else echo "exit $1"; fi
}
# What is in folder D: "name (size), ...", "nothing", "(no folder)".
left() {
  local d=$1
  [ -d "$d" ] || {
    echo "(no folder)"
    return
  }
  local s
  s=$(find "$d" -mindepth 1 -maxdepth 1 -printf '%f\t%s\t%y\n' 2> /dev/null | LC_ALL=C sort | awk -F'\t' '
    function h(b) { return b < 1024 ? b " B" : b < 1048576 ? sprintf("%.0f kB", b / 1024) : sprintf("%.1f MB", b / 1048576) }
    { printf "%s%s%s", (NR > 1 ? ", " : ""), $1, ($3 == "d" ? "/" : " (" h($2) ")") }')
  echo "${s:-nothing}"
}
tmps() { find "$1" -name '*.tmp*' 2> /dev/null | tr '\n' ' '; }

# write_failure WHAT D O FILE_RE KIND: slung (run as sl O ...) failed to write a file of D: exit 1
# (not a signal), one line on stderr "cannot write ...FILE...", no "wrote" on stdout, no
# temporaries, and never a complete-looking output. KIND: run (no log.csv, no summary.json),
# mcap (no run.mcap; log.csv only with summary.json), sweep (sweep.json absent or whole with
# "complete": false).
write_failure() {
  local what=$1 d=$2 o=$3 re=$4 kind=$5
  ck "$what: exit 1" "$(code_says "$RC"), expected 1; stderr: $(show "$o.err")" [ "$RC" -eq 1 ]
  ck "$what: one line on stderr" "$(errlines "$o.err") lines: $(show "$o.err")" [ "$(errlines "$o.err")" -eq 1 ]
  ck "$what: stderr names the file" "expected 'cannot write ...($re)...', got: $(show "$o.err")" \
    grep -Eq "cannot write .*($re)" "$o.err"
  ck "$what: no 'wrote' on stdout" "stdout: $(show "$o.out")" bash -c "! grep -q wrote '$o.out'"
  local t
  t=$(tmps "$d")
  ck "$what: no temporaries left" "left: $t" [ -z "$t" ]
  case $kind in
    run)
      ck "$what: no log.csv or summary.json (nothing complete-looking)" "left: $(left "$d")" \
        bash -c "[ ! -e '$d/log.csv' ] && [ ! -e '$d/summary.json' ]"
      ;;
    mcap)
      ck "$what: no run.mcap" "left: $(left "$d")" [ ! -e "$d/run.mcap" ]
      ck "$what: log.csv only with summary.json" "left: $(left "$d")" \
        bash -c "{ [ -e '$d/log.csv' ] && [ -e '$d/summary.json' ]; } || { [ ! -e '$d/log.csv' ] && [ ! -e '$d/summary.json' ]; }"
      ;;
    sweep)
      local out
      out=$("$PY" "$CHECKPY" sweep-after-failure "$d" 2>&1)
      ck "$what: no 0-byte, partial or complete-looking sweep.json" "$out" [ -z "$out" ]
      ;;
  esac
}
# injected WHAT LOG: the shim says it did inject the fault (else the checks above prove nothing).
injected() {
  ck "$1: the fault was injected" "the shim never failed a call (no $2)" [ -s "$2" ]
  rm -f "$2"
}
# check_run WHAT D: shared/tools/check-run passes on the run folder D (skipped without it).
check_run() {
  local what=$1 d=$2 out rc
  if [ -z "$CHECK" ]; then return; fi
  out=$("$PY" "$CHECK" "$d" 2>&1)
  rc=$?
  ck "$what: check-run passes" "$(echo "$out" | head -5 | tr '\n' '|')" [ $rc -eq 0 ]
}

# ---------------------------------------------------------------------------------------------
# 1a. The tmpfs part: run by "run.sh __tmpfs SLUNG TMP RES" in its own mount namespace (or, as
# root without unshare, here, unmounting at the end).
tmpfs_part() {
  local M=$TMP/tmpfs k total o=$TMP/tmpfs_cmd
  mkdir -p "$M"
  # shellcheck disable=SC2064 # M is expanded now: it is local
  trap "umount '$M' 2> /dev/null" EXIT
  if ! mount -t tmpfs -o size=64k tmpfs "$M" 2> "$TMP/mount.err"; then
    skip "1a tmpfs: cannot mount a tmpfs here ($(show "$TMP/mount.err")): the full-disk checks run with the shim only"
    return
  fi
  # 64 kB: the log does not fit.
  sl "$o" -- run ch3_step --out "$M/r"
  write_failure "tmpfs 64 kB: run ch3_step" "$M/r" "$o" 'log\.csv|column store' run
  row "tmpfs 64 kB: run ch3_step (log.csv does not fit)" "$RC" "$(left "$M/r")"
  umount "$M"
  if ! mount -t tmpfs -o size=1m tmpfs "$M" 2> "$TMP/mount.err"; then
    bad "1a tmpfs: a 64 kB tmpfs could be mounted, a 1 MB one not: $(show "$TMP/mount.err")"
    return
  fi
  total=$(stat -f -c %a "$M")
  # 1 MB: the log (5.8 MB) does not fit.
  sl "$o" -- run ch3_step --out "$M/r"
  write_failure "tmpfs 1 MB: run ch3_step" "$M/r" "$o" 'log\.csv|column store' run
  row "tmpfs 1 MB: run ch3_step (log.csv does not fit)" "$RC" "$(left "$M/r")"
  # fill K: leaves K free blocks.
  fill() {
    rm -rf "$M/fill" "$M/r" "$M/s"
    [ $((total - $1)) -gt 0 ] && dd if=/dev/zero of="$M/fill" bs=4096 count=$((total - $1)) 2> /dev/null
    return 0
  }
  # The log fits, the summary does not: a 3 s run (about 450 kB of log.csv, and the column
  # store beside it) with the least free space that is not enough for the whole folder (found by
  # bisection, every probe checked).
  local args=(run ch3_step --set sim.duration=3 --out "$M/r")
  fill "$total"
  sl "$o" -- "${args[@]}"
  if [ "$RC" -ne 0 ]; then
    bad "tmpfs 1 MB: a 3 s ch3_step does not fit in an empty 1 MB tmpfs ($(code_says $RC): $(show "$o.err")); cannot test 'the log fits, the summary does not'"
  else
    local lo=1 hi=$total mid
    while [ $((hi - lo)) -gt 1 ]; do
      mid=$(((lo + hi) / 2))
      fill "$mid"
      sl "$o" -- "${args[@]}"
      if [ "$RC" -eq 0 ]; then
        hi=$mid
        ck "tmpfs probe $mid blocks free: exit 0 is a whole folder" "left: $(left "$M/r")" \
          bash -c "[ -s '$M/r/log.csv' ] && [ -s '$M/r/summary.json' ] && [ -z \"\$(find '$M/r' -name '*.tmp*')\" ]"
      else
        lo=$mid
        write_failure "tmpfs probe $mid blocks free" "$M/r" "$o" 'log\.csv|column store|summary\.json|scenario\.yaml' run
      fi
    done
    fill "$lo"
    sl "$o" -- "${args[@]}"
    write_failure "tmpfs, $lo blocks free (the log fits, not the summary): run ch3_step" "$M/r" "$o" 'summary\.json|scenario\.yaml' run
    row "tmpfs 1 MB, $lo of $total blocks free: run 3 s (log.csv fits, $(grep -Eo 'summary\.json|scenario\.yaml' "$o.err" | head -1) does not)" "$RC" "$(left "$M/r")"
  fi
  # A sweep on a full disk: 0, 1, 2, ... blocks free until it fits; one of them must fail on
  # sweep.json itself.
  local sweep_named=0
  for k in 0 1 2 3 4 5; do
    fill "$k"
    sl "$o" -- sweep ch8_recovery --seeds 3 --jobs 1 --out "$M/s"
    if [ "$RC" -eq 0 ]; then
      local out
      out=$("$PY" "$CHECKPY" sweep-complete "$M/s" 3 2>&1)
      ck "tmpfs, $k blocks free: sweep exit 0 is a whole sweep.json" "$out" [ -z "$out" ]
      row "tmpfs full, $k blocks free: sweep --seeds 3 (fits)" "$RC" "$(left "$M/s")"
      break
    fi
    if grep -q "\.slung\.lock" "$o.err"; then
      # Not even the lock file can be written: a write failure (exit 1), one line naming it.
      ck "tmpfs, $k blocks free: sweep cannot lock: exit 1" "$(code_says $RC)" [ "$RC" -eq 1 ]
      ck "tmpfs, $k blocks free: sweep cannot lock: one line" "$(show "$o.err")" [ "$(lines "$o.err")" -eq 1 ]
      ck "tmpfs, $k blocks free: sweep cannot lock: says no space" "$(show "$o.err")" grep -q "No space left" "$o.err"
      ck "tmpfs, $k blocks free: sweep cannot lock: nothing left" "left: $(left "$M/s")" \
        bash -c "[ -z \"\$(find '$M/s' -type f 2>/dev/null)\" ]"
    else
      write_failure "tmpfs, $k blocks free: sweep --seeds 3" "$M/s" "$o" 'sweep\.json|per_run\.jsonl' sweep
      grep -q 'sweep\.json' "$o.err" && sweep_named=1
    fi
    row "tmpfs full, $k blocks free: sweep --seeds 3 ($(grep -Eo 'lock|sweep\.json|per_run\.jsonl' "$o.err" | head -1) fails)" "$RC" "$(left "$M/s")"
  done
  ck "tmpfs full: a sweep failed on sweep.json itself" "no case with 0-5 free blocks failed on sweep.json" [ $sweep_named -eq 1 ]
  rm -rf "${M:?}"/*
  umount "$M"
  trap - EXIT
}

if [ "${1:-}" = "__tmpfs" ]; then
  SLUNG=$2 TMP=$3 RES=$4
  tmpfs_part
  exit 0
fi

# ---------------------------------------------------------------------------------------------
if [ $# -lt 2 ]; then
  echo "usage: run.sh SLUNG TMPDIR [WRITE_SHIM THREAD_SHIM CHECK_RUN]"
  exit 2
fi
SLUNG=$1 TMP=$2 WSHIM=${3:-} TSHIM=${4:-} CHECK=${5:-/work/shared/tools/check-run}
START=$(date +%s.%N)
case $SLUNG in /*) ;; *) SLUNG=$(pwd)/$SLUNG ;; esac
rm -rf "$TMP" && mkdir -p "$TMP"
TMP=$(cd "$TMP" && pwd)
RES=$TMP/results
: > "$RES"
cd "$TMP" || exit 1

if [ ! -f "$CHECK" ]; then
  if [ -n "${CI:-}" ]; then
    bad "check-run not found at $CHECK (CI=$CI)"
  else
    echo "check-run not found at $CHECK: its checks are skipped"
    skip "check-run not found at $CHECK"
  fi
  CHECK=""
fi
# The shims: the ones given, or built here.
for s in write_fail thread_fail; do
  v=WSHIM
  [ $s = thread_fail ] && v=TSHIM
  if [ -z "${!v}" ] || [ ! -f "${!v}" ]; then
    cc -D_GNU_SOURCE -O2 -shared -fPIC -o "$TMP/$s.so" "$HERE/$s.c" -ldl || {
      echo "FAIL: cannot build $HERE/$s.c"
      exit 1
    }
    printf -v "$v" %s "$TMP/$s.so"
  fi
done
# Under ASan the shim comes before the ASan runtime in the library list.
ASAN="ASAN_OPTIONS=verify_asan_link_order=0:${ASAN_OPTIONS:-}"
# A background command of a non-interactive shell starts with SIGINT ignored; env
# --default-signal gives it the default disposition back (slung then installs its own).
DEFSIG=(env)
env "--default-signal=INT,TERM" true 2> /dev/null && DEFSIG=(env "--default-signal=INT,TERM")

# ---------------------------------------------------------------------------------------------
echo "== 1a. full disk: a small tmpfs (at ${SECONDS} s)"
NS=""
if [ "$(id -u)" -eq 0 ]; then
  if unshare --mount true 2> /dev/null; then NS="unshare --mount"; else NS="direct"; fi
elif unshare --user --map-root-user --mount true 2> "$TMP/unshare.err"; then
  NS="unshare --user --map-root-user --mount"
fi
if [ -z "$NS" ]; then
  skip "1a tmpfs: not root and no unprivileged user namespace (unshare: $(show "$TMP/unshare.err")): the full-disk checks run with the shim only"
elif [ "$NS" = direct ]; then
  bash "$SELF" __tmpfs "$SLUNG" "$TMP" "$RES"
else
  $NS bash "$SELF" __tmpfs "$SLUNG" "$TMP" "$RES"
fi

# ---------------------------------------------------------------------------------------------
echo "== 1b. full disk: the write-failure shim (at ${SECONDS} s)"
# shim_case WHAT D FILE_RE KIND VAR=VALUE... -- ARGS...: slung ARGS with the shim; then the
# write_failure checks and a table row.
shim_case() {
  local what=$1 d=$2 re=$3 kind=$4
  shift 4
  local envs=()
  while [ "$1" != "--" ]; do
    envs+=("$1")
    shift
  done
  shift
  rm -rf "$d"
  local o=$TMP/shim_cmd flog=$TMP/shim.log
  rm -f "$flog"
  sl "$o" LD_PRELOAD="$WSHIM" "$ASAN" FAIL_LOG="$flog" "${envs[@]}" -- "$@"
  injected "$what" "$flog"
  write_failure "$what" "$d" "$o" "$re" "$kind"
  row "shim: $what" "$RC" "$(left "$d")"
}
W=$TMP/shim
shim_case "run, log.csv fails at its first byte" "$W/log0" 'log\.csv' run \
  FAIL_PATH_SUBSTR=log.csv FAIL_AFTER_BYTES=0 -- run ch3_step --out "$W/log0"
shim_case "run, log.csv fails after 100 kB" "$W/log100k" 'log\.csv' run \
  FAIL_PATH_SUBSTR=log.csv FAIL_AFTER_BYTES=100000 -- run ch3_step --out "$W/log100k"
shim_case "run, log.csv: the flush at close fails" "$W/logflush" 'log\.csv' run \
  FAIL_PATH_SUBSTR=log.csv FAIL_AFTER_BYTES=100000 FAIL_MODE=close -- run ch3_step --out "$W/logflush"
shim_case "run, log.csv: only fclose fails" "$W/logfclose" 'log\.csv' run \
  FAIL_PATH_SUBSTR=log.csv FAIL_AFTER_BYTES=100000 FAIL_MODE=fclose -- run ch3_step --out "$W/logfclose"
shim_case "run, the column store fails after 100 kB" "$W/store" 'column store' run \
  FAIL_PATH_SUBSTR="$W/store" FAIL_ONLY_TMPFILE=1 FAIL_AFTER_BYTES=100000 -- run ch3_step --out "$W/store"
shim_case "run, every file of the folder, after 2 MB" "$W/folder" 'log\.csv|column store' run \
  FAIL_PATH_SUBSTR="$W/folder" FAIL_AFTER_BYTES=2000000 -- run ch3_step --out "$W/folder"
shim_case "run, summary.json fails after 100 bytes (log.csv written)" "$W/summary" 'summary\.json' run \
  FAIL_PATH_SUBSTR=summary.json FAIL_AFTER_BYTES=100 -- run ch3_step --out "$W/summary"
shim_case "run, summary.json: only fclose fails" "$W/summaryfclose" 'summary\.json' run \
  FAIL_PATH_SUBSTR=summary.json FAIL_AFTER_BYTES=0 FAIL_MODE=fclose -- run ch3_step --out "$W/summaryfclose"
shim_case "run, scenario.yaml fails after 100 bytes" "$W/yaml" 'scenario\.yaml' run \
  FAIL_PATH_SUBSTR=scenario.yaml FAIL_AFTER_BYTES=100 -- run ch3_step --out "$W/yaml"
shim_case "run --mcap, run.mcap fails at its first byte" "$W/mcap0" 'run\.mcap' mcap \
  FAIL_PATH_SUBSTR=run.mcap FAIL_AFTER_BYTES=0 -- run ch3_step --mcap --out "$W/mcap0"
shim_case "run --mcap, run.mcap fails after 100 kB" "$W/mcap100k" 'run\.mcap' mcap \
  FAIL_PATH_SUBSTR=run.mcap FAIL_AFTER_BYTES=100000 -- run ch3_step --mcap --out "$W/mcap100k"
SW=(sweep ch8_recovery --seeds 3 --jobs 1)
shim_case "sweep, sweep.json fails at its first byte" "$W/sweep0" 'sweep\.json' sweep \
  FAIL_PATH_SUBSTR=sweep.json FAIL_AFTER_BYTES=0 -- "${SW[@]}" --out "$W/sweep0"
shim_case "sweep, sweep.json fails after 1000 bytes" "$W/sweep1k" 'sweep\.json' sweep \
  FAIL_PATH_SUBSTR=sweep.json FAIL_AFTER_BYTES=1000 -- "${SW[@]}" --out "$W/sweep1k"
shim_case "sweep, sweep.json: only fclose fails" "$W/sweepfclose" 'sweep\.json' sweep \
  FAIL_PATH_SUBSTR=sweep.json FAIL_AFTER_BYTES=0 FAIL_MODE=fclose -- "${SW[@]}" --out "$W/sweepfclose"
shim_case "sweep, the journal per_run.jsonl fails after 400 bytes" "$W/journal" 'per_run\.jsonl' sweep \
  FAIL_PATH_SUBSTR=per_run.jsonl FAIL_AFTER_BYTES=400 -- "${SW[@]}" --out "$W/journal"
# Nothing lost: the runs of a sweep whose sweep.json could not be written are in its journal,
# and --resume (the disk no longer full) finishes it.
o=$TMP/shim_resume
sl "$o" -- sweep --resume "$W/sweep1k"
ck "sweep --resume after sweep.json failed: exit 0" "$(code_says $RC); stderr: $(show "$o.err")" [ "$RC" -eq 0 ]
out=$("$PY" "$CHECKPY" sweep-complete "$W/sweep1k" 3 2>&1)
ck "sweep --resume after sweep.json failed: a whole sweep.json" "$out" [ -z "$out" ]
row "shim: sweep.json failed, then sweep --resume (no shim)" "$RC" "$(left "$W/sweep1k")"

# ---------------------------------------------------------------------------------------------
echo "== 2. SIGINT / SIGTERM during run (at ${SECONDS} s)"
for sig in INT TERM; do
  D=$TMP/sig_run_$sig o=$TMP/sig_run_$sig.cmd
  "${DEFSIG[@]}" "$SLUNG" run ch3_step --set sim.duration=3000 --out "$D" > "$o.out" 2> "$o.err" &
  P=$!
  sleep 1
  alive=1
  kill -0 $P 2> /dev/null || alive=0
  kill -$sig $P 2> /dev/null
  wait $P
  RC=$?
  want=130
  [ $sig = TERM ] && want=143
  what="run ch3_step, SIG$sig after 1 s"
  ck "$what: still running when signalled" "it had ended (exit $RC): the run is too short for this machine" [ $alive -eq 1 ]
  ck "$what: exit $want" "$(code_says $RC); stderr: $(show "$o.err")" [ "$RC" -eq $want ]
  out=$("$PY" "$CHECKPY" interrupted-run "$D" SIG$sig 2>&1)
  ck "$what: summary.json interrupted, log.csv whole rows to that time" "$(echo "$out" | tail -n +2 | tr '\n' '|') [$(echo "$out" | head -1)]" \
    [ -z "$(echo "$out" | grep -v '^rows=')" ]
  t=$(tmps "$D")
  ck "$what: no temporaries left" "left: $t" [ -z "$t" ]
  ck "$what: no lock file left" "left: $(left "$D")" [ ! -e "$D/.slung.lock" ]
  check_run "$what" "$D"
  row "SIG$sig during run" "$RC" "$(left "$D")"
  rm -f "$D/log.csv"  # 100+ MB
done

# ---------------------------------------------------------------------------------------------
# Sweep sizes (ch8_recovery, about 0.1 s a seed in Release, ten times that under the
# sanitizers: the ASan build passes smaller ones).
NS=${SLUNG_FAULT_SEEDS:-60}
NSUB=${SLUNG_FAULT_SUB_SEEDS:-20}
echo "== 3. SIGINT / SIGTERM during sweep, then --resume (at ${SECONDS} s)"
S2=$TMP/sweep_whole
o=$TMP/sweep_whole.cmd
sl "$o" -- sweep ch8_recovery --seeds $NS --jobs 2 --out "$S2"
ck "uninterrupted sweep --seeds $NS: exit 0" "$(code_says $RC); stderr: $(show "$o.err")" [ "$RC" -eq 0 ]
for sig in INT TERM; do
  S=$TMP/sig_sweep_$sig o=$TMP/sig_sweep_$sig.cmd
  "${DEFSIG[@]}" "$SLUNG" sweep ch8_recovery --seeds $NS --jobs 2 --out "$S" > "$o.out" 2> "$o.err" &
  P=$!
  sleep 2
  alive=1
  kill -0 $P 2> /dev/null || alive=0
  kill -$sig $P 2> /dev/null
  wait $P
  RC=$?
  want=130
  [ $sig = TERM ] && want=143
  what="sweep --seeds $NS, SIG$sig after 2 s"
  ck "$what: still running when signalled" "it had ended (exit $RC)" [ $alive -eq 1 ]
  ck "$what: exit $want" "$(code_says $RC); stderr: $(show "$o.err")" [ "$RC" -eq $want ]
  out=$("$PY" "$CHECKPY" sweep-interrupted "$S" $NS SIG$sig 2>&1)
  runs=$(echo "$out" | sed -n 's/^runs=//p')
  ck "$what: sweep.json incomplete (complete false, runs, missing_runs, signal), journal there" \
    "$(echo "$out" | grep -v '^runs=' | tr '\n' '|')" [ -z "$(echo "$out" | grep -v '^runs=')" ]
  t=$(tmps "$S")
  ck "$what: no temporaries left" "left: $t" [ -z "$t" ]
  row "SIG$sig during sweep (${runs:-?} of $NS runs done)" "$RC" "$(left "$S")"
  if [ $sig = INT ]; then
    # merge refuses an incomplete shard; --resume takes no FILE and no --seeds.
    sl "$o.merge" -- merge "$S" --out "$TMP/merged_incomplete"
    ck "merge of an interrupted sweep: exit 2" "$(code_says $RC); stderr: $(show "$o.merge.err")" [ "$RC" -eq 2 ]
    ck "merge of an interrupted sweep: one line" "$(show "$o.merge.err")" [ "$(lines "$o.merge.err")" -eq 1 ]
    ck "merge of an interrupted sweep: no merged sweep.json" "left: $(left "$TMP/merged_incomplete")" \
      [ ! -e "$TMP/merged_incomplete/sweep.json" ]
    row "merge of an interrupted sweep" "$RC" "$(left "$TMP/merged_incomplete")"
    sl "$o.file" -- sweep ch8_recovery --resume "$S"
    ck "sweep FILE --resume DIR: exit 2" "$(code_says $RC); stderr: $(show "$o.file.err")" [ "$RC" -eq 2 ]
    ck "sweep FILE --resume DIR: one line" "$(show "$o.file.err")" [ "$(lines "$o.file.err")" -eq 1 ]
    sl "$o.seeds" -- sweep --resume "$S" --seeds 5
    ck "sweep --resume DIR --seeds 5: exit 2" "$(code_says $RC); stderr: $(show "$o.seeds.err")" [ "$RC" -eq 2 ]
    ck "sweep --resume DIR --seeds 5: one line" "$(show "$o.seeds.err")" [ "$(lines "$o.seeds.err")" -eq 1 ]
    out=$("$PY" "$CHECKPY" sweep-interrupted "$S" $NS SIG$sig 2>&1)
    ck "the refused --resume and merge left the interrupted sweep as it was" "$(echo "$out" | tr '\n' '|')" \
      [ -z "$(echo "$out" | grep -v '^runs=')" -a "$(echo "$out" | sed -n 's/^runs=//p')" = "$runs" ]
  fi
  sl "$o.resume" -- sweep --resume "$S"
  ck "sweep --resume after SIG$sig: exit 0" "$(code_says $RC); stderr: $(show "$o.resume.err")" [ "$RC" -eq 0 ]
  out=$("$PY" "$CHECKPY" sweep-complete "$S" $NS "${runs:-0}" 2>&1)
  ck "sweep --resume after SIG$sig: complete, $NS runs, resumed_runs = $runs, no journal" "$out" [ -z "$out" ]
  out=$("$PY" "$CHECKPY" same-per-run "$S" "$S2" 2>&1)
  ck "sweep --resume after SIG$sig: per_run = the uninterrupted sweep's (but wall_time_s)" "$out" [ -z "$out" ]
  t=$(tmps "$S")
  ck "sweep --resume after SIG$sig: no temporaries left" "left: $t" [ -z "$t" ]
  row "sweep --resume after SIG$sig" "$RC" "$(left "$S")"
done
sl "$TMP/resume_complete" -- sweep --resume "$TMP/sig_sweep_INT"
ck "sweep --resume of a complete sweep: exit 2" "$(code_says $RC); stderr: $(show "$TMP/resume_complete.err")" [ "$RC" -eq 2 ]
ck "sweep --resume of a complete sweep: one line" "$(show "$TMP/resume_complete.err")" [ "$(lines "$TMP/resume_complete.err")" -eq 1 ]
out=$("$PY" "$CHECKPY" sweep-complete "$TMP/sig_sweep_INT" $NS 2>&1)
ck "sweep --resume of a complete sweep: sweep.json untouched" "$out" [ -z "$out" ]
row "sweep --resume of a complete sweep" "$RC" "$(left "$TMP/sig_sweep_INT")"

# Nothing is run twice: a sweep cut after its first 3 of 6 runs (its journal made from a whole
# --keep-runs sweep, so that it does not depend on timing); --resume must leave the 3 runs'
# folders alone (each seed_000K/summary.json gets a marker line that a run written again would
# not have) and run the other 3.
K=$TMP/resume_once
sl "$K.whole" -- sweep ch8_recovery --seeds 6 --jobs 2 --keep-runs --out "$K"
"$PY" - "$K" "$(realpath "$(dirname "$SLUNG")")" << 'PYEOF'
import json, os, shutil, sys
d, bindir = sys.argv[1], sys.argv[2]
j = json.load(open(os.path.join(d, "sweep.json")))
# The scenario as a fresh sweep records it: the bundled file next to the binary.
scen = os.path.join(bindir, "share", "slung", "scenarios", "ch8_recovery.yaml")
head = {"sweep": {"file": scen, "overrides": [], "seeds_total": 6, "first_seed": 1,
                  "shard": {"index": 1, "count": 1}, "keep_runs": True}}
with open(os.path.join(d, "per_run.jsonl"), "w") as f:
    f.write(json.dumps(head) + "\n")
    for r in j["per_run"][:3]:
        f.write(json.dumps(r) + "\n")
# Runs 4-6 never happened.
for s in (4, 5, 6):
    shutil.rmtree(os.path.join(d, "seed_%04d" % s))
os.remove(os.path.join(d, "sweep.json"))
PYEOF
for k in 1 2 3; do echo "marker" >> "$K/seed_000$k/summary.json"; done
sl "$K.resume" -- sweep --resume "$K"
marked=$(grep -l '^marker$' "$K"/seed_000{1,2,3}/summary.json 2> /dev/null | wc -l)
ck "sweep --resume runs nothing twice: exit 0" "$(code_says $RC); $(show "$K.resume.err")" [ "$RC" -eq 0 ]
ck "sweep --resume runs nothing twice: the 3 done runs' folders untouched" \
  "$marked of 3 still carry the marker" [ "$marked" -eq 3 ]
ck "sweep --resume runs the 3 missing runs" "left: $(left "$K")" \
  test -f "$K/seed_0004/summary.json" -a -f "$K/seed_0005/summary.json" -a -f "$K/seed_0006/summary.json"
got=$("$PY" -c "import json,sys; j=json.load(open(sys.argv[1])); print(j['runs'], j.get('resumed_runs'), j['complete'])" "$K/sweep.json")
ck "sweep --resume: 6 runs, 3 resumed, complete" "got $got" [ "$got" = "6 3 True" ]
row "sweep --resume of a sweep cut after 3 of 6 (--keep-runs)" "$RC" "$(left "$K")"

# ---------------------------------------------------------------------------------------------
echo "== 4. two slungs on one folder; kill -9 (at ${SECONDS} s)"
X=$TMP/shared_run o=$TMP/shared_run
"$SLUNG" run ch3_step --set sim.duration=1500 --set log.rate_hz=20 --out "$X" > "$o.1.out" 2> "$o.1.err" &
P=$!
sleep 0.3
alive=1
kill -0 $P 2> /dev/null || alive=0
sl "$o.2" -- run ch3_step --out "$X"
RC2=$RC
wait $P
RC=$?
ck "two runs on one folder: the first still running at the second" "it had ended" [ $alive -eq 1 ]
ck "two runs on one folder: the second exits 2" "$(code_says $RC2); stderr: $(show "$o.2.err")" [ "$RC2" -eq 2 ]
ck "two runs on one folder: the second says who holds it" \
  "expected 'slung: $X: in use by another slung (pid $P)', got: $(show "$o.2.err")" \
  [ "$(cat "$o.2.err")" = "slung: $X: in use by another slung (pid $P)" ]
ck "two runs on one folder: the first exits 0" "$(code_says $RC); stderr: $(show "$o.1.err")" [ "$RC" -eq 0 ]
out=$("$PY" "$CHECKPY" whole-rows "$X" 2>&1)
ck "two runs on one folder: the first's log.csv whole, status ok" "$(echo "$out" | grep -v '^rows=' | tr '\n' '|')" \
  [ -z "$(echo "$out" | grep -v '^rows=')" ]
ck "two runs on one folder: the first's log.csv is 1500 s long" "$out" grep -q 'last_t=1500' <<< "$out"
t=$(tmps "$X")
ck "two runs on one folder: no temporaries left" "left: $t" [ -z "$t" ]
check_run "two runs on one folder: the first's folder" "$X"
row "second run on a folder in use" "$RC2" "$(left "$X") (the first's, exit $RC)"
sl "$o.3" -- run ch3_step --out "$X"
ck "a third run on the folder, after the first: exit 0" "$(code_says $RC); stderr: $(show "$o.3.err")" [ "$RC" -eq 0 ]
check_run "a third run on the folder" "$X"
row "third run on the folder, after the first ended" "$RC" "$(left "$X")"

Y=$TMP/shared_sweep o=$TMP/shared_sweep
"$SLUNG" sweep ch8_recovery --seeds $NSUB --jobs 1 --out "$Y" > "$o.1.out" 2> "$o.1.err" &
P=$!
sleep 0.3
alive=1
kill -0 $P 2> /dev/null || alive=0
sl "$o.2" -- sweep ch8_recovery --seeds $NSUB --jobs 1 --out "$Y"
RC2=$RC
sl "$o.r" -- run ch3_step --out "$Y"
RCR=$RC
wait $P
RC=$?
ck "two sweeps on one folder: the first still running at the second" "it had ended" [ $alive -eq 1 ]
ck "two sweeps on one folder: the second exits 2" "$(code_says $RC2); stderr: $(show "$o.2.err")" [ "$RC2" -eq 2 ]
ck "two sweeps on one folder: the second says who holds it" \
  "expected 'slung: $Y: in use by another slung (pid $P)', got: $(show "$o.2.err")" \
  [ "$(cat "$o.2.err")" = "slung: $Y: in use by another slung (pid $P)" ]
ck "a run on a sweep's folder in use: exit 2 naming the pid" "$(code_says $RCR); stderr: $(show "$o.r.err")" \
  [ "$RCR" -eq 2 -a "$(cat "$o.r.err")" = "slung: $Y: in use by another slung (pid $P)" ]
ck "two sweeps on one folder: the first exits 0" "$(code_says $RC); stderr: $(show "$o.1.err")" [ "$RC" -eq 0 ]
out=$("$PY" "$CHECKPY" sweep-complete "$Y" $NSUB 2>&1)
ck "two sweeps on one folder: the first's sweep.json whole ($NSUB runs)" "$out" [ -z "$out" ]
if [ -f "$S2/sweep.json" ]; then
  out=$("$PY" "$CHECKPY" same-per-run "$Y" "$S2" $NSUB 2>&1)
  ck "two sweeps on one folder: the first's per_run = seeds 1-$NSUB of the $NS-seed sweep" "$out" [ -z "$out" ]
fi
row "second sweep on a folder in use" "$RC2" "$(left "$Y") (the first's, exit $RC)"
sl "$o.3" -- sweep ch8_recovery --seeds 2 --jobs 1 --out "$Y"
ck "a third sweep on the folder, after the first: exit 0" "$(code_says $RC); stderr: $(show "$o.3.err")" [ "$RC" -eq 0 ]
out=$("$PY" "$CHECKPY" sweep-complete "$Y" 2 2>&1)
ck "a third sweep on the folder: its own sweep.json (2 runs)" "$out" [ -z "$out" ]
row "third sweep on the folder, after the first ended" "$RC" "$(left "$Y")"

K=$TMP/killed o=$TMP/killed
"$SLUNG" run ch3_step --set sim.duration=3000 --out "$K" > "$o.1.out" 2> "$o.1.err" &
P=$!
sleep 0.7
stale=$(cd "$K" 2> /dev/null && ls log.csv.tmp.$P.* 2> /dev/null | head -1)
kill -9 $P 2> /dev/null
wait $P 2> /dev/null
RC=$?
ck "kill -9 of a run: it was killed" "$(code_says $RC)" [ "$RC" -eq 137 ]
ck "kill -9 of a run: its streaming log.csv.tmp.$P.N is there" "left: $(left "$K")" [ -n "$stale" ]
: > "$K/log.csv.tmp"
: > "$K/summary.json.tmp.12345.0"
row "kill -9 during run (then log.csv.tmp, summary.json.tmp.12345.0 planted)" "$RC" "$(left "$K")"
sl "$o.2" -- run ch3_step --out "$K"
ck "the next run on a killed run's folder: exit 0" "$(code_says $RC); stderr: $(show "$o.2.err")" [ "$RC" -eq 0 ]
t=$(tmps "$K")
ck "the next run on a killed run's folder: the stale temporaries are gone" "left: $t" [ -z "$t" ]
extra=$(find "$K" -mindepth 1 -maxdepth 1 ! -name log.csv ! -name summary.json ! -name scenario.yaml -printf '%f ')
ck "the next run on a killed run's folder: only log.csv, summary.json, scenario.yaml" "also: $extra" [ -z "$extra" ]
check_run "the next run on a killed run's folder" "$K"
row "next run on the killed run's folder" "$RC" "$(left "$K")"

# ---------------------------------------------------------------------------------------------
echo "== 5. thread-creation failure (at ${SECONDS} s)"
T=$TMP/threads o=$TMP/threads flog=$TMP/thread.log
for allowed in 1 0; do
  rm -rf "$T" "$flog"
  what="sweep --seeds $NSUB --jobs 4, $allowed thread(s) allowed"
  sl "$o" LD_PRELOAD="$TSHIM" "$ASAN" FAIL_THREADS_AFTER=$allowed FAIL_LOG="$flog" -- \
    sweep ch8_recovery --seeds $NSUB --jobs 4 --out "$T"
  injected "$what" "$flog"
  ck "$what: exit 1" "$(code_says $RC); stderr: $(show "$o.err")" [ "$RC" -eq 1 ]
  ck "$what: one line on stderr" "$(errlines "$o.err") lines: $(show "$o.err")" [ "$(errlines "$o.err")" -eq 1 ]
  ck "$what: stderr says a worker thread could not be started" "$(show "$o.err")" \
    grep -Eiq "(cannot|could not|can't|failed to|unable to) (start|create).*thread|thread.*(could not|cannot) be (started|created)" "$o.err"
  ck "$what: no 'wrote' on stdout" "$(show "$o.out")" bash -c "! grep -q wrote '$o.out'"
  t=$(tmps "$T")
  ck "$what: no temporaries left" "left: $t" [ -z "$t" ]
  out=$("$PY" "$CHECKPY" sweep-incomplete "$T" $NSUB 2>&1)
  runs=$(echo "$out" | sed -n 's/^runs=//p')
  ck "$what: sweep.json with complete false" "$(echo "$out" | grep -v '^runs=' | tr '\n' '|')" [ -z "$(echo "$out" | grep -v '^runs=')" ]
  row "pthread_create fails after $allowed: sweep --jobs 4 (${runs:-?} of $NSUB runs done)" "$RC" "$(left "$T")"
  if [ "$allowed" -eq 1 ]; then
    sl "$o.resume" -- sweep --resume "$T" --jobs 1
    ck "sweep --resume --jobs 1 after the thread failure: exit 0" "$(code_says $RC); stderr: $(show "$o.resume.err")" [ "$RC" -eq 0 ]
    out=$("$PY" "$CHECKPY" sweep-complete "$T" $NSUB "${runs:-0}" 2>&1)
    ck "sweep --resume --jobs 1 after the thread failure: complete, $NSUB runs" "$out" [ -z "$out" ]
    if [ -f "$S2/sweep.json" ]; then
      out=$("$PY" "$CHECKPY" same-per-run "$T" "$S2" $NSUB 2>&1)
      ck "sweep --resume after the thread failure: per_run = seeds 1-$NSUB of the $NS-seed sweep" "$out" [ -z "$out" ]
    fi
    row "sweep --resume --jobs 1 (no shim)" "$RC" "$(left "$T")"
  fi
done
# run --mcap: the MCAP writer runs on a thread. Either it writes inline (exit 0, a whole folder
# with run.mcap) or it is a clean one-line error naming the thread (exit 1, nothing
# complete-looking).
T2=$TMP/threads_mcap o=$TMP/threads_mcap
rm -f "$flog"
sl "$o" LD_PRELOAD="$TSHIM" "$ASAN" FAIL_THREADS_AFTER=0 FAIL_LOG="$flog" -- run ch3_step --mcap --out "$T2"
what="run --mcap, no thread allowed"
echo "$what: $(code_says $RC), stderr: $(show "$o.err")"
t=$(tmps "$T2")
ck "$what: no temporaries left" "left: $t" [ -z "$t" ]
if [ "$RC" -eq 0 ]; then
  ck "$what: exit 0 is a whole folder with run.mcap" "left: $(left "$T2")" \
    bash -c "[ -s '$T2/log.csv' ] && [ -s '$T2/summary.json' ] && [ -s '$T2/run.mcap' ]"
  check_run "$what" "$T2"
else
  ck "$what: a clean error: exit 1" "$(code_says $RC); stderr: $(show "$o.err")" [ "$RC" -eq 1 ]
  ck "$what: a clean error: one line on stderr" "$(lines "$o.err") lines: $(show "$o.err")" [ "$(lines "$o.err")" -eq 1 ]
  ck "$what: a clean error: it says a thread could not be started" \
    "got '$(show "$o.err")', which does not say that a thread could not be started" \
    grep -Eiq "thread" "$o.err"
  ck "$what: a clean error: no log.csv or summary.json" "left: $(left "$T2")" \
    bash -c "[ ! -e '$T2/log.csv' ] && [ ! -e '$T2/summary.json' ]"
fi
row "pthread_create fails always: run --mcap" "$RC" "$(left "$T2")"

# ---------------------------------------------------------------------------------------------
ELAPSED=$(awk -v a="$START" -v b="$(date +%s.%N)" 'BEGIN { printf "%.0f", b - a }')
echo
echo "fault | exit code | what is left on disk"
grep '^ROW ' "$RES" | cut -c5- | awk -F'|' '{ printf "%s | %s | %s\n", $1, $2, $3 }'
echo
grep '^SKIP ' "$RES" | sed 's/^SKIP /skipped: /'
npass=$(grep -c '^PASS ' "$RES")
nfail=$(grep -c '^FAIL ' "$RES")
if [ "$nfail" -gt 0 ]; then
  echo "fault suite: $nfail of $((npass + nfail)) checks FAILED (${ELAPSED} s; outputs kept in $TMP):"
  grep '^FAIL ' "$RES" | sed 's/^FAIL /  FAIL: /'
  exit 1
fi
echo "fault suite: $npass checks passed (${ELAPSED} s)"
cd / && rm -rf "$TMP"
exit 0
