"""A real recording with its revisit at another speed or in another light, with a stop or sensor noise, or at a
higher frame rate, ground truth carried over.

    python -m hsart.retime SRC --out DIR [--revisit-speed F] [--revisit-gain G]
        [--stop-first N] [--stop-revisit N] [--noise S] [--frame-rate K]

SRC is a dataset folder (docs/contract.md section 8) whose ground truth has a
revisit; DIR is a new or empty folder outside SRC. The recording's first pass
is every frame before its first query frame with a true pair, its revisit
every frame from there on. DIR gets the same frames, decoded and written
again as PNG, with fewer of them on one side, the revisit dimmer, one
frame held, every frame noisier, or blends between them:

  --revisit-speed F  the revisit at F x the first pass's speed, F in
                     [0.5, 2] (default 1): for F > 1 the revisit keeps its
                     frames floor(k x F + 1/2), k = 0, 1, ..., for F < 1 the
                     first pass keeps its frames floor(k / F + 1/2), so the
                     revisit moves F x as far along the first pass a frame.
  --revisit-gain G   the revisit's RGB (so its HSV value) multiplied by G,
                     rounded and clipped to 0..255, G in [0.1, 2] (default
                     1): 0.7 is a dimmer day.
  --stop-first N     the robot stands still for N frames in the middle of
  --stop-revisit N   its first pass, or of its revisit: frame floor(n / 2)
                     of the pass's n kept frames is held, written N more
                     times as it is, N in [0, 1000] (default 0). The held
                     copies are the same place: each has the pairs of the
                     frame it copies, and none with another copy (standing
                     still is no revisit).
  --noise S          every frame through sensor noise, as a camera sees
                     it: every channel of every pixel plus a normal deviate
                     of S levels (8-bit), rounded and clipped to 0..255, S
                     in [0, 50] (default 0); frame i of the copy draws from
                     numpy's default_rng(i), so the copy is the same each
                     run, and a stop's copies differ by their noise only.
  --frame-rate K     the camera at K x the frame rate, K in 1..4 (default
                     1): every frame but the last is followed by K - 1
                     blends toward the next one, (1 - j / K) x it + j / K x
                     the next in RGB, rounded to the nearest (halves to
                     even), j = 1 .. K - 1: both passes in K x the frames.
                     A blend shows the place of its nearer frame (the
                     earlier at a tie), has its pairs, none with another
                     frame of the same place, and the revisit's gain when
                     that frame lies in the revisit; the copy's
                     exclusion_frames is K x the source's (10 without one).
                     With --revisit-gain and --noise only.

At least one of them must change something (a speed that drops a frame, a
gain that changes a pixel value, a stop, noise, a frame rate). Dropping frames is how a robot's
other speed shows in its camera: the places are those of the recording, only
passed in fewer frames. loops.csv keeps every true pair whose two frames are
kept, renumbered (a source with positions.csv only has its ground truth,
positions within gt_radius_m, written out the same way). A pair whose two
frames both lie in the revisit (rtabmap-samples' frames 78 to 83 against 40
to 45) keeps its own relative speed. dataset.json keeps the source's
exclusion_frames (K x it with --frame-rate K), source and licence fields and
records retimed_from, revisit_speed, revisit_gain, stop_first, stop_revisit,
noise, frame_rate, frames and a description; its name says them, e.g.
corridor-revisit1.25x, corridor-gain0.7, corridor-stop20first,
corridor-stop20revisit-noise3 or corridor-rate2x. The source's NOTICE is copied
with its frames. The copy is written into a temporary folder beside DIR and
moved there whole: a failed or interrupted copy (Ctrl-C, SIGTERM) leaves
DIR as it was.
"""
import argparse
import json
import math
import os
import pathlib
import shutil
import signal
import sys
import tempfile

import numpy as np

from .dataset import DEFAULT_EXCLUSION, MAX_EXCLUSION, Dataset, DatasetError, check_new_folder

