#!/usr/bin/env python3
"""tests/weight_bits.c built against the full library and against one built with HSART_WEIGHT_BITS=BITS: the
one-format build must print the full build's digest for BITS and refuse the other format (exit 1 otherwise).

    same_digests.py FULL_PROGRAM ONE_FORMAT_PROGRAM BITS
"""
import subprocess
import sys


def lines(program):
    """{bits: digest or "refused"} from a program's output; its exit status must be 0."""
    done = subprocess.run([program], capture_output=True, text=True)
    if done.returncode != 0:
        raise SystemExit(f"{program} exited {done.returncode}: {done.stderr.strip()}")
    return dict(line.split() for line in done.stdout.splitlines())


def main(full, one_format, bits):
    other = "8" if bits == "16" else "16"
    want, got = lines(full), lines(one_format)
    if "refused" in want.values() or set(want) != {"16", "8"}:
        print(f"the full library must run both formats: {want}")
        return 1
    if got.get(bits) != want[bits]:
        print(f"{bits}-bit digest {got.get(bits)} against the full library's {want[bits]}")
        return 1
    if got.get(other) != "refused":
        print(f"{other}-bit weights not refused: {got.get(other)}")
        return 1
    print(f"{bits}-bit digest {want[bits]} as the full library's; {other}-bit refused")
    return 0


if __name__ == "__main__":
    sys.exit(main(*sys.argv[1:]))
