"""The leave-one-out choice of the sweep (hsart.eval.choose) over the two tests, and the temporal curve's
score of the two together (two_test_score), on hand-made decided frames."""
import math

import numpy as np
import pytest

from hsart import eval as hsart_eval
from hsart.metrics import evaluate


def test_the_choice_takes_the_match_that_removes_look_alikes():
    # (score, trajectory_match, is_true): a look-alike at 6 deviations whose stretches match 0.95, true loops
    # at 4 and 5 deviations that match 0.97 and 0.98.
    a = [(6.0, 0.95, False), (4.0, 0.97, True), (5.0, 0.98, True)]
    b = [(4.5, 0.975, True), (3.0, 0.99, False)]
    results = {"a": {"k": (a, 0.0, 0.5)}, "b": {"k": (b, 0.0, 0.5)}}
    key, recall, ap, threshold, match, enough = hsart_eval.choose(results, ["a", "b"], {"a": 2, "b": 1})
    assert key == "k"
    # Without a match test the lowest clean min_score is 6.25: no loop. A match above 0.95 removes the
    # look-alike; b's false frame (0.99) then sets min_score 3.25, and every true frame passes.
    assert recall == pytest.approx(1.0)
    assert threshold == pytest.approx(3.25)
    assert 0.95 < match <= 0.97
    assert match == max(m for m in hsart_eval.MATCH_GRID if m <= 0.97)  # ties keep the strictest
    assert enough == 0  # 3-tuples have no recognised frames: the strictest, none


def test_no_match_test_when_none_helps():
    a = [(6.0, 0.99, False), (7.0, 0.99, True)]
    results = {"a": {"k": (a, 0.0, 1.0)}}
    _, recall, _, threshold, match, _ = hsart_eval.choose(results, ["a"], {"a": 1})
    assert threshold == pytest.approx(6.25) and recall == pytest.approx(1.0)
    assert match == hsart_eval.MATCH_GRID[0] == 0.99  # the strictest that keeps the true frame


def test_two_test_score_passes_through_the_operating_point():
    gate = 63438 / 65535
    at = hsart_eval.two_test_score(5.0, gate, 3.5, 0.968)  # exactly at the match threshold: min_score
    assert at == pytest.approx(3.5)
    below = hsart_eval.two_test_score(9.0, 63437 / 65535, 3.5, 0.968)  # one step short of it
    assert below < 3.5
    assert hsart_eval.two_test_score(3.0, 0.999, 3.5, 0.968) == 3.0  # the deviation decides
    assert hsart_eval.two_test_score(3.0, 0.5, 3.5, 0.0) == 3.0  # no test: the deviation alone
    assert hsart_eval.two_test_score(3.0, 1.0, 3.5, 0.968) == 3.0  # identical cells
    # Above min_score, the two tests move together: 2 x the score needs half the distance.
    x = hsart_eval.two_test_score(10.0, 1 - (65535 - 63438) / 2 / 65535, 3.5, 0.968)
    assert x == pytest.approx(7.0, rel=1e-3)


def test_evaluate_scored_is_the_curve_of_one_query_a_pair():
    """The pairs as detections of their own queries on a diagonal ground truth, with a true query
    of its own for each positive no pair reaches: the same R@100P and AP as metrics.evaluate gives."""
    rng = np.random.default_rng(5)
    for _ in range(300):
        scored = [(float(rng.integers(0, 6)) / 2, bool(rng.random() < 0.6)) for _ in range(rng.integers(0, 25))]
        positives = int(rng.integers(0, len(scored) + 5))
        hits = sum(ok for _, ok in scored)
        size = max(1, len(scored) + max(0, positives - hits))
        gt = np.zeros((size, size), dtype=bool)
        for i, (_, ok) in enumerate(scored):
            gt[i, i] = ok
        for i in range(len(scored), len(scored) + max(0, positives - hits)):
            gt[i, i] = True
        curve = evaluate([(i, i, s) for i, (s, _) in enumerate(scored)], gt)
        assert hsart_eval.evaluate_scored(scored, positives) == (curve.recall_at_100_precision,
                                                                 curve.average_precision)


def test_evaluate_scored_counts_the_positives_it_does_not_reach():
    r100, ap = hsart_eval.evaluate_scored([(3.0, True), (2.0, False), (1.0, True)], 4)
    assert r100 == pytest.approx(0.25)
    assert ap == pytest.approx(1 * 0.25 + 2 / 3 * 0.25)
    assert math.isfinite(hsart_eval.evaluate_scored([], 0)[1])


