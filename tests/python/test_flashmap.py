"""python -m hsart.flashmap: a memory or a tracker snapshot as a flash image and as a C array that a
program links and hands to hsart_art_init_map."""
import pathlib
import shutil
import subprocess
import sys

import numpy as np
import pytest

import hsart
from data_paths import REPO
from hsart import flashmap

PROGRAM = r"""
#include <stdio.h>
#include "hsart/map.h"
#include "taught.h"
static uint16_t weights[HSART_ART_WEIGHTS_LENGTH(128, 64)]; /* enough for any map of up to 64 cells */
static hsart_cell_t cells[64];
int main(void)
{
    hsart_art_t art;
    hsart_art_config_t c = hsart_art_config_default();
    c.capacity = 64;
    int status = hsart_art_init_map(&art, &c, hsart_taught_map, hsart_taught_map_size, weights,
                                    sizeof weights / sizeof weights[0], cells, 64);
    printf("%d %u %u\n", status, (unsigned)art.map_cells, (unsigned)art.frames);
    return status != HSART_OK;
}
"""


def run_flashmap(*args):
    return subprocess.run([sys.executable, "-m", "hsart.flashmap", *map(str, args)], capture_output=True,
                          text=True, timeout=60)


def taught_tracker(frames=60):
    rng = np.random.default_rng(5)
    tracker = hsart.Tracker(128, capacity=64, history=256)
    places = rng.integers(0, 65535 // 128, size=(20, 128)).astype(np.uint16)
    for f in range(frames):
        tracker.process_descriptor(places[(f * 2 // 3) % 20])
    return tracker


def test_a_memory_blob_is_written_as_it_is(tmp_path):
    blob = taught_tracker().memory_blob()
    (tmp_path / "m.hsart").write_bytes(blob)
    p = run_flashmap(tmp_path / "m.hsart", "--image", tmp_path / "map.bin")
    assert p.returncode == 0, p.stderr
    assert (tmp_path / "map.bin").read_bytes() == blob
    assert "cells of dim 128" in p.stdout


def test_a_tracker_snapshot_gives_its_memory(tmp_path):
    tracker = taught_tracker()
    assert flashmap.memory_blob(tracker.save()) == tracker.memory_blob()


@pytest.mark.skipif(shutil.which("gcc") is None, reason="needs gcc")
def test_the_c_array_links_into_a_program_and_maps(tmp_path):
    tracker = taught_tracker()
    (tmp_path / "t.hsart").write_bytes(tracker.save())
    p = run_flashmap(tmp_path / "t.hsart", "--c", tmp_path / "taught.c")
    assert p.returncode == 0, p.stderr
    (tmp_path / "main.c").write_text(PROGRAM)
    exe = tmp_path / "main"
    library = hsart.library_path()
    subprocess.run(["gcc", "-std=c99", "-Wall", "-Wextra", "-pedantic", "-Werror", f"-I{REPO / 'include'}",
                    f"-I{tmp_path}", str(tmp_path / "main.c"), str(tmp_path / "taught.c"), library,
                    f"-Wl,-rpath,{pathlib.Path(library).resolve().parent}", "-o", str(exe)], check=True)
    out = subprocess.run([str(exe)], capture_output=True, text=True).stdout.split()
    memory = hsart.VisualMemory.from_bytes(tracker.memory_blob())
    assert out == ["0", str(len(memory)), str(memory.frames)]


def test_bad_inputs_are_named(tmp_path):
    (tmp_path / "notes.txt").write_text("not a map")
    p = run_flashmap(tmp_path / "notes.txt")
    assert p.returncode == 2 and "no HSAM magic" in p.stderr
    p = run_flashmap(tmp_path / "missing.hsart")
    assert p.returncode == 2 and "cannot read" in p.stderr
    blob = bytearray(taught_tracker().memory_blob())
    blob[60] ^= 1
    (tmp_path / "bad.hsart").write_bytes(blob)
    p = run_flashmap(tmp_path / "bad.hsart")
    assert p.returncode == 2 and "HSART_ERR_CRC_MISMATCH" in p.stderr
    (tmp_path / "good.hsart").write_bytes(taught_tracker().memory_blob())
    p = run_flashmap(tmp_path / "good.hsart", "--name", "2bad")
    assert p.returncode == 2 and "not a C identifier" in p.stderr
    p = run_flashmap(tmp_path / "good.hsart", "--c", tmp_path / "map.txt")
    assert p.returncode == 2 and "must end in .c" in p.stderr
