#!/usr/bin/env python3
"""What the recognised frames tell apart (docs/results.md, "The decision"): on each recording, the decided
frames of the temporal method with neither the score nor the trajectory test (min_score 0,
min_trajectory_match 0), split into true loops and the false ones that stand out (score at least the default
min_score), and how many of each have at least N recognised frames, for N of 3, 4 and 6 (the non-zero values
of hsart.eval's RECOGNISED_GRID).

    .venv/bin/python tools/recognised.py [RECORDING ...] [--markdown]

With no recording: every recording in ../shared/datasets (or $HSART_DATASETS) and the synthetic routes of
tools/results.sh under out/ (run it first). Each recording's exclusion_frames is its dataset.json's.
"""
import argparse
import pathlib
import sys

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "python"))
import hsart  # noqa: E402
from hsart.dataset import Dataset, DatasetError  # noqa: E402
from hsart.eval import RECOGNISED_GRID  # noqa: E402
from recordings import default_recordings, print_table  # noqa: E402


def decided_frames(path):
    """(score, recognised, is_true) of every decided frame, with no test but the matcher's own."""
    ds = Dataset(path)
    descriptors = np.stack([hsart.describe(img) for img in ds.frames()])
    tracker = hsart.Tracker(descriptors.shape[1], capacity=len(descriptors), exclusion_frames=ds.exclusion_frames,
                            min_score=0.0, min_trajectory_match=0.0)
    decisions = [tracker.process_descriptor(d) for d in descriptors]
    return ds.name, [(d.score, d.recognised, bool(ds.gt[d.frame, d.best_frame])) for d in decisions if d.best_frame >= 0]


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("recordings", nargs="*", type=pathlib.Path,
                        help="dataset folders (default: the shared recordings and tools/results.sh's routes)")
    parser.add_argument("--markdown", action="store_true", help="print a markdown table")
    args = parser.parse_args(argv)
    stand_out = hsart.loop.sequence_defaults()["min_score"]
    grid = sorted(k for k in RECOGNISED_GRID if k > 0)
    head = ["recording", "true loops"] + [f"with >= {k}" for k in grid] + \
           [f"false at >= {stand_out:g}"] + [f"with >= {k}" for k in grid]
    rows = []
    for path in args.recordings or default_recordings():
        try:
            name, frames = decided_frames(path)
        except DatasetError as exc:
            parser.error(str(exc))
        true = [r for _, r, ok in frames if ok]
        false = [r for s, r, ok in frames if not ok and s >= stand_out]
        rows.append([name, len(true)] + [sum(r >= k for r in true) for k in grid]
                    + [len(false)] + [sum(r >= k for r in false) for k in grid])
    print_table(head, rows, args.markdown)
    return 0


if __name__ == "__main__":
    sys.exit(main())
