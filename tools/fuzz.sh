#!/usr/bin/env bash
# Coverage-guided fuzzing of the loaders and the descriptor with libFuzzer
# (clang, with AddressSanitizer and UndefinedBehaviorSanitizer).
#   tools/fuzz.sh [SECONDS_PER_TARGET] [TARGET...]    # default 60 s, all targets
# Starts from the committed corpora (tests/fuzz/corpus/<target>, read only)
# and writes new inputs to build-fuzz/corpus/<target>. A crash stops the run
# with a nonzero status and leaves its input in build-fuzz/artifacts/; copy
# it into tests/fuzz/crashes/<target>/ so that the replay tests keep it.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(persist_load journal_load describe dataset_meta)

CLANG=$(command -v clang-14 || command -v clang || true)
if [ -z "$CLANG" ]; then
  echo "fuzz: clang not found (apt-get install clang libclang-rt-14-dev)" >&2
  exit 1
fi
out=build-fuzz
mkdir -p "$out/artifacts"
flags=(-std=c99 -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -Iinclude)

# fuzz_one TARGET: build the target, fuzz it for $seconds, leave its exit status in $out/TARGET.rc.
fuzz_one() {
  local t=$1 rc=0
  local seeds=("tests/fuzz/corpus/${t%_load}" "tests/fuzz/crashes/$t") extra=()
  [ "$t" = persist_load ] && seeds+=(tests/data)
  [ "$t" = dataset_meta ] && extra=(-Itools/cli tools/cli/dataset_meta.c)  # hsart run's dataset.json reader
  mkdir -p "$out/corpus/$t"
  if "$CLANG" "${flags[@]}" src/*.c "${extra[@]}" "tests/fuzz/fuzz_$t.c" -o "$out/fuzz_$t" >"$out/$t.log" 2>&1; then
    "$out/fuzz_$t" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
      -artifact_prefix="$out/artifacts/$t-" "$out/corpus/$t" "${seeds[@]}" >>"$out/$t.log" 2>&1 || rc=$?
  else
    rc=$?
  fi
  echo "$rc" >"$out/$t.rc"
}

# One target per CPU at a time: each gets a whole CPU for its seconds.
cpus=$(nproc 2>/dev/null || echo 1)
for t in "${targets[@]}"; do
  while [ "$(jobs -rp | wc -l)" -ge "$cpus" ]; do wait -n || true; done
  echo "fuzz: $t for ${seconds}s"
  rm -f "$out/$t.rc"
  fuzz_one "$t" &
done
wait
failed=0
for t in "${targets[@]}"; do
  echo "fuzz: $t"
  grep -E "^(INFO: seed corpus|stat::number_of_executed_units|stat::peak_rss|==[0-9]+==ERROR|SUMMARY)" "$out/$t.log" || true
  rc=$(cat "$out/$t.rc" 2>/dev/null || echo "no status")
  if [ "$rc" != 0 ]; then
    tail -n 30 "$out/$t.log" >&2
    echo "fuzz: $t failed (exit $rc); inputs in $out/artifacts/, log in $out/$t.log" >&2
    failed=1
  fi
done
[ "$failed" = 0 ] || exit 1
echo "fuzz: no crash in ${targets[*]}"
