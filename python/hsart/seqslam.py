"""SeqSLAM baseline: sequence matching of small patch-normalised images.

A baseline for the evaluation harness, written in numpy from the description
in M. Milford and G. Wyeth, "SeqSLAM: Visual route-based navigation for sunny
summer days and stormy winter nights", ICRA 2012. It runs on one recording:
for query frame t every frame r < t - exclusion_frames is a candidate
reference, as for the harness's other baselines.

Steps (the function doing each in brackets):
  1. [preprocess] grey, resize to size = (width, height) pixels with area
     averaging, then patch normalisation: within each patch x patch block,
     subtract the block's mean and divide by its standard deviation.
  2. [difference_matrix] D[t, r] = mean absolute difference of the two
     preprocessed images (unitless: pixels are in block-std units).
  3. [enhance] local contrast enhancement: each D[t, r] becomes a z-score
     against D[t, r'] for the candidates r' within +-window of r.
  4. [sequence_scores] velocity search: S[t, r] = lowest sum of enhanced
     differences along straight trajectories through (t - i, r - v*i),
     i = 0..length-1, for each slope v in slopes (reference frames per
     query frame).
  5. [detect_preprocessed] per query, best reference r* = argmin S[t, :];
     score = margin of the best over the second best outside +-window of r*.
     It runs steps 2 to 4 one query row at a time, with the same results as
     the functions' [N, N] matrices and memory for length rows.

Defaults: 64x32 pixels, patch 8, window 10 (both the contrast-enhancement
neighbourhood and the uniqueness window, R_window), length 10 (d_s), slopes
0.8..1.25. They follow the defaults OpenSeqSLAM (Suenderhauf 2013) publishes
for the paper's method: 64x32, patch side 8, R_window 10, d_s 10, v from 0.8
to 1.2 in steps of 0.1. The one change is the top slope, 1.25 = 1/0.8 instead
of 1.2, so that slowing down and speeding up by the same factor are both
covered. Where the paper accepts a match when the best/second-best ratio is
below a fixed threshold, here the margin is returned as a score (higher is
better) and the harness sweeps the threshold.
"""
import math
import numbers

import numpy as np

from . import _args

STD_FLOOR = 1e-6    # the smallest std enhance() divides by (units of D)
FLAT_PATCH = 1e-4   # a patch whose std (grey levels, 0..255) is below this is flat: it becomes zeros
_BLOCK_ELEMENTS = 1 << 23   # difference_matrix's temporary, in float32 elements (32 MiB)
_ROWS = 256                 # enhance() works on this many query rows at a time


def _size(size):
    if not (isinstance(size, (tuple, list)) and len(size) == 2):
        raise ValueError(f"size must be a (width, height) pair, got {size!r}")
    return _args.integer("size[0] (width)", size[0], 1), _args.integer("size[1] (height)", size[1], 1)


def _patch(patch, size):
    patch = _args.integer("patch", patch, 1)
    w, h = size
    # Whole patches only, so that every pixel is normalised over the same number of pixels.
    if w % patch or h % patch:
        raise ValueError(f"patch must divide both sides of size {w}x{h}, got {patch}")
    return patch


def _slopes(slopes):
    try:
        values = [float(v) for v in slopes]
    except TypeError:
        raise ValueError(f"slopes must be a sequence of positive numbers, got {slopes!r}") from None
    if not values or any(isinstance(v, bool) or not isinstance(v, numbers.Real) for v in slopes):
        raise ValueError(f"slopes must be a non-empty sequence of positive numbers, got {slopes!r}")
    if any(not math.isfinite(v) or v <= 0 for v in values):
        raise ValueError(f"slopes must all be finite and > 0, got {values}")
    return values


