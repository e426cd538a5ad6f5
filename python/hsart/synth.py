"""A deterministic synthetic street route, so that the main job needs no download.

    python -m hsart.synth --out DIR [--frames N] [--seed S] [--width W --height H]
        [--revisit-speed F] [--lighting-change F] [--colour-cast F]
        [--partial-revisit F] [--aliasing] [--no-revisit] [--blocks N]

The robot drives laps of a rectangular block circuit (160 m x 100 m, a lap is
520 m of driving), each lap at its own speed (1.5, 1.3, 1.7, 1.4 m per frame,
cycled) and lane offset. Each frame is rendered procedurally: a sky gradient,
façades of many hues with windows along both sides (anchored to the world, so
a revisit sees the same buildings), trees, a road below the horizon, passing
vehicles (different on every pass) and slowly drifting light. Frames are
streamed one at a time: any length, constant memory. The folder follows
docs/contract.md section 8: images/, positions.csv (frame,x,y in metres), dataset.json.

Harder routes (none is on by default; without them the route is the one above,
bit for bit). A "pass after the first" is every frame from the second lap on.

  --revisit-speed F    laps 2, 3, ... are all driven at F x the first lap's
                       speed (F x 1.5 m per frame) instead of their own
                       speeds; F in [0.25, 4].
  --lighting-change F  frames of laps 2, 3, ... have their RGB (so their HSV
                       value) multiplied by F: 0.6 is dusk, 1.3 a brighter
                       day; F in [0.1, 2].
  --colour-cast F      frames of laps 2, 3, ... are tinted warm (evening
                       light): RGB multiplied by (1, 1 - 0.2F, 1 - 0.45F);
                       F in (0, 1].
  --partial-revisit F  the second lap drives only the first F of the circuit
                       (0.5: the first 260 m, the bottom and right streets),
                       then the route goes on for good along new streets
                       never seen before: new buildings, a straight street
                       10 km from the circuit (positions there are never
                       within a ground-truth radius of the circuit, and it
                       never returns; speed and lane still change every
                       520 m driven); F in (0, 1].
  --aliasing           perceptual aliasing: the 110 m of façades at addresses
                       22-132 m (bottom street) appear again at 286-396 m (top
                       street, 100 m away), both sides, windows and trees
                       alike; on new streets, likewise within every 520 m.
                       Ground truth stays positional: these are not loops.
  --no-revisit         the same drive unrolled into one straight street of new
                       buildings that never returns: the ground truth is
                       empty, every reported loop is false. Combines with
                       --aliasing only.
  --blocks N           a tour of N blocks, each its own circuit of new
                       buildings 1 km from the next: every lap drives one
                       block, chosen in a pseudo-random order from the seed
                       (each block first in turn, then any), so revisits come
                       after gaps of any length, spread over the whole route
                       (the long route of the working memory, wm.h); N in
                       2..64. Not with --partial-revisit or --no-revisit.

dataset.json records each option given (revisit_speed, lighting_change,
colour_cast, partial_revisit, aliasing, no_revisit, blocks) and the name says which
ones made the route, e.g. synthetic-route-seed7-speed0.8-light0.6.
"""
import argparse
import json
import math
import numbers
import pathlib
import sys

import numpy as np

from .dataset import DatasetError, check_new_folder

