"""tools/gt_alignment.py: where the raw descriptors and the tracker put a revisit, against its ground truth."""
import importlib.util
import subprocess
import sys

import numpy as np
import pytest

from data_paths import REPO, datasets_root

SPEC = importlib.util.spec_from_file_location("gt_alignment", REPO / "tools" / "gt_alignment.py")
sys.path.insert(0, str(REPO / "tools"))  # its own import of tools/recordings.py
gt_alignment = importlib.util.module_from_spec(SPEC)
SPEC.loader.exec_module(gt_alignment)


def test_only_odd_windows_of_consecutive_frames_have_a_centre():
    gt = np.zeros((10, 10), dtype=bool)
    gt[5, 1:4] = True   # 1 2 3: centre 2, half-width 1
    gt[6, 0:2] = True   # 0 1: an even window, clipped at the start
    gt[7, [1, 3, 4]] = True  # not consecutive
    gt[8, 4] = True     # one frame: itself, half-width 0
    assert gt_alignment.windowed_queries(gt) == {5: (2, 1), 8: (4, 0)}


def test_a_revisit_copied_frame_for_frame_is_found_at_its_first_pass_frame():
    rng = np.random.default_rng(3)
    first = rng.integers(0, 65536, size=(30, 16))
    revisit = first + rng.integers(-40, 40, size=first.shape)  # the same places, a little noise
    descriptors = np.vstack([first, revisit]).astype(np.uint16)
    nearest, sequence = gt_alignment.raw_estimates(descriptors, exclusion=5, length=4)
    for t in range(33, 60):
        assert nearest[t] == t - 30 and sequence[t] == t - 30, t
    # no candidate older than the exclusion: none; too few frames for a sequence of 4: none
    assert nearest[5] == -1 and sequence[5] == -1
    assert nearest[6] == 0 and sequence[6] == -1


def test_the_command_prints_a_row_per_recording_and_refuses_a_bad_length():
    corridor = datasets_root() / "corridor"
    if not (corridor / "images").is_dir():
        pytest.skip(f"{corridor} not found")
    tool = [sys.executable, str(REPO / "tools" / "gt_alignment.py")]
    out = subprocess.run(tool + [str(corridor), "--markdown"], capture_output=True, text=True, check=True).stdout
    rows = [line for line in out.splitlines() if line.startswith("| corridor |")]
    assert len(rows) == 1
    # queries, mean offset, within per estimate: three estimates after the name and the query count
    cells = [c.strip() for c in rows[0].strip("|").split("|")]
    assert len(cells) == 5 and int(cells[1]) > 0
    bad = subprocess.run(tool + [str(corridor), "--length", "0"], capture_output=True, text=True)
    assert bad.returncode == 2 and "--length must be at least 1" in bad.stderr
