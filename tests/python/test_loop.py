"""The Python loop detector and pipeline over the C layer."""
import numpy as np
import pytest

import hsart


def test_pipeline_reports_a_revisit_on_every_frame():
    """The chain filter: every frame of a revisit after the first k - 1 reports its loop."""
    rng = np.random.default_rng(2)
    places = rng.integers(0, 256, (12, 8, 8, 3), dtype=np.uint8)  # 12 distinct little worlds
    route = list(range(12)) + list(range(12))                    # driven twice
    pipe = hsart.Pipeline((8, 8), capacity=64, vigilance=0.999, exclusion_frames=5, consistency=3, tolerance=0,
                          filter="chain", roi=(0, 0, 8, 8))
    decisions = [pipe.process(places[p]) for p in route]
    assert [d.is_new for d in decisions[:12]] == [True] * 12
    assert [d.candidate_frame for d in decisions[12:]] == list(range(12))
    assert [d.loop for d in decisions[12:]] == [False, False] + [True] * 10
    assert [d.matched_frame for d in decisions[14:]] == list(range(2, 12))
    assert all(0 < d.score <= 1 for d in decisions[14:])


def test_sequence_filter_reports_the_revisit():
    """The sequence filter (the default) on the same route: every revisit frame matches its twin."""
    rng = np.random.default_rng(2)
    places = rng.integers(0, 256, (12, 8, 8, 3), dtype=np.uint8)
    route = list(range(12)) + list(range(12))
    # A route this short has few candidates: decide from 2, and ask for 3 deviations.
    pipe = hsart.Pipeline((8, 8), capacity=64, vigilance=0.999, exclusion_frames=5, length=3, min_candidates=2,
                          min_score=3.0, roi=(0, 0, 8, 8))
    decisions = [pipe.process(places[p]) for p in route]
    assert not any(d.loop for d in decisions[:12])
    assert [d.matched_frame for d in decisions[12:]] == list(range(12))
    assert [d.best_frame for d in decisions[12:]] == list(range(12))


def test_detector_refuses_what_is_not_a_result():
    with pytest.raises(TypeError, match="art_result"):
        hsart.LoopDetector(4).update(object())


def test_unknown_filter():
    with pytest.raises(ValueError, match="filter"):
        hsart.Tracker(8, filter="kalman")


@pytest.mark.parametrize("kwargs,exc,word", [
    (dict(consistency=0), ValueError, "consistency"),
    (dict(consistency=33), ValueError, "consistency"),
    (dict(tolerance=-1), ValueError, "tolerance"),
    (dict(max_gap=0), ValueError, "max_gap"),
    (dict(min_match=2.0), ValueError, "min_match"),
    (dict(exclusion_frames=1.5), TypeError, "exclusion_frames"),
])
def test_bad_detector_parameters(kwargs, exc, word):
    with pytest.raises(exc, match=word):
        hsart.LoopDetector(16, **kwargs)


def test_defaults_are_c_s():
    """Tracker, Pipeline and hsart.eval start from hsart_tracker_config_default()."""
    from hsart import eval as hsart_eval
    from hsart._lib import lib
    c = lib.hsart_tracker_config_default()
    t = hsart.Tracker(16)
    got = t.config
    assert (got.memory.capacity, got.memory.vigilance, got.memory.choice, got.memory.learning_rate) == \
        (c.memory.capacity, c.memory.vigilance, c.memory.choice, c.memory.learning_rate)
    assert (got.candidate.consistency, got.candidate.tolerance, got.candidate.max_gap, got.candidate.exclusion_frames,
            got.history, got.learn) == (c.candidate.consistency, c.candidate.tolerance, c.candidate.max_gap,
                                        c.candidate.exclusion_frames, c.history, 1)
    d = hsart.loop.tracker_defaults()
    args = hsart_eval.build_parser().parse_args(["x", "--out", "y"])
    assert (args.vigilance, args.choice, args.learning_rate, args.consistency, args.chain_tolerance, args.max_gap) == \
        (d["vigilance"], d["choice"], d["learning_rate"], d["consistency"], d["tolerance"], d["max_gap"])
    assert (got.backfill, args.backfill, d["backfill"]) == (c.backfill,) * 3


