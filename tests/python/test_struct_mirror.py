"""The shim's ctypes mirrors of the C structs (python/hsart/_lib.py) have C's sizes and field offsets, as the
build tree's tests/layout_probe prints them (its sizes, and the offsets of the fields it names)."""
import ctypes
import importlib
import os
import pathlib
import subprocess

import pytest

from data_paths import REPO

_lib = importlib.import_module("hsart._lib")  # the module: the package binds the name to its library

PROBE = pathlib.Path(os.environ.get("HSART_LAYOUT_PROBE", REPO / "build" / "tests" / "layout_probe"))
MIRRORS = {"hsart_image_t": _lib.Image, "hsart_describe_config_t": _lib.DescribeConfig,
           "hsart_art_config_t": _lib.ArtConfig, "hsart_cell_t": _lib.Cell, "hsart_art_t": _lib.Art,
           "hsart_art_result_t": _lib.ArtResult, "hsart_loop_config_t": _lib.LoopConfig,
           "hsart_loop_cell_t": _lib.LoopCell, "hsart_loop_t": _lib.Loop, "hsart_loop_decision_t": _lib.LoopDecision,
           "hsart_seq_config_t": _lib.SeqConfig, "hsart_seq_cell_t": _lib.SeqCell, "hsart_seq_t": _lib.Seq,
           "hsart_seq_decision_t": _lib.SeqDecision, "hsart_tracker_config_t": _lib.TrackerConfig,
           "hsart_tracker_t": _lib.TrackerState, "hsart_tracker_decision_t": _lib.TrackerDecision}


@pytest.mark.skipif(not PROBE.exists(), reason=f"{PROBE} not built (meson option tests)")
def test_the_mirrors_have_the_c_layout():
    lines = subprocess.run([str(PROBE)], capture_output=True, text=True, check=True).stdout.splitlines()
    checked = set()
    for line in lines:
        name, value = line.rsplit(" ", 1)
        struct, _, field = name.partition(".")
        if struct not in MIRRORS:
            continue
        mirror = MIRRORS[struct]
        got = getattr(mirror, field).offset if field else ctypes.sizeof(mirror)
        assert got == int(value), f"{name}: the shim's {mirror.__name__} has {got}, C {value}"
        checked.add(struct)
    assert checked == set(MIRRORS)  # every mirror has its size checked