SPEED_RANGE = (0.5, 2.0)
GAIN_RANGE = (0.1, 2.0)
STOP_MAX = 1000  # frames a stop may add
NOISE_RANGE = (0.0, 50.0)  # sensor noise, 8-bit levels
FRAME_RATE_MAX = 4  # times the source's frame rate
KEPT_FIELDS = ("exclusion_frames", "source", "licence")  # of the source's dataset.json


def check_options(revisit_speed=1.0, revisit_gain=1.0, stop_first=0, stop_revisit=0, noise=0.0, frame_rate=1):
    """ValueError naming the option out of its range (or not a finite number, or a stop or a frame rate not a
    whole number), a frame rate with a speed or a stop, or when none changes anything."""
    for name, value, (low, high) in (("revisit_speed", revisit_speed, SPEED_RANGE),
                                     ("revisit_gain", revisit_gain, GAIN_RANGE),
                                     ("noise", noise, NOISE_RANGE)):
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) \
                or not low <= value <= high:
            raise ValueError(f"{name} must be a number in [{low:g}, {high:g}], got {value!r}")
    for name, value in (("stop_first", stop_first), ("stop_revisit", stop_revisit)):
        if isinstance(value, bool) or not isinstance(value, int) or not 0 <= value <= STOP_MAX:
            raise ValueError(f"{name} must be a whole number of frames in [0, {STOP_MAX}], got {value!r}")
    if isinstance(frame_rate, bool) or not isinstance(frame_rate, int) or not 1 <= frame_rate <= FRAME_RATE_MAX:
        raise ValueError(f"frame_rate must be a whole number in [1, {FRAME_RATE_MAX}], got {frame_rate!r}")
    if frame_rate > 1 and (revisit_speed != 1 or stop_first or stop_revisit):
        raise ValueError("frame_rate combines with revisit_gain and noise only, not with revisit_speed or a stop")
    if revisit_speed == 1 and round(255 * revisit_gain) == 255 and stop_first == stop_revisit == 0 and not noise \
            and frame_rate == 1:
        # then no pixel value changes either
        raise ValueError("nothing to change: give a revisit_speed, a revisit_gain or a frame_rate other than 1, a "
                         "stop or noise")


def revisit_start(gt):
    """The first query frame with a true pair: where the revisit begins. DatasetError when there is none."""
    queries = np.flatnonzero(gt.any(axis=1))
    if queries.size == 0:
        raise DatasetError("the ground truth has no revisit (no query frame with a true pair): nothing to retime")
    return int(queries[0])


def every(start, stop, step):
    """Frames start + floor(k x step + 1/2) below stop, k = 0, 1, ...: step >= 1 keeps one frame in step."""
    kept, k = [], 0
    while start + math.floor(k * step + 0.5) < stop:
        kept.append(start + math.floor(k * step + 0.5))
        k += 1
    return kept


def kept_frames(frames, start, revisit_speed):
    """The source frames the retimed recording keeps, in order (revisit_start's start)."""
    if revisit_speed >= 1:
        return list(range(start)) + every(start, frames, revisit_speed)
    return every(0, start, 1 / revisit_speed) + list(range(start, frames))


