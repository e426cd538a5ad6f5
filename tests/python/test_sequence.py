"""The sequence matcher (include/hsart/seq.h) against an integer reference, and its parameters."""
import numpy as np
import pytest

import hsart
import reference as ref
from test_memory import dataset_descriptors, q, random_stream  # noqa: F401 (a fixture)


def run_both(stream, vigilance, length, exclusion, history, min_score=1.0, window=256, slopes=(1.0,),
             min_candidates=2, peak_drop=0.1):
    dim = stream.shape[1]
    n = len(stream)
    mem = hsart.VisualMemory(dim, n, vigilance, 0.01, 0.5)
    model = ref.FuzzyArt(dim, n, q(vigilance), q(0.01), q(0.5))
    matcher = hsart.SequenceMatcher(n, history, length, exclusion, min_score, window, min_candidates, peak_drop,
                                    slopes)
    q8 = lambda x: int(np.floor(x * 256 + 0.5))  # noqa: E731
    want = ref.SequenceMatcher(length, exclusion, q8(min_score), history, window, [q8(v) for v in slopes],
                               min_candidates, q8(peak_drop))
    scores = np.zeros(n, np.uint16)
    loops = 0
    for a in stream:
        # The match of every cell, before learning (docs/contract.md section 4's S_j), as floor(S_j / dim).
        inp = np.concatenate([a, 65535 - a]).astype(np.int64)
        expected = [int(np.minimum(inp, w).sum()) // dim for w in model.weights]
        r = mem.present_raw(a, learn=True, scores=scores)
        cell, is_new, _ = model.present(a)
        assert (r.cell, r.is_new) == (cell, is_new)
        if is_new:
            expected.append(65535)
        np.testing.assert_array_equal(scores[: len(mem)], expected)
        d = matcher.update(r, scores, len(mem))
        best, score, sequence, loop, candidates = want.update(cell, expected)
        assert d.candidates == candidates
        if best is None:
            assert d.best_frame == 2**32 - 1 and not d.loop
        else:
            assert (d.best_frame, d.best_score, d.sequence_score, bool(d.loop)) == (best, score, sequence, loop)
            loops += loop
    return loops


@pytest.mark.parametrize("vigilance,length,exclusion,history,window", [
    (0.97, 8, 10, 1000, 256), (0.99, 12, 5, 1000, 256), (0.95, 1, 0, 1000, 256), (0.985, 64, 3, 1000, 256),
    (0.98, 6, 4, 25, 256), (0.97, 8, 10, 1000, 0), (0.98, 6, 4, 25, 0), (0.97, 8, 10, 1000, 7),
])
def test_random_streams_match_reference(vigilance, length, exclusion, history, window):
    rng = np.random.default_rng(length * 31 + exclusion)
    # A route that is driven twice: the second pass revisits the first.
    route = random_stream(rng, 60, 16, prototypes=20, noise=2500)
    again = np.clip(route.astype(np.int64) + rng.integers(-800, 801, route.shape), 0, 65535).astype(np.uint16)
    loops = run_both(np.concatenate([route, again]), vigilance, length, exclusion, history, window=window)
    assert loops > 0


@pytest.mark.parametrize("slopes,min_candidates,peak_drop", [
    ((0.8, 0.89, 1.0, 1.125, 1.25), 22, 0.1), ((0.5, 2.0), 2, 1.0), ((1.0,), 5, 0.0), ((1 / 256, 4.0, 1.0), 3, 0.5),
])
def test_slopes_and_decision_match_reference(slopes, min_candidates, peak_drop):
    """Every slope of the search, the peak bound and the minimum of candidates, ties included (a route
    of few prototypes makes many equal scores)."""
    rng = np.random.default_rng(len(slopes) * 7 + min_candidates)
    route = random_stream(rng, 50, 16, prototypes=8, noise=1500)
    again = np.clip(route[::2].astype(np.int64) + rng.integers(-600, 601, route[::2].shape), 0, 65535)
    stream = np.concatenate([route, again.astype(np.uint16), route[:20]])
    run_both(stream, 0.97, 10, 6, 1000, min_score=2.0, slopes=slopes, min_candidates=min_candidates,
             peak_drop=peak_drop)


@pytest.mark.parametrize("window", [256, 0])
def test_dataset_descriptors_match_reference(dataset_descriptors, window):
    run_both(dataset_descriptors, 0.98, 12, 10, 84, window=window, slopes=(0.8, 0.89, 1.0, 1.125, 1.25),
             min_candidates=22)


def test_revisit_is_found_at_the_right_frame():
    """A route of distinct places driven twice: every frame of the second pass matches its twin."""
    rng = np.random.default_rng(5)
    places = rng.integers(0, 65536, (40, 32)).astype(np.uint16)
    tracker = hsart.Tracker(32, capacity=100, vigilance=0.9, length=6, exclusion_frames=10)  # default min_score
    decisions = [tracker.process_descriptor(p) for p in np.concatenate([places, places])]
    second = decisions[40 + 6:]
    assert all(d.loop and d.matched_frame == d.frame - 40 for d in second)
    assert not any(d.loop for d in decisions[:40])


@pytest.mark.parametrize("kwargs,exc,word", [
    (dict(length=0), ValueError, "length"), (dict(length=65), ValueError, "length"),
    (dict(history=0), ValueError, "history"), (dict(min_score=float("nan")), ValueError, "min_score"),
    (dict(min_score="high"), TypeError, "min_score"), (dict(exclusion_frames=-1), ValueError, "exclusion"),
    (dict(cell_mean_window=-1), ValueError, "cell_mean_window"),
    (dict(cell_mean_window=65536), ValueError, "cell_mean_window"),
    (dict(cell_mean_window=2.5), TypeError, "cell_mean_window"),
    (dict(min_candidates=1), ValueError, "min_candidates"), (dict(peak_drop=1.5), ValueError, "peak_drop"),
    (dict(peak_drop=-0.1), ValueError, "peak_drop"), (dict(slopes=()), ValueError, "slopes"),
    (dict(slopes=(0.0,)), ValueError, "slopes"), (dict(slopes=(4.5,)), ValueError, "slopes"),
    (dict(slopes=(1.0,) * 17), ValueError, "slopes"), (dict(slopes=1.0), TypeError, "slopes"),
    (dict(slopes=("fast",)), TypeError, "slopes"),
])
def test_bad_parameters(kwargs, exc, word):
    with pytest.raises(exc, match=word):
        hsart.SequenceMatcher(10, **kwargs)


def test_frames_must_follow_each_other():
    mem = hsart.VisualMemory(4, 8, 0.9)
    matcher = hsart.SequenceMatcher(8)
    scores = np.zeros(8, np.uint16)
    r = mem.present_raw(np.array([1, 2, 3, 4], np.uint16), scores=scores)
    matcher.update(r, scores, len(mem))
    with pytest.raises(hsart.HsartError, match="HSART_ERR_FRAME_ORDER"):
        matcher.update(r, scores, len(mem))  # the same frame again
    r = mem.present_raw(np.array([60000, 60000, 60000, 60000], np.uint16), learn=False, scores=scores)
    assert r.cell == -1
    with pytest.raises(hsart.HsartError, match="HSART_ERR_NO_CELL"):
        matcher.update(r, scores, len(mem))  # a result without a cell


def test_update_checks_its_arguments():
    mem = hsart.VisualMemory(4, 8, 0.9)
    matcher = hsart.SequenceMatcher(8)
    scores = np.zeros(8, np.uint16)
    r = mem.present_raw(np.array([1, 2, 3, 4], np.uint16), scores=scores)
    with pytest.raises(TypeError, match="scores"):
        matcher.update(r, scores[:0], 1)            # fewer scores than scored
    with pytest.raises(TypeError, match="scores"):
        matcher.update(r, scores.astype(np.int32), 1)
    with pytest.raises(ValueError, match="scored"):
        matcher.update(r, scores, 9)                # more than the matcher's cells
    with pytest.raises(TypeError, match="art_result"):
        matcher.update("result", scores, 1)


def test_scores_are_recognise_only():
    mem = hsart.VisualMemory(4, 8, 0.5)
    a = np.array([100, 200, 300, 400], np.uint16)
    mem.present(a)
    before = mem.to_bytes()
    s = mem.scores(a)
    assert s.tolist() == [65535] and mem.to_bytes() == before
    with pytest.raises(TypeError, match="scores"):
        mem.present_raw(a, scores=np.zeros(2, np.uint16))  # shorter than the capacity


def test_defaults_are_read_from_c():
    """The shim's matcher and the evaluation's options start from hsart_seq_config_default()."""
    from hsart import eval as hsart_eval
    from hsart._lib import lib
    c = lib.hsart_seq_config_default()
    got = hsart.SequenceMatcher(8).config
    for field in ("length", "exclusion_frames", "min_score", "cell_mean_window", "min_candidates", "peak_drop",
                  "slope_count"):
        assert getattr(got, field) == getattr(c, field), field
    assert list(got.slopes) == list(c.slopes)
    defaults = hsart.loop.sequence_defaults()
    args = hsart_eval.build_parser().parse_args(["x", "--out", "y"])
    assert (args.length, args.min_score, args.cell_mean_window, args.min_candidates, args.peak_drop,
            tuple(args.slopes)) == (defaults["length"], defaults["min_score"], defaults["cell_mean_window"],
                                    defaults["min_candidates"], defaults["peak_drop"], defaults["slopes"])
    assert c.min_score == 832 and c.slope_count == 5  # the documented defaults (seq.h)
    assert lib.hsart_tracker_config_default().min_trajectory_match == 63438  # and tracker.h's
    assert hsart.loop.tracker_defaults()["min_trajectory_match"] == 63438 / 65535
    assert args.min_trajectory_match == 63438 / 65535
    assert lib.hsart_tracker_config_default().min_recognised == 3  # tracker.h's HSART_TRACKER_MIN_RECOGNISED
    assert hsart.loop.tracker_defaults()["min_recognised"] == args.min_recognised == 3
    assert lib.hsart_tracker_config_default().hold == 64  # tracker.h's HSART_TRACKER_HOLD
    assert hsart.loop.tracker_defaults()["hold"] == args.hold == 0.25


@pytest.mark.parametrize("speed", [0.8, 1.25])
def test_revisit_at_another_speed(speed):
    """A route of distinct places driven again at `speed` times the first pass: the slope search lines the
    sequences up and matches each frame of the second pass to its place's frame of the first pass."""
    rng = np.random.default_rng(int(speed * 100))
    places = rng.integers(0, 65536, (120, 32)).astype(np.uint16)
    second = [int(i * speed) for i in range(int(120 / speed))]
    stream = np.concatenate([places, places[second]])

    def run(**options):
        # No trajectory test: these places are independent random descriptors, so a reference frame one
        # off (the slopes round) matches nothing, as no place of a real route is unlike its neighbours.
        # No hold: the slower pass repeats frames exactly (floor(i x speed)), which a tracker that holds
        # would leave out, turning it into a pass at the first one's speed; the slopes are what is tested.
        tracker = hsart.Tracker(32, capacity=400, vigilance=0.9, exclusion_frames=10, min_trajectory_match=0.0,
                                hold=0.0, **options)
        return [tracker.process_descriptor(p) for p in stream][120 + 12:]

    searched, straight = run(), run(slopes=(1.0,))
    truth = [second[d.frame - 120] for d in searched]
    hits = [abs(d.best_frame - m) <= 1 for d, m in zip(searched, truth)]
    assert np.mean(hits) >= 0.95
    assert all(d.loop for d in searched)
    # One slope lines up only the last few frames of each sequence: lower scores, fewer loops.
    assert np.mean([d.score for d in straight]) < 0.8 * np.mean([d.score for d in searched])
    assert np.mean([abs(d.best_frame - m) <= 1 for d, m in zip(straight, truth)]) < np.mean(hits)


def test_loops_need_the_trajectory_match():
    """A loop needs its trajectory_match at least min_trajectory_match (tracker.h): at 1.0 none is left of a
    route driven twice with noise (only identical cells that learned one descriptor each match 1.0); at the
    default every loop's match reaches it."""
    rng = np.random.default_rng(5)
    places = rng.integers(2000, 63536, (80, 32))
    again = places + rng.integers(-2000, 2001, places.shape)
    stream = np.concatenate([places, again]).astype(np.uint16)

    def run(**options):
        tracker = hsart.Tracker(32, capacity=200, vigilance=0.9, exclusion_frames=10, **options)
        return [tracker.process_descriptor(p) for p in stream]

    off, strict, default = run(min_trajectory_match=0.0), run(min_trajectory_match=1.0, min_recognised=0), run()
    assert sum(d.loop for d in off) > 40
    assert not any(d.loop for d in strict)
    gate = hsart.loop.tracker_defaults()["min_trajectory_match"]
    enough = hsart.loop.tracker_defaults()["min_recognised"]
    assert any(d.loop for d in default)
    assert all(d.trajectory_match >= gate or d.recognised >= enough for d in default if d.loop)
    # The second pass resonates with the first pass's cells: recognised frames pass loops the strict test
    # takes back, and a strict test with them passes exactly those.
    recognising = run(min_trajectory_match=1.0)
    assert any(d.loop for d in recognising)
    assert [d.loop for d in recognising] == [o.loop and o.recognised >= enough for o in off]
    assert [d.best_frame for d in default] == [d.best_frame for d in off]  # the test decides, not the matcher
    assert all(0.0 <= d.trajectory_match <= 1.0 for d in default)
    with pytest.raises(ValueError, match="min_trajectory_match"):
        hsart.Tracker(32, capacity=8, min_trajectory_match=1.5)
    with pytest.raises(ValueError, match="min_recognised"):
        hsart.Tracker(32, capacity=8, min_recognised=65)
    with pytest.raises(TypeError, match="min_recognised"):
        hsart.Tracker(32, capacity=8, min_recognised=2.5)
