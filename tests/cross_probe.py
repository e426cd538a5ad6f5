#!/usr/bin/env python3
"""Run a probe program natively and on another target under qemu-user; outputs must match.

    cross_probe.py --host HOST_EXE --cc CROSS_GCC --qemu QEMU --source-root DIR --out DIR \
        --program tests/persist_probe.c [--expect-byte-order big] -- ARGS...

Compiles the program and the core sources statically with the cross compiler,
runs both builds with ARGS, and compares their standard output line by line.
Exit 77 (skipped) when the cross compiler or qemu is missing.
"""
import argparse
import pathlib
import shutil
import subprocess
import sys


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--host", required=True)
    ap.add_argument("--cc", required=True)
    ap.add_argument("--qemu", required=True)
    ap.add_argument("--source-root", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--program", required=True)
    ap.add_argument("--expect-byte-order")
    ap.add_argument("args", nargs="*")
    a = ap.parse_args()
    for tool in (a.cc, a.qemu):
        if shutil.which(tool) is None:
            print(f"SKIP: {tool} not installed (tools/bootstrap.sh installs it)")
            return 77
    root = pathlib.Path(a.source_root)
    out = pathlib.Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    exe = out / (pathlib.Path(a.program).stem + "-" + pathlib.Path(a.cc).name.replace("-gcc", ""))
    sources = sorted(str(p) for p in (root / "src").glob("*.c"))
    cmd = [a.cc, "-std=c99", "-O2", "-Wall", "-Wextra", "-Werror", "-static", "-I", str(root / "include"),
           *sources, str(root / a.program), "-o", str(exe)]
    subprocess.run(cmd, check=True)
    native = subprocess.run([a.host, *a.args], capture_output=True, text=True, timeout=120)
    cross = subprocess.run([a.qemu, str(exe), *a.args], capture_output=True, text=True, timeout=600)
    print(f"native: exit {native.returncode}, {native.stderr.strip()}")
    print(f"{pathlib.Path(a.cc).name} under {pathlib.Path(a.qemu).name}: exit {cross.returncode}, "
          f"{cross.stderr.strip()}")
    if a.expect_byte_order and f"byte order: {a.expect_byte_order}" not in cross.stderr:
        print(f"FAIL: the target is not {a.expect_byte_order}-endian")
        return 1
    if native.returncode != 0 or cross.returncode != 0:
        print(native.stdout[-2000:], cross.stdout[-2000:], sep="\n---\n")
        return 1
    if native.stdout != cross.stdout:
        for i, (x, y) in enumerate(zip(native.stdout.splitlines(), cross.stdout.splitlines())):
            if x != y:
                print(f"FAIL: line {i + 1} differs:\n  native: {x}\n  cross:  {y}")
                break
        else:
            print("FAIL: outputs differ in length")
        return 1
    print(f"OK: {len(native.stdout.splitlines())} lines identical")
    return 0


if __name__ == "__main__":
    sys.exit(main())
