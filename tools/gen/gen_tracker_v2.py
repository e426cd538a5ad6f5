#!/usr/bin/env python3
"""Write the committed version-2 tracker snapshot that every later build must still load.

    python tools/gen/gen_tracker_v2.py            # writes tests/data/tracker_v2.bin and .json
    python tools/gen/gen_tracker_v2.py --check    # the library still writes those bytes

Like tests/data/memory_v1.bin, the snapshot is history, not a golden vector
to refresh: the script refuses to overwrite it unless --force is given. It is
a tracker of 16-element descriptors (capacity 40, sequences of 6 frames,
history 48, so that the ring has wrapped) saved after 60 frames of a route
that passes 20 places three times with noise. The .json beside it records
the configuration, the 30 descriptors that follow and the decisions an
uninterrupted tracker makes on them: a tracker that loads the snapshot must
make the same ones (tests/python/test_snapshot_data.py).
"""
import pathlib
import sys

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "python"))
import hsart  # noqa: E402
import committed  # noqa: E402  (tools/gen, beside this file)

OUT = ROOT / "tests" / "data" / "tracker_v2"
CONFIG = {"capacity": 40, "vigilance": 0.93, "exclusion_frames": 5, "history": 48, "length": 6,
          "min_candidates": 6, "min_score": 1.5, "consistency": 2}
SAVED_AT, FRAMES = 60, 90


def descriptors():
    # A small LCG rather than numpy's generators, so that the stream is the same on any numpy.
    state = 20261216
    def rand():
        nonlocal state
        state = (state * 1103515245 + 12345) % 2**31
        return state >> 8
    places = [[rand() % 65536 for _ in range(16)] for _ in range(20)]
    return [np.array([min(65535, max(0, v + rand() % 1201 - 600)) for v in places[t % 20]], dtype=np.uint16)
            for t in range(FRAMES)]


def decision_fields(d):
    return {"frame": d.frame, "cell": d.cell, "loop": d.loop, "matched_frame": d.matched_frame,
            "best_frame": d.best_frame, "score_q8": round(d.score * 256), "candidate_frame": d.candidate_frame}


def main():
    args = committed.arguments(__doc__.splitlines()[0], "snapshot")
    stream = descriptors()
    # as the version that wrote it decided: no trajectory test, no following
    tracker = hsart.Tracker(16, min_trajectory_match=0.0, min_follow_score=0.0, **CONFIG)
    for d in stream[:SAVED_AT]:
        tracker.process_descriptor(d)
    blob = tracker.save()
    cells = tracker.cells
    after = [decision_fields(tracker.process_descriptor(d)) for d in stream[SAVED_AT:]]
    summary = {"format_version": 2, "dim": 16, "config": CONFIG, "saved_at_frame": SAVED_AT,
               "cells": cells, "blob_bytes": len(blob),
               "descriptors_after": [d.tolist() for d in stream[SAVED_AT:]], "decisions_after": after}
    return committed.publish(args, OUT, blob, summary, f"{sum(d['loop'] for d in after)} loops after the save")


if __name__ == "__main__":
    sys.exit(main())
