"""A deterministic synthetic street route, so that the main job needs no download.

    python -m hsart.synth --out DIR [--frames N] [--seed S] [--width W --height H]

The robot drives laps of a rectangular block circuit (several loops), each lap
at its own speed and lane offset. Each frame is rendered procedurally: a sky
gradient, façades of many hues with windows along both sides (anchored to the
world, so a revisit sees the same buildings), trees, a road below the horizon,
passing vehicles (different on every pass) and slowly drifting light. Frames
are streamed one at a time: any length, constant memory. The folder follows
SPEC section 4: images/, positions.csv (frame,x,y in metres), dataset.json.
"""
import argparse
import json
import math
import pathlib
import sys

import numpy as np

BLOCK_W, BLOCK_H = 160.0, 100.0   # the circuit, metres
LAP_SPEEDS = (1.5, 1.3, 1.7, 1.4)  # metres per frame, one per lap (cycled)
LANE_OFFSETS = (0.0, 0.8, -0.6, 0.4)
STREET_HALF_WIDTH = 9.0
BUILDING_M = 11.0
FACADE_HEIGHT_M = 14.0
CAMERA_HEIGHT_M = 1.5


def lap_length():
    return 2 * (BLOCK_W + BLOCK_H)


def position(address):
    """World (x, y) of an arc-length address along the circuit (counter-clockwise from the origin)."""
    a = address % lap_length()
    if a < BLOCK_W:
        return a, 0.0
    a -= BLOCK_W
    if a < BLOCK_H:
        return BLOCK_W, a
    a -= BLOCK_H
    if a < BLOCK_W:
        return BLOCK_W - a, BLOCK_H
    return 0.0, BLOCK_H - (a - BLOCK_W)


def _hash(values, salt):
    """Deterministic pseudo-random floats in [0, 1) from integer arrays."""
    x = (np.asarray(values, dtype=np.uint64) * np.uint64(0x9E3779B97F4A7C15) + np.uint64(salt)) & np.uint64(2**64 - 1)
    x ^= x >> np.uint64(31)
    x = (x * np.uint64(0xBF58476D1CE4E5B9)) & np.uint64(2**64 - 1)
    x ^= x >> np.uint64(29)
    return (x & np.uint64(0xFFFFFF)).astype(np.float64) / float(0x1000000)


def _hsv_to_rgb(h, s, v):
    """Vectorised HSV (all in [0, 1]) to RGB floats in [0, 1]."""
    i = np.floor(h * 6.0) % 6
    f = h * 6.0 - np.floor(h * 6.0)
    p, q, t = v * (1 - s), v * (1 - f * s), v * (1 - (1 - f) * s)
    choices = [(v, t, p), (q, v, p), (p, v, t), (p, q, v), (t, p, v), (v, p, q)]
    out = np.zeros(np.broadcast(h, s, v).shape + (3,))
    for k, (r, g, b) in enumerate(choices):
        mask = i == k
        out[..., 0] = np.where(mask, r, out[..., 0])
        out[..., 1] = np.where(mask, g, out[..., 1])
        out[..., 2] = np.where(mask, b, out[..., 2])
    return out


