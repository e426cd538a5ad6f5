#!/usr/bin/env python3
"""Recognition with 8-bit weights beside 16-bit ones (docs/contract.md section 4.6), at the defaults, on
each recording: the evaluation (python -m hsart.eval) run twice, --weight-bits 16 and 8, side by side.

    tools/results.sh                      # generates the synthetic routes under out/
    .venv/bin/python tools/weight_bits.py [RECORDING...] [--out out/weights] [--markdown]

With no RECORDING: every recording of the shared datasets folder ($HSART_DATASETS, else ../shared/datasets)
and the synthetic routes tools/results.sh generated (out/synthetic*). Prints, per recording, the cells,
the average precision, the recall at 100% precision and the loops reported at the defaults (false ones in
brackets) of both formats, and whether 8 bits hold the targets of issue 19: AP at least the 16-bit AP
less 0.02, and no false loop 16 bits do not make. Exit 1 when a recording misses them.
"""
import argparse
import contextlib
import io
import json
import pathlib
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "python"))
from hsart import eval as evaluation  # noqa: E402
from recordings import default_recordings  # noqa: E402

AP_SLACK = 0.02


def evaluate(recordings, bits, out):
    """summary.json of hsart.eval over the recordings with --weight-bits bits, its output kept quiet."""
    folder = out / f"bits{bits}"
    args = [str(r) for r in recordings] + ["--out", str(folder), "--weight-bits", str(bits), "--no-plots",
                                           "--quiet", "--methods", "temporal"]
    with contextlib.redirect_stdout(io.StringIO()):
        status = evaluation.main(args)
    if status != 0:
        raise SystemExit(f"python -m hsart.eval {' '.join(args)} exited with {status}")
    summary = json.loads((folder / "summary.json").read_text()) if len(recordings) > 1 else None
    if summary is None:  # one recording: its metrics.json at the top
        m = json.loads((folder / "metrics.json").read_text())
        summary = {m["dataset"]: m}
    return summary


def rows(wide, narrow):
    """One row a recording: (name, frames, values of both formats, whether the targets hold)."""
    out = []
    for name, w in wide.items():
        n = narrow[name]
        ow, on = w["operating_point"], n["operating_point"]
        holds = n["average_precision"] >= w["average_precision"] - AP_SLACK and on["false_loops"] <= ow["false_loops"]
        out.append((name, w["frames"], (w["cells"], n["cells"]), (w["average_precision"], n["average_precision"]),
                    (w["recall_at_100_precision"], n["recall_at_100_precision"]),
                    ((ow["loops"], ow["false_loops"]), (on["loops"], on["false_loops"])), holds))
    return out


def table(results, markdown):
    head = ("recording", "frames", "cells 16 / 8", "AP 16 / 8", "R@100P 16 / 8", "loops (false) 16 / 8", "targets")
    lines = []
    for name, frames, cells, ap, r100, loops, holds in results:
        lines.append((name, f"{frames:,}", f"{cells[0]:,} / {cells[1]:,}", f"{ap[0]:.3f} / {ap[1]:.3f}",
                      f"{r100[0]:.3f} / {r100[1]:.3f}",
                      f"{loops[0][0]} ({loops[0][1]}) / {loops[1][0]} ({loops[1][1]})", "hold" if holds else "MISSED"))
    if markdown:
        print("| " + " | ".join(head) + " |")
        print("|" + "|".join("---" if i == 0 else "---:" for i in range(len(head))) + "|")
        for line in lines:
            print("| " + " | ".join(line) + " |")
        return
    widths = [max(len(h), *(len(line[i]) for line in lines)) for i, h in enumerate(head)]
    for line in [head, *lines]:
        print("  ".join(v.ljust(w) if i == 0 else v.rjust(w) for i, (v, w) in enumerate(zip(line, widths))))


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("recordings", nargs="*", type=pathlib.Path, help="dataset folders (default: see above)")
    parser.add_argument("--out", type=pathlib.Path, default=ROOT / "out" / "weights", help="evaluation output")
    parser.add_argument("--markdown", action="store_true", help="a Markdown table (docs/performance.md)")
    args = parser.parse_args(argv)
    recordings = args.recordings or default_recordings()
    if not recordings:
        parser.error("no recording found: give dataset folders, or run tools/results.sh first")
    results = rows(evaluate(recordings, 16, args.out), evaluate(recordings, 8, args.out))
    table(results, args.markdown)
    return 0 if all(r[-1] for r in results) else 1


if __name__ == "__main__":
    sys.exit(main())
