"""The leave-one-out choice of the sweep (hsart.eval.choose) over the two tests, and the temporal curve's
score of the two together (two_test_score), on hand-made decided frames."""
import math

import pytest

from hsart import eval as hsart_eval


def test_the_choice_takes_the_match_that_removes_look_alikes():
    # (score, trajectory_match, is_true): a look-alike at 6 deviations whose stretches match 0.95, true loops
    # at 4 and 5 deviations that match 0.97 and 0.98.
    a = [(6.0, 0.95, False), (4.0, 0.97, True), (5.0, 0.98, True)]
    b = [(4.5, 0.975, True), (3.0, 0.99, False)]
    results = {"a": {"k": (a, 0.0, 0.5)}, "b": {"k": (b, 0.0, 0.5)}}
    key, recall, ap, threshold, match = hsart_eval.choose(results, ["a", "b"], {"a": 2, "b": 1})
    assert key == "k"
    # Without a match test the lowest clean min_score is 6.25: no loop. A match above 0.95 removes the
    # look-alike; b's false frame (0.99) then sets min_score 3.25, and every true frame passes.
    assert recall == pytest.approx(1.0)
    assert threshold == pytest.approx(3.25)
    assert 0.95 < match <= 0.97
    assert match == max(m for m in hsart_eval.MATCH_GRID if m <= 0.97)  # ties keep the strictest


def test_no_match_test_when_none_helps():
    a = [(6.0, 0.99, False), (7.0, 0.99, True)]
    results = {"a": {"k": (a, 0.0, 1.0)}}
    _, recall, _, threshold, match = hsart_eval.choose(results, ["a"], {"a": 1})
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
    _, _, _, alone, _ = hsart_eval.choose({"a": {"k": (a, 0.0, 1.0)}}, ["a"], {"a": 1})
    _, recall, _, both, _ = hsart_eval.choose({"a": {"k": (a, 0.0, 1.0, other)}}, ["a"], {"a": 1})
    assert alone == pytest.approx(3.0)
    assert both == pytest.approx(3.25) and recall == pytest.approx(1.0)
