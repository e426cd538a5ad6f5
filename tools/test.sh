#!/usr/bin/env bash
# README command 2: every test. Installs what it needs first (tools/bootstrap.sh test).
# CI=true also installs the optional artlib reference so that its test runs.
#
# Stages, in order (HSART_STAGES="unit python" runs only some):
#   unit      meson test: cmocka per module, outside client, fuzz-corpus replay,
#             big-endian and mps2-an385 QEMU runs, firmware footprint proofs
#   python    pytest: numpy reference, artlib, CLI, persistence, regression
#   wheel     the package as pip installs it: the sdist (committed files), the wheel built from it,
#             installed with its extras into a clean venv in a temporary folder, and the Python
#             suite run there from outside the repository with HSART_LIBRARY unset
#   qemu      the whole cmocka suite built for arm64 and armhf, under qemu-user
#   guide     docs/firmware.md's command blocks, run as written: the minimal
#             firmware with Meson and with Make, on QEMU's Cortex-M3 and M4F
#   docs      the API reference of include/hsart/ with Doxygen, warnings as errors
#   sanitize  meson test and pytest with AddressSanitizer + UBSan (gcc)
#   valgrind  meson test under valgrind memcheck, and the Python tests of the
#             shim's C calls (memory, sequence, loop, persistence, bad inputs;
#             not the exhaustive 2^24-colour ones, hours under valgrind)
#   footprint the firmware footprint report (sizes, stacks, symbols per target)
#   lint      cppcheck and clang-tidy on src/
#   fuzz      libFuzzer, HSART_FUZZ_SECONDS (default 60) per target
set -euo pipefail
cd "$(dirname "$0")/.."
if [ "${CI:-}" = true ]; then export HSART_WITH_ARTLIB=1; fi
# took STAGE: note the wall time since $started; the times are printed once every stage has passed.
timings=()
took() { timings+=("$1 $((SECONDS - started)) s"); }
started=$SECONDS
tools/bootstrap.sh test
took bootstrap
stages=${HSART_STAGES:-unit python wheel qemu guide docs sanitize valgrind footprint lint fuzz}
want() { [[ " $stages " == *" $1 "* ]]; }
# pytest shares the tests out over the CPUs (pytest-xdist).
parallel=(-n auto)

if want unit; then
  started=$SECONDS
  echo "== C tests (meson test)"
  meson test -C build --print-errorlogs
  took unit
fi
if want python; then
  started=$SECONDS
  echo "== Python tests (pytest)"
  .venv/bin/python -m pytest tests/python -q -rs "${parallel[@]}" "$@"
  took python
fi
if want wheel; then
  started=$SECONDS
  echo "== the package as pip installs it: sdist, wheel, clean venv, pytest outside the repository"
  wheel_dir=$(mktemp -d "${TMPDIR:-/tmp}/hsart-wheel.XXXXXX")
  trap 'rm -rf "$wheel_dir"' EXIT
  if ! .venv/bin/python -m build --outdir "$wheel_dir/dist" . >"$wheel_dir/build.log" 2>&1; then
    cat "$wheel_dir/build.log"; exit 1
  fi
  wheel=$(ls "$wheel_dir"/dist/hsart-*.whl)
  echo "built $(basename "$wheel") from $(basename "$(ls "$wheel_dir"/dist/hsart-*.tar.gz)")"
  # Debian's numpy and OpenCV (as in .venv), nothing of the repository: hsart comes from the wheel alone.
  /usr/bin/python3 -m venv --system-site-packages "$wheel_dir/venv"
  "$wheel_dir/venv/bin/pip" install -q --disable-pip-version-check "$wheel[dask,test]" "pytest-xdist>=3"
  repo=$PWD
  (cd "$wheel_dir" && env -u HSART_LIBRARY -u PYTHONPATH "$wheel_dir/venv/bin/python" -c \
    'import hsart; print("hsart", hsart.__version__, "from", hsart.__file__, "library", hsart.library_path())')
  (cd "$wheel_dir" && env -u HSART_LIBRARY -u PYTHONPATH "$wheel_dir/venv/bin/python" -m pytest \
    "$repo/tests/python" -q -rs -p no:cacheprovider "${parallel[@]}" "$@")
  rm -rf "$wheel_dir"; trap - EXIT
  took wheel