class Route:
    """The route's frames and positions; frame(t) renders frame t alone (random access, no state)."""

    def __init__(self, frames=1200, seed=7, width=320, height=240):
        self.frames, self.seed, self.width, self.height = frames, seed, width, height
        self.focal = width * 0.6
        self.horizon = height // 2
        self._address = np.zeros(frames)
        self._lap = np.zeros(frames, dtype=int)
        a, lap = 0.0, 0
        for t in range(frames):
            self._address[t], self._lap[t] = a, lap
            a += LAP_SPEEDS[lap % len(LAP_SPEEDS)]
            if a >= (lap + 1) * lap_length():
                lap += 1

    def positions(self):
        """[frames, 2] metres, including the lane offset of each lap."""
        out = np.zeros((self.frames, 2))
        for t in range(self.frames):
            out[t] = position(self._address[t])
        return out

    def _facade(self, side, address, lateral):
        """Colours (RGB float) of façade columns at arc-length addresses; side 0 left, 1 right."""
        building = np.floor(address / BUILDING_M).astype(np.int64) % 100000
        salt = self.seed * 1000 + side * 17
        hue = _hash(building, salt + 1)
        sat = 0.25 + 0.7 * _hash(building, salt + 2)
        val = 0.35 + 0.6 * _hash(building, salt + 3)
        return hue, sat, val

    def frame(self, t):
        """RGB uint8 [height, width, 3] of frame t."""
        w, h, hz = self.width, self.height, self.horizon
        address = self._address[t] % lap_length()  # world-anchored: the same façades every lap
        lap = self._lap[t]
        lane = LANE_OFFSETS[lap % len(LANE_OFFSETS)]
        rng = np.random.default_rng(self.seed * 1_000_003 + t)
        xs = np.arange(w) + 0.5
        rows = np.arange(h)[:, None] + 0.5
        left = xs < w / 2
        tan = np.abs(xs - w / 2) / self.focal + 1e-6
        lateral = np.where(left, STREET_HALF_WIDTH + lane, STREET_HALF_WIDTH - lane)
        depth = lateral / tan                                    # forward metres to the façade
        facade_address = address + depth
        hue, sat, val = np.where(left, 0, 1), 0.0, 0.0
        hl, sl, vl = self._facade(0, facade_address, lateral)
        hr, sr, vr = self._facade(1, facade_address, lateral)
        hue, sat, val = np.where(left, hl, hr), np.where(left, sl, sr), np.where(left, vl, vr)
        # Windows: a darker, bluer grid, by façade position and height.
        top = hz - (FACADE_HEIGHT_M - CAMERA_HEIGHT_M) * self.focal / depth   # row of the roof line
        bottom = hz + CAMERA_HEIGHT_M * self.focal / depth                    # row of the façade foot
        height_m = (hz - rows) * depth / self.focal + CAMERA_HEIGHT_M          # metres above ground
        window = ((facade_address % 3.0) < 1.4) & ((height_m % 3.2) > 1.2) & (height_m > 2.5)
        on_facade = (rows >= top) & (rows < bottom)
        # Trees on the pavement, at world-anchored addresses, in front of the lower façade.
        tree_id = np.floor(facade_address / 23.0).astype(np.int64)
        has_tree = _hash(tree_id * 2 + left, self.seed + 99) < 0.45
        tree_here = has_tree & ((facade_address % 23.0) < 5.0)
        crown = on_facade & tree_here & (height_m > 2.0) & (height_m < 7.0)
        light = 0.8 + 0.2 * math.sin(2 * math.pi * t / 700.0 + self.seed)          # drifting light
        sky_v = 0.75 + 0.2 * (rows / hz)
        H = np.broadcast_to(np.full((h, 1), 0.58), (h, w)).copy()
        S = np.broadcast_to(0.25 + 0.25 * (1 - rows / h), (h, w)).copy()
        V = np.broadcast_to(sky_v, (h, w)).copy()
        H = np.where(on_facade, hue, H)
        S = np.where(on_facade, np.where(window, 0.3, sat), S)
        V = np.where(on_facade, np.where(window, val * 0.45, val), V)
        H = np.where(crown, 0.3 + 0.05 * _hash(tree_id, 5), H)
        S = np.where(crown, 0.7, S)
        V = np.where(crown, 0.45, V)
        road = rows >= np.maximum(bottom, hz)
        H = np.where(road, 0.1, H)
        S = np.where(road, 0.05, S)
        V = np.where(road, 0.35 + 0.1 * (rows / h), V)
        rgb = _hsv_to_rgb(H, S, np.clip(V * light, 0, 1))
        # Passing vehicles: random boxes around the horizon, new on every frame and pass.
        for _ in range(rng.integers(0, 4)):
            cx, size = rng.uniform(0, w), rng.uniform(0.08, 0.3) * h
            x0, x1 = int(max(0, cx - size)), int(min(w, cx + size))
            y0, y1 = int(hz - size * 0.5), int(min(h, hz + size * 0.6))
            rgb[y0:y1, x0:x1] = _hsv_to_rgb(np.array(rng.uniform()), np.array(rng.uniform(0.2, 1.0)),
                                            np.array(rng.uniform(0.3, 1.0)))
        rgb += rng.normal(0, 0.015, rgb.shape)                                    # sensor noise
        return (np.clip(rgb, 0, 1) * 255 + 0.5).astype(np.uint8)

    def __iter__(self):
        for t in range(self.frames):
            yield self.frame(t)


def write_dataset(out, frames=1200, seed=7, width=320, height=240, progress=None):
    """Render the route into a SPEC section 4 folder; returns its path. Streams frame by frame."""
    import cv2
    out = pathlib.Path(out)
    (out / "images").mkdir(parents=True, exist_ok=True)
    route = Route(frames, seed, width, height)
    pos = route.positions()
    for t in range(frames):
        img = route.frame(t)
        if not cv2.imwrite(str(out / "images" / f"{t:06d}.png"), img[:, :, ::-1], [cv2.IMWRITE_PNG_COMPRESSION, 1]):
            raise OSError(f"cannot write {out / 'images'}")
        if progress:
            progress(t + 1, frames)
    with open(out / "positions.csv", "w") as f:
        f.write("frame,x,y\n")
        for t, (x, y) in enumerate(pos):
            f.write(f"{t},{x:.3f},{y:.3f}\n")
    meta = {"name": f"synthetic-route-seed{seed}", "source": "hsart.synth (procedural, deterministic)",
            "licence": "MIT (generated by hsart)", "fps": 10, "frames": frames, "seed": seed,
            "width": width, "height": height, "exclusion_frames": 50, "gt_radius_m": 4.0}
    (out / "dataset.json").write_text(json.dumps(meta, indent=2) + "\n")
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python -m hsart.synth", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", required=True, help="dataset folder to write")
    ap.add_argument("--frames", type=int, default=1200, help="number of frames (default 1200: about 3.5 laps)")
    ap.add_argument("--seed", type=int, default=7, help="world and noise seed (default 7)")
    ap.add_argument("--width", type=int, default=320, help="frame width in pixels (default 320)")
    ap.add_argument("--height", type=int, default=240, help="frame height in pixels (default 240)")
    args = ap.parse_args(argv)
    if args.frames < 1 or args.width < 8 or args.height < 8:
        ap.error("--frames must be >= 1 and --width, --height >= 8")
    write_dataset(args.out, args.frames, args.seed, args.width, args.height)
    print(f"wrote {args.frames} frames to {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
