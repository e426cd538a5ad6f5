#!/usr/bin/env python3
"""A bounded working memory on a long route (include/hsart/wm.h): loops at the defaults with every cell in
RAM and with working memories of a few sizes, on the same frames.

    python3 tools/working_memory.py [--frames 20000] [--blocks 8] [--slots 64 256 1024] [--markdown]
                                    [--retrieve N] [--anchors N] [--min-recognised N]

The route is python -m hsart.synth's tour of --blocks blocks (160 x 120 frames, seed 7): each lap drives
one block, in a pseudo-random order, so revisits come after gaps of any length, spread over the whole
route; --blocks 1 is the one circuit, lap after lap. Its descriptors are cached in out/working-memory/.
Every tracker runs at the library's defaults but for the exclusion (the synthetic route's 50 frames, as hsart.eval uses) and a history of the whole
route (every revisit can be matched). A loop (t, m) is true when m < t - 50 and frames t and m are within
the route's ground-truth radius (4 m); recall is the true loops over the frames that have an earlier
frame within the radius (docs/contract.md section 9). Per working memory: the cells committed, the
records read and written per frame (the store's traffic), and whether the targets of issue 19 hold at
256 slots: no false loop, recall at least 80 % of the unbounded memory's, at most one read a frame.
Exit 1 when they do not.
"""
import argparse
import pathlib
import sys
import time

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "python"))
import hsart  # noqa: E402
from hsart import synth  # noqa: E402
from hsart.wm import CellStore, WorkingMemoryTracker  # noqa: E402

EXCLUSION, RADIUS_M = 50, 4.0  # the synthetic route's (hsart.synth's dataset.json)
WIDTH, HEIGHT, SEED = 160, 120, 7


def descriptors(route, cache):
    """The route's default descriptors, [frames, 128] uint16, computed once and kept in cache."""
    if cache.is_file():
        return np.load(cache)
    describe = hsart.Describer((HEIGHT, WIDTH))
    out = np.stack([describe(route.frame(t)) for t in range(route.frames)])
    cache.parent.mkdir(parents=True, exist_ok=True)
    np.save(cache, out)
    return out


def revisiting(pos):
    """Per frame: whether an earlier frame, at least EXCLUSION + 1 back, lies within RADIUS_M."""
    out = np.zeros(len(pos), bool)
    for start in range(0, len(pos), 1000):
        t = np.arange(start, min(start + 1000, len(pos)))
        d2 = ((pos[t, None, :] - pos[None, :, :]) ** 2).sum(axis=2)
        out[t] = ((d2 <= RADIUS_M ** 2) & (np.arange(len(pos))[None, :] < t[:, None] - EXCLUSION)).any(axis=1)
    return out


def run(tracker, stream, pos):
    """(loops, true loops, false loops, the false loops' distances in metres) of the tracker over the
    descriptors, and seconds."""
    loops = true = 0
    misses = []
    start = time.perf_counter()
    decisions = [tracker.process_descriptor(d) for d in stream]
    seconds = time.perf_counter() - start
    for decision in hsart.take_back(decisions):  # with the frames a later loop takes back
        if decision.loop:
            t, m = decision.frame, decision.matched_frame
            loops += 1
            distance = float(np.sqrt(((pos[t] - pos[m]) ** 2).sum()))
            if m < t - EXCLUSION and distance <= RADIUS_M:
                true += 1
            else:
                misses.append(distance)
    return loops, true, loops - true, misses, seconds


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--frames", type=int, default=20000, help="frames of the route (default 20000)")
    ap.add_argument("--blocks", type=int, default=8, help="blocks the route tours; 1: the one circuit (default 8)")
    ap.add_argument("--slots", type=int, nargs="+", default=[64, 256, 1024],
                    help="working memories (default 64 256 1024)")
    ap.add_argument("--markdown", action="store_true", help="a Markdown table (docs/performance.md)")
    ap.add_argument("--retrieve", type=int, default=None, help="neighbours brought back (default: the library's)")
    ap.add_argument("--anchors", type=int, default=None, help="most anchors (default: the library's, half the slots)")
    ap.add_argument("--min-recognised", type=int, default=None,
                    help="recognised frames that pass a loop without the trajectory test (default: the library's; "
                         "0: never)")
    ap.add_argument("--backfill", type=int, default=None,
                    help="frames a loop that starts a path may take back (default: the library's; 0: none)")
    args = ap.parse_args(argv)
    route = synth.Route(args.frames, SEED, WIDTH, HEIGHT, blocks=args.blocks if args.blocks != 1 else None)
    stream = descriptors(route, ROOT / "out" / "working-memory" / f"{route.name()}-{args.frames}.npy")
    pos = route.positions()
    positives = int(revisiting(pos).sum())
    options = dict(history=args.frames, exclusion_frames=EXCLUSION, min_recognised=args.min_recognised,
                   backfill=args.backfill)
    rows = []
    unbounded = hsart.Tracker(stream.shape[1], capacity=args.frames, **options)
    loops, true, false, _, seconds = run(unbounded, stream, pos)
    base_recall = true / max(positives, 1)
    rows.append(("all in RAM", unbounded.cells, loops, true, false, base_recall, 1.0, None, None, seconds))
    holds, misses_256 = True, []
    for slots in args.slots:
        tracker = WorkingMemoryTracker(stream.shape[1], slots, CellStore(args.frames), retrieve=args.retrieve,
                                       anchors=args.anchors, **options)
        loops, true, false, misses, seconds = run(tracker, stream, pos)
        recall = true / max(positives, 1)
        ratio = recall / base_recall if base_recall > 0 else 0.0
        reads, writes = tracker.reads / args.frames, tracker.writes / args.frames
        if slots == 256:
            holds = false == 0 and ratio >= 0.8 and reads <= 1.0
            misses_256 = misses
        rows.append((f"{slots} slots", tracker.cells, loops, true, false, recall, ratio, reads, writes, seconds))
    print(f"{route.name()}, {args.frames:,} frames, {positives:,} frames revisit an earlier one "
          f"(exclusion {EXCLUSION}, radius {RADIUS_M:g} m); history {args.frames:,}, the library's defaults")
    head = ("memory", "cells", "loops", "true", "false", "recall", "of all in RAM", "reads a frame", "writes a frame")
    lines = [(name, f"{cells:,}", f"{loops:,}", f"{true:,}", f"{false:,}", f"{recall:.3f}", f"{ratio:.2f}",
              "-" if reads is None else f"{reads:.3f}", "-" if writes is None else f"{writes:.3f}")
             for name, cells, loops, true, false, recall, ratio, reads, writes, _ in rows]
    if args.markdown:
        print("| " + " | ".join(head) + " |")
        print("|---|" + "---:|" * (len(head) - 1))
        for line in lines:
            print("| " + " | ".join(line) + " |")
    else:
        widths = [max(len(h), *(len(line[i]) for line in lines)) for i, h in enumerate(head)]
        for line in [head, *lines]:
            print("  ".join(v.ljust(w) if i == 0 else v.rjust(w) for i, (v, w) in enumerate(zip(line, widths))))
    if 256 in args.slots:
        if misses_256:
            print(f"false loops at 256 slots: the matched frame {min(misses_256):.1f} to {max(misses_256):.1f} m "
                  f"from the query frame (radius {RADIUS_M:g} m)")
        print(f"targets at 256 slots (no false loop, recall >= 0.8 of all in RAM, <= 1 read a frame): "
              f"{'hold' if holds else 'MISSED'}")
    return 0 if holds else 1


if __name__ == "__main__":
    sys.exit(main())
