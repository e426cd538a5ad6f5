#!/usr/bin/env python3
"""Instructions per frame on Cortex-M0+, M3 and M4F, counted under QEMU.

    python3 examples/firmware/bench.py [--out DIR] [--timeout S] [TARGET...]

Builds examples/firmware/bench_main.c with the core (src/*.c) at -Os for each
target and for this machine, runs each target build under qemu-system-arm
with `-icount shift=0` (the virtual clock advances 1 ns per instruction;
bench_main.c reads it through SysTick), requires its stdout (the digest of
every result) to equal the host build's, and prints the counts as the
markdown tables of docs/performance.md: per stage, the frame (describe +
present over 256 cells + sequence matching with a full history of 4,096
frames), the per-unit constants the headers quote, and frames per second at
48 and 120 MHz if every instruction took one cycle (an upper bound: loads,
taken branches and, on the M0+, more take two).

QEMU 7.2 has no Cortex-M0 or M0+ board with enough RAM (mps2-an385 refuses
-cpu cortex-m0; the micro:bit's nRF51 has 16 KiB), so the Cortex-M0+ build
(ARMv6-M, Thumb-1) runs on mps2-an385's Cortex-M3, which executes ARMv6-M
code unchanged: its count is the M0+ code's instruction count. Exit 77 when
arm-none-eabi-gcc or qemu-system-arm is missing.
"""
import argparse
import pathlib
import re
import shutil
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parents[2]
TARGETS = {  # name: (compiler flags, QEMU board and CPU)
    "cortex-m0plus": ("-mcpu=cortex-m0plus -mthumb -mfloat-abi=soft", "-M mps2-an385 -cpu cortex-m3"),
    "cortex-m3": ("-mcpu=cortex-m3 -mthumb -mfloat-abi=soft", "-M mps2-an385 -cpu cortex-m3"),
    "cortex-m4f": ("-mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard", "-M mps2-an386 -cpu cortex-m4"),
}
LABELS = {"cortex-m0plus": "Cortex-M0+ (Thumb-1 code on QEMU's M3)", "cortex-m3": "Cortex-M3",
          "cortex-m4f": "Cortex-M4F"}
CFLAGS = ["-std=c99", "-Os", "-Wall", "-Wextra", "-Werror"]
STAGES = ["describe 160x120", "present 256 cells", "seq 4085 candidates"]
TARGET_FRAME = {"cortex-m0plus": 3_000_000, "cortex-m4f": 1_500_000}  # issue 18's targets
QEMU = "qemu-system-arm -nographic -semihosting-config enable=on,target=native -icount shift=0"


def sources():
    return [str(p) for p in sorted((ROOT / "src").glob("*.c"))] + [str(ROOT / "examples" / "firmware" / "bench_main.c")]


def build_host(out):
    exe = out / "bench-host"
    subprocess.run(["cc", *CFLAGS, f"-I{ROOT / 'include'}", *sources(), "-o", str(exe)], check=True)
    return exe


def build_target(name, out):
    flags, _ = TARGETS[name]
    exe = out / f"bench-{name}.elf"
    subprocess.run(["arm-none-eabi-gcc", *CFLAGS, *flags.split(), "--specs=nano.specs", "--specs=rdimon.specs",
                    "-Wl,--section-start=.vectors=0x0", f"-I{ROOT / 'include'}", *sources(),
                    str(ROOT / "examples" / "minimal" / "startup.c"), "-o", str(exe)], check=True)
    return exe


def run_target(name, exe, timeout):
    _, board = TARGETS[name]
    p = subprocess.run(["timeout", str(timeout), *QEMU.split(), *board.split(), "-kernel", str(exe)],
                       capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"{name}: exit {p.returncode} under QEMU (124: timeout, a fault hangs)\n{p.stdout}{p.stderr}")
    counts = {m.group(1): int(m.group(2)) for m in re.finditer(r"count (.+?): (\d+) instructions", p.stderr)}
    return p.stdout, counts