BLOCK_W, BLOCK_H = 160.0, 100.0   # the circuit, metres
LAP_SPEEDS = (1.5, 1.3, 1.7, 1.4)  # metres per frame, one per lap (cycled)
LANE_OFFSETS = (0.0, 0.8, -0.6, 0.4)
MAX_SIDE = 4096        # pixels: --width and --height (a frame of 48 MiB at most)
MAX_SEED = 2**32 - 1   # --seed
STREET_HALF_WIDTH = 9.0
BUILDING_M = 11.0
FACADE_HEIGHT_M = 14.0
CAMERA_HEIGHT_M = 1.5
# New streets (--partial-revisit, --no-revisit): a straight street along +x, 10 km
# from the circuit, with façade addresses from 100 laps on (new buildings; a
# multiple of the lap length, so --aliasing places its copies alike there).
NEW_STREET_ORIGIN = (0.0, -10_000.0)
NEW_STREET_ADDRESS = 100 * 2 * (BLOCK_W + BLOCK_H)
# --blocks: block k's façades have addresses from k * 1000 laps on (after the new streets' 100), and its
# circuit lies k km along +x.
BLOCK_ADDRESS = 1000 * 2 * (BLOCK_W + BLOCK_H)
BLOCK_SPACING_M = 1000.0
# --aliasing: façade addresses [286, 396) m of every lap show [22, 132) m (whole buildings 2-11).
ALIAS_SOURCE = (22.0, 132.0)
ALIAS_SHIFT = 264.0
WARM_CAST = np.array([0.0, 0.2, 0.45])   # --colour-cast: RGB *= 1 - F * WARM_CAST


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


def check_size(frames, seed, width, height):
    """Raise ValueError, naming the command-line option, if the route's length, seed or frame size is out of
    range (frames >= 1, seed in [0, MAX_SEED], sides in [8, MAX_SIDE])."""
    for name, value in (("--frames", frames), ("--seed", seed), ("--width", width), ("--height", height)):
        if isinstance(value, bool) or not isinstance(value, numbers.Integral):
            raise ValueError(f"{name} must be a whole number, got {value!r}")
    if frames < 1:
        raise ValueError(f"--frames must be >= 1, got {frames}")
    if not 0 <= seed <= MAX_SEED:
        raise ValueError(f"--seed must be in [0, {MAX_SEED}], got {seed}")
    if not (8 <= width <= MAX_SIDE and 8 <= height <= MAX_SIDE):
        raise ValueError(f"--width and --height must be in [8, {MAX_SIDE}], got {width} x {height}")


def check_options(revisit_speed=None, lighting_change=None, colour_cast=None, partial_revisit=None,
                  aliasing=False, no_revisit=False, blocks=None):
    """Raise ValueError, naming the command-line option, if an option is out of range (None: off)."""
    def within(name, value, low, high, low_open=False):
        if value is None:
            return
        if not (low < value <= high if low_open else low <= value <= high):   # also refuses NaN
            raise ValueError(f"{name} must be in {'(' if low_open else '['}{low:g}, {high:g}], got {value}")
    within("--revisit-speed", revisit_speed, 0.25, 4.0)
    within("--lighting-change", lighting_change, 0.1, 2.0)
    within("--colour-cast", colour_cast, 0.0, 1.0, low_open=True)
    within("--partial-revisit", partial_revisit, 0.0, 1.0, low_open=True)
    if blocks is not None:
        if isinstance(blocks, bool) or not isinstance(blocks, int) or not 2 <= blocks <= 64:
            raise ValueError(f"--blocks must be a whole number in [2, 64], got {blocks}")
        if partial_revisit is not None or no_revisit:
            raise ValueError("--blocks tours circuits: it cannot be combined with --partial-revisit or --no-revisit")
    if no_revisit:
        given = [name for name, value in (("--revisit-speed", revisit_speed), ("--lighting-change", lighting_change),
                                          ("--colour-cast", colour_cast), ("--partial-revisit", partial_revisit))
                 if value is not None]
        if given:
            raise ValueError(f"--no-revisit has no pass after the first: it cannot be combined with {', '.join(given)}")


