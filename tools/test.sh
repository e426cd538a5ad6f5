#!/usr/bin/env bash
# README command 2: every test. Installs what it needs first (tools/bootstrap.sh).
# CI=true also installs the optional artlib reference so that its test runs.
set -euo pipefail
cd "$(dirname "$0")/.."
if [ "${CI:-}" = true ]; then export HSART_WITH_ARTLIB=1; fi
tools/bootstrap.sh
echo "== C tests (meson test)"
meson test -C build --print-errorlogs
echo "== Python tests (pytest)"
.venv/bin/python -m pytest tests/python -q -rs "$@"