def per_unit(c):
    """The constants of the headers' cost formulas, from two measurements each."""
    pixels = (320 * 120 - 160 * 60)  # counted pixels (the rows above the horizon) of QVGA minus QQVGA
    describe_pixel = (c["describe 320x240"] - c["describe 160x120"]) / pixels
    table_pixel = (c["describe 320x240, RGB565 table"] - c["describe 160x120, RGB565 table"]) / pixels
    present_cell = (c["present 256 cells"] - c["present 128 cells"]) / 128
    seq_candidate = (c["seq 4085 candidates"] - c["seq 1024 candidates"]) / (4085 - 1024)
    return {
        "describe: per counted pixel": describe_pixel,
        "describe: fixed": c["describe 160x120"] - describe_pixel * 160 * 60,
        "describe with the RGB565 table: per counted pixel": table_pixel,
        "describe with the RGB565 table: fixed": c["describe 160x120, RGB565 table"] - table_pixel * 160 * 60,
        "present: per cell (dim 128)": present_cell,
        "present: fixed": c["present 256 cells"] - present_cell * 256,
        "sequence: per candidate (length 12, 5 slopes)": seq_candidate,
        "sequence: fixed (256 cells)": c["seq 4085 candidates"] - seq_candidate * 4085,
        "single-frame candidate (hsart_loop_update)": c["loop"],
    }


# The frames of the table: (label, stages summed). The targets apply to each.
FRAMES = [("**frame** (the three)", STAGES),
          ("frame with the RGB565 table", ["describe 160x120, RGB565 table", "present 256 cells",
                                           "seq 4085 candidates"]),
          ("frame with the RGB565 table and 8-bit weights", ["describe 160x120, RGB565 table",
                                                             "present 256 cells, 8-bit weights",
                                                             "seq 4085 candidates"])]


def table(results):
    names = list(results)
    out = ["| stage | " + " | ".join(LABELS[n] for n in names) + " |", "|---|" + "---:|" * len(names)]
    rows = [("describe, 160 x 120 RGB565 (hsart_describe)", "describe 160x120"),
            ("describe, the same with the RGB565 table (table565)", "describe 160x120, RGB565 table"),
            ("present, 256 cells (hsart_art_present_scores)", "present 256 cells"),
            ("present, 256 cells of 8-bit weights", "present 256 cells, 8-bit weights"),
            ("sequence matcher, 4,085 candidates (hsart_seq_update)", "seq 4085 candidates")]
    for label, key in rows:
        out.append(f"| {label} | " + " | ".join(f"{results[n][key]:,}" for n in names) + " |")
    for label, stages in FRAMES:
        frame = {n: sum(results[n][s] for s in stages) for n in names}
        out.append(f"| {label} | " + " | ".join(f"{frame[n]:,}" for n in names) + " |")
        out.append("| target for it | " + " | ".join(
            f"{TARGET_FRAME[n]:,} ({'met' if frame[n] <= TARGET_FRAME[n] else 'over'})" if n in TARGET_FRAME else "-"
            for n in names) + " |")
        out.append("| frames/s at 48 / 120 MHz, 1 instruction a cycle | " +
                   " | ".join(f"{48e6 / frame[n]:.1f} / {120e6 / frame[n]:.1f}" for n in names) + " |")
    out += ["", "| per-unit constant (instructions) | " + " | ".join(LABELS[n] for n in names) + " |",
            "|---|" + "---:|" * len(names)]
    units = {n: per_unit(results[n]) for n in names}
    for key in units[names[0]]:
        out.append(f"| {key} | " + " | ".join(f"{units[n][key]:,.1f}" for n in names) + " |")
    out += ["", "| other counts (instructions) | " + " | ".join(LABELS[n] for n in names) + " |",
            "|---|" + "---:|" * len(names)]
    for key in results[names[0]]:
        if key not in STAGES:
            out.append(f"| {key} | " + " | ".join(f"{results[n][key]:,}" for n in names) + " |")
    return "\n".join(out)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("targets", nargs="*", help=f"some of {', '.join(TARGETS)} (default: all)")
    ap.add_argument("--out", type=pathlib.Path, default=ROOT / "build" / "bench-firmware")
    ap.add_argument("--timeout", type=int, default=600)
    a = ap.parse_args()
    targets = a.targets or list(TARGETS)
    if any(t not in TARGETS for t in targets):
        ap.error(f"known targets: {', '.join(TARGETS)}")
    for tool in ("arm-none-eabi-gcc", "qemu-system-arm", "cc"):
        if shutil.which(tool) is None:
            print(f"SKIP: {tool} not installed (tools/bootstrap.sh installs it)")
            return 77
    a.out.mkdir(parents=True, exist_ok=True)
    host = subprocess.run([str(build_host(a.out))], capture_output=True, text=True, check=True).stdout
    results = {}
    for name in targets:
        stdout, counts = run_target(name, build_target(name, a.out), a.timeout)
        if stdout != host:
            sys.exit(f"{name}: the results differ from the host build's:\n{stdout}---\n{host}")
        results[name] = counts
        print(f"{name}: {host.strip().splitlines()[-1]} as on the host; {len(counts)} counts", file=sys.stderr)
    print(table(results))
    return 0


if __name__ == "__main__":
    sys.exit(main())
