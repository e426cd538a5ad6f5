#!/usr/bin/env bash
# README command 1, the main job: evaluate loop-closure detection.
#   tools/run.sh                 generate the default synthetic route (out/synthetic), evaluate it
#   tools/run.sh DATASET [opts]  evaluate a dataset folder (docs/contract.md section 8); opts go to python -m hsart.eval
# Results (metrics.json, frames.csv, plots) go to out/<dataset name>/. Installs what it needs first.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/bootstrap.sh main
PY=.venv/bin/python
if [ $# -ge 1 ] && [ "${1#-}" = "$1" ]; then
  dataset=$1; shift
else
  dataset=out/synthetic
  if [ ! -f "$dataset/dataset.json" ]; then
    rm -rf "$dataset" # what an interrupted run left: hsart.synth writes into a new folder only
    echo "generating the default synthetic route into $dataset"
    "$PY" -m hsart.synth --out "$dataset"
  fi
fi
name=$(basename "$dataset")
exec "$PY" -m hsart.eval "$dataset" --out "out/$name" "$@"
