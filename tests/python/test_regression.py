"""Dataset-level regression: the default configuration must not lose more than 0.02
of recall at 100% precision or average precision against the committed metrics
(tests/python/expected_metrics.json, written by tools/update_expected_metrics.py)."""
import json
import pathlib

import pytest

from regression_cases import CASES, run_case

EXPECTED = json.loads((pathlib.Path(__file__).parent / "expected_metrics.json").read_text())
SPEC_KEYS = {"dataset", "frames", "gt_pairs", "positive_queries", "detections", "recall_at_100_precision",
             "average_precision", "cells", "frames_per_second", "config"}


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
    out = tmp_path / (name + "-out")
    rows = (out / "frames.csv").read_text().splitlines()
    assert rows[0].startswith("frame,cell,new,loop,matched_frame,score") and len(rows) == metrics["frames"] + 1
