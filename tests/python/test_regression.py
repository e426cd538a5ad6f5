"""Dataset-level regression: the default configuration must not lose more than 0.02
of recall at 100% precision, average precision or recall at the operating point,
nor make more false loops at its threshold, against the committed metrics
(tests/python/expected_metrics.json, written by tools/gen/update_expected_metrics.py)."""
import json
import pathlib

import pytest

from regression_cases import CASES, run_case

EXPECTED = json.loads((pathlib.Path(__file__).parent / "expected_metrics.json").read_text())
SPEC_KEYS = {"dataset", "frames", "gt_pairs", "positive_queries", "detections", "recall_at_100_precision",
             "average_precision", "cells", "frames_per_second", "config", "operating_point"}
OPERATING_KEYS = {"loops", "true_loops", "false_loops", "precision", "recall"}


@pytest.mark.parametrize("name", CASES)
def test_metrics_do_not_regress(name, tmp_path):
    metrics = run_case(name, tmp_path)
    if metrics is None:
        pytest.skip(f"dataset {name} not found (set HSART_DATASETS)")
    assert SPEC_KEYS <= metrics.keys()
    assert metrics["frames"] == EXPECTED[name]["frames"]
    for method, want in EXPECTED[name]["methods"].items():
        got = metrics["methods"][method]
        for key in ("recall_at_100_precision", "average_precision"):
            assert got[key] >= want[key] - 0.02, f"{name} {method} {key}: {got[key]} < {want[key]} - 0.02"
        op, want_op = got["operating_point"], want["operating_point"]
        assert OPERATING_KEYS <= op.keys()
        assert op["loops"] == op["true_loops"] + op["false_loops"]
        assert op["false_loops"] <= want_op["false_loops"], f"{name} {method}: more false loops at the threshold"
        assert op["recall"] >= want_op["recall"] - 0.02, f"{name} {method}: recall at the threshold fell"
    assert metrics["operating_point"] == metrics["methods"]["temporal"]["operating_point"]
    out = tmp_path / (name + "-out")
    assert b"\r" not in (out / "frames.csv").read_bytes()  # LF lines, as the CLI prints them
    rows = (out / "frames.csv").read_text().splitlines()
    assert rows[0].startswith("frame,cell,new,loop,matched_frame,score") and len(rows) == metrics["frames"] + 1
