#!/usr/bin/env bash
# Static analysis of the core (src/): cppcheck and clang-tidy, both with the
# committed configuration (tools/lint/cppcheck-suppressions.txt, tools/lint/clang-tidy.yaml),
# both failing on any finding. Needs build/compile_commands.json (tools/bootstrap.sh).
set -euo pipefail
cd "$(dirname "$0")/../.."
cpus=$(nproc 2>/dev/null || echo 1)
echo "lint: cppcheck $(cppcheck --version | cut -d' ' -f2)"
cppcheck -j "$cpus" --std=c99 --enable=warning,style,performance,portability --inline-suppr --error-exitcode=1 -q \
  -I include --suppressions-list=tools/lint/cppcheck-suppressions.txt src/
echo "lint: clang-tidy $(clang-tidy --version | grep -o 'version [0-9.]*')"
# Findings are errors (WarningsAsErrors in tools/lint/clang-tidy.yaml); the count of
# suppressed system-header warnings is noise and is filtered out.
rc=0
# One clang-tidy per CPU, a few files each (xargs fails when any of them does).
out=$(printf '%s\n' src/*.c | xargs -P "$cpus" -n 4 clang-tidy --quiet --config-file=tools/lint/clang-tidy.yaml \
  -p build 2>&1) || rc=$?
printf '%s\n' "$out" | grep -v "warnings generated" || true
[ "$rc" -eq 0 ] || { echo "lint: clang-tidy found problems" >&2; exit 1; }
echo "lint: src/ is clean"