def test_full_memory_and_recognise_only():
    """A full memory keeps deciding (frames filed under their best cell, one frame per call); a
    recognise-only tracker loaded with a taught map never changes it and localises on it."""
    rng = np.random.default_rng(4)
    places = rng.integers(0, 65536, (40, 16)).astype(np.uint16)
    full = hsart.Tracker(16, capacity=10, vigilance=0.9, exclusion_frames=5, min_candidates=4)
    decisions = [full.process_descriptor(p) for p in np.concatenate([places, places])]
    assert [d.frame for d in decisions] == list(range(80)) and full.cells == 10
    assert not all(d.learned for d in decisions) and all(0 <= d.cell < 10 for d in decisions)
    assert any(d.best_frame >= 0 for d in decisions if not d.learned)

    teach = hsart.Tracker(16, capacity=64, vigilance=0.9)
    for p in places:
        teach.process_descriptor(p)
    blob = teach.memory_blob()
    repeat = hsart.Tracker(16, capacity=64, vigilance=0.9, learn=False)
    repeat.load(blob)
    cells = [repeat.process_descriptor(p).cell for p in places]
    assert repeat.memory_blob() == blob and repeat.cells == teach.cells
    assert cells == [teach.process_descriptor(p).cell for p in places]  # the same cells the teacher learned
    with pytest.raises(TypeError, match="learn"):
        hsart.Tracker(16, learn=1)
    with pytest.raises(TypeError, match="blob"):
        repeat.load("map")


SPLIT_GROUPS = 4  # split points k = group, group + 4, ...: tests a parallel runner can share out


@pytest.mark.parametrize("group", range(SPLIT_GROUPS))
@pytest.mark.parametrize("name", ["rtabmap-samples", "corridor"])
def test_every_split_point_resumes_exactly(dataset_descriptors_of, name, group):
    """Run frames 0..k-1, save, load into a fresh tracker, run the rest: every decision of every frame
    equals the uninterrupted run's, for every k (this group's share of them)."""
    descriptors = dataset_descriptors_of(name)
    options = dict(capacity=len(descriptors), exclusion_frames=10, history=len(descriptors))
    straight = hsart.Tracker(descriptors.shape[1], **options)
    want = [straight.process_descriptor(d) for d in descriptors]
    assert sum(d.best_frame >= 0 for d in want) > len(want) // 2
    first = hsart.Tracker(descriptors.shape[1], **options)  # frames 0..k-1 before each save
    for k in range(len(descriptors) + 1):
        if k > 0:
            first.process_descriptor(descriptors[k - 1])
        if k % SPLIT_GROUPS != group:
            continue
        resumed = hsart.Tracker(descriptors.shape[1], **options)
        resumed.load(first.save())
        assert resumed.frame == k
        assert [resumed.process_descriptor(d) for d in descriptors[k:]] == want[k:], f"split at {k}"


def test_load_refuses_and_keeps():
    t = hsart.Tracker(16, capacity=8)
    t.process_descriptor(np.full(16, 1000, np.uint16))
    blob = t.save()
    other = hsart.Tracker(16, capacity=8)
    other.process_descriptor(np.full(16, 50000, np.uint16))
    before = other.save()
    bad = bytearray(blob)
    bad[-1] ^= 1
    with pytest.raises(hsart.HsartError, match="HSART_ERR_CRC_MISMATCH"):
        other.load(bytes(bad))
    with pytest.raises(hsart.HsartError, match="HSART_ERR_DIMENSION"):
        hsart.Tracker(17, capacity=8).load(blob)
    assert other.save() == before
    other.load(blob)
    assert other.save() == blob and other.frame == 1


def test_misaligned_descriptors_are_copied_aligned():
    """A descriptor that starts at an odd address (as numpy arrays unpickled from a byte buffer may) gives the
    decisions of an aligned one: the shim hands the C library aligned uint16_t elements only."""
    rng = np.random.default_rng(8)
    places = rng.integers(0, 65536, (30, 16)).astype(np.uint16)
    raw = bytearray(1 + places.nbytes)
    raw[1:] = places.tobytes()
    odd = np.frombuffer(bytes(raw), dtype=np.uint16, offset=1).reshape(places.shape)
    assert not odd.flags.aligned
    a, b = hsart.Tracker(16, capacity=64, vigilance=0.9), hsart.Tracker(16, capacity=64, vigilance=0.9)
    assert [a.process_descriptor(p) for p in np.concatenate([places, places])] == \
        [b.process_descriptor(p) for p in np.concatenate([odd, odd])]
    mem = hsart.VisualMemory(16, 64, vigilance=0.9)
    assert mem.present(odd[0]).is_new and mem.present(np.ascontiguousarray(places[0])).cell == 0


