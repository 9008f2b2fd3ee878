#!/usr/bin/env bash
# Sets up (Debian packages, the report viewer), builds, and runs the default scenario
# (ch3_step_damped) with its HTML report.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/web.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build build -j "$(nproc)" --target slung _slung  # the CLI and the Python module (build/python/slung)
./build/slung run scenarios/ch3_step_damped.yaml --out runs/ch3_step_damped --report
