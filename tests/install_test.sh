#!/usr/bin/env bash
# install_relocated: `cmake --install` into a temporary prefix, move the prefix, then use it
# from another folder with no SLUNG_* variables: the installed slung runs a bundled scenario by
# name and writes its report; pkg-config's flags and find_package(slung) each build a small
# program (tests/install/consumer.cpp) that runs and reports too. Also: no path to the source
# folder is compiled into the slung binary, and nothing installed names the original prefix.
#
# Then examples/custom_controller, a user's controller outside the tree, is configured and built
# against the moved prefix; it runs ch3_step with controller.type: example_pd (the run folder
# passes check-run --newton when CHECK_RUN is given), flies the controller contract, and bad
# input exits 2.
#
#   install_test.sh BUILD_DIR SOURCE_DIR SLUNG_BIN CXX TMP [EXTRA_CXX_FLAGS [CHECK_RUN]]
set -u
BUILD=$1 SRC=$2 SLUNG=$3 CXX=$4 TMP=$5 EXTRA=${6:-} CHECK_RUN=${7:-}
CMAKE=${CMAKE:-cmake}
fail=0
bad() { echo "FAIL: $*"; fail=1; }
step() { echo "== $*"; }
unset SLUNG_SCENARIOS SLUNG_REPORT_TEMPLATE
rm -rf "$TMP" && mkdir -p "$TMP/elsewhere"

# The source folder as given and with symbolic links resolved. (CMakeLists.txt maps file names
# relative to it with -ffile-prefix-map; GCC's ASan/UBSan instrumentation ignores that map and
# records each source's full path, so a sanitizer build, EXTRA_CXX_FLAGS=-fsanitize=..., is
# not checked: it is never installed for use.)
no_source_path() {
  for s in "$SRC" "$(cd "$SRC" && pwd -P)"; do
    n=$(grep -c -a -F "$s" "$1")
    [ "$n" -eq 0 ] || bad "$1 contains $s ($n times): $(strings "$1" | grep -F "$s" | head -3)"
  done
}
sanitized=0
case "$EXTRA" in *-fsanitize*) sanitized=1 ;; esac
if [ $sanitized -eq 0 ]; then
  step "no source path in $SLUNG"
  no_source_path "$SLUNG"
else
  step "sanitizer build: the source-path check of $SLUNG is skipped"
fi

step "cmake --install $BUILD --prefix $TMP/prefix"
"$CMAKE" --install "$BUILD" --prefix "$TMP/prefix" > "$TMP/install.log" 2>&1 ||
  { cat "$TMP/install.log"; bad "cmake --install failed"; exit 1; }
mv "$TMP/prefix" "$TMP/moved"
P=$TMP/moved

for f in bin/slung include/slung/io/data_dir.hpp include/slung/world/single_lift_sim.hpp \
  lib/libslung_core.a lib/libslung_scenario.a lib/libslung_io.a lib/libslung_report.a \
  lib/cmake/slung/slungConfig.cmake lib/cmake/slung/slungConfigVersion.cmake \
  lib/cmake/slung/slungTargets.cmake lib/pkgconfig/slung.pc share/slung/report-template.html \
  share/slung/scenarios/ch3_step.yaml; do
  [ -f "$P/$f" ] || bad "not installed: $f"
