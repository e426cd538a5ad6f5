#!/usr/bin/env python3
"""What a full memory decides (docs/results.md, "The decision"): the default tracker over each recording
with a memory of a few capacities, the loops it reports and how many are false.

    .venv/bin/python tools/full_memory.py [RECORDING ...] [--capacity 48 256 0] [--history 4096] [--markdown]

Each entry is "loops, false loops, frames filed without learning". Once the memory is full, a frame that
resonates with no cell is filed under its best cell without learning.
Such a frame is neither a recognised frame nor part of the trajectory test (tracker.h). A held frame (the
camera stood still) is not presented at all, and is not counted. A capacity of 0 stands
for the recording's frames, a memory that never fills. With no recording: every recording in
../shared/datasets (or $HSART_DATASETS) and the synthetic routes of tools/results.sh under out/ (run it
first). Each recording's exclusion_frames is its dataset.json's.
"""
import argparse
import pathlib
import sys

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "python"))
import hsart  # noqa: E402
from hsart.dataset import Dataset, DatasetError  # noqa: E402
from recordings import default_recordings, print_table  # noqa: E402


def operating_point(ds, descriptors, capacity, history):
    """(loops, false loops, frames filed without learning) of the default tracker at that capacity."""
    tracker = hsart.Tracker(descriptors.shape[1], capacity=capacity or len(descriptors), history=history,
                            exclusion_frames=ds.exclusion_frames)
    decisions = hsart.take_back([tracker.process_descriptor(d) for d in descriptors])
    loops = [d for d in decisions if d.loop]
    # A held frame (the camera stood still, tracker.h) is not presented at all: it is not one filed without learning.
    return (len(loops), sum(not ds.gt[d.frame, d.matched_frame] for d in loops),
            sum(not d.learned and not d.held for d in decisions))


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("recordings", nargs="*", type=pathlib.Path,
                        help="dataset folders (default: the shared recordings and tools/results.sh's routes)")
    parser.add_argument("--capacity", type=int, nargs="+", default=[48, 256, 0], metavar="CELLS",
                        help="capacities to run at, 0 for the recording's frames (default 48 256 0)")
    parser.add_argument("--history", type=int, default=hsart.loop.tracker_defaults()["history"], metavar="FRAMES",
                        help="frames a loop can reach back (default: the library's, 4096)")
    parser.add_argument("--markdown", action="store_true", help="print a markdown table")
    args = parser.parse_args(argv)
    if any(c < 0 for c in args.capacity):
        parser.error("--capacity: cells must be 0 (the recording's frames) or more")
    if args.history < 1:
        parser.error("--history: frames must be 1 or more")
    head = ["recording", "frames"] + [f"{c or 'all'} cells" for c in args.capacity]
    rows = []
    for path in args.recordings or default_recordings():
        try:
            ds = Dataset(path)
        except DatasetError as exc:
            parser.error(str(exc))
        descriptors = np.stack([hsart.describe(img) for img in ds.frames()])
        rows.append([ds.name, len(ds)] + [", ".join(map(str, operating_point(ds, descriptors, c, args.history)))
                                          for c in args.capacity])
    print_table(head, rows, args.markdown)
    return 0


if __name__ == "__main__":
    sys.exit(main())
