#!/usr/bin/env bash
# Install what hsart needs on a Debian machine, then configure and build.
# Safe to run again: each step is skipped when already done, and says in one
# line what it installs and why (apt's own output goes to build/bootstrap.log).
#   tools/bootstrap.sh main   # the main job (tools/run.sh): compiler, Meson, numpy, OpenCV, matplotlib
#   tools/bootstrap.sh test   # also everything the test command needs (tools/test.sh)
#   HSART_WITH_ARTLIB=1 tools/bootstrap.sh test   # also the artlib reference (about 800 MB)
#   HSART_JOBS=1 tools/bootstrap.sh ...            # build with that many jobs (default: ninja's own choice)
set -euo pipefail
cd "$(dirname "$0")/.."
profile=${1:-test}
case "$profile" in main | test) ;; *) echo "usage: tools/bootstrap.sh [main|test]" >&2; exit 2 ;; esac
mkdir -p build
LOG=build/bootstrap.log

SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO=sudo
apt_updated=0

# logged COMMAND...: run it with its output in the log; on failure show the log's end and stop.
logged() {
  "$@" >>"$LOG" 2>&1 || { tail -30 "$LOG"; exit 1; }
}

# apt_need WHY PACKAGE...: install the packages not yet installed, in one line of output.
apt_need() {
  local why=$1; shift
  local missing=() p
  for p in "$@"; do
    # Captured, not piped into grep -q: under pipefail an early grep exit fails the pipeline.
    # (A multiarch package answers once per architecture.)
    [[ "$(dpkg-query -W -f='${Status}\n' "$p" 2>/dev/null || true)" == *"install ok installed"* ]] || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  echo "bootstrap: apt-get install ${missing[*]} ($why)"
  if [ $apt_updated = 0 ]; then
    logged $SUDO apt-get update -q
    apt_updated=1
  fi
  # env, not a prefix assignment: sudo would drop the variable.
  logged $SUDO env DEBIAN_FRONTEND=noninteractive apt-get install -y -q "${missing[@]}"
}

# pip_need WHY MODULE SPEC...: pip-install the specs into .venv unless MODULE imports.
pip_need() {
  local why=$1 module=$2; shift 2
  .venv/bin/python -I -c "import $module" 2>/dev/null && return 0
  echo "bootstrap: pip install $* ($why)"
  logged .venv/bin/pip install -q --disable-pip-version-check "$@"
}

# --- The main job: build the library, evaluate recordings. -----------------------------
apt_need "the C compiler and Meson, to build libhsart" gcc meson ninja-build pkg-config
apt_need "Python with Debian's numpy, OpenCV 4.6 (PyPI's is 5) and matplotlib, for the evaluation" \
  python3 python3-venv python3-pip python3-numpy python3-opencv python3-matplotlib
if [ ! -x .venv/bin/python ]; then
  echo "bootstrap: python3 -m venv --system-site-packages .venv (the repository's own Python environment)"
  /usr/bin/python3 -m venv --system-site-packages .venv
fi
# The shim of the repository's python/ folder (it loads build/src/libhsart.so) on the venv's path, through
# a path file: no installed copy whose metadata could fall behind. An editable install of older
# checkouts goes first.
pth="$(.venv/bin/python -c 'import sysconfig; print(sysconfig.get_paths()["purelib"])')/hsart-dev.pth"
if [ "$(cat "$pth" 2>/dev/null)" != "$PWD/python" ]; then
  if .venv/bin/python -m pip show -q hsart >/dev/null 2>&1; then
    echo "bootstrap: pip uninstall hsart (an editable install, replaced by a path file)"
    logged .venv/bin/pip uninstall -q -y hsart
  fi
  echo "bootstrap: $pth (puts the hsart shim of python/ on the venv's path)"
  echo "$PWD/python" >"$pth"
fi

# --- The test command: checkers, cross compilers, emulators, test-only Python packages. ---
if [ "$profile" = test ]; then
  apt_need "C++, cmocka and OpenCV's headers, for the unit tests and the hsart CLI" g++ libcmocka-dev libopencv-dev
  apt_need "sanitizers, libFuzzer, valgrind and static analysis" \
    clang libclang-rt-14-dev valgrind cppcheck clang-tidy
  apt_need "Doxygen, for the API reference" doxygen
  apt_need "git, whose file list meson dist packs into the wheel stage's sdist (a copy made without git has none)" git
  apt_need "Cortex-M, RISC-V and big-endian cross compilers and QEMU, for the firmware tests" \
    gcc-arm-none-eabi libnewlib-arm-none-eabi qemu-system-arm qemu-user-static \
    gcc-riscv64-unknown-elf picolibc-riscv64-unknown-elf gcc-powerpc-linux-gnu libc6-dev-powerpc-cross \
    gcc-aarch64-linux-gnu gcc-arm-linux-gnueabihf
  foreign=" $(dpkg --print-foreign-architectures | tr '\n' ' ') "
  for arch in arm64 armhf; do
    if [[ "$foreign" != *" $arch "* ]]; then
      echo "bootstrap: dpkg --add-architecture $arch (cmocka for the suites under qemu-user)"
      $SUDO dpkg --add-architecture "$arch"
      apt_updated=0
    fi
  done
  apt_need "cmocka for arm64 and armhf, for the suites under qemu-user" libcmocka-dev:arm64 libcmocka-dev:armhf
  pip_need "the Python test runner" pytest "pytest>=7"
  pip_need "pytest's runner over both CPUs" xdist "pytest-xdist>=3"
  pip_need "Dask jobs of python -m hsart.eval and their two-worker test" distributed "distributed>=2023.1"
  pip_need "the PEP 517 front end of the wheel stage" build "build>=1"
  if [ "${HSART_WITH_ARTLIB:-0}" = 1 ]; then
    pip_need "the artlib reference Fuzzy ART, for its comparison test" artlib "artlib==0.1.12"
  fi
fi

# --- Build. The unit tests need cmocka: the test profile enables them. -------------------
if [ ! -f build/build.ninja ]; then
  echo "bootstrap: meson setup build"
  logged meson setup build
fi
if [ "$profile" = test ] && ! grep -q '"name": "tests", "value": "enabled"' build/meson-info/intro-buildoptions.json 2>/dev/null; then
  echo "bootstrap: meson configure build -Dtests=enabled -Dopencv=enabled (the unit tests and the CLI)"
  logged meson configure build -Dtests=enabled -Dopencv=enabled
fi
echo "bootstrap: ninja -C build (libhsart$([ "$profile" = test ] && echo ", the tests and the CLI"))"
case "${HSART_JOBS:-1}" in *[!0-9]* | 0) echo "bootstrap: HSART_JOBS must be a positive number, got '$HSART_JOBS'" >&2; exit 2 ;; esac
logged ninja -C build ${HSART_JOBS:+-j "$HSART_JOBS"}
