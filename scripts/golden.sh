#!/usr/bin/env bash
# Regenerates the golden files of tests/test_golden.cpp from fresh runs of every bundled scenario:
#   bash scripts/golden.sh [--metrics-only] [SLUNG_BINARY]      (default build/slung)
# tests/golden/metrics.json (scripts/golden_metrics.py, which first prints every headline number
# that moves) and tests/golden/log_columns.tsv (scripts/golden_logs.py). Run it only when an
# issue asks for a change in behaviour, and put the printed changes in the closing note.
set -euo pipefail
cd "$(dirname "$0")/.."
logs=1
if [ "${1:-}" = "--metrics-only" ]; then logs=0; shift; fi
SLUNG=${1:-build/slung}
PY=/usr/bin/python3
[ -x "$PY" ] || PY=python3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
dirs=()
for f in scenarios/*.yaml; do
  name=$(basename "$f" .yaml)
  "$SLUNG" run "$f" --out "$tmp/$name" > /dev/null
  dirs+=("$tmp/$name")
done
"$PY" scripts/golden_metrics.py tests/golden/metrics.json "${dirs[@]}"
if [ $logs -eq 1 ]; then "$PY" scripts/golden_logs.py tests/golden/log_columns.tsv "${dirs[@]}"; fi