def preprocess(img, size=(64, 32), patch=8):
    """One frame as SeqSLAM compares it: float32 [height, width], patch-normalised.

    img: RGB [H, W, 3] or grey [H, W], uint8 or float in 0..255. It is turned
    grey (ITU-R 601 weights), resized to size = (width, height) with
    cv2.INTER_AREA, and each patch x patch block is mapped to mean 0 and std 1
    (population std); a block flatter than FLAT_PATCH grey levels becomes 0.
    patch must divide both width and height.
    """
    import cv2  # lazily: the rest of the module works without OpenCV
    w, h = _size(size)
    patch = _patch(patch, (w, h))
    img = np.asarray(img)
    if img.ndim not in (2, 3) or (img.ndim == 3 and img.shape[2] != 3) or img.size == 0:
        raise ValueError(f"img must be a non-empty RGB [H, W, 3] or grey [H, W] array, got shape {img.shape}")
    grey = img.astype(np.float32)   # float throughout: no rounding to uint8 before the resize
    if grey.ndim == 3:
        grey = cv2.cvtColor(grey, cv2.COLOR_RGB2GRAY)
    small = cv2.resize(grey, (w, h), interpolation=cv2.INTER_AREA).astype(np.float64)
    blocks = small.reshape(h // patch, patch, w // patch, patch)
    mean = blocks.mean(axis=(1, 3), keepdims=True)
    std = blocks.std(axis=(1, 3), keepdims=True)
    out = np.where(std > FLAT_PATCH, (blocks - mean) / np.maximum(std, FLAT_PATCH), 0.0)
    return out.reshape(h, w).astype(np.float32)


def difference_matrix(pre):
    """D[t, r] = mean over pixels of |pre[t] - pre[r]|, float64 [N, N].

    pre: [N, ...] preprocessed frames (any trailing shape, flattened). D is
    symmetric with a zero diagonal; for patch-normalised frames its values are
    about 0..2 (two unrelated frames give about 2/sqrt(pi) = 1.13).
    """
    x = np.asarray(pre, dtype=np.float32)
    if x.ndim < 2 or x.shape[0] == 0:
        raise ValueError(f"pre must be a non-empty stack [N, ...] of preprocessed frames, got shape {x.shape}")
    n = x.shape[0]
    x = x.reshape(n, -1)
    d = x.shape[1]
    out = np.zeros((n, n))
    # L1 has no matrix-product form: rows in blocks against the rows after them,
    # mirrored, keeping the [block, N, pixels] temporary small.
    block = max(1, _BLOCK_ELEMENTS // max(1, n * d))
    for i0 in range(0, n, block):
        i1 = min(n, i0 + block)
        part = np.abs(x[i0:i1, None, :] - x[None, i0:, :]).sum(axis=2, dtype=np.float64) / d
        out[i0:i1, i0:] = part
        out[i0:, i0:i1] = part.T
    return out


def enhance(D, window=10, exclusion=0):
    """Local contrast enhancement of D over each query's candidates, float64 [N, N].

    For query t the candidates are r < t - exclusion (frames). Each candidate's
    D[t, r] becomes (D[t, r] - m) / max(s, STD_FLOOR), with m, s the mean and
    population std of D[t, r'] for the candidates r' in [r - window, r + window].
    At the edges the window is cut, not shifted: near frame 0 and near the
    exclusion zone it holds fewer frames (at least r itself), all of them
    candidates, so no excluded frame (the query's own recent past, which is
    similar to it) leaks into the statistics. Non-candidates are NaN. Values
    are z-scores: negative means more similar than the neighbourhood.
    """
    D = np.asarray(D, dtype=np.float64)
    if D.ndim != 2 or D.shape[0] != D.shape[1]:
        raise ValueError(f"D must be a square matrix, got shape {D.shape}")
    window = _args.integer("window", window, 1)
    exclusion = _args.integer("exclusion", exclusion, 0)
    n = D.shape[0]
    out = np.empty((n, n))
    for t0 in range(0, n, _ROWS):                   # rows in blocks: a few [rows, N] temporaries
        out[t0:t0 + _ROWS] = _enhance_rows(D[t0:t0 + _ROWS], t0, window, exclusion)
    return out


def _enhance_rows(rows, t0, window, exclusion):
    """enhance() of the query rows t0, t0 + 1, ... of D (rows: [k, N]); NaN for non-candidates. A row's
    entries from its own count of candidates on are never read."""
    n = rows.shape[1]
    r = np.arange(n)[None, :]
    lo = np.maximum(r - window, 0)
    count = np.maximum(np.arange(t0, t0 + len(rows))[:, None] - exclusion, 0)  # candidates 0..count-1
    valid = r < count
    # Windowed sums from prefix sums along each row: sum D[t, lo:hi] = c[hi] - c[lo].
    c1 = np.zeros((len(rows), n + 1))
    c2 = np.zeros((len(rows), n + 1))
    np.cumsum(rows, axis=1, out=c1[:, 1:])
    np.cumsum(rows * rows, axis=1, out=c2[:, 1:])
    # Non-candidates get the window [lo, lo + 1), just to stay defined; they are masked below.
    hi = np.where(valid, np.minimum(r + window + 1, count), lo + 1)
    lo_b = np.broadcast_to(lo, hi.shape)
    k = hi - lo_b
    mean = (np.take_along_axis(c1, hi, 1) - np.take_along_axis(c1, lo_b, 1)) / k
    var = (np.take_along_axis(c2, hi, 1) - np.take_along_axis(c2, lo_b, 1)) / k - mean * mean
    std = np.sqrt(np.maximum(var, 0.0))         # the difference of sums can dip below 0 by rounding
    block = (rows - mean) / np.maximum(std, STD_FLOOR)
    block[~valid] = np.nan
    return block


def sequence_scores(Dh, length=10, slopes=(0.8, 0.9, 1.0, 1.1, 1.25)):
    """S[t, r] = min over slopes v of sum_{i<length} Dh[t - i, r - round(v*i)], float64 [N, N].

    Dh: the enhanced matrix (NaN for non-candidates). round is half up, so the
    trajectory of slope v visits r - floor(v*i + 0.5). A trajectory that runs
    before query or reference frame 0, or meets a non-candidate (NaN) entry,
    i.e. reaches into that earlier query's exclusion zone, is skipped; S is
    +inf where every slope was skipped (always for t < length - 1). Lower is
    a better match; units are z-scores summed over length frames.
    """
    Dh = np.asarray(Dh, dtype=np.float64)
    length = _args.integer("length", length, 1)
    slopes = _slopes(slopes)
    n = Dh.shape[0]
    best = np.full((n, n), np.inf)
    for v in slopes:
        acc = np.zeros((n, n))
        for i in range(length):
            k = int(math.floor(v * i + 0.5))
            if i >= n or k >= n:
                acc[:] = np.nan
                break
            # acc[t, r] += Dh[t - i, r - k]; cells whose trajectory leaves the matrix are NaN.
            acc[i:, k:] += Dh[:n - i, :n - k]
            acc[:i, :] = np.nan
            acc[:, :k] = np.nan
        best = np.fmin(best, acc)                   # fmin skips NaN: a skipped trajectory never wins
    return best


def _check_common(exclusion_frames, length, window, slopes):
    _args.integer("exclusion_frames", exclusion_frames, 0)
    _args.integer("length", length, 1)
    _args.integer("window", window, 1)
    _slopes(slopes)


def detect_preprocessed(pre, exclusion_frames, length=10, window=10, slopes=(0.8, 0.9, 1.0, 1.1, 1.25)):
    """detect() on frames already passed through preprocess(): pre is [N, h, w].

    The same detections as the matrices of difference_matrix, enhance and sequence_scores, one query row
    at a time: a query's row of D against the frames before it, enhanced, and its sequence scores from the
    enhanced rows of the length queries up to it. It holds length rows of N values and the preprocessed
    frames, never an [N, N] matrix (20,000 frames: about 2 MB of rows, where the matrices took 13 GB)."""
    _check_common(exclusion_frames, length, window, slopes)
    if len(pre) == 0:
        return []
    x = np.asarray(pre, dtype=np.float32)
    if x.ndim < 2:
        raise ValueError(f"pre must be a non-empty stack [N, ...] of preprocessed frames, got shape {x.shape}")
    n = x.shape[0]
    if length > n:
        return []  # no trajectory fits: the matrices' scores are all +inf
    x = x.reshape(n, -1)
    steps = [[int(math.floor(v * i + 0.5)) for i in range(length)] for v in _slopes(slopes)]
    enhanced = np.full((length, n), np.nan)  # query u's enhanced row at u % length
    detections = []
    for t in range(n):
        count = max(t - exclusion_frames, 0)
        row = np.zeros(n)  # from count on never read (_enhance_rows): zeros keep its sums finite
        row[:count] = _differences(x, t, count)
        enhanced[t % length] = _enhance_rows(row[None, :], t, window, exclusion_frames)[0]
        scores = _sequence_row(enhanced, t, steps, n)
        finite = np.isfinite(scores)
        r_best = int(np.argmin(np.where(finite, scores, np.inf)))
        best = scores[r_best]
        near = np.abs(np.arange(n) - r_best) <= window
        second = np.where(finite & ~near, scores, np.inf).min()
        # Score: (second - best) / length, the mean per-frame margin in z-score
        # units, >= 0, higher = more unique. Not OpenSeqSLAM's ratio best/second:
        # the enhanced sums are negative for good matches and may straddle 0, so
        # the ratio's meaning flips with their sign; a difference of z-scores is
        # already scale-free. A query with no second candidate outside the window
        # has no evidence of uniqueness and gets no detection.
        if np.isfinite(best) and np.isfinite(second):
            detections.append((t, r_best, float((second - best) / length)))
    return detections


def _differences(x, t, count):
    """D[t, :count] of difference_matrix (x: the flattened frames, [N, pixels]), in blocks of rows."""
    d = x.shape[1]
    out = np.empty(count)
    block = max(1, _BLOCK_ELEMENTS // max(1, d))
    for r0 in range(0, count, block):
        r1 = min(count, r0 + block)
        out[r0:r1] = np.abs(x[t][None, :] - x[r0:r1]).sum(axis=1, dtype=np.float64) / d
    return out


def _sequence_row(enhanced, t, steps, n):
    """sequence_scores()[t] from the enhanced rows of queries t - length + 1 .. t (enhanced[u % length])."""
    length = len(enhanced)
    best = np.full(n, np.inf)
    for ks in steps:
        acc = np.zeros(n)
        for i, k in enumerate(ks):
            if i >= n or k >= n or i > t:
                acc[:] = np.nan   # the trajectory runs before frame 0
                break
            acc[k:] += enhanced[(t - i) % length][:n - k]
            acc[:k] = np.nan
        best = np.fmin(best, acc)                   # fmin skips NaN: a skipped trajectory never wins
    return best


def detect(frames, exclusion_frames, length=10, size=(64, 32), patch=8, window=10,
           slopes=(0.8, 0.9, 1.0, 1.1, 1.25)):
    """SeqSLAM loop detections on one recording: a list of (t, matched_frame, score).

    frames: iterable of RGB uint8 [H, W, 3] (or grey [H, W]) frames in order.
    exclusion_frames: query t may match r < t - exclusion_frames only (>= 0).
    length: frames per matched sequence (d_s, >= 1); queries t < length - 1
    get no detection. size: (width, height) after resizing, pixels. patch:
    patch-normalisation side, pixels, dividing both sides of size. window:
    contrast-enhancement half-width and uniqueness half-width, frames (>= 1).
    slopes: trajectory slopes, reference frames per query frame (> 0).
    At most one detection per query; score >= 0, higher = more confident
    (see detect_preprocessed for its definition).
    """
    _check_common(exclusion_frames, length, window, slopes)
    size = _size(size)
    patch = _patch(patch, size)
    pre = [preprocess(f, size, patch) for f in frames]
    if not pre:
        return []
    return detect_preprocessed(np.stack(pre), exclusion_frames, length, window, slopes)
