#!/usr/bin/env python3
"""The result tables of README.md and docs/results.md, from an evaluation's summary.json.

    .venv/bin/python tools/results_table.py SUMMARY --sweep DIR... [--kept-out DIR...] [--format readme|per-recording]

SUMMARY is the summary.json that `python -m hsart.eval DIR... --out OUT` wrote (tools/results.sh: out/results);
--sweep names the recordings of the leave-one-out sweep that chose the defaults, --kept-out the ones evaluated
at the defaults but kept out of it (tools/results.sh: the aliasing route and the copies of hsart.retime), in the
order their rows are printed. Each row is labelled from the recording's dataset.json: a shared recording by its
name, a route of hsart.synth and a copy of hsart.retime by what their options changed.

readme (README.md, "Results at the defaults"): R@100P, AP and the operating point (loops, false, recall) of
hsart (the method `temporal`) on every recording, and for each recording that is neither a route nor a copy
those of the matcher alone (`temporal_ungated`) and of SeqSLAM too. per-recording (docs/results.md, "Per
recording at the defaults"): a row a recording that is not a copy, hsart's operating point beside the matcher's.
"-" stands for a recall or a curve of a recording with no positive query.
"""
import argparse
import json
import pathlib
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "python"))
from hsart.dataset import DatasetError, read_meta  # noqa: E402

PEERS = [("temporal_ungated", "the matcher alone (no tests, no following)"), ("seqslam", "SeqSLAM, same frames")]


def synth_changes(meta):
    """What a route's hsart.synth options changed, in words (none for the default route)."""
    words = {"revisit_speed": "revisit at {:g}x speed", "lighting_change": "light x {:g} on revisit",
             "colour_cast": "warm colour cast {:g} on revisit", "partial_revisit": "{:g} of the circuit revisited",
             "aliasing": "aliasing", "no_revisit": "no revisit", "blocks": "{} blocks"}
    return [text.format(meta[key]) for key, text in words.items() if meta.get(key)]


def retime_changes(meta):
    """What a copy's hsart.retime options changed, in words."""
    changed = [(meta.get("revisit_speed", 1) != 1, f"revisit at {meta.get('revisit_speed', 1):g}x"),
               (meta.get("revisit_gain", 1) != 1, f"light x {meta.get('revisit_gain', 1):g} on revisit"),
               (meta.get("stop_first"), f"a stop of {meta.get('stop_first')} frames in the first pass"),
               (meta.get("stop_revisit"), f"a stop of {meta.get('stop_revisit')} frames in the revisit"),
               (meta.get("noise"), f"sensor noise {meta.get('noise', 0):g}")]
    return [text for on, text in changed if on]


def kind(meta):
    """'route' (hsart.synth), 'copy' (hsart.retime) or 'recording'."""
    if "retimed_from" in meta:
        return "copy"
    return "route" if str(meta.get("source", "")).startswith("hsart.synth") else "recording"


def label(meta, frames, kept_out):
    """The row's recording column."""
    out = "; not in the sweep" if kept_out else ""
    if kind(meta) == "copy":
        return f"{meta['retimed_from']}, {', '.join(retime_changes(meta))} ({frames:,}{out})"
    if kind(meta) == "route":
        changes = synth_changes(meta)
        what = f"synthetic, {', '.join(changes)}" if changes else "synthetic route"
        return f"{what} (seed {meta.get('seed')}, {frames:,} frames{out})"
    return f"{meta['name']} ({frames:,} frames{out})"


def operating(method, positives):
    """loops, false, recall; recall '-' without positives."""
    op = method["operating_point"]
    return op["loops"], op["false_loops"], f"{op['recall']:.3f}" if positives else "-"


def curve(method, positives):
    """R@100P, AP; '-' without positives."""
    if not positives:
        return "-", "-"
    return f"{method['recall_at_100_precision']:.3f}", f"{method['average_precision']:.3f}"


def readme_rows(entries):
    rows = [["recording", "method", "R@100P", "AP", "loops", "false", "recall"]]
    for meta, result, kept_out in entries:
        positives, methods = result["positive_queries"], result["methods"]
        rows.append([label(meta, result["frames"], kept_out), "**hsart**", *curve(methods["temporal"], positives),
                     *operating(methods["temporal"], positives)])
        if kind(meta) == "recording":
            rows += [["", name, *curve(methods[key], positives), *operating(methods[key], positives)]
                     for key, name in PEERS if key in methods]
    return rows


def per_recording_rows(entries):
    rows = [["recording", "hsart: loops, false, recall", f"{PEERS[0][1]}", "R@100P, AP (hsart)"]]
    for meta, result, kept_out in entries:
        if kind(meta) == "copy":
            continue  # docs/results.md gives the copies sections of their own
        positives, methods = result["positive_queries"], result["methods"]
        hsart_curve = curve(methods["temporal"], positives)
        rows.append([label(meta, result["frames"], kept_out),
                     ", ".join(map(str, operating(methods["temporal"], positives))),
                     ", ".join(map(str, operating(methods[PEERS[0][0]], positives))),
                     "-" if not positives else ", ".join(hsart_curve)])
    return rows


def markdown(rows):
    head, *body = rows
    return "\n".join(["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
                     + ["| " + " | ".join(map(str, r)) + " |" for r in body])


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("summary", type=pathlib.Path, help="summary.json of python -m hsart.eval")
    ap.add_argument("--sweep", type=pathlib.Path, nargs="+", required=True, metavar="DIR",
                    help="the recordings of the sweep, in the order of their rows")
    ap.add_argument("--kept-out", type=pathlib.Path, nargs="*", default=[], metavar="DIR",
                    help="recordings evaluated at the defaults, kept out of the sweep")
    ap.add_argument("--format", choices=("readme", "per-recording"), default="readme")
    args = ap.parse_args(argv)
    try:
        summary = json.loads(args.summary.read_text())
    except (OSError, ValueError) as exc:
        ap.error(f"{args.summary}: {exc}")
    entries = []
    for folder, kept_out in [(f, False) for f in args.sweep] + [(f, True) for f in args.kept_out]:
        try:
            meta = {"name": folder.name, **read_meta(folder)}
        except DatasetError as exc:
            ap.error(str(exc))
        if meta["name"] not in summary:
            ap.error(f"{folder}: {meta['name']} is not in {args.summary}")
        entries.append((meta, summary[meta["name"]], kept_out))
    print(markdown(readme_rows(entries) if args.format == "readme" else per_recording_rows(entries)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
