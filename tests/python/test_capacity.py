"""tools/capacity.py: cells per frame from the evaluation's metrics, and the tracker's own byte counts."""
import ctypes
import json
import subprocess
import sys

import hsart
from data_paths import REPO
from hsart._lib import TrackerState


def test_capacity_table_uses_the_trackers_own_sizes(tmp_path):
    (tmp_path / "route").mkdir()
    (tmp_path / "route" / "metrics.json").write_text(json.dumps({"dataset": "route", "frames": 100, "cells": 50}))
    p = subprocess.run([sys.executable, str(REPO / "tools" / "capacity.py"), "--results", str(tmp_path),
                        "--minutes", "1", "--fps", "1"], capture_output=True, text=True, timeout=60)
    assert p.returncode == 0, p.stderr
    rows = [line for line in p.stdout.splitlines() if line.startswith("| route |")]
    assert len(rows) == 4, p.stdout  # 16 bits, then 8, then the working memory's for each
    from hsart.wm import CellStore, WorkingMemoryTracker
    from hsart._lib import Wm
    for row, bits, record in zip(rows[2:], (16, 8), (36 + 4 * 128, 36 + 2 * 128)):
        wm = WorkingMemoryTracker(128, 256, CellStore(), history=60, weight_bits=bits)
        ram = 4 * wm._arena.size + ctypes.sizeof(Wm)
        assert row.endswith(f"| 0.50 | 30: {ram / 1024:,.0f} KiB, {30 * record / 1024:,.0f} KiB |"), row
    rows = rows[:2]
    # 60 frames at 0.5 cells a frame: 30 cells, a history of 60 frames.
    for row, bits, weight_bytes in zip(rows, (16, 8), (4 * 128, 2 * 128)):
        tracker = hsart.Tracker(128, capacity=30, history=60, weight_bits=bits)
        in_ram = 4 * tracker._arena.size + ctypes.sizeof(TrackerState)
        over_map = in_ram - 30 * weight_bytes
        flash = 40 + 30 * (12 + weight_bytes) + 4
        assert row.endswith(f"| 0.50 | 30: {in_ram / 1024:,.0f} KiB / {over_map / 1024:,.0f} KiB, "
                            f"{flash / 1024:,.0f} KiB |"), row


def test_capacity_without_results_says_what_to_run(tmp_path):
    p = subprocess.run([sys.executable, str(REPO / "tools" / "capacity.py"), "--results", str(tmp_path)],
                       capture_output=True, text=True, timeout=60)
    assert p.returncode == 2 and "run tools/results.sh first" in p.stderr
