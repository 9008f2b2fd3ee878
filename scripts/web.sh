#!/usr/bin/env bash
# Builds the report viewer: web/ (three.js + uPlot, from the npm lock file) bundled into one
# self-contained file, web/dist/report-template.html, which `slung report` fills with run data.
# Installs what is missing first: Debian's nodejs, npm and chromium (the browser test's
# headless browser), then web/node_modules. A quick no-op when everything is up to date.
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

out=dist/report-template.html
newer=""
[ -f "$out" ] && newer="$(find src build.mjs package-lock.json -newer "$out" -print -quit)"
if [ -f "$out" ] && [ -z "$newer" ]; then
  echo "web: $out is up to date"
else
  node build.mjs
fi