done
n_src=$(ls "$SRC"/scenarios/*.yaml | wc -l)
n_inst=$(ls "$P"/share/slung/scenarios/*.yaml | wc -l)
[ "$n_src" -eq "$n_inst" ] || bad "$n_inst scenarios installed, the source has $n_src"
n_hdr=$(cd "$SRC/include" && find slung -name '*.hpp' | wc -l)
n_ihdr=$(cd "$P/include" && find slung -name '*.hpp' | wc -l)
[ "$n_hdr" -eq "$n_ihdr" ] || bad "$n_ihdr headers installed, the source has $n_hdr"
targets=$(cat "$P"/lib/cmake/slung/slungTargets*.cmake)
grep -q slung_warnings <<< "$targets" && bad "slung_warnings leaks into the exported targets"
grep -q EIGEN_RUNTIME_NO_MALLOC <<< "$targets" || bad "EIGEN_RUNTIME_NO_MALLOC not exported"
for t in core scenario io report; do
  grep -q "add_library(slung::$t STATIC IMPORTED)" <<< "$targets" || bad "no target slung::$t"
done
# Relocatable and independent of the source folder: no installed file names either.
hits=$(grep -rlF -e "$TMP/prefix" "$P")
[ -z "$hits" ] || bad "installed files name the install prefix: $hits"
if [ $sanitized -eq 0 ]; then
  hits=$(grep -rlF -e "$SRC" -e "$(cd "$SRC" && pwd -P)" "$P")
  [ -z "$hits" ] || bad "installed files name the source folder: $hits"
fi

step "installed slung, moved prefix, run from another folder"
cd "$TMP/elsewhere" || exit 1
"$P/bin/slung" run ch3_step --out R > run.log 2>&1 || { cat run.log; bad "slung run ch3_step"; }
for f in log.csv summary.json scenario.yaml; do [ -s "R/$f" ] || bad "slung run wrote no R/$f"; done
"$P/bin/slung" report R --out R/report.html > report.log 2>&1 ||
  { cat report.log; bad "slung report"; }
[ -s R/report.html ] && [ "$(stat -c %s R/report.html)" -gt 100000 ] || bad "no R/report.html"
[ "$("$P/bin/slung" list | grep -c '^ch')" -eq "$n_src" ] || bad "slung list"

step "pkg-config --cflags --libs slung"
export PKG_CONFIG_PATH=$P/lib/pkgconfig
flags=$(pkg-config --cflags --libs slung) || bad "pkg-config --cflags --libs slung failed"
echo "$flags"
grep -q -- "-DEIGEN_RUNTIME_NO_MALLOC" <<< "$flags" || bad "pkg-config: no EIGEN_RUNTIME_NO_MALLOC"
grep -q -- "-lslung_report -lslung_io -lslung_scenario -lslung_core" <<< "$flags" ||  # report reads logs with io
  bad "pkg-config: libraries out of order"
datadir=$(pkg-config --variable=slung_datadir slung)
[ -d "$datadir/scenarios" ] || bad "pkg-config slung_datadir $datadir has no scenarios"
# shellcheck disable=SC2086 # the flags are words
"$CXX" -std=c++20 $EXTRA "$SRC/tests/install/consumer.cpp" -o pc_consumer $flags > pc.log 2>&1 ||
  { cat pc.log; bad "a program with pkg-config's flags does not build"; }
if [ -x pc_consumer ]; then
  ./pc_consumer pc_out "$datadir" > pc_run.log 2>&1 ||
    { cat pc_run.log; bad "pc_consumer failed"; }
  grep -q '^scenario ch3_step$' pc_run.log || bad "pc_consumer: $(cat pc_run.log)"
  [ -s pc_out/log.csv ] && [ -s pc_out/report.html ] || bad "pc_consumer wrote no run or report"
fi
unset PKG_CONFIG_PATH

step "find_package(slung) in a CMake project"
"$CMAKE" -S "$SRC/tests/install" -B cm_build -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$P" -DCMAKE_CXX_COMPILER="$CXX" -DCMAKE_CXX_FLAGS="$EXTRA" \
  -DCMAKE_EXE_LINKER_FLAGS="$EXTRA" > cm.log 2>&1 || { cat cm.log; bad "consumer configure"; }
"$CMAKE" --build cm_build >> cm.log 2>&1 || { cat cm.log; bad "consumer build"; }
if [ -x cm_build/consumer ]; then
  # No data-folder argument: slungConfig.cmake's SLUNG_INSTALLED_DATA_DIR finds the data.
  cm_build/consumer cm_out > cm_run.log 2>&1 || { cat cm_run.log; bad "consumer failed"; }
  grep -q '^scenario ch3_step$' cm_run.log || bad "consumer: $(cat cm_run.log)"
  grep -q "^data $P/share/slung$" cm_run.log || bad "consumer data folder: $(cat cm_run.log)"
  [ -s cm_out/log.csv ] && [ -s cm_out/report.html ] || bad "consumer wrote no run or report"
fi

step "examples/custom_controller against the moved prefix"
"$CMAKE" -S "$SRC/examples/custom_controller" -B ex_build -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$P" -DCMAKE_CXX_COMPILER="$CXX" -DCMAKE_CXX_FLAGS="$EXTRA" \
  -DCMAKE_EXE_LINKER_FLAGS="$EXTRA" > ex.log 2>&1 || { cat ex.log; bad "example configure"; }
"$CMAKE" --build ex_build >> ex.log 2>&1 || { cat ex.log; bad "example build"; }
if [ -x ex_build/custom_controller ]; then
  ex_build/custom_controller ch3_step --out pd > ex_run.log 2>&1 ||
    { cat ex_run.log; bad "custom_controller ch3_step"; }
  grep -q '"status": "ok"' pd/summary.json || bad "example run: status not ok"
  grep -q 'type: example_pd' pd/scenario.yaml || bad "example run: not example_pd"
  if [ -n "$CHECK_RUN" ] && [ -f "$CHECK_RUN" ]; then
    out=$(python3 "$CHECK_RUN" pd --newton) || bad "example run: check-run: $out"
  elif [ -n "${CI:-}" ]; then
    bad "check-run not found at '$CHECK_RUN' (CI=$CI)"
  fi
  ex_build/custom_controller ch3_step --contract > ex_contract.log 2>&1 ||
    { cat ex_contract.log; bad "example_pd fails the controller contract"; }
  msg=$(ex_build/custom_controller ch3_step --set controller.kp=-1 --out bad 2>&1); code=$?
  [ $code -eq 2 ] || bad "example bad input exited $code"
  case "$msg" in *"key 'controller.kp': must be > 0 (got -1)"*) ;;
    *) bad "example bad input message: $msg" ;; esac
  [ ! -e bad ] || bad "example bad input wrote a folder"
fi

# The Python module (when slung was built with it: SLUNG_PYTHON is its interpreter): installed
# where that python3 finds it under the prefix, it finds the moved prefix's data by itself.
if [ -n "${SLUNG_PYTHON:-}" ]; then
  step "Python module from the moved prefix"
  pkg=$(ls -d "$P"/lib/python3*/dist-packages/slung 2>/dev/null | head -1)
  if [ -z "$pkg" ] || ! ls "$pkg"/_slung*.so > /dev/null 2>&1; then
    bad "the Python package slung is not installed under $P/lib/python3*/dist-packages"
  else
    out=$(cd "$TMP/elsewhere" && PYTHONPATH=$(dirname "$pkg") "$SLUNG_PYTHON" -c "
import slung
r = slung.run('ch3_step', seed=1, out='py_run')
print(r.status, slung.data_dir(), len(r.log['t']))
env = slung.envs.make('SlungSingleLift-v0')
env.reset(seed=0)
print('env', env.step(env.action_space.sample())[0].shape)
" 2>&1) || bad "python: $out"
    case "$out" in "ok $P/share/slung 4001"*"env (16,)"*) ;; *) bad "python from the prefix: $out" ;; esac
    cmp -s "$TMP/elsewhere/py_run/log.csv" "$TMP/elsewhere/R/log.csv" ||
      bad "the installed module's ch3_step log.csv differs from the installed CLI's"
  fi
fi

[ $fail -eq 0 ] && echo "install_relocated: ok"
exit $fail