def with_stops(kept, start, stop_first, stop_revisit):
    """kept with the middle frame of the first pass's kept frames (those before start) held for stop_first
    more frames, and the middle of the revisit's for stop_revisit: each repeated after itself."""
    held = {}
    for count, side in ((stop_first, [f for f in kept if f < start]), (stop_revisit, [f for f in kept if f >= start])):
        if count and side:
            held[side[len(side) // 2]] = count
    return [f for frame in kept for f in [frame] * (1 + held.get(frame, 0))]


def with_blends(frames, frame_rate):
    """The copy's frames at frame_rate x the rate: (frame, j) for frame j / frame_rate of the way to the next
    one, every frame but the last followed by frame_rate - 1 blends."""
    return [(f, j) for f in range(frames) for j in range(frame_rate if f + 1 < frames else 1)]


def place_of(frame, j, frame_rate):
    """The source frame whose place a blend shows: the nearer one, the earlier at a tie."""
    return frame + (2 * j > frame_rate)


def retimed_pairs(gt, kept):
    """The true pairs (query, reference) of gt whose frames are both kept, in the kept frames' numbering (kept:
    the source frame whose place each frame of the copy shows): a frame kept more than once (a stop, or a
    frame and the blends nearer it) gives each of its copies its pairs, and no pair with another copy."""
    copies = {}
    for i, old in enumerate(kept):
        copies.setdefault(old, []).append(i)
    return sorted((q, r) for old_q, old_r in zip(*np.nonzero(gt)) if old_q in copies and old_r in copies
                  for q in copies[old_q] for r in copies[old_r] if r < q)


def changes_of(start, revisit_speed, revisit_gain, stop_first=0, stop_revisit=0, noise=0.0, frame_rate=1):
    """For each option that changes something, in order: its part of the copy's name (revisitFx, gainG,
    stopNfirst, stopNrevisit, noiseS, rateKx) and its words in the description (start: the revisit's first
    frame)."""
    return [(part, text) for changed, part, text in (
        (revisit_speed != 1, f"revisit{revisit_speed:g}x",
         f"its revisit (frames {start} on) at {revisit_speed:g}x the first pass's speed"),
        (revisit_gain != 1, f"gain{revisit_gain:g}", f"its revisit's light x {revisit_gain:g}"),
        (stop_first, f"stop{stop_first}first", f"a stop of {stop_first} frames in the middle of its first pass"),
        (stop_revisit, f"stop{stop_revisit}revisit", f"a stop of {stop_revisit} frames in the middle of its revisit"),
        (noise, f"noise{noise:g}", f"sensor noise of {noise:g} levels on every frame"),
        (frame_rate > 1, f"rate{frame_rate}x",
         f"{frame_rate} x its frame rate ({frame_rate - 1} blend{'s' if frame_rate > 2 else ''} after every frame but the "
         "last)")) if changed]


def check_target(out, source):
    """DatasetError unless out (a resolved path) is a new or empty folder outside the source folder."""
    root = source.resolve()
    if out == root or root in out.parents:
        raise DatasetError(f"{out} is in the source folder {source}: write the copy elsewhere")
    check_new_folder(out)


def to_pixels(values):
    """8-bit pixels from real values: rounded to the nearest (halves to even), clipped to [0, 255]."""
    return np.clip(np.rint(values), 0, 255).astype(np.uint8)


def write_frames(ds, positions, frame_rate, start, revisit_gain, folder, out, progress, noise=0.0):
    """The copy's frames into folder/images, as PNG; out names the copy in an error. positions: (frame, j) for
    each, source frame `frame`, or j / frame_rate of the way from it to the next (with_blends)."""
    import cv2
    (folder / "images").mkdir()
    decoded = {}  # the last two source frames read: a blend needs the frame after its own

    def read(frame):
        if frame not in decoded:
            path = ds.files[frame]
            image = cv2.imread(str(path), cv2.IMREAD_COLOR)
            if image is None:
                raise DatasetError(f"{path}: OpenCV cannot read this image")
            for old in [f for f in decoded if f < frame - 1]:
                del decoded[old]
            decoded[frame] = image
        return decoded[frame]

    for i, (frame, j) in enumerate(positions):
        target = folder / "images" / f"{i:06d}.png"
        if i > 0 and positions[i - 1] == (frame, j) and not noise:  # a held copy: its PNG again, not encoded again
            shutil.copyfile(folder / "images" / f"{i - 1:06d}.png", target)
        else:
            bgr = read(frame)
            if j:  # a blend toward the next frame
                mixed = (frame_rate - j) * bgr.astype(np.float64) + j * read(frame + 1).astype(np.float64)
                bgr = to_pixels(mixed / frame_rate)
            if revisit_gain != 1 and place_of(frame, j, frame_rate) >= start:  # the light of the pass it shows
                bgr = to_pixels(bgr.astype(np.float64) * revisit_gain)
            seen = bgr
            if noise:
                deviates = np.random.default_rng(i).normal(0.0, noise, bgr.shape)
                seen = to_pixels(bgr + deviates)
            if not cv2.imwrite(str(target), seen, [cv2.IMWRITE_PNG_COMPRESSION, 1]):
                raise OSError(f"cannot write {out}: OpenCV could not write frame {i} as PNG")
        if progress:
            progress(i + 1, len(positions))


def write_retimed(src, out, revisit_speed=1.0, revisit_gain=1.0, progress=None, stop_first=0, stop_revisit=0,
                  noise=0.0, frame_rate=1):
    """The retimed copy of dataset folder src in out (see the module's text); returns its dataset.json as a dict.
    ValueError for options out of range or changing nothing, DatasetError for a source that is no dataset or
    has no revisit, for an out that is not a new or empty folder outside it and for a copy that would change
    nothing, OSError when it cannot be written. out is complete, or as it was: an exception, Ctrl-C among
    them, removes the temporary folder (.NAME.partial.* beside out); only a SIGKILL can leave it."""
    check_options(revisit_speed, revisit_gain, stop_first, stop_revisit, noise, frame_rate)
    ds = Dataset(src)
    start = revisit_start(ds.gt)
    thinned = kept_frames(len(ds), start, revisit_speed)
    if revisit_speed != 1 and len(thinned) == len(ds) and round(255 * revisit_gain) == 255 and \
            stop_first == stop_revisit == 0 and not noise:
        raise DatasetError(f"a revisit speed of {revisit_speed:g} drops no frame of {ds.name}: nothing to change")
    if stop_first and start == 0:  # a revisit from frame 0 on: revisit_start is the first frame with a pair
        raise DatasetError(f"{ds.name} has no first pass before its revisit (frame 0 has a true pair): no stop in it")
    kept = with_stops(thinned, start, stop_first, stop_revisit)
    # check_options: a frame rate comes with no speed and no stop, so kept is then every frame
    positions = with_blends(len(ds), frame_rate) if frame_rate > 1 else [(f, 0) for f in kept]
    places = [place_of(f, j, frame_rate) for f, j in positions]
    out = pathlib.Path(out).resolve()  # "." and a link to a folder are the folder itself
    check_target(out, ds.root)
    changes = changes_of(start, revisit_speed, revisit_gain, stop_first, stop_revisit, noise, frame_rate)
    meta = {"name": "-".join([ds.name] + [part for part, _ in changes]), "retimed_from": ds.name,
            "description": f"{ds.name} with {' and '.join(text for _, text in changes)} (python -m hsart.retime): "
                           f"{len(positions)} frames from its {len(ds)}",
            "revisit_speed": revisit_speed, "revisit_gain": revisit_gain, "stop_first": stop_first,
            "stop_revisit": stop_revisit, "noise": noise, "frame_rate": frame_rate, "frames": len(positions),
            **{k: ds.meta[k] for k in KEPT_FIELDS if k in ds.meta}}
    if frame_rate > 1:  # the same time, in frame_rate x the frames
        meta["exclusion_frames"] = frame_rate * int(ds.meta.get("exclusion_frames", DEFAULT_EXCLUSION))
        if meta["exclusion_frames"] > MAX_EXCLUSION:
            raise DatasetError(f"{ds.name}'s exclusion_frames x {frame_rate} is above {MAX_EXCLUSION}: "
                               "no dataset.json could hold it")
    made = [p for p in [out.parent, *out.parent.parents] if not p.exists()]  # the folders to make above out
    out.parent.mkdir(parents=True, exist_ok=True)
    partial = pathlib.Path(tempfile.mkdtemp(prefix=f".{out.name}.partial.", dir=out.parent))  # one rename
    try:
        write_frames(ds, positions, frame_rate, start, revisit_gain, partial, out, progress, noise)
        with open(partial / "loops.csv", "w") as f:
            f.write("query,reference\n")
            f.writelines(f"{q},{r}\n" for q, r in retimed_pairs(ds.gt, places))
        if (ds.root / "NOTICE").is_file():
            shutil.copyfile(ds.root / "NOTICE", partial / "NOTICE")
        (partial / "dataset.json").write_text(json.dumps(meta, indent=2) + "\n")
        os.chmod(partial, 0o777 & ~_umask())  # mkdtemp makes it 0700; a folder of data is the user's usual
        os.replace(partial, out)  # over an empty folder too
    except BaseException:
        shutil.rmtree(partial, ignore_errors=True)
        for folder in made:  # innermost first: they hold nothing else
            folder.rmdir()
        raise
    return meta


def _umask():
    mask = os.umask(0)
    os.umask(mask)
    return mask


def _terminated(signum, frame):
    raise KeyboardInterrupt


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python -m hsart.retime", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("source", help="dataset folder whose ground truth has a revisit")
    ap.add_argument("--out", required=True, help="the copy's folder: new, or empty, and outside the source")
    ap.add_argument("--revisit-speed", type=float, default=1.0, metavar="F",
                    help=f"the revisit at F x the first pass's speed, F in [{SPEED_RANGE[0]:g}, {SPEED_RANGE[1]:g}] "
                         "(default 1)")
    ap.add_argument("--revisit-gain", type=float, default=1.0, metavar="G",
                    help=f"the revisit's RGB multiplied by G, G in [{GAIN_RANGE[0]:g}, {GAIN_RANGE[1]:g}] (default 1)")
    ap.add_argument("--stop-first", type=int, default=0, metavar="N",
                    help=f"the robot stands still for N frames in the middle of its first pass, N in [0, {STOP_MAX}] "
                         "(default 0)")
    ap.add_argument("--stop-revisit", type=int, default=0, metavar="N",
                    help=f"the robot stands still for N frames in the middle of its revisit, N in [0, {STOP_MAX}] "
                         "(default 0)")
    ap.add_argument("--noise", type=float, default=0.0, metavar="S",
                    help=f"every frame through sensor noise of S levels, S in [{NOISE_RANGE[0]:g}, "
                         f"{NOISE_RANGE[1]:g}] (default 0)")
    ap.add_argument("--frame-rate", type=int, default=1, metavar="K",
                    help=f"the camera at K x the frame rate, K in 1..{FRAME_RATE_MAX}: blends between frames "
                         "(default 1)")
    args = ap.parse_args(argv)
    try:
        check_options(args.revisit_speed, args.revisit_gain, args.stop_first, args.stop_revisit, args.noise,
                      args.frame_rate)
    except ValueError as exc:
        message = str(exc)
        for name in ("revisit_speed", "revisit_gain", "stop_first", "stop_revisit", "noise", "frame_rate"):
            message = message.replace(name, "--" + name.replace("_", "-"))
        ap.error(message)
    # A kill (SIGTERM) unwinds like Ctrl-C, so that the temporary folder goes with it.
    previous = signal.signal(signal.SIGTERM, _terminated)
    try:
        meta = write_retimed(args.source, args.out, args.revisit_speed, args.revisit_gain, None, args.stop_first,
                             args.stop_revisit, args.noise, args.frame_rate)
    except KeyboardInterrupt:
        print(f"hsart.retime: interrupted: {args.out} is as it was", file=sys.stderr)
        return 130
    except DatasetError as exc:
        print(f"hsart.retime: {exc}", file=sys.stderr)
        return 2
    except OSError as exc:
        print(f"hsart.retime: cannot write {args.out}: {exc.strerror}" if exc.strerror else f"hsart.retime: {exc}",
              file=sys.stderr)
        return 2
    finally:
        signal.signal(signal.SIGTERM, previous)
    print(f"wrote {meta['frames']} frames to {args.out} ({meta['name']})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
