"""The tracker's recognised frames (tracker.h, docs/contract.md 7.3) against a direct computation from the
frames' cells, and the loop rule that uses them: a loop needs the trajectory test or min_recognised of them."""
import dataclasses
import subprocess
import sys

import numpy as np
import pytest

import hsart

NO_FRAME = None


def first_frames(decisions, run_gap):
    """For every frame t, a function cell -> (the cell's first frame, its last learning frame) as the
    single-frame candidate knows them after frame t: the first frame of the run before its latest run, or
    of its only run (runs of the frames that learned, split where the cell is away more than run_gap
    frames); a cell never seen has none."""
    seen = {}  # cell: the first frames of its runs, and its last frame
    for d in decisions:
        if d.learned and d.cell >= 0:
            runs, last = seen.get(d.cell, ([], None))
            if d.is_new:
                runs, last = [], None  # a cell committed now starts afresh
            if last is None or d.frame - last > run_gap:
                runs = runs + [d.frame]
            seen[d.cell] = (runs, d.frame)
        yield {c: (runs[-2] if len(runs) > 1 else runs[0], last) for c, (runs, last) in seen.items()}


def direct_recognised(decisions, length, exclusion, run_gap):
    """Each decided frame's recognised: of its last `length` frames u, those filed under a cell whose first
    frame is at least exclusion frames before u, and not after the cell's last learning frame (a cell the
    candidate layer has not seen does not count, nor does a frame filed without learning)."""
    out = {}
    for d, known in zip(decisions, first_frames(decisions, run_gap)):
        if d.best_frame < 0:
            continue
        window = decisions[max(0, d.frame - length + 1): d.frame + 1]
        out[d.frame] = sum(1 for w in window if w.cell in known and w.frame - known[w.cell][0] >= exclusion
                           and w.frame <= known[w.cell][1])
    return out


def run(descriptors, **options):
    tracker = hsart.Tracker(descriptors.shape[1], capacity=options.pop("capacity", len(descriptors)), **options)
    return [tracker.process_descriptor(d) for d in descriptors]


@pytest.mark.parametrize("name, exclusion", [("rtabmap-samples", 10), ("corridor", 20)])
def test_recognised_frames_on_the_recording(dataset_descriptors_of, name, exclusion):
    descriptors = dataset_descriptors_of(name)
    length = hsart.loop.sequence_defaults()["length"]
    decisions = run(descriptors, exclusion_frames=exclusion)
    want = direct_recognised(decisions, length, exclusion, exclusion)
    got = {d.frame: d.recognised for d in decisions if d.best_frame >= 0}
    assert got == want
    assert 0 < max(got.values()) <= length
    assert all(d.recognised == 0 for d in decisions if d.best_frame < 0)


@pytest.mark.parametrize("name, exclusion", [("rtabmap-samples", 10), ("corridor", 20)])
def test_a_loop_needs_the_trajectory_test_or_recognised_frames(dataset_descriptors_of, name, exclusion):
    descriptors = dataset_descriptors_of(name)
    defaults = hsart.loop.tracker_defaults()
    gate, enough = round(defaults["min_trajectory_match"] * 65535), defaults["min_recognised"]
    ungated = run(descriptors, exclusion_frames=exclusion, min_trajectory_match=0.0, min_follow_score=0.0)
    for k in (0, 1, enough, 12):
        decided = run(descriptors, exclusion_frames=exclusion, min_recognised=k, min_follow_score=0.0)
        want = [u.loop and (round(u.trajectory_match * 65535) >= gate or (k > 0 and u.recognised >= k))
                for u in ungated]
        assert [d.loop for d in decided] == want, k
        assert [d.recognised for d in decided] == [u.recognised for u in ungated]  # the rule decides, nothing else
    if name == "rtabmap-samples":  # the revisit resonates with the first pass's cells: they pass loops
        passed = [u for u in ungated if u.loop and round(u.trajectory_match * 65535) < gate and u.recognised >= enough]
        assert len(passed) >= 5


