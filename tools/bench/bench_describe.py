#!/usr/bin/env python3
"""Benchmark (not a test): hsart.describe against OpenCV on 640x480 frames.

The peer, measured in the same process on one thread: cv2.cvtColor(BGR2HSV)
of the attention window, then cv2.calcHist of the 8 x 4 hue x saturation bins
over each of the four patches (what the paper's pipeline would do with
OpenCV). Prints milliseconds per frame and the ratio hsart / OpenCV
(below 1.0: hsart is faster; issue 18's target is 0.4 on the development
VM). --format gives hsart the same frames in another pixel format (rgb565:
the frames rounded to 5-6-5 bits), against the same BGR peer. On x86 the
library bins with AVX2 when the CPU has it (the line "cpu avx2" says), SSE2
otherwise.

    .venv/bin/python tools/bench/bench_describe.py [--frames N] [--repeat R] [--format F]
"""
import argparse
import pathlib
import time

import cv2
import numpy as np

import hsart


def frames(n, seed=1):
    """Real-looking 640x480 content: dataset frames resized if present, else smooth random colour fields."""
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(n):
        small = rng.integers(0, 256, (12, 16, 3), dtype=np.uint8)
        img = cv2.resize(small, (640, 480), interpolation=cv2.INTER_CUBIC)
        img = cv2.add(img, rng.integers(0, 24, img.shape, dtype=np.uint8))
        out.append(img)
    return out


def opencv_describe(bgr):
    window = bgr[: bgr.shape[0] // 2]
    hsv = cv2.cvtColor(window, cv2.COLOR_BGR2HSV)
    h, w = hsv.shape[:2]
    hists = []
    for j in range(2):
        for i in range(2):
            patch = hsv[j * h // 2:(j + 1) * h // 2, i * w // 2:(i + 1) * w // 2]
            hist = cv2.calcHist([patch], [0, 1], None, [8, 4], [0, 180, 0, 256])
            hists.append(hist.ravel() / (patch.shape[0] * patch.shape[1]))
    return np.concatenate(hists)


def convert(bgr, pixel_format):
    """The BGR frame in another of hsart's pixel formats (rgb565 as little-endian uint16 words)."""
    if pixel_format == "bgr":
        return bgr
    if pixel_format == "rgb565":
        b, g, r = (bgr[..., i].astype(np.uint16) for i in range(3))
        return np.ascontiguousarray(((r >> 3) << 11) | ((g >> 2) << 5) | (b >> 3))
    code = {"rgb": cv2.COLOR_BGR2RGB, "rgba": cv2.COLOR_BGR2RGBA, "bgra": cv2.COLOR_BGR2BGRA}[pixel_format]
    return np.ascontiguousarray(cv2.cvtColor(bgr, code))


def cpu_has_avx2():
    """'yes' or 'no' from /proc/cpuinfo's flags, 'unknown' where there is none (not Linux)."""
    try:
        text = pathlib.Path("/proc/cpuinfo").read_text()
    except OSError:
        return "unknown"
    return "yes" if " avx2" in text else "no"


def best_time(fn, images, repeat):
    best = float("inf")
    for _ in range(repeat):
        start = time.perf_counter()
        for img in images:
            fn(img)
        best = min(best, (time.perf_counter() - start) / len(images))
    return best


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--frames", type=int, default=20)
    ap.add_argument("--repeat", type=int, default=7)
    ap.add_argument("--format", default="bgr", choices=["bgr", "rgb", "rgba", "bgra", "rgb565"],
                    help="pixel format hsart reads (OpenCV always reads BGR)")
    args = ap.parse_args()
    cv2.setNumThreads(1)
    images = frames(args.frames)
    ours = [convert(im, args.format) for im in images]
    describer = hsart.Describer(ours[0].shape, pixel_format=args.format)
    out = np.empty(describer.length, np.uint16)
    t_hsart = best_time(lambda im: describer(im, out), ours, args.repeat)
    t_cv = best_time(opencv_describe, images, args.repeat)
    print(f"640x480 {args.format.upper()} (OpenCV: BGR), default config (8x4 bins, 2x2 grid, upper half), "
          f"one thread, best of {args.repeat}; cpu avx2: {cpu_has_avx2()}")
    print(f"hsart.describe        {t_hsart * 1e3:8.3f} ms/frame  ({t_hsart * 1e9 / (640 * 240):.2f} ns/pixel)")
    print(f"cv2 cvtColor+calcHist {t_cv * 1e3:8.3f} ms/frame")
    print(f"ratio hsart/opencv    {t_hsart / t_cv:8.3f}  (target <= 0.4)")


if __name__ == "__main__":
    main()
