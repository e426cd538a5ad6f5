#!/usr/bin/env python3
"""Benchmark (not a test): hsart.describe against OpenCV on 640x480 frames.

The peer, measured in the same process on one thread: cv2.cvtColor(BGR2HSV)
of the attention window, then cv2.calcHist of the 8 x 4 hue x saturation bins
over each of the four patches (what the paper's pipeline would do with
OpenCV). Prints milliseconds per frame and the ratio hsart / OpenCV
(below 1.0: hsart is faster).

    .venv/bin/python tools/bench_describe.py [--frames N] [--repeat R]
"""
import argparse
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
    args = ap.parse_args()
    cv2.setNumThreads(1)
    images = frames(args.frames)
    describer = hsart.Describer(images[0].shape, pixel_format="bgr")
    out = np.empty(describer.length, np.uint16)
    t_hsart = best_time(lambda im: describer(im, out), images, args.repeat)
    t_cv = best_time(opencv_describe, images, args.repeat)
    print(f"640x480 BGR, default config (8x4 bins, 2x2 grid, upper half), one thread, best of {args.repeat}")
    print(f"hsart.describe        {t_hsart * 1e3:8.3f} ms/frame  ({t_hsart * 1e9 / (640 * 240):.2f} ns/pixel)")
    print(f"cv2 cvtColor+calcHist {t_cv * 1e3:8.3f} ms/frame")
    print(f"ratio hsart/opencv    {t_hsart / t_cv:8.3f}  (target <= 1.0)")


if __name__ == "__main__":
    main()
