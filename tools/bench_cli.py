#!/usr/bin/env python3
"""Benchmark (not a test): frames per second of `hsart run` on a 640x480 video,
with decoding and without, beside the Python shim on the same video in the same run.

    .venv/bin/python tools/bench_cli.py [--frames 1000] [--dataset DIR] [--synthetic]

The video is MJPG, made from the shared dataset's frames resized to 640x480
and repeated (or, without the dataset, 100 frames of the synthetic route);
with --synthetic, every frame is a distinct frame of the synthetic route, so
the memory grows as on a long drive. The CLI's own --stats
split the time between decoding (OpenCV, incl. BGR->RGB) and the pipeline
(descriptor, memory, loop detection). The peer is hsart.Pipeline fed by
cv2.VideoCapture: the same C core behind Python and numpy.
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

ROOT = pathlib.Path(__file__).resolve().parent.parent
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


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--frames", type=int, default=1000)
    default = pathlib.Path(os.environ.get("HSART_DATASETS", ROOT.parent / "shared" / "datasets")) / "rtabmap-samples"
    ap.add_argument("--dataset", type=pathlib.Path, default=default)
    ap.add_argument("--synthetic", action="store_true",
                    help="distinct frames of the synthetic route instead of the dataset's, repeated "
                         "(rendering takes about 0.1 s per frame)")
    args = ap.parse_args()
    if not CLI.exists():
        sys.exit(f"{CLI} not built (meson feature 'opencv')")
    with tempfile.TemporaryDirectory() as tmp:
        video = pathlib.Path(tmp) / "route.avi"
        make_video(video, args.frames, args.dataset, args.synthetic)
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