class Route:
    """The route's frames and positions; frame(t) renders frame t alone (random access, no state).

    The keyword options are those of the command line (module docstring); None or False is off."""

    def __init__(self, frames=1200, seed=7, width=320, height=240, revisit_speed=None, lighting_change=None,
                 colour_cast=None, partial_revisit=None, aliasing=False, no_revisit=False, blocks=None):
        check_size(frames, seed, width, height)
        check_options(revisit_speed, lighting_change, colour_cast, partial_revisit, aliasing, no_revisit, blocks)
        self.blocks = blocks
        self.frames, self.seed, self.width, self.height = frames, seed, width, height
        self.revisit_speed, self.lighting_change, self.colour_cast = revisit_speed, lighting_change, colour_cast
        self.partial_revisit, self.aliasing, self.no_revisit = partial_revisit, bool(aliasing), bool(no_revisit)
        self.focal = width * 0.6
        self.horizon = height // 2
        self._tint = None   # RGB multiplier of every frame from the second lap on
        if lighting_change is not None or colour_cast is not None:
            self._tint = (lighting_change or 1.0) * (1.0 - (colour_cast or 0.0) * WARM_CAST)
        # Driven distance from which the route is on the new streets (inf: never).
        new_from = math.inf
        if no_revisit:
            new_from = 0.0
        elif partial_revisit is not None:
            new_from = (1.0 + partial_revisit) * lap_length()
        self._view = np.zeros(frames)         # the camera's façade address, metres
        self._pos = np.zeros((frames, 2))     # world position, metres
        self._lap = np.zeros(frames, dtype=int)
        a, lap = 0.0, 0                       # driven distance, metres; lap: every lap_length() of driving
        fastest = max(max(LAP_SPEEDS), (revisit_speed or 0.0) * LAP_SPEEDS[0])   # metres a frame
        tour = self.tour(int(frames * fastest / lap_length()) + 2)
        for t in range(frames):
            if a >= new_from:
                s = a - new_from              # metres along the new streets
                self._view[t] = NEW_STREET_ADDRESS + s
                self._pos[t] = NEW_STREET_ORIGIN[0] + s, NEW_STREET_ORIGIN[1]
            else:
                block = tour[lap]
                self._view[t] = block * BLOCK_ADDRESS + a % lap_length()   # world-anchored: the same façades
                x, y = position(a)                                          # every lap of a block
                self._pos[t] = x + block * BLOCK_SPACING_M, y
            self._lap[t] = lap
            if lap >= 1 and revisit_speed is not None:
                a += revisit_speed * LAP_SPEEDS[0]
            else:
                a += LAP_SPEEDS[lap % len(LAP_SPEEDS)]
            if a >= (lap + 1) * lap_length():
                lap += 1

    def tour(self, laps):
        """The block each lap drives: all 0 without --blocks; with it, each block first in turn (from the
        seed's order), then blocks drawn from the seed, so that the gaps between visits vary."""
        if self.blocks is None:
            return [0] * laps
        rng = np.random.default_rng(self.seed + 10_000)
        first = [int(b) for b in rng.permutation(self.blocks)]
        return (first + [int(b) for b in rng.integers(0, self.blocks, max(0, laps - self.blocks))])[:max(laps, 1)]

    def options(self):
        """The options that are on, as dataset.json records them (empty for the default route)."""
        given = {"revisit_speed": self.revisit_speed, "lighting_change": self.lighting_change,
                 "colour_cast": self.colour_cast, "partial_revisit": self.partial_revisit,
                 "aliasing": self.aliasing or None, "no_revisit": self.no_revisit or None, "blocks": self.blocks}
        return {k: v for k, v in given.items() if v is not None}

    def name(self):
        """synthetic-route-seed7, with a tag per option that is on (-speed0.8-light0.6-...)."""
        tags = {"revisit_speed": "speed{:g}", "lighting_change": "light{:g}", "colour_cast": "cast{:g}",
                "partial_revisit": "partial{:g}", "aliasing": "aliasing", "no_revisit": "norevisit",
                "blocks": "blocks{:d}"}
        return "-".join([f"synthetic-route-seed{self.seed}"] + [tags[k].format(v) for k, v in self.options().items()])

    def positions(self):
        """[frames, 2] metres: the street's centre line (lane offsets, within 1 m, are left out)."""
        return self._pos.copy()

    def appearance(self, address):
        """The façade address (metres) whose look the façade at address has: itself, or with
        aliasing, within [286, 396) m of each lap, the one 264 m before."""
        if not self.aliasing:
            return address
        r = np.mod(address, lap_length())
        copy = (r >= ALIAS_SOURCE[0] + ALIAS_SHIFT) & (r < ALIAS_SOURCE[1] + ALIAS_SHIFT)
        return np.where(copy, address - ALIAS_SHIFT, address)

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
        address = self._view[t]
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
        if self.aliasing:
            facade_address = self.appearance(facade_address)   # windows and trees repeat too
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
        if self._tint is not None and lap >= 1:
            rgb *= self._tint                  # the light of a later pass, vehicles included
        rgb += rng.normal(0, 0.015, rgb.shape)                                    # sensor noise
        return (np.clip(rgb, 0, 1) * 255 + 0.5).astype(np.uint8)

    def __iter__(self):
        for t in range(self.frames):
            yield self.frame(t)


