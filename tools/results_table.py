#!/usr/bin/env python3
"""The result tables of README.md and docs/results.md, from an evaluation's summary.json.

    .venv/bin/python tools/results_table.py SUMMARY --sweep DIR... [--kept-out DIR...] [--format readme|per-recording]

SUMMARY is the summary.json that `python -m hsart.eval DIR... --out OUT` wrote (tools/results.sh: out/results);
--sweep names the recordings of the leave-one-out sweep that chose the defaults, --kept-out the ones evaluated
at the defaults but kept out of it (tools/results.sh: the aliasing route and the copies of hsart.retime), in the
order their rows are printed. Each row is labelled with the recording's name (its dataset.json's, else its
folder's), which hsart.synth and hsart.retime make from what their options changed.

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
from hsart.dataset import DatasetError, dataset_name, read_meta  # noqa: E402
from hsart.report import markdown  # noqa: E402

PEERS = [("temporal_ungated", "the matcher alone (no tests, no following)"), ("seqslam", "SeqSLAM, same frames")]


def kind(meta):
    """'route' (hsart.synth), 'copy' (hsart.retime) or 'recording'."""
    if "retimed_from" in meta:
        return "copy"
    return "route" if str(meta.get("source", "")).startswith("hsart.synth") else "recording"


def label(meta, frames, kept_out):
    """The row's recording column: the recording's name (hsart.synth and hsart.retime name a route or a copy
    after what their options changed), its frames, and whether it was kept out of the sweep."""
    return f"{meta['name']} ({frames:,} frames{'; not in the sweep' if kept_out else ''})"


def method_of(result, key, folder):
    """The summary's entry of a method; SystemExit naming what is missing (an evaluation without it)."""
    if key not in result["methods"]:
        sys.exit(f"results_table.py: {folder}: the summary has no method {key} (evaluate without --methods)")
    return result["methods"][key]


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
    for meta, result, kept_out, folder in entries:
        positives, hsart = result["positive_queries"], method_of(result, "temporal", folder)
        rows.append([label(meta, result["frames"], kept_out), "**hsart**", *curve(hsart, positives),
                     *operating(hsart, positives)])
        if kind(meta) == "recording":
            for key, name in PEERS:
                peer = method_of(result, key, folder)
                rows.append(["", name, *curve(peer, positives), *operating(peer, positives)])
    return rows


def per_recording_rows(entries):
    rows = [["recording", "hsart: loops, false, recall", f"{PEERS[0][1]}", "R@100P, AP (hsart)"]]
    for meta, result, kept_out, folder in entries:
        if kind(meta) == "copy":
            continue  # docs/results.md gives the copies sections of their own
        positives, hsart = result["positive_queries"], method_of(result, "temporal", folder)
        rows.append([label(meta, result["frames"], kept_out),
                     ", ".join(map(str, operating(hsart, positives))),
                     ", ".join(map(str, operating(method_of(result, PEERS[0][0], folder), positives))),
                     ", ".join(curve(hsart, positives)) if positives else "-"])
    return rows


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
            meta = read_meta(folder)
            meta["name"] = dataset_name(folder, meta)
        except DatasetError as exc:
            ap.error(str(exc))
        if meta["name"] not in summary:
            ap.error(f"{folder}: {meta['name']} is not in {args.summary}")
        entries.append((meta, summary[meta["name"]], kept_out, folder))
    head, *body = readme_rows(entries) if args.format == "readme" else per_recording_rows(entries)
    print(markdown(head, body), end="")
    return 0


if __name__ == "__main__":
    sys.exit(main())
