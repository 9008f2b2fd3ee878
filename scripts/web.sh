#!/usr/bin/env bash
# Sets up the report viewer's tools: Debian's nodejs and npm (the CMake build needs them to
# bundle web/ into build/share/slung/report-template.html, which `slung report` fills with run
# data), chromium (the browser test's headless browser), then web/node_modules (three.js, uPlot,
# esbuild, playwright-core, from the npm lock file). A quick no-op when everything is up to
# date. The bundle itself is made by the build (web/build.mjs --out ..., cmake/build_viewer.cmake);
# `node web/build.mjs` alone writes web/dist/report-template.html.
set -euo pipefail
cd "$(dirname "$0")/../web"

missing=()
command -v node > /dev/null 2>&1 || missing+=(nodejs)
command -v npm > /dev/null 2>&1 || missing+=(npm)
[ -x /usr/bin/chromium ] || missing+=(chromium fonts-liberation)
if [ ${#missing[@]} -gt 0 ]; then
  echo "web: installing ${missing[*]}"
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# npm records what it installed in node_modules/.package-lock.json.
npm_flags=(--no-audit --no-fund --loglevel=error)
if [ ! -f package-lock.json ]; then
  echo "web: npm install (creates package-lock.json)"
  npm install "${npm_flags[@]}"
elif [ ! -f node_modules/.package-lock.json ] ||
  [ package-lock.json -nt node_modules/.package-lock.json ]; then
  echo "web: npm ci"
  npm ci "${npm_flags[@]}"
fi
echo "web: node, npm, chromium and web/node_modules are present"
