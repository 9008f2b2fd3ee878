#!/usr/bin/env bash
# Mutation check of the test suite (scripts/mutation.py; the mutants are scripts/mutants.txt):
#   bash scripts/mutation.sh [--quick] [--only ID,...] [--without-golden] [--scratch DIR]
# Run it before resolving an issue that touches src/ and put the last line in the note.
set -euo pipefail
cd "$(dirname "$0")/.."
PY=/usr/bin/python3
[ -x "$PY" ] || PY=python3
exec "$PY" scripts/mutation.py "$@"
