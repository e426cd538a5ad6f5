#!/usr/bin/env bash
# The README's result tables: every recording in the shared datasets folder, the
# synthetic routes and the shared recordings retimed, evaluated at the defaults,
# then the leave-one-out sweep (the aliasing route and the retimed copies not in it).
#   tools/results.sh [DATASETS_DIR]   (default: $HSART_DATASETS, else ../shared/datasets)
# Writes out/results/ (summary.json, per recording metrics) and out/sweep/sweep.json, and prints the tables of
# README.md and docs/results.md made from them (tools/results_table.py).
set -euo pipefail
cd "$(dirname "$0")/.."
tools/bootstrap.sh main
PY=.venv/bin/python
root=${1:-${HSART_DATASETS:-../shared/datasets}}
recordings=()
for d in "$root"/*/; do
  [ -d "$d/images" ] && recordings+=("${d%/}")
done
# name: options of python -m hsart.synth
routes=("synthetic:" "synthetic-norevisit:--frames 600 --width 160 --height 120 --no-revisit --seed 11"
        "synthetic-speed0.8:--frames 900 --width 160 --height 120 --revisit-speed 0.8 --seed 3"
        "synthetic-light0.6:--frames 900 --width 160 --height 120 --lighting-change 0.6 --seed 5"
        "synthetic-speed1.25:--frames 900 --width 160 --height 120 --revisit-speed 1.25 --seed 21"
        "synthetic-cast0.8:--frames 900 --width 160 --height 120 --colour-cast 0.8 --seed 17"
        "synthetic-partial0.5:--frames 900 --width 160 --height 120 --partial-revisit 0.5 --seed 9"
        "synthetic-norevisit41:--frames 900 --width 160 --height 120 --no-revisit --seed 41")
# Evaluated at the defaults but kept out of the sweep: its look-alikes are copies of one another, pixel for
# pixel but for passing cars, which no appearance cue tells apart (hsart.synth --aliasing).
stress=("synthetic-aliasing:--frames 900 --width 160 --height 120 --aliasing --seed 13")
generate() {
  local name=${1%%:*} opts=${1#*:}
  if [ ! -f "out/$name/dataset.json" ]; then
    rm -rf "out/$name" # what an interrupted run left: hsart.synth writes into a new folder only
    echo "generating out/$name (python -m hsart.synth $opts)"
    # shellcheck disable=SC2086
    "$PY" -m hsart.synth --out "out/$name" $opts
  fi
}
shared=("${recordings[@]}")
for route in "${routes[@]}"; do
  generate "$route"
  recordings+=("out/${route%%:*}")
done
generate "${stress[0]}"
# Also at the defaults and out of the sweep: each shared recording with its revisit at 0.8x and 1.25x the first
# pass's speed, in 0.7x the light, with a stop of 20 frames in the middle of its first pass or of its revisit, with
# sensor noise, and at twice the frame rate (python -m hsart.retime): the same places in fewer frames, dimmer, one
# of them held, noisier, or in twice the frames.
retimed=()
for d in "${shared[@]}"; do
  for opts in "--revisit-speed 0.8:revisit0.8x" "--revisit-speed 1.25:revisit1.25x" "--revisit-gain 0.7:gain0.7" \
              "--stop-first 20:stop20first" "--stop-revisit 20:stop20revisit" \
              "--stop-first 20 --noise 3:stop20first-noise3" "--stop-revisit 20 --noise 3:stop20revisit-noise3" \
              "--noise 3:noise3" "--frame-rate 2:rate2x"; do
    folder="out/retimed/$(basename "$d")-${opts#*:}"
    if [ ! -f "$folder/dataset.json" ]; then
      rm -rf "$folder" # what an interrupted run left: hsart.retime writes into a new folder only
      echo "generating $folder (python -m hsart.retime $d ${opts%%:*})"
      # A recording whose ground truth has no revisit has nothing to retime: hsart.retime says so, and it is left out.
      # shellcheck disable=SC2086
      "$PY" -m hsart.retime "$d" --out "$folder" ${opts%%:*} || continue
    fi
    retimed+=("$folder")
  done
done
"$PY" -m hsart.eval "${recordings[@]}" "out/${stress[0]%%:*}" "${retimed[@]}" --out out/results --no-plots --quiet
for format in readme per-recording; do
  echo
  echo "The table of $([ $format = readme ] && echo 'README.md, "Results at the defaults"' || echo 'docs/results.md, "Per recording at the defaults"') (tools/results_table.py):"
  "$PY" tools/results_table.py out/results/summary.json --format $format --sweep "${recordings[@]}" \
    --kept-out "out/${stress[0]%%:*}" "${retimed[@]}"
done
echo
"$PY" -m hsart.eval "${recordings[@]}" --out out/sweep --sweep --quiet --methods temporal | sed -n '/leave one out/,$p'