fi
if want qemu; then
  started=$SECONDS
  for arch in arm64:aarch64-linux-gnu armhf:arm-linux-gnueabihf; do
    name=${arch%%:*}; triplet=${arch#*:}
    echo "== C tests for $name under qemu-user (meson test)"
    [ -f "build-$name/build.ninja" ] ||
      meson setup "build-$name" --cross-file "tools/cross/$triplet.txt" -Dpython=disabled -Dopencv=disabled >/dev/null
    ninja -C "build-$name" ${HSART_JOBS:+-j "$HSART_JOBS"} >/dev/null
    # Every 7th colour (and row of 4096 colours) of test_hs_quantize's 2^24-colour sweeps, 2.4 million a
    # bin-count pair: the target's integer arithmetic, checked on all colours on the host, at a seventh
    # of the emulator's time.
    HSART_TEST_COLOUR_STRIDE=7 meson test -C "build-$name" --print-errorlogs
  done
  took qemu
fi
if want guide; then
  started=$SECONDS
  echo "== the firmware guide, run as written (tools/check_guide.py docs/firmware.md)"
  .venv/bin/python tools/check_guide.py docs/firmware.md
  took guide
fi
if want docs; then
  started=$SECONDS
  echo "== the API reference (Doxygen, warnings are errors: tools/docs.sh)"
  tools/docs.sh
  took docs
fi
if want sanitize; then
  started=$SECONDS
  echo "== C tests with AddressSanitizer and UndefinedBehaviorSanitizer (meson test)"
  [ -f build-asan/build.ninja ] ||
    meson setup build-asan -Db_sanitize=address,undefined -Db_lundef=false -Doptimization=1 \
      -Dc_args=-fno-sanitize-recover=all -Dcpp_args=-fno-sanitize-recover=all >/dev/null
  ninja -C build-asan ${HSART_JOBS:+-j "$HSART_JOBS"} >/dev/null
  meson test -C build-asan --print-errorlogs --no-suite cross
  echo "== Python tests against the sanitized library (pytest)"
  LD_PRELOAD="$(gcc -print-file-name=libasan.so) $(gcc -print-file-name=libubsan.so)" \
    ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
    HSART_LIBRARY="$PWD/build-asan/src/libhsart.so" HSART_CLI="$PWD/build-asan/tools/cli/hsart" \
    .venv/bin/python -m pytest tests/python -q -rs -p no:cacheprovider "${parallel[@]}" "$@"
  took sanitize
fi
if want valgrind; then
  started=$SECONDS
  echo "== C tests under valgrind (meson test)"
  # Memory checking, not arithmetic: the 2^24-colour sweeps of test_hs_quantize take every 251st colour
  # (and row of 4096 colours) here; the other stages run them whole.
  HSART_TEST_COLOUR_STRIDE=251 meson test -C build --print-errorlogs --no-suite cross --no-suite generated \
    --no-suite static --wrapper "valgrind --error-exitcode=99 --leak-check=full --errors-for-leak-kinds=definite,indirect --quiet"
  echo "== Python tests of the shim under valgrind (pytest)"
  # Both CPUs: pytest-xdist's workers are children of the traced interpreter.
  PYTHONMALLOC=malloc valgrind --trace-children=yes --error-exitcode=99 --leak-check=no --quiet \
    --suppressions=tools/lint/valgrind-python.supp .venv/bin/python -m pytest -q -p no:cacheprovider \
    "${parallel[@]}" tests/python/test_bad_inputs.py tests/python/test_persist.py tests/python/test_sequence.py \
    tests/python/test_loop.py tests/python/test_memory.py tests/python/test_map.py -k "not artlib"
  took valgrind
fi
if want footprint; then
  started=$SECONDS
  echo "== firmware footprint (tools/footprint.py, -Os)"
  .venv/bin/python tools/footprint.py --check --builddir build/footprint
  took footprint
fi
if want lint; then
  started=$SECONDS
  echo "== static analysis (cppcheck, clang-tidy)"
  tools/lint/lint.sh
  took lint
fi
if want fuzz; then
  started=$SECONDS
  echo "== fuzzing (libFuzzer, ${HSART_FUZZ_SECONDS:-60} s per target)"
  tools/fuzz.sh "${HSART_FUZZ_SECONDS:-60}"
  took fuzz
fi
echo "== all stages passed: $stages"
echo "== wall time per stage: $(IFS=,; echo "${timings[*]}" | sed 's/,/, /g')"