def test_the_other_weight_format_keeps_its_loops_clean_too():
    # The format asked for has no false frame above 3.0; the other format's run of the same recording has
    # one at 3.1 (a result's fourth item), so min_score rises to the next step above it.
    a = [(3.9, 0.99, True), (2.9, 0.99, False)]
    other = [(3.8, 0.99, True), (3.1, 0.99, False)]
    _, _, _, alone, *_ = hsart_eval.choose({"a": {"k": (a, 0.0, 1.0)}}, ["a"], {"a": 1})
    _, recall, _, both, *_ = hsart_eval.choose({"a": {"k": (a, 0.0, 1.0, other)}}, ["a"], {"a": 1})
    assert alone == pytest.approx(3.0)
    assert both == pytest.approx(3.25) and recall == pytest.approx(1.0)


def test_recognised_frames_pass_a_true_loop_the_match_takes_back():
    # (score, trajectory_match, is_true, recognised): a look-alike at 6 deviations with no recognised frame
    # and a revisit whose stretch matches only 0.95 but whose frames resonate with old cells (5 of them).
    # The match that removes the look-alike takes the revisit back too; min_recognised passes it again.
    a = [(6.0, 0.95, False, 0), (4.0, 0.95, True, 5), (5.0, 0.98, True, 0)]
    key, recall, _, threshold, match, enough = hsart_eval.choose({"a": {"k": (a, 0.0, 0.5)}}, ["a"], {"a": 2})
    assert recall == pytest.approx(1.0) and threshold == pytest.approx(0.25)
    assert match == 0.98  # the strictest that keeps the other true frame
    assert enough == 4  # the strictest on the grid that still passes 5: ties keep the strictest
    # With the look-alike's frames recognised as well, no min_recognised helps: the strictest, none.
    b = [(6.0, 0.95, False, 5), (4.0, 0.95, True, 5), (5.0, 0.98, True, 0)]
    _, recall, _, threshold, match, enough = hsart_eval.choose({"a": {"k": (b, 0.0, 0.5)}}, ["a"], {"a": 2})
    assert enough == 0 and recall == pytest.approx(0.5)


def test_two_test_score_of_a_recognised_frame_is_its_score():
    assert hsart_eval.two_test_score(5.0, 0.5, 3.5, 0.968, recognised=3, min_recognised=3) == 5.0
    assert hsart_eval.two_test_score(5.0, 0.5, 3.5, 0.968, recognised=2, min_recognised=3) < 3.5
    assert hsart_eval.two_test_score(5.0, 0.5, 3.5, 0.968, recognised=12, min_recognised=0) < 3.5  # 0: never


def test_the_choice_keeps_the_other_formats_curve_within_its_ap_loss():
    # Two configurations with the same recall (every true frame above min_score): "long" has the better mean
    # AP of the grid point, but with the other weight format its false frame ranks above a true one (AP
    # 0.917 against 1.0); "short" ranks the two formats alike. The choice is "short": the other format would
    # lose more than OTHER_FORMAT_AP_LOSS of AP with "long".
    frames = [(5.0, 1.0, True, 0), (4.0, 1.0, True, 0), (2.0, 1.0, True, 0), (1.0, 1.0, False, 0)]
    long_other = [(5.0, 1.0, True, 0), (4.0, 1.0, True, 0), (1.5, 1.0, False, 0), (1.2, 1.0, True, 0)]
    results = {"a": {"long": (frames, 0.0, 0.9, long_other), "short": (frames, 0.0, 0.8, frames)}}
    key, recall, *_ = hsart_eval.choose(results, ["a"], {"a": 3})
    assert key == "short" and recall == pytest.approx(1.0)
    # Without the other format's loss, the better AP of the grid point makes the choice.
    results = {"a": {"long": (frames, 0.0, 0.9, frames), "short": (frames, 0.0, 0.8, frames)}}
    assert hsart_eval.choose(results, ["a"], {"a": 3})[0] == "long"


def frames(*rows):
    """Decided frames as sweep_job keeps them: (score, trajectory_match, is_true, recognised, frame,
    best_frame, follow_match), from (frame, best_frame, score, trajectory_match, follow_match, is_true)."""
    return [(s, m, ok, 0, t, b, f) for t, b, s, m, f, ok in rows]


def test_following_extends_a_loop_along_its_path_and_stops_where_it_leaves():
    # Frame 10 passes both tests; 11 and 12 fail the trajectory test but land where the loop predicts; 13
    # lands 3 frames off the prediction; 15 comes after a frame with no best frame (14): nothing to follow.
    every = frames((10, 0, 4.0, 0.99, 0.99, True), (11, 1, 3.0, 0.95, 0.97, True), (12, 4, 2.6, 0.95, 0.97, True),
                   (13, 8, 3.0, 0.95, 0.97, False), (15, 9, 3.0, 0.95, 0.97, True), (16, 10, 3.0, 0.95, 0.94, True))
    decided = hsart_eval.decide_following(every, 3.25, 0.968, 0, 2.5, 0.9575)
    assert [loop for _, _, loop in decided] == [True, True, True, False, False, False]
    # a followed frame ranks at min_score at least; one that is no loop keeps its two-test score
    assert decided[1][0] == pytest.approx(3.25) and decided[3][0] < 3.25
    off = hsart_eval.decide_following(every, 3.25, 0.968, 0, 0.0, 0.0)  # min_follow_score 0: no following
    assert [loop for _, _, loop in off] == [True, False, False, False, False, False]
    below = hsart_eval.decide_following(every, 3.25, 0.968, 0, 2.75, 0.9575)  # frame 12 stands 2.6 out
    assert [loop for _, _, loop in below] == [True, True, False, False, False, False]
    unlike = hsart_eval.decide_following(every, 3.25, 0.968, 0, 2.5, 0.98)  # the newest pair must match 0.98
    assert [loop for _, _, loop in unlike] == [True, False, False, False, False, False]