def write_dataset(out, frames=1200, seed=7, width=320, height=240, progress=None, **options):
    """Render the route into a docs/contract.md section 8 folder; returns its path. Streams frame by frame.

    options: the keyword options of Route (revisit_speed, lighting_change, colour_cast,
    partial_revisit, aliasing, no_revisit), recorded in dataset.json when on."""
    import cv2
    route = Route(frames, seed, width, height, **options)   # checks the options before writing anything
    out = pathlib.Path(out)
    check_new_folder(out)  # a route written over another would mix their frames
    (out / "images").mkdir(parents=True, exist_ok=True)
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
    meta = {"name": route.name(), "source": "hsart.synth (procedural, deterministic)",
            "licence": "MIT (generated by hsart)", "fps": 10, "frames": frames, "seed": seed,
            "width": width, "height": height, "exclusion_frames": 50, "gt_radius_m": 4.0, **route.options()}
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
    ap.add_argument("--revisit-speed", type=float, metavar="F",
                    help="laps 2, 3, ... at F x the first lap's speed, F in [0.25, 4] (default: each lap its own)")
    ap.add_argument("--lighting-change", type=float, metavar="F",
                    help="RGB (HSV value) of laps 2, 3, ... multiplied by F, F in [0.1, 2] (default: unchanged)")
    ap.add_argument("--colour-cast", type=float, metavar="F",
                    help="warm tint of laps 2, 3, ...: RGB x (1, 1-0.2F, 1-0.45F), F in (0, 1] (default: none)")
    ap.add_argument("--partial-revisit", type=float, metavar="F",
                    help="lap 2 drives only the first F of the circuit, then new streets for good, F in (0, 1]")
    ap.add_argument("--aliasing", action="store_true",
                    help="façades at 286-396 m of the circuit repeat those at 22-132 m (100 m away)")
    ap.add_argument("--no-revisit", action="store_true",
                    help="one straight street of new buildings, never returning: empty ground truth")
    ap.add_argument("--blocks", type=int, metavar="N",
                    help="a tour of N blocks in a pseudo-random order, N in [2, 64] (default: one block)")
    args = ap.parse_args(argv)
    options = {k: getattr(args, k) for k in ("revisit_speed", "lighting_change", "colour_cast", "partial_revisit",
                                             "aliasing", "no_revisit", "blocks")}
    try:
        check_size(args.frames, args.seed, args.width, args.height)
        check_options(**options)
    except ValueError as exc:
        ap.error(str(exc))
    try:
        write_dataset(args.out, args.frames, args.seed, args.width, args.height, **options)
    except DatasetError as exc:
        print(f"python -m hsart.synth: {exc}", file=sys.stderr)
        return 2
    except OSError as exc:
        print(f"python -m hsart.synth: cannot write {args.out}: {exc.strerror or exc}", file=sys.stderr)
        return 2
    print(f"wrote {args.frames} frames to {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
