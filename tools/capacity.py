#!/usr/bin/env python3
"""Capacity planning: view cells per frame on each recording, and the RAM and flash of a tracker for a
drive of N minutes at F frames per second, with every cell in RAM or with the cells in a taught map
(include/hsart/map.h: a tracker over a map keeps only the map cells' metadata and loop state in RAM).

    tools/results.sh                      # writes out/results/<recording>/metrics.json
    python3 tools/capacity.py [--results out/results] [--minutes 10 60] [--fps 5] [--length 12]
                              [--weight-bits 16 8]

A recording's rate is its cells over its frames at the defaults (capacity = frames, so the memory never
fills). A drive of N minutes at F frames/s then needs rate * N * 60 * F cells (rounded up), and its history
holds the whole drive (every frame can be matched, 10 bytes a frame). The byte counts are the C library's
own (hsart_tracker_arena_words, hsart_tracker_map_arena_words, sizeof(hsart_tracker_t), the blob size of
HSART_PERSIST_BLOB_SIZE and HSART_PERSIST_BLOB8_SIZE), at dim 128, one table for each weight format (16-
and 8-bit weights, docs/contract.md section 4.6); then, for each format, a working memory of --slots slots
(include/hsart/wm.h, hsart_wm_arena_words, hsart_wm_record_bytes): its RAM, fixed but for the history, and
the store's bytes for the drive's cells.
"""
import argparse
import ctypes
import json
import math
import pathlib
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "python"))
from hsart._lib import TrackerConfig, TrackerState, Wm, check, lib  # noqa: E402

DIM = 128


def recordings(results):
    """(name, frames, cells) of every metrics.json under results, by name."""
    rows = []
    for path in sorted(pathlib.Path(results).glob("*/metrics.json")):
        m = json.loads(path.read_text())
        rows.append((m["dataset"], int(m["frames"]), int(m["cells"])))
    return rows


def tracker_config(capacity, history, length, weight_bits):
    """The library's default tracker configuration with these four values."""
    cfg = lib.hsart_tracker_config_default()
    cfg.memory.capacity = capacity
    cfg.memory.weight_bits = weight_bits
    cfg.sequence.length = length
    cfg.history = history
    return cfg


def tracker_bytes(cells, history, length, weight_bits=16):
    """(RAM with every cell in RAM, RAM over a map holding every cell, the map's flash) in bytes."""
    cfg = tracker_config(cells, history, length, weight_bits)
    words, map_words = ctypes.c_size_t(), ctypes.c_size_t()
    check(lib.hsart_tracker_arena_words(ctypes.byref(cfg), ctypes.byref(words)), "capacity")
    # Every cell in the map: its weights stay in flash.
    check(lib.hsart_tracker_map_arena_words(ctypes.byref(cfg), cells, ctypes.byref(map_words)), "capacity")
    in_ram = 4 * words.value + ctypes.sizeof(TrackerState)
    over_map = 4 * map_words.value + ctypes.sizeof(TrackerState)
    weight_bytes = 2 * DIM * (2 if weight_bits == 16 else 1)
    flash = 40 + cells * (12 + weight_bytes) + 4  # HSART_PERSIST_BLOB_SIZE (BLOB8_SIZE for 8 bits)(dim, cells)
    return in_ram, over_map, flash


def working_memory_bytes(slots, cells, history, length, weight_bits=16):
    """(RAM of a working-memory tracker of `slots` slots, its store for `cells` cells) in bytes (wm.h)."""
    cfg = tracker_config(slots, history, length, weight_bits)
    words, record = ctypes.c_size_t(), ctypes.c_size_t()
    check(lib.hsart_wm_arena_words(ctypes.byref(cfg), ctypes.byref(words)), "capacity")
    check(lib.hsart_wm_record_bytes(ctypes.byref(cfg), ctypes.byref(record)), "capacity")
    return 4 * words.value + ctypes.sizeof(Wm), cells * record.value


def print_table(title, what, rows, args, cell, with_counts=False):
    """One Markdown table: a row a recording, a column a drive length, cell(cells, drive frames) its text."""
    print(f"{title}, sequences of {args.length}, {args.fps:g} frames/s; history: the whole drive")
    counts = "frames | cells | " if with_counts else ""
    print(f"| recording | {counts}cells per frame | " + " | ".join(f"{m:g} min: {what}" for m in args.minutes) + " |")
    print("|---|" + "---|" * (3 if with_counts else 1) + "---|" * len(args.minutes))
    for name, frames, cells in rows:
        rate = cells / frames
        cols = []
        for minutes in args.minutes:
            drive = math.ceil(minutes * 60 * args.fps)
            need = math.ceil(rate * drive)
            cols.append(f"{need:,}: {cell(need, drive)}")
        known = f"{frames:,} | {cells:,} | " if with_counts else ""
        print(f"| {name} | {known}{rate:.2f} | " + " | ".join(cols) + " |")
    print()


def kib(n):
    return f"{n / 1024:,.0f} KiB" if n < 10 * 1024 * 1024 else f"{n / 1024 / 1024:,.1f} MiB"


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--results", type=pathlib.Path, default=ROOT / "out" / "results",
                        help="the folder tools/results.sh writes (default out/results)")
    parser.add_argument("--minutes", type=float, nargs="+", default=[10, 60], help="drive lengths (default 10 60)")
    parser.add_argument("--fps", type=float, default=5, help="frames per second (default 5)")
    parser.add_argument("--length", type=int, default=12, help="sequence length (default 12)")
    parser.add_argument("--weight-bits", type=int, nargs="+", default=[16, 8], choices=(16, 8),
                        help="weight formats, one table each (default 16 8)")
    parser.add_argument("--slots", type=int, default=256,
                        help="the working memory of the bounded tables (include/hsart/wm.h; default 256)")
    args = parser.parse_args(argv)
    rows = recordings(args.results)
    if not rows:
        parser.exit(2, f"capacity: no */metrics.json under {args.results}: run tools/results.sh first\n")
    if args.fps <= 0 or any(m <= 0 for m in args.minutes) or not 1 <= args.length <= 64:
        parser.error("--fps and --minutes must be positive, --length in 1..64")
    for bits in args.weight_bits:
        print_table(f"tracker of dim {DIM}, {bits}-bit weights", "cells, RAM all in RAM / over a map, map flash",
                    rows, args, lambda cells, drive, b=bits: "{} / {}, {}".format(
                        *map(kib, tracker_bytes(cells, drive, args.length, b))), with_counts=True)
    for bits in args.weight_bits:
        print_table(f"working memory of {args.slots} slots (wm.h), {bits}-bit weights", "cells, RAM, store", rows,
                    args, lambda cells, drive, b=bits: "{}, {}".format(
                        *map(kib, working_memory_bytes(args.slots, cells, drive, args.length, b))))
    return 0


if __name__ == "__main__":
    sys.exit(main())