def test_recognise_only_has_no_recognised_frame():
    """A tracker that recognises only records no run, so no cell of its (loaded) memory counts: a frame of
    the taught route is not a revisit of this tracker's own frames, and every loop needs the trajectory test."""
    rng = np.random.default_rng(3)
    places = rng.integers(0, 65536, (60, 32)).astype(np.uint16)
    teacher = hsart.Tracker(32, capacity=100, vigilance=0.9)
    for p in places:
        teacher.process_descriptor(p)
    robot = hsart.Tracker(32, capacity=100, vigilance=0.9, learn=False)
    robot.load(teacher.memory_blob())
    decisions = [robot.process_descriptor(p) for p in np.concatenate([places, places])]
    decided = [d for d in decisions if d.best_frame >= 0]
    assert decided and all(d.recognised == 0 for d in decided)
    gate = round(hsart.loop.tracker_defaults()["min_trajectory_match"] * 65535)
    assert all(round(d.trajectory_match * 65535) >= gate for d in decisions if d.loop)


@pytest.mark.parametrize("name, exclusion", [("rtabmap-samples", 10), ("corridor", 20)])
def test_a_frame_filed_without_learning_is_not_recognised(dataset_descriptors_of, name, exclusion):
    """A memory that fills halfway files every later frame that would need a new cell under its best cell,
    which it did not resonate with: those frames are no recognised frames, though their cells were seen
    long before (a frame that resonates still learns, and counts; so does one filed before its cell's
    last learning frame, which the candidate layer's runs cannot tell from a learning one)."""
    descriptors = dataset_descriptors_of(name)
    length = hsart.loop.sequence_defaults()["length"]
    whole = run(descriptors, exclusion_frames=exclusion)
    capacity = max(d.cell for d in whole[: len(whole) // 2]) + 1  # the cells of the first half
    decisions = run(descriptors, exclusion_frames=exclusion, capacity=capacity)
    full = [d.frame for d in decisions if not d.learned]
    assert full and full[0] < len(decisions) * 3 // 4
    got = {d.frame: d.recognised for d in decisions if d.best_frame >= 0}
    assert got == direct_recognised(decisions, length, exclusion, exclusion)
    # what counting every filed frame would give: the later frames' cells were seen long before
    every_frame_learned = [dataclasses.replace(d, learned=True) for d in decisions]
    assert any(n > 0 for f, n in direct_recognised(every_frame_learned, length, exclusion, exclusion).items()
               if f >= full[0] + length)


def test_recognised_frames_stay_within_the_history():
    """With a history shorter than the sequence, only the frames the history holds are counted."""
    rng = np.random.default_rng(4)
    places = rng.integers(0, 65536, (20, 16)).astype(np.uint16)
    stream = np.concatenate([places, places, places])
    tracker = hsart.Tracker(16, capacity=64, vigilance=0.9, history=3, length=12, exclusion_frames=0, min_candidates=2)
    decisions = [tracker.process_descriptor(p) for p in stream]
    assert any(d.best_frame >= 0 for d in decisions)
    assert max(d.recognised for d in decisions) <= 3


def test_recognise_only_over_a_snapshot_keeps_its_trajectory_test(dataset_descriptors_of):
    """A recognise-only tracker files every frame without learning, over a snapshot's cells and runs too:
    it counts no recognised frame (it cannot tell which frames resonated), and keeps every frame in the
    trajectory test (only a learning tracker's full memory leaves frames out), so a robot that resumes its
    taught corridor recognising only finds the second run."""
    descriptors = dataset_descriptors_of("corridor")
    teacher = hsart.Tracker(descriptors.shape[1], capacity=len(descriptors), exclusion_frames=20)
    for d in descriptors[:111]:
        teacher.process_descriptor(d)
    robot = hsart.Tracker(descriptors.shape[1], capacity=len(descriptors), exclusion_frames=20, learn=False)
    robot.load(teacher.save())
    decisions = [robot.process_descriptor(d) for d in descriptors[111:]]
    assert not any(d.learned for d in decisions)
    loops = [d for d in decisions if d.loop]
    assert len(loops) >= 30
    assert all(d.recognised == 0 for d in decisions)


def test_a_full_memory_over_loaded_cells_makes_no_false_loop(tmp_path):
    """A learning tracker whose memory is full of a loaded memory's cells (a map's, a blob's) files the frames
    of a new place under their best loaded cell, without learning; those cells have no run, so those frames
    are neither recognised nor in the trajectory test. On a route that never comes back, no loop."""
    subprocess.run([sys.executable, "-m", "hsart.synth", "--out", str(tmp_path), "--frames", "600", "--width", "160",
                    "--height", "120", "--no-revisit", "--seed", "11"], check=True, capture_output=True)
    from hsart.dataset import Dataset
    ds = Dataset(tmp_path)
    descriptors = np.stack([hsart.describe(img) for img in ds.frames()])
    teacher = hsart.Tracker(descriptors.shape[1], capacity=len(descriptors), exclusion_frames=ds.exclusion_frames)
    cells = max(teacher.process_descriptor(d).cell for d in descriptors[:300]) + 1
    robot = hsart.Tracker(descriptors.shape[1], capacity=cells, exclusion_frames=ds.exclusion_frames)
    robot.load(teacher.memory_blob())
    decisions = [robot.process_descriptor(d) for d in descriptors[300:]]
    assert sum(not d.learned for d in decisions) > 100  # full: most frames filed under a loaded cell
    assert not any(d.loop for d in decisions)


@pytest.mark.parametrize("name, exclusion", [("rtabmap-samples", 10), ("corridor", 20)])
@pytest.mark.parametrize("follow_score, follow_match", [(None, None), (0.5, 0.0), (1.5, 0.96), (3.0, 0.9)])
def test_following_against_its_reference(dataset_descriptors_of, name, exclusion, follow_score, follow_match):
    """tracker.h's following, applied here to the decisions of a tracker that does not follow (its memory and
    matcher are the same: following changes decisions only), equals the tracker's own with keep_path off, and
    hsart.eval's simulation of it (decide_following, which the sweep chooses its thresholds with before it
    runs the tracker for keep_path) agrees."""
    from hsart.dataset import Dataset
    from hsart.eval import decide_following
    from data_paths import datasets_root
    descriptors = dataset_descriptors_of(name)
    defaults = hsart.loop.tracker_defaults()
    score_q = round((defaults["min_follow_score"] if follow_score is None else follow_score) * 256)
    match_q = round((defaults["min_follow_match"] if follow_match is None else follow_match) * 65535)
    plain = run(descriptors, exclusion_frames=exclusion, min_follow_score=0.0)
    followed = run(descriptors, exclusion_frames=exclusion, min_follow_score=follow_score,
                   min_follow_match=follow_match, keep_path=False)
    predicted, want = 0, []
    for u in plain:
        on_path = u.best_frame >= 0 and predicted > 0 and abs(u.best_frame - predicted) <= hsart.loop.FOLLOW_TOLERANCE
        follows = (on_path and not u.loop and score_q > 0 and round(u.score * 256) >= score_q
                   and u.follow_match > 0 and round(u.follow_match * 65535) >= match_q)
        loop = u.loop or follows
        want.append((loop, u.best_frame if loop else -1, follows))
        predicted = u.best_frame + 1 if score_q > 0 and (loop or on_path) else 0
    assert [(d.loop, d.matched_frame, d.followed) for d in followed] == want
    assert [d.follow_match for d in followed] == [u.follow_match for u in plain]
    if follow_score is None or follow_score == 0.5:  # the defaults follow loops on both recordings
        assert any(f for _, _, f in want)
    gt = Dataset(datasets_root() / name).gt
    every = [(d.score, d.trajectory_match, bool(gt[d.frame, d.best_frame]), d.recognised, d.frame, d.best_frame,
              d.follow_match) for d in plain if d.best_frame >= 0]
    sequence = hsart.loop.sequence_defaults()
    simulated = decide_following(every, sequence["min_score"], defaults["min_trajectory_match"],
                                 defaults["min_recognised"], score_q / 256, match_q / 65535)
    assert [loop for _, _, loop in simulated] == [d.loop for d in followed if d.best_frame >= 0]


def test_a_tracker_without_following_keeps_no_path(dataset_descriptors_of):
    """min_follow_score 0: the snapshot's follow (header offset 28) stays 0, so every build loads it; with
    following, a snapshot saved on rtabmap-samples' revisit holds the path's prediction."""
    descriptors = dataset_descriptors_of("rtabmap-samples")
    for score, on_path in ((0.0, False), (None, True)):
        tracker = hsart.Tracker(descriptors.shape[1], capacity=len(descriptors), min_follow_score=score)
        decisions = [tracker.process_descriptor(d) for d in descriptors]
        follow = int.from_bytes(tracker.save()[28:32], "little")
        assert (follow != 0) == on_path
        if on_path:
            assert decisions[-1].loop and follow == decisions[-1].best_frame + 1
