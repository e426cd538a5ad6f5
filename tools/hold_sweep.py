#!/usr/bin/env python3
"""The hold's default, chosen by leaving one recording out (docs/results.md, "Real recordings with a stop or
sensor noise").

    python3 tools/hold_sweep.py RECORDING... [--holds 0 0.1 0.2 0.25 0.3 0.35 0.4] [--out out/hold] [--reuse]

Runs `python -m hsart.eval RECORDING --methods temporal --hold H` for every hold H (all else at the
defaults) into OUT/NAME-H (--reuse: an OUT/NAME-H/metrics.json already there is taken as it is), then
prints two markdown tables:
- per recording and hold: loops reported at the defaults, false ones, recall;
- leave one out: for each family left out (a recording and its copies: a recording whose dataset.json name
  starts with another's name and "-", as hsart.retime names them), the hold chosen on the other families,
  then what it gives on the family left out, beside the default's.

The choice on a set of recordings: among the holds that make, on none of them, more false loops than hold
0, the one with the most true loops over all of them; ties go to the larger hold, which still holds a stop
seen through sensor noise (whose frames are not exact copies).
"""
import argparse
import json
import pathlib
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
PYTHON = ROOT / ".venv" / "bin" / "python"


def evaluate(recording, hold, out, reuse):
    """The temporal method's operating point on recording at this hold."""
    folder = out / f"{recording.name}-{hold:g}"
    if not (reuse and (folder / "metrics.json").exists()):
            subprocess.run([str(PYTHON), "-m", "hsart.eval", str(recording), "--out", str(folder), "--methods",
                        "temporal", "--hold", str(hold), "--quiet"], check=True, cwd=ROOT, stdout=subprocess.DEVNULL)
    return json.loads((folder / "metrics.json").read_text())["methods"]["temporal"]["operating_point"]


def families(names):
    """Each recording's family: the shortest other name it extends with "-", else its own."""
    return {n: min((m for m in names if n.startswith(m + "-")), key=len, default=n) for n in names}


def choose(results, holds, names):
    """The hold chosen on the recordings `names` (the module's rule)."""
    def allowed(h):
        return all(results[n][h]["false_loops"] <= results[n][holds[0]]["false_loops"] for n in names)
    return max((h for h in holds if allowed(h)), key=lambda h: (sum(results[n][h]["true_loops"] for n in names), h))


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("recordings", nargs="+", type=pathlib.Path)
    parser.add_argument("--holds", type=float, nargs="+", default=[0.0, 0.1, 0.2, 0.25, 0.3, 0.35, 0.4],
                        help="hold values, the first the reference for false loops (default 0 0.1 0.2 0.25 0.3 0.35 0.4)")
    parser.add_argument("--out", type=pathlib.Path, default=ROOT / "out" / "hold")
    parser.add_argument("--reuse", action="store_true", help="take the evaluations already in OUT")
    parser.add_argument("--default", type=float, default=0.25, help="the shipped default, for the last table")
    args = parser.parse_args(argv)
    if args.default not in args.holds:
        parser.error(f"--default {args.default} must be among --holds")
    names = {}
    for r in args.recordings:
        meta = json.loads((r / "dataset.json").read_text())
        names[meta.get("name", r.name)] = r
    results = {n: {h: evaluate(r, h, args.out, args.reuse) for h in args.holds} for n, r in names.items()}
    print("| recording | " + " | ".join(f"hold {h:g}: loops, false, recall" for h in args.holds) + " |")
    print("|---|" + "---|" * len(args.holds))
    for n in names:
        cells = [f"{o['loops']}, {o['false_loops']}, {o['recall']:.3f}" for o in (results[n][h] for h in args.holds)]
        print(f"| {n} | " + " | ".join(cells) + " |")
    family = families(list(names))
    print()
    print("| left out | hold chosen on the others | on it: loops, false, recall | at the default "
          f"{args.default:g} |")
    print("|---|---|---|---|")
    for f in sorted(set(family.values())):
        inside = [n for n in names if family[n] == f]
        h = choose(results, args.holds, [n for n in names if family[n] != f])
        def on(hold):
            o = [results[n][hold] for n in inside]
            loops, false = sum(x["loops"] for x in o), sum(x["false_loops"] for x in o)
            return f"{loops}, {false}, {sum(x['recall'] for x in o) / len(o):.3f}"
        print(f"| {f} ({len(inside)}) | {h:g} | {on(h)} | {on(args.default)} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
