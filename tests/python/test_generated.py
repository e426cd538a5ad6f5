"""Committed generated files are what their generators write."""
import subprocess
import sys

import pytest

from conftest import dataset_path
from data_paths import REPO


def check(*args):
    p = subprocess.run([sys.executable, *map(str, args), "--check"], capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stdout + p.stderr


def test_firmware_frames_are_current():
    pytest.importorskip("cv2")
    check(REPO / "examples" / "firmware" / "gen_frames.py", "--dataset", dataset_path("rtabmap-samples"))


def test_the_library_still_writes_the_committed_v1_blob():
    """Version 1 is the current format. A version 2 ends this test, never the blob:
    test_persist.py keeps loading it."""
    check(REPO / "tools" / "gen" / "gen_persist_v1.py")
