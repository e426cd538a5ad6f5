#!/usr/bin/env python3
"""Benchmark (not a test): frames per second of `hsart run` on a 640x480 video,
with decoding and without, beside the Python shim on the same video in the same run.

    .venv/bin/python tools/bench/bench_cli.py [--frames 1000] [--dataset DIR] [--synthetic]
    .venv/bin/python tools/bench/bench_cli.py --history 4096 16384 65536 [--repeat 3] [--compare OTHER_HSART]

The video is MJPG, made from the shared dataset's frames resized to 640x480
and repeated (or, without the dataset, 100 frames of the synthetic route);
with --synthetic, every frame is a distinct frame of the synthetic route, so
the memory grows as on a long drive. The CLI's own --stats
split the time between decoding (OpenCV, incl. BGR->RGB) and the pipeline
(descriptor, memory, loop detection). The peer is hsart.Pipeline fed by
cv2.VideoCapture: the same C core behind Python and numpy.

--history H...: frames per second without decoding with a full history of H
frames, the sequence matcher's cost: each run starts from a snapshot (--load)
whose history is full (a tracker fed the video's descriptors H + 1 times
through the shim, with no candidates scored), so that every frame of the
video scores H - 11 candidates; a run without a full history would average
half as many, and none at all beyond the frames of the video. The peer, in
the same run, is the same CLI with --history 1: every stage but the
candidates' scores. Each configuration runs --repeat times, interleaved, and
keeps its best; --compare measures another hsart binary (a build of an
earlier commit) on the same snapshots and video and prints the ratio.
"""
import argparse
import os
import pathlib
import re
import subprocess
import sys
import tempfile
import time

import cv2

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "python"))
import hsart  # noqa: E402
from hsart.dataset import image_files  # noqa: E402

CLI = ROOT / "build" / "tools" / "cli" / "hsart"


def make_video(path, frames, dataset, synthetic):
    writer = cv2.VideoWriter(str(path), cv2.VideoWriter_fourcc(*"MJPG"), 30, (640, 480))
    if synthetic or not dataset.is_dir():
        # The synthetic route at 640x480: every frame distinct with --synthetic
        # (a long drive whose memory keeps growing), else 100 frames repeated.
        from hsart.synth import Route
        route = Route(frames=frames if synthetic else 100, seed=7, width=640, height=480)
        for i in range(frames):
            writer.write(cv2.cvtColor(route.frame(i % route.frames), cv2.COLOR_RGB2BGR))
    else:
        sources = [cv2.resize(cv2.imread(str(f)), (640, 480), interpolation=cv2.INTER_LINEAR)
                   for f in image_files(dataset)]
        for i in range(frames):
            writer.write(sources[i % len(sources)])
    writer.release()


def stats(cli, args):
    """Frames per second without decoding (the CLI's own --stats) and the cells it ended with."""
    p = subprocess.run([str(cli), "run", *args, "--stats"], capture_output=True, text=True, check=True)
    m = re.search(r"(\d+) cells, (\d+) loops; .* (\d+) frames/s with decoding, (\d+) without", p.stderr)
    return int(m.group(4)), int(m.group(1))


def full_history(video, history, path):
    """A snapshot of the CLI's default tracker with a full history of `history` frames: the video's
    descriptors, in order and again, history + 1 times; no candidate is scored (min_candidates 2^31)."""
    cap = cv2.VideoCapture(str(video))
    describer = hsart.Describer((480, 640, 3))
    descriptors = []
    while True:
        ok, bgr = cap.read()
        if not ok:
            break
        descriptors.append(describer(cv2.cvtColor(bgr, cv2.COLOR_BGR2RGB)))
    tracker = hsart.Tracker(describer.length, history=history, min_candidates=2**31)  # the CLI's defaults
    for i in range(history + 1):
        tracker.process_descriptor(descriptors[i % len(descriptors)])
    path.write_bytes(tracker.save())
    return path


