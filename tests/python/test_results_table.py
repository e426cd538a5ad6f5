"""tools/results_table.py: the README's and docs/results.md's tables from an evaluation's summary.json."""
import json
import subprocess
import sys

from data_paths import REPO


def method(r100, ap, loops, false, recall):
    return {"recall_at_100_precision": r100, "average_precision": ap,
            "operating_point": {"loops": loops, "false_loops": false, "recall": recall}}


def recording(tmp_path, folder, meta, frames, positives, **methods):
    """A dataset folder with its dataset.json, and its summary entry."""
    (tmp_path / folder).mkdir()
    (tmp_path / folder / "dataset.json").write_text(json.dumps(meta))
    return meta.get("name", folder), {"frames": frames, "positive_queries": positives, "methods": methods}


def table(tmp_path, entries, *args):
    summary = tmp_path / "summary.json"
    summary.write_text(json.dumps(dict(entries)))
    return subprocess.run([sys.executable, str(REPO / "tools" / "results_table.py"), str(summary), *args],
                          capture_output=True, text=True, cwd=tmp_path)


def test_rows_name_each_recording_and_give_peers_to_shared_ones_only(tmp_path):
    both = dict(temporal=method(0.886, 0.925, 35, 0, 0.795), temporal_ungated=method(0.455, 0.908, 30, 1, 0.659),
                seqslam=method(0.045, 0.429, 51, 23, 0.636))
    entries = [
        recording(tmp_path, "shared", {"name": "walk"}, 1234, 44, **both),
        recording(tmp_path, "route", {"source": "hsart.synth (procedural)", "seed": 11, "no_revisit": True},
                  600, 0, **{**both, "temporal": method(0.0, 0.0, 0, 0, 0.0)}),
        recording(tmp_path, "copy", {"name": "walk-x", "retimed_from": "walk", "revisit_speed": 0.8,
                                     "stop_revisit": 20, "noise": 3.0}, 76, 44, **both),
    ]
    p = table(tmp_path, entries, "--sweep", "shared", "route", "--kept-out", "copy")
    assert p.returncode == 0, p.stderr
    assert p.stdout.splitlines() == [
        "| recording | method | R@100P | AP | loops | false | recall |",
        "|---|---|---|---|---|---|---|",
        "| walk (1,234 frames) | **hsart** | 0.886 | 0.925 | 35 | 0 | 0.795 |",
        "|  | the matcher alone (no tests, no following) | 0.455 | 0.908 | 30 | 1 | 0.659 |",
        "|  | SeqSLAM, same frames | 0.045 | 0.429 | 51 | 23 | 0.636 |",
        "| route (600 frames) | **hsart** | - | - | 0 | 0 | - |",
        "| walk-x (76 frames; not in the sweep) | **hsart** | 0.886 | 0.925 | 35 | 0 | 0.795 |",
    ]
    p = table(tmp_path, entries, "--format", "per-recording", "--sweep", "shared", "route", "--kept-out", "copy")
    assert p.returncode == 0, p.stderr
    assert p.stdout.splitlines()[2:] == [  # the copy has a section of its own there
        "| walk (1,234 frames) | 35, 0, 0.795 | 30, 1, 0.659 | 0.886, 0.925 |",
        "| route (600 frames) | 0, 0, - | 30, 1, - | - |",
    ]


def test_a_recording_missing_from_the_summary_is_named(tmp_path):
    entries = [recording(tmp_path, "shared", {}, 10, 1, temporal=method(1, 1, 1, 0, 1))]
    (tmp_path / "other").mkdir()
    p = table(tmp_path, entries, "--sweep", "shared", "other")
    assert p.returncode == 2 and p.stdout == ""
    assert p.stderr.splitlines()[-1].endswith(f"error: other: other is not in {tmp_path / 'summary.json'}")
    (tmp_path / "summary.json").write_text("{")
    p = subprocess.run([sys.executable, str(REPO / "tools" / "results_table.py"), str(tmp_path / "summary.json"),
                        "--sweep", "shared"], capture_output=True, text=True, cwd=tmp_path)
    assert p.returncode == 2 and "summary.json" in p.stderr.splitlines()[-1]


def test_a_summary_without_a_method_of_the_table_is_named(tmp_path):
    entries = [recording(tmp_path, "shared", {}, 10, 1, temporal=method(1, 1, 1, 0, 1))]  # --methods temporal
    p = table(tmp_path, entries, "--sweep", "shared")
    assert p.returncode == 1 and p.stdout == "" and "Traceback" not in p.stderr
    assert p.stderr == "results_table.py: shared: the summary has no method temporal_ungated (evaluate without --methods)\n"
