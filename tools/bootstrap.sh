#!/usr/bin/env bash
# Install what hsart needs on a Debian machine, then configure and build.
# Safe to run again: each step is skipped when already done.
#   tools/bootstrap.sh            # system packages, .venv, build/
#   HSART_WITH_ARTLIB=1 tools/bootstrap.sh   # also the artlib reference (about 800 MB)
set -euo pipefail
cd "$(dirname "$0")/.."

DEB_PACKAGES=(meson ninja-build pkg-config gcc g++ libcmocka-dev libopencv-dev
              python3 python3-venv python3-pip python3-numpy python3-opencv python3-matplotlib
              # checkers: sanitizers, libFuzzer, valgrind, static analysis
              clang libclang-rt-14-dev valgrind cppcheck clang-tidy
              # firmware targets and emulators (tools/cross, tests/cross_probe.py)
              gcc-arm-none-eabi libnewlib-arm-none-eabi qemu-system-arm qemu-user-static
              gcc-riscv64-unknown-elf picolibc-riscv64-unknown-elf
              gcc-powerpc-linux-gnu libc6-dev-powerpc-cross
              gcc-aarch64-linux-gnu gcc-arm-linux-gnueabihf
              # cmocka for the suites under qemu-user (Debian multiarch)
              libcmocka-dev:arm64 libcmocka-dev:armhf)
missing=()
for p in "${DEB_PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "bootstrap: installing ${missing[*]}"
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO=sudo
  for arch in arm64 armhf; do
    dpkg --print-foreign-architectures | grep -qx "$arch" || $SUDO dpkg --add-architecture "$arch"
  done
  $SUDO apt-get update -q
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q "${missing[@]}"
fi

# Debian's python3 with its numpy and OpenCV 4.6 (PyPI's wheels are OpenCV 5).
if [ ! -x .venv/bin/python ]; then
  /usr/bin/python3 -m venv --system-site-packages .venv
fi
# pytest, and the shim installed editable: importing it needs the library built below.
# Installed again when hsart.__version__ moved (the editable install's metadata is a copy).
want_version=$(sed -n 's/^__version__ = "\(.*\)"$/\1/p' python/hsart/__init__.py)
have_version=$(.venv/bin/pip show hsart 2>/dev/null | sed -n 's/^Version: //p' || true)
if ! .venv/bin/python -c "import pytest" 2>/dev/null || [ "$have_version" != "$want_version" ]; then
  .venv/bin/pip install -q --disable-pip-version-check "pytest>=7" -e python
fi
# distributed: Dask jobs for python -m hsart.eval --workers/--scheduler, and the test of a two-worker cluster.
if ! .venv/bin/python -c "import distributed" 2>/dev/null; then
  .venv/bin/pip install -q --disable-pip-version-check "distributed>=2023.1"
fi
# build: the PEP 517 front end the wheel stage of tools/test.sh uses (the sdist, then the wheel from it).
if ! .venv/bin/python -I -c "import build" 2>/dev/null; then  # -I: not the build/ folder
  .venv/bin/pip install -q --disable-pip-version-check "build>=1"
fi
if [ "${HSART_WITH_ARTLIB:-0}" = 1 ] && ! .venv/bin/python -c "import artlib" 2>/dev/null; then
  .venv/bin/pip install -q --disable-pip-version-check "artlib==0.1.12"
fi

if [ ! -f build/build.ninja ]; then
  meson setup build
fi
ninja -C build
