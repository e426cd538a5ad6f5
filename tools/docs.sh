#!/usr/bin/env bash
# The API reference of include/hsart/ with Doxygen (docs/Doxyfile): build/docs/api/index.html.
# Fails on the first warning: an undocumented function, parameter, return value or field.
set -euo pipefail
cd "$(dirname "$0")/.."
command -v doxygen >/dev/null || { echo "docs: doxygen is not installed (apt-get install doxygen)"; exit 1; }
mkdir -p build/docs
doxygen docs/Doxyfile
echo "docs: build/docs/api/index.html, no warning"
