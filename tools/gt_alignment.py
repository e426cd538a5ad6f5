#!/usr/bin/env python3
"""Where the images themselves put a revisit, against the centre of its ground truth (docs/results.md,
"Localisation"): on each recording, for every query whose ground truth is one window of consecutive
reference frames, the offset in frames from the window's centre of
- the nearest neighbour: the reference frame whose descriptor lies closest (L1) to the query's;
- the best sequence: the reference frame m whose last `length` frames m - i lie closest, summed, to the
  query's last `length` frames t - i (slope 1, no memory, no cell);
- the tracker: its best frame at the defaults (hsart.Tracker, the recording's exclusion_frames).
Each counts the queries whose frame it finds within --window frames of the centre, as their mean offset
and the share within the ground truth's own half-width. An offset that the raw descriptors share with the
tracker is the recording's (where its ground truth was aligned), not the matcher's.

    .venv/bin/python tools/gt_alignment.py [RECORDING ...] [--length 12] [--window 8] [--markdown]

With no recording: every recording in ../shared/datasets (or $HSART_DATASETS) and the synthetic routes of
tools/results.sh under out/ (run it first). Only frames older than the query by more than the recording's
exclusion_frames are compared, as the evaluation does.
"""
import argparse
import pathlib
import sys

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "python"))
import hsart  # noqa: E402
from hsart.dataset import Dataset, DatasetError  # noqa: E402
from hsart.seqslam import difference_matrix  # noqa: E402
from recordings import default_recordings, print_table  # noqa: E402

ESTIMATES = ("nearest neighbour", "best sequence", "tracker")


def windowed_queries(gt):
    """{query: (centre, half-width)} of every query whose ground truth is one run of consecutive frames
    of odd length (its centre a frame)."""
    out = {}
    for q in range(gt.shape[0]):
        refs = np.flatnonzero(gt[q])
        if len(refs) and len(refs) % 2 == 1 and refs[-1] - refs[0] + 1 == len(refs):
            out[q] = (int(refs[len(refs) // 2]), len(refs) // 2)
    return out


def raw_estimates(descriptors, exclusion, length):
    """Per query t: (nearest neighbour, best sequence) among the frames m < t - exclusion (-1: none)."""
    n = len(descriptors)
    # [query, reference]: the mean L1 distance, computed in blocks (exact: integer sums over one divisor)
    dist = difference_matrix(descriptors)
    nearest, sequence = np.full(n, -1), np.full(n, -1)
    for t in range(n):
        top = t - exclusion  # candidates m < top
        if top <= 0:
            continue
        nearest[t] = int(np.argmin(dist[t, :top]))
        if t + 1 >= length and top > length - 1:
            # sums over i < length of dist[t - i, m - i], for m = length - 1 .. top - 1
            sums = sum(dist[t - i, length - 1 - i: top - i] for i in range(length))
            sequence[t] = length - 1 + int(np.argmin(sums))
    return nearest, sequence


def tracker_estimates(descriptors, exclusion):
    """Per query: the tracker's best frame at the defaults (-1: none)."""
    tracker = hsart.Tracker(descriptors.shape[1], capacity=len(descriptors), exclusion_frames=exclusion)
    return np.array([tracker.process_descriptor(x).best_frame for x in descriptors])


def alignment(path, length, window):
    """(name, queries, [(found, mean offset, within the ground truth)] per estimate)."""
    ds = Dataset(path)
    descriptors = np.stack([hsart.describe(img) for img in ds.frames()])
    queries = windowed_queries(ds.gt)
    found = raw_estimates(descriptors, ds.exclusion_frames, length) + (tracker_estimates(descriptors,
                                                                                         ds.exclusion_frames),)
    rows = []
    for estimate in found:
        offsets = [(int(estimate[q]) - c, half) for q, (c, half) in queries.items()
                   if estimate[q] >= 0 and abs(int(estimate[q]) - c) <= window]
        if offsets:
            mean = sum(o for o, _ in offsets) / len(offsets)
            within = sum(abs(o) <= half for o, half in offsets) / len(offsets)
            rows.append((len(offsets), f"{mean:+.2f}", f"{within:.3f}"))
        else:
            rows.append((0, "-", "-"))
    return ds.name, len(queries), rows


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("recordings", nargs="*", type=pathlib.Path,
                        help="dataset folders (default: the shared recordings and tools/results.sh's routes)")
    parser.add_argument("--length", type=int, default=12, help="frames of the best sequence (default 12)")
    parser.add_argument("--window", type=int, default=8,
                        help="frames from the centre within which an estimate counts (default 8)")
    parser.add_argument("--markdown", action="store_true", help="print a markdown table")
    args = parser.parse_args(argv)
    if args.length < 1 or args.window < 0:
        parser.error(f"--length must be at least 1 and --window at least 0, got {args.length} and {args.window}")
    head = ["recording", "windowed queries"] + [f"{e}: queries, mean offset, within" for e in ESTIMATES]
    rows = []
    for path in args.recordings or default_recordings():
        try:
            name, queries, estimates = alignment(path, args.length, args.window)
        except DatasetError as exc:
            parser.error(str(exc))
        rows.append([name, queries] + [", ".join(str(x) for x in e) for e in estimates])
    print_table(head, rows, args.markdown)
    return 0


if __name__ == "__main__":
    sys.exit(main())
