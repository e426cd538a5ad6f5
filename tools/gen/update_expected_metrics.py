#!/usr/bin/env python3
"""Regenerate tests/python/expected_metrics.json by running the evaluation.

The regression test (tests/python/test_regression.py) fails when recall at
100% precision or average precision falls more than 0.02 below these. Run
this only when a change is meant to move the numbers, and say why in the
commit.

    .venv/bin/python tools/gen/update_expected_metrics.py
"""
import json
import pathlib
import sys
import tempfile

HERE = pathlib.Path(__file__).resolve().parents[1]  # tools/
sys.path.insert(0, str(HERE.parent / "tests" / "python"))
from regression_cases import CASES, run_case  # noqa: E402

TARGET = HERE.parent / "tests" / "python" / "expected_metrics.json"


def main():
    expected = {}
    with tempfile.TemporaryDirectory() as tmp:
        for name in CASES:
            metrics = run_case(name, pathlib.Path(tmp))
            if metrics is None:
                print(f"{name}: dataset missing, not updated")
                continue
            expected[name] = {"frames": metrics["frames"], "methods": metrics["methods"]}
            print(name, json.dumps(metrics["methods"]))
    TARGET.write_text(json.dumps(expected, indent=2, sort_keys=True) + "\n")
    print(f"wrote {TARGET}")


if __name__ == "__main__":
    main()
