"""The metric code on hand-made detections with known precision-recall values."""
import numpy as np
import pytest

from hsart.metrics import evaluate


def gt_of(pairs, frames=10):
    gt = np.zeros((frames, frames), bool)
    for q, r in pairs:
        gt[q, r] = True
    return gt


def test_perfect_detector():
    gt = gt_of([(5, 0), (6, 1), (7, 2), (7, 3)])
    c = evaluate([(5, 0, 0.9), (6, 1, 0.8), (7, 3, 0.7)], gt)
    assert c.positive_queries == 3
    assert c.recall_at_100_precision == 1.0
    assert c.average_precision == pytest.approx(1.0)


def test_known_curve():
    gt = gt_of([(4, 0), (5, 1), (6, 2), (7, 3)])
    # ranked: TP, FP, TP, FP, TP  -> precision 1, 1/2, 2/3, 2/4, 3/5; recall .25, .25, .5, .5, .75
    dets = [(4, 0, 0.9), (8, 1, 0.8), (5, 1, 0.7), (9, 0, 0.6), (6, 2, 0.5)]
    c = evaluate(dets, gt)
    assert c.recall_at_100_precision == 0.25
    assert c.average_precision == pytest.approx(1 * 0.25 + (2 / 3) * 0.25 + (3 / 5) * 0.25)
    np.testing.assert_allclose(c.precision, [1, 1 / 2, 2 / 3, 2 / 4, 3 / 5])
    np.testing.assert_allclose(c.recall, [.25, .25, .5, .5, .75])


def test_false_positive_first_gives_zero_recall_at_full_precision():
    gt = gt_of([(4, 0)])
    c = evaluate([(5, 1, 0.9), (4, 0, 0.5)], gt)
    assert c.recall_at_100_precision == 0.0
    assert c.average_precision == pytest.approx(0.5)


def test_tie_with_a_false_positive_cannot_be_split():
    gt = gt_of([(4, 0), (5, 1)])
    c = evaluate([(4, 0, 0.9), (5, 1, 0.7), (6, 3, 0.7)], gt)
    assert c.recall_at_100_precision == 0.5


def test_wrong_reference_is_a_false_positive_and_no_detections_is_zero():
    gt = gt_of([(4, 0)])
    assert evaluate([(4, 2, 0.9)], gt).recall_at_100_precision == 0.0
    empty = evaluate([], gt)
    assert empty.recall_at_100_precision == 0.0 and empty.average_precision == 0.0


def test_two_detections_for_one_frame_are_refused():
    with pytest.raises(ValueError, match="frame 4"):
        evaluate([(4, 0, 0.9), (4, 1, 0.8)], gt_of([(4, 0)]))


def test_regression_gate_passes_on_equal_results_and_names_a_planted_regression(tmp_path, capsys):
    """python -m hsart.eval ... --compare OLD/summary.json --tolerance 0.01: exit 0 on identical results; a
    planted regression beyond the tolerance makes it exit 1 and name the recording, method and metric; a
    larger tolerance lets it pass; an unreadable OLD is exit 2."""
    import copy
    import json
    from hsart import eval as hsart_eval
    from hsart import synth
    data = synth.write_dataset(tmp_path / "route", frames=120, width=64, height=48)
    args = [str(data), "--no-plots", "--quiet", "--methods", "temporal", "paper"]
    assert hsart_eval.main(args + ["--out", str(tmp_path / "a")]) == 0
    old = json.loads((tmp_path / "a" / "summary.json").read_text())
    assert hsart_eval.main(args + ["--out", str(tmp_path / "b"), "--compare", str(tmp_path / "a" / "summary.json"),
                                   "--tolerance", "0.01"]) == 0
    assert "0 regression(s)" in capsys.readouterr().out
    better = copy.deepcopy(old)  # OLD claims more than we have: a regression of ours
    name = next(iter(better))
    better[name]["methods"]["temporal"]["average_precision"] += 0.05
    better[name]["methods"]["paper"]["operating_point"]["recall"] += 0.005  # within the tolerance
    (tmp_path / "old.json").write_text(json.dumps(better))
    gate = ["--compare", str(tmp_path / "old.json"), "--tolerance", "0.01"]
    assert hsart_eval.main(args + ["--out", str(tmp_path / "c")] + gate) == 1
    out = capsys.readouterr().out
    assert f"regression: {name} temporal average_precision" in out and "1 regression(s)" in out
    assert f"regression: {name} paper" not in out
    assert hsart_eval.main(args + ["--out", str(tmp_path / "c"), "--compare", str(tmp_path / "old.json")]) == 1
    assert "(tolerance 0.01)" in capsys.readouterr().out  # the default
    assert hsart_eval.main(args + ["--out", str(tmp_path / "c"), "--compare", str(tmp_path / "old.json"),
                                   "--tolerance", "0.1"]) == 0
    (tmp_path / "bad.json").write_text("[1, 2]")
    assert hsart_eval.main(args + ["--out", str(tmp_path / "d"), "--compare", str(tmp_path / "bad.json")]) == 2
    # A gate that compares nothing passes nothing; a summary not shaped like one is named, not a traceback.
    capsys.readouterr()
    for bad, says in [({}, "no metric of a recording and method of this run to compare"),
                      ({"another-route": old[name]}, "its recordings: another-route"),
                      ({name: 5}, f"{name}: not an object"),
                      ({name: {"methods": [1]}}, f"{name}.methods: not an object"),
                      ({name: {"methods": {"temporal": {"average_precision": "high"}}}},
                       f"{name}.methods.temporal.average_precision: not a number (\"high\")")]:
        (tmp_path / "bad.json").write_text(json.dumps(bad))
        assert hsart_eval.main(args + ["--out", str(tmp_path / "d"), "--compare", str(tmp_path / "bad.json")]) == 2
        assert says in capsys.readouterr().err
