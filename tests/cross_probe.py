#!/usr/bin/env python3
"""Build a program for another target, run it there under QEMU, and compare
its standard output with the same program built for the host.

    cross_probe.py --host HOST_EXE --cc CROSS_GCC --run "QEMU ARGS" --source-root DIR --out DIR \
        --program FILE.c [--extra FILE.c] [--include DIR] [--cflags "..."] [--tag NAME] \
        [--expect-byte-order big] [--expect-stderr REGEX]... -- PROGRAM_ARGS...

The cross build compiles the core sources (src/*.c) with the program, with
-Werror. QEMU runs under `timeout` (a fault on a bare-metal target hangs).
--expect-stderr fails the run when the target's stderr has no match for
REGEX (the benchmark firmware's instruction counts); --tag names the cross
build apart when one program is built for several targets.
Exit 77 (skipped) when the cross compiler or QEMU is not installed.
"""
import argparse
import pathlib
import re
import shlex
import shutil
import subprocess
import sys


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--host", required=True, help="the same program built for this machine")
    ap.add_argument("--cc", required=True)
    ap.add_argument("--run", required=True, help="emulator command line; the program follows it")
    ap.add_argument("--source-root", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--program", required=True)
    ap.add_argument("--extra", action="append", default=[], help="more sources for the target only")
    ap.add_argument("--include", action="append", default=[])
    ap.add_argument("--cflags", default="-static")
    ap.add_argument("--expect-byte-order", help="the program prints 'byte order: X' on stderr")
    ap.add_argument("--expect-stderr", action="append", default=[], help="a regular expression the target's stderr matches")
    ap.add_argument("--tag", default="", help="suffix of the cross build's file name")
    ap.add_argument("--timeout", type=int, default=300)
    ap.add_argument("args", nargs="*")
    a = ap.parse_args()
    run = shlex.split(a.run)
    for tool in (a.cc, run[0]):
        if shutil.which(tool) is None:
            print(f"SKIP: {tool} not installed (tools/bootstrap.sh installs it)")
            return 77
    root = pathlib.Path(a.source_root)
    out = pathlib.Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    exe = out / f"{pathlib.Path(a.program).stem}-{pathlib.Path(a.cc).name.removesuffix('-gcc')}{'-' + a.tag if a.tag else ''}"
    sources = sorted(str(p) for p in (root / "src").glob("*.c"))
    includes = [f"-I{root / 'include'}", *(f"-I{root / d}" for d in a.include)]
    cmd = [a.cc, "-std=c99", "-O2", "-Wall", "-Wextra", "-Werror", *shlex.split(a.cflags), *includes, *sources,
           str(root / a.program), *(str(root / e) for e in a.extra), "-o", str(exe)]
    subprocess.run(cmd, check=True)
    native = subprocess.run([a.host, *a.args], capture_output=True, text=True, timeout=120)
    try:
        cross = subprocess.run(["timeout", str(a.timeout), *run, str(exe), *a.args], capture_output=True, text=True,
                               timeout=a.timeout + 30)
    except subprocess.TimeoutExpired:
        print(f"FAIL: {exe.name} did not finish in {a.timeout} s under {run[0]} (a fault hangs)")
        return 1
    print(f"native: exit {native.returncode} {native.stderr.strip()}")
    print(f"{exe.name} under {run[0]}: exit {cross.returncode} {cross.stderr.strip()}")
    if a.expect_byte_order and f"byte order: {a.expect_byte_order}" not in cross.stderr:
        print(f"FAIL: the target is not {a.expect_byte_order}-endian")
        return 1
    missing = [r for r in a.expect_stderr if re.search(r, cross.stderr) is None]
    if missing:
        print(f"FAIL: nothing on the target's stderr matches {missing}")
        return 1
    if native.returncode != 0 or cross.returncode != 0:
        print(native.stdout[-2000:], cross.stdout[-2000:], sep="\n---\n")
        return 1
    if native.stdout != cross.stdout:
        for i, (x, y) in enumerate(zip(native.stdout.splitlines(), cross.stdout.splitlines())):
            if x != y:
                print(f"FAIL: line {i + 1} differs:\n  native: {x}\n  target: {y}")
                break
        else:
            print("FAIL: outputs differ in length")
        return 1
    print(native.stdout.strip().splitlines()[-1])
    print(f"OK: {len(native.stdout.splitlines())} lines identical")
    return 0


if __name__ == "__main__":
    sys.exit(main())
