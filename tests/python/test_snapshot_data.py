"""The committed version-2 snapshot (tests/data/tracker_v2.bin, tools/gen/gen_tracker_v2.py) loads in this
version and the tracker then decides as the one that saved it did."""
import json
import pathlib

import numpy as np

import hsart

DATA = pathlib.Path(__file__).resolve().parent.parent / "data"


def test_committed_v2_snapshot_resumes():
    blob = (DATA / "tracker_v2.bin").read_bytes()
    want = json.loads((DATA / "tracker_v2.json").read_text())
    # Saved by a version without the trajectory test: its decisions are the ones with the test off.
    tracker = hsart.Tracker(want["dim"], **{"min_trajectory_match": 0.0, "min_follow_score": 0.0, **want["config"]})
    tracker.load(blob)
    assert tracker.frame == want["saved_at_frame"]
    assert tracker.cells == want["cells"]
    for descriptor, expected in zip(want["descriptors_after"], want["decisions_after"]):
        d = tracker.process_descriptor(np.array(descriptor, dtype=np.uint16))
        got = {"frame": d.frame, "cell": d.cell, "loop": d.loop, "matched_frame": d.matched_frame,
               "best_frame": d.best_frame, "score_q8": round(d.score * 256), "candidate_frame": d.candidate_frame}
        assert got == expected
    assert sum(e["loop"] for e in want["decisions_after"]) > 0  # the proof checks loops, not only their absence