def sweep(args, video, tmp):
    clis = {"hsart run": CLI, **({"compare": args.compare} if args.compare else {})}
    runs = {(name, h): [] for name in clis for h in [1, *args.history]}
    cells = {}
    snapshots = {h: full_history(video, h, pathlib.Path(tmp) / f"history-{h}.bin") for h in args.history}
    for _ in range(args.repeat):  # interleaved: a slow moment of the machine hits every configuration alike
        for (name, h), fps in runs.items():
            load = ["--history", "1"] if h == 1 else ["--load", str(snapshots[h])]
            f, cells[h] = stats(clis[name], [str(video), *load])
            fps.append(f)
    best = {key: max(v) for key, v in runs.items()}
    print(f"{args.frames} frames of 640x480 MJPG, frames/s without decoding (the CLI's --stats), best of "
          f"{args.repeat} interleaved runs; with a full history every frame scores history - 11 candidates "
          f"(length 12, 5 slopes); {cells[args.history[0]]} cells")
    print("history 1: no candidate scored (the peer: describe, memory, candidate layer); matcher: the time per frame "
          "above the peer's")
    head = f"{'history':>8s}"
    for name in clis:
        head += f" | {name + ' frames/s':>20s} {'/ peer':>7s} {'matcher ms':>10s}"
    print(head + (" | hsart run / compare" if args.compare else ""))
    for h in [1, *args.history]:
        line = f"{h:8d}"
        for name in clis:
            fps, peer = best[(name, h)], best[(name, 1)]
            line += f" | {fps:20d} {fps / peer:7.2f} {max(0.0, 1e3 / fps - 1e3 / peer):10.3f}"
        if args.compare:
            line += f" | {best[('hsart run', h)] / best[('compare', h)]:20.2f}"
        print(line)
    first = args.history[0]
    for h in args.history[1:]:
        print(f"hsart run, history {h} against {first}: {h / first:.0f}x the candidates, "
              f"{best[('hsart run', first)] / best[('hsart run', h)]:.2f}x the time per frame")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--frames", type=int, default=1000)
    default = pathlib.Path(os.environ.get("HSART_DATASETS", ROOT.parent / "shared" / "datasets")) / "rtabmap-samples"
    ap.add_argument("--dataset", type=pathlib.Path, default=default)
    ap.add_argument("--synthetic", action="store_true",
                    help="distinct frames of the synthetic route instead of the dataset's, repeated "
                         "(rendering takes about 0.1 s per frame)")
    ap.add_argument("--history", type=int, nargs="+", metavar="H",
                    help="frames per second with a full history of H frames, for each H (see above)")
    ap.add_argument("--repeat", type=int, default=3, help="runs of each --history configuration (the best is kept)")
    ap.add_argument("--compare", type=pathlib.Path, metavar="HSART",
                    help="another hsart binary to measure beside it (--history)")
    args = ap.parse_args()
    if not CLI.exists():
        sys.exit(f"{CLI} not built (meson feature 'opencv')")
    with tempfile.TemporaryDirectory() as tmp:
        video = pathlib.Path(tmp) / "route.avi"
        make_video(video, args.frames, args.dataset, args.synthetic)
        if args.history:
            sweep(args, video, tmp)
            return
        start = time.perf_counter()
        p = subprocess.run([str(CLI), "run", str(video), "--stats", "--capacity", str(args.frames)],
                           capture_output=True, text=True, check=True)
        cli_wall = time.perf_counter() - start
        m = re.search(r"(\d+) frames/s with decoding, (\d+) without", p.stderr)
        with_decoding, without = int(m.group(1)), int(m.group(2))
        memory = re.search(r"(\d+) cells, (\d+) loops", p.stderr)

        cap = cv2.VideoCapture(str(video))
        pipe = hsart.Pipeline((480, 640, 3), capacity=args.frames)
        n, decode_s, pipe_s = 0, 0.0, 0.0
        while True:
            t0 = time.perf_counter()
            ok, bgr = cap.read()
            if not ok:
                break
            rgb = cv2.cvtColor(bgr, cv2.COLOR_BGR2RGB)
            t1 = time.perf_counter()
            pipe.process(rgb)
            t2 = time.perf_counter()
            decode_s, pipe_s, n = decode_s + t1 - t0, pipe_s + t2 - t1, n + 1
    py_with, py_without = n / (decode_s + pipe_s), n / pipe_s
    print(f"{args.frames} frames of 640x480 MJPG, one process each, one thread; "
          f"the CLI ended with {memory.group(1)} cells and reported {memory.group(2)} loops")
    print(f"hsart run : {with_decoding:6d} frames/s with decoding, {without:6d} without "
          f"(wall {cli_wall:.2f} s incl. start-up)")
    print(f"Python    : {py_with:6.0f} frames/s with decoding, {py_without:6.0f} without")
    print(f"ratio CLI / Python: {with_decoding / py_with:.2f} with decoding, {without / py_without:.2f} without")
    print(f"decoding share of the CLI's time: {1 - with_decoding / without:.0%}")


if __name__ == "__main__":
    main()