def test_following_is_chosen_clean_and_strictest_among_ties():
    # a: following from frame 10 passes 11 (true) at any pair; 12 (false) stands 2.0 out with a pair's match
    # of 0.95. b: nothing to follow. The choice must leave 12 out: a score above 2.0 or a match above 0.95.
    a = frames((10, 0, 4.0, 0.99, 0.99, True), (11, 1, 3.0, 0.95, 0.97, True), (12, 2, 2.0, 0.95, 0.95, False))
    b = frames((5, 0, 4.0, 0.99, 0.99, True))
    results = {"a": {"k": (a, 0.0, 0.5)}, "b": {"k": (b, 0.0, 0.5)}}
    choice = ("k", 0.0, 0.0, 3.25, 0.968, 0)
    score, match, recall = hsart_eval.choose_following(results, ["a", "b"], {"a": 2, "b": 1}, choice, {})
    assert recall == pytest.approx((1.0 + 1.0) / 2)  # a: 10 and 11 of 2 revisits; b: 5 of 1
    assert (score, match) == (3.0, hsart_eval.FOLLOW_MATCH_GRID[0])  # the strictest pair that passes 11
    decided = hsart_eval.decide_following(a, 3.25, 0.968, 0, score, match)
    assert [loop for _, _, loop in decided] == [True, True, False]


def test_the_path_goes_on_through_a_frame_that_stands_out_too_little():
    # 11 stands 2.0 out: no loop, but its best frame stays on the path, so 12 is followed; 13 leaves the path
    # (best 20), and 14, back where the path would be, has no path to follow.
    every = frames((10, 0, 4.0, 0.99, 0.99, True), (11, 1, 2.0, 0.95, 0.97, True), (12, 2, 3.0, 0.95, 0.97, True),
                   (13, 20, 3.0, 0.95, 0.97, False), (14, 4, 3.0, 0.95, 0.97, True))
    decided = hsart_eval.decide_following(every, 3.25, 0.968, 0, 2.5, 0.9575)
    assert [loop for _, _, loop in decided] == [True, False, True, False, False]


def test_keep_path_and_backfill_are_chosen_clean_and_least_among_ties():
    """choose_tracker_rules over TRACKER_GRID's (keep_path, backfill) pairs: the best mean recall among the pairs
    with no false loop on any recording with either weight format (a row: true, false, R@100P, AP, false with the
    other format); ties go to the least pair, keep_path first; (False, 0) when none is clean."""
    grid = hsart_eval.TRACKER_GRID
    assert grid[0] == (False, 0) and grid.index((True, 0)) == len(hsart_eval.BACKFILL_GRID)

    def rows(true_of, false_of=lambda pair: 0, other_false_of=lambda pair: 0):
        return [(true_of(pair), false_of(pair), 0.0, 0.0, other_false_of(pair)) for pair in grid]

    positives = {"a": 10, "b": 10, "none": 0}
    # keep_path adds 2 true loops on "a", the backfill 1 a frame up to 4 on both; beyond 4 it adds a false one
    a = rows(lambda p: 5 + 2 * p[0] + min(p[1], 4), lambda p: int(p[1] > 4))
    b = rows(lambda p: 5 + min(p[1], 4))
    none = rows(lambda p: 0)
    assert hsart_eval.choose_tracker_rules({"a": a, "b": b, "none": none}, ["a", "b", "none"], positives) == \
        (True, 4, pytest.approx(np.mean([11 / 10, 9 / 10])))
    # where keep_path adds nothing, the tie goes to keep_path off
    assert hsart_eval.choose_tracker_rules({"b": b}, ["b"], positives)[:2] == (False, 4)
    # a false loop with the other weight format rules a pair out as one with the format asked for does
    other = rows(lambda p: 5 + 2 * p[0] + min(p[1], 4), other_false_of=lambda p: int(p[0]))
    assert hsart_eval.choose_tracker_rules({"a": other}, ["a"], positives)[:2] == (False, 4)
    dirty = rows(lambda p: 5, lambda p: 1)
    assert hsart_eval.choose_tracker_rules({"a": dirty}, ["a"], positives) == (False, 0, pytest.approx(0.5))