def _row(frame, loop=False, matched=-1, backfill=()):
    return hsart.Decision(frame, 0, False, 0.0, False, -1, 0.0, loop, matched, 0.0, backfill=backfill)


def test_take_back_marks_the_frames_that_are_no_loop_yet():
    """hsart.take_back: a later decision's backfill makes loops of the frames it names that are no loop, matched
    as it says; a frame already a loop keeps its own match, and a frame not in the list is ignored."""
    rows = [_row(0), _row(1, loop=True, matched=0), _row(2), _row(3, loop=True, matched=1,
                                                                       backfill=((2, 0), (1, 7), (9, 4)))]
    got = hsart.take_back(rows)
    assert [(d.loop, d.matched_frame, d.taken_back) for d in got] == \
        [(False, -1, False), (True, 0, False), (True, 0, True), (True, 1, False)]
    assert rows[2].loop is False  # the decisions themselves do not change
    assert hsart.take_back([]) == []


def test_backfill_is_the_trackers_and_checked(dataset_descriptors_of):
    """On rtabmap-samples at the defaults, the revisit's first loop takes frames back (each before it, matched
    earlier than itself); backfill=0 takes none; a backfill outside 0..63 is refused."""
    descriptors = dataset_descriptors_of("rtabmap-samples")
    for backfill, any_taken in ((None, True), (0, False)):
        tracker = hsart.Tracker(descriptors.shape[1], capacity=len(descriptors), history=len(descriptors),
                                backfill=backfill)
        decisions = [tracker.process_descriptor(d) for d in descriptors]
        pairs = [(d.frame, f, m) for d in decisions for f, m in d.backfill]
        assert bool(pairs) == any_taken
        assert all(d.loop and not d.followed for d in decisions if d.backfill)
        assert all(t - hsart.loop.tracker_defaults()["backfill"] <= f < t and m < f for t, f, m in pairs)
    for bad in (-1, 64):
        with pytest.raises(ValueError, match="backfill"):
            hsart.Tracker(8, backfill=bad)


def test_keep_path_follows_the_path_where_its_best_frame_leaves_it(dataset_descriptors_of):
    """On corridor (exclusion 20, its dataset.json's) at the defaults, the revisit's best frames leave its path for
    a stretch of its own run that looks alike, about 50 frames back: keep_path follows the path there instead,
    each such frame matched within 2 frames of where the path predicts,
    beyond 2 of its best; with keep_path False the decisions are the same until the first of them, which is no
    loop. keep_path is a bool."""
    descriptors = dataset_descriptors_of("corridor")
    runs = {}
    for keep in (True, False):
        tracker = hsart.Tracker(descriptors.shape[1], capacity=len(descriptors), history=len(descriptors),
                                exclusion_frames=20, keep_path=keep)
        runs[keep] = [tracker.process_descriptor(d) for d in descriptors]
    assert hsart.loop.tracker_defaults()["keep_path"] is True
    kept = [d for d in runs[True] if d.loop and not d.taken_back and d.matched_frame != d.best_frame]
    assert kept and all(d.followed and abs(d.matched_frame - d.best_frame) > 2 for d in kept)
    for d in kept:  # the path's prediction: the frame before's match (its best frame when it only stayed on it) + 1
        before = runs[True][d.frame - 1]
        predicted = (before.matched_frame if before.loop else before.best_frame) + 1
        assert abs(d.matched_frame - predicted) <= hsart.loop.FOLLOW_TOLERANCE
    first = kept[0].frame
    assert [(d.loop, d.matched_frame) for d in runs[False][:first]] == \
        [(d.loop, d.matched_frame) for d in runs[True][:first]]
    assert not runs[False][first].loop
    assert sum(d.loop for d in runs[True]) > sum(d.loop for d in runs[False])
    for bad in (1, "yes"):
        with pytest.raises(TypeError, match="keep_path"):
            hsart.Tracker(8, keep_path=bad)
