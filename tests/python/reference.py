"""Independent numpy implementations of docs/contract.md sections 2-4, for the tests.

Written from the contract's text (docs/contract.md), in int64, without the C core's tricks (no
reciprocals, no cached sums), so that agreement means something.
"""
import numpy as np


def widen_rgb565(words):
    w = words.astype(np.int64)
    r5, g6, b5 = w >> 11, (w >> 5) & 0x3F, w & 0x1F
    return (r5 << 3) | (r5 >> 2), (g6 << 2) | (g6 >> 4), (b5 << 3) | (b5 >> 2)


def hs_bins(r, g, b, nh=8, ns=4):
    r, g, b = (np.asarray(x, dtype=np.int64) for x in (r, g, b))
    v = np.maximum(np.maximum(r, g), b)
    m = np.minimum(np.minimum(r, g), b)
    c = v - m
    s = np.where(v == 0, 0, np.minimum(ns - 1, (ns * c) // np.maximum(v, 1)))
    num_r = g - b
    num_r = np.where(num_r < 0, num_r + 6 * c, num_r)
    num = np.where(v == r, num_r, np.where(v == g, b - r + 2 * c, r - g + 4 * c))
    h = np.where(c == 0, 0, np.minimum(nh - 1, (nh * num) // np.maximum(6 * c, 1)))
    return h * ns + s


def on_boundary(r, g, b, nh=8, ns=4):
    """True where the exact hue or saturation lies on a bin edge."""
    r, g, b = (np.asarray(x, dtype=np.int64) for x in (r, g, b))
    v = np.maximum(np.maximum(r, g), b)
    m = np.minimum(np.minimum(r, g), b)
    c = v - m
    num_r = g - b
    num_r = np.where(num_r < 0, num_r + 6 * c, num_r)
    num = np.where(v == r, num_r, np.where(v == g, b - r + 2 * c, r - g + 4 * c))
    sat_edge = (v > 0) & ((ns * c) % np.maximum(v, 1) == 0)
    hue_edge = (c > 0) & ((nh * num) % np.maximum(6 * c, 1) == 0)
    return sat_edge | hue_edge


def describe(rgb, nh=8, ns=4, grid=(2, 2), roi=None, horizon=None, step=1, norm="sum"):
    height, width = rgb.shape[:2]
    if roi is None:
        roi = (0, 0, width, height // 2 if horizon is None else horizon)
    x0, y0, w, h = roi
    gx, gy = grid
    k = hs_bins(rgb[..., 0], rgb[..., 1], rgb[..., 2], nh, ns)
    out = []
    for j in range(gy):
        for i in range(gx):
            cols = [x for x in range(x0 + i * w // gx, x0 + (i + 1) * w // gx) if (x - x0) % step == 0]
            rows = [y for y in range(y0 + j * h // gy, y0 + (j + 1) * h // gy) if (y - y0) % step == 0]
            counts = np.bincount(k[np.ix_(rows, cols)].ravel(), minlength=nh * ns).astype(np.int64)
            n = counts.sum() if norm == "sum" else counts.max()
            out.append((counts * 65535 + n // 2) // n)
    return np.concatenate(out).astype(np.uint16)


def narrow(a):
    """Section 4.6: a unorm16 descriptor rounded to unorm8, round(a * 255 / 65535)."""
    return (np.asarray(a, dtype=np.int64) * 255 + 32767) // 65535


class FuzzyArt:
    """docs/contract.md section 4 in plain integers (one cell at a time, Python ints).

    weight_bits=8: section 4.6, the unorm16 descriptor narrowed to unorm8, 8-bit weights, and every
    sum read in unorm16 units (257 times the 8-bit sum).
    """

    def __init__(self, dim, capacity, rho_q, alpha_q, beta_q, frozen=0, weight_bits=16):
        """frozen: the first cells never learn (a taught map, include/hsart/map.h)."""
        self.dim, self.capacity = dim, capacity
        self.rho_q, self.alpha_q, self.beta_q = rho_q, alpha_q, beta_q
        self.weights = np.zeros((0, 2 * dim), dtype=np.int64)
        self.frozen = frozen
        self.one, self.scale = (255, 257) if weight_bits == 8 else (65535, 1)

    def present(self, a, learn=True):
        a = narrow(a) if self.one == 255 else np.asarray(a, dtype=np.int64)
        inp = np.concatenate([a, self.one - a])
        norm_i = self.dim * 65535
        best, best_s, best_w = -1, 0, 0
        for j, w in enumerate(self.weights):
            s = self.scale * int(np.minimum(inp, w).sum())
            wj = self.scale * int(w.sum())
            if s * 65535 < self.rho_q * norm_i:
                continue
            if best < 0 or s * (self.alpha_q + best_w) > best_s * (self.alpha_q + wj):
                best, best_s, best_w = j, s, wj
        if best >= 0:
            if learn and best >= self.frozen:
                w = self.weights[best]
                self.weights[best] = (self.beta_q * np.minimum(inp, w) + (65535 - self.beta_q) * w + 32767) // 65535
            return best, False, best_s
        if not learn:
            return -1, False, 0
        if len(self.weights) >= self.capacity:
            return None  # memory full
        self.weights = np.vstack([self.weights, inp[None, :]])
        return len(self.weights) - 1, True, norm_i


def parse_blob_v1(blob):
    """An independent reader of the version-1 blob layout of include/hsart/persist.h (16- or 8-bit weights:
    the weight format at offset 22, 0 or 8)."""
    import struct
    import zlib
    magic, version, header_len, dim, capacity, vig, choice, rate, fmt, count, frames, payload, reserved2 = \
        struct.unpack_from("<4sHHIIHHHHIIII", blob, 0)
    assert (magic, version, header_len, reserved2) == (b"HSAM", 1, 40, 0) and fmt in (0, 8)
    width = 1 if fmt == 8 else 2
    assert payload == count * (12 + 2 * width * dim) and len(blob) == 40 + payload + 4
    (crc,) = struct.unpack_from("<I", blob, len(blob) - 4)
    assert crc == zlib.crc32(blob[:-4])
    meta = np.frombuffer(blob, dtype="<u4", count=3 * count, offset=40).reshape(count, 3)
    weights = np.frombuffer(blob, dtype="<u2" if width == 2 else "u1", count=2 * dim * count,
                            offset=40 + 12 * count).reshape(count, 2 * dim)
    return {"dim": dim, "capacity": capacity, "vigilance_q": vig, "choice_q": choice, "learning_rate_q": rate,
            "weight_bits": 8 if fmt == 8 else 16, "count": count, "frames": frames, "activations": meta[:, 0],
            "first_frame": meta[:, 1], "last_frame": meta[:, 2], "weights": weights}


def _trunc_div(a, b):
    """C's integer division: toward zero."""
    q = abs(a) // abs(b)
    return q if (a >= 0) == (b > 0) else -q


def peak_centre(peak, top, limit):
    """The offset of the peak's centre in the candidate scores `peak` (its first at 0), whose best is top
    and bound limit: the mean offset weighted by the square of each height above the bound in 256ths of
    the top's, rounded to the nearest, ties to the earlier (seq.h)."""
    weights = [((x - limit + 1) * 256 // (top - limit + 1)) ** 2 for x in peak]
    total = sum(weights)
    return (sum(i * w for i, w in enumerate(weights)) + (total - 1) // 2) // total


class SequenceMatcher:
    """include/hsart/seq.h in plain integers: MAD-normalized matches (Q8), centred on each cell's
    running mean (Q16, at most `window` frames; 0: not centred), summed along trajectories of every
    slope (Q8 reference frames per query frame), then the best candidate's deviation above the
    frame's candidates and the centre of its peak."""

    def __init__(self, length, exclusion_frames, min_score_q8, history, window=256, slopes_q8=(256,),
                 min_candidates=2, peak_drop_q8=26):
        self.k, self.exclusion, self.min_score, self.history = length, exclusion_frames, min_score_q8, history
        self.window, self.slopes, self.min_candidates, self.peak_drop = window, slopes_q8, min_candidates, peak_drop_q8
        self.rows, self.cells = [], []
        self.means, self.counts = [], []  # per cell: Q16 mean, frames in it

    def centre(self, z):
        if self.window == 0:
            return z
        while len(self.means) < len(z):
            self.means.append(0)
            self.counts.append(0)
        out = []
        for j, x in enumerate(z):
            out.append(max(-32768, min(32767, x - self.means[j] // 256)))  # floor, as seq.c
            self.counts[j] = min(self.counts[j] + 1, self.window)
            self.means[j] += _trunc_div(x * 256 - self.means[j], self.counts[j])
        return out

    @staticmethod
    def normalize(scores):
        s = [int(x) for x in scores]
        n = len(s)
        mean = sum(s) // n if n else 0
        mad = (sum(abs(x - mean) for x in s) // n if n else 0) or 1
        return [max(-32768, min(32767, _trunc_div((x - mean) * 256, mad))) for x in s]

    def score(self, t, m, lowest):
        """Q(t, m): the best over the slopes of the sum along the trajectory back from m."""
        best = None
        for v in self.slopes:
            q = 0
            for i in range(min(self.k, t + 1)):
                off = (v * i + 128) // 256
                if off > m - lowest:
                    break
                row, c = self.rows[t - i], self.cells[m - off]
                q += row[c] if c < len(row) else 0
            best = q if best is None else max(best, q)
        return best

    def update(self, cell, scores):
        """scores: the match of every cell (count after this frame); returns (best_frame, best_score_q8,
        sequence_score_q8, loop, candidates), best_frame None with fewer than min_candidates."""
        t = len(self.cells)
        self.cells.append(cell)
        self.rows.append(self.centre(self.normalize(scores)))
        lowest = max(0, t + 1 - self.history)
        q = [self.score(t, m, lowest) for m in range(lowest, t - self.exclusion)]
        n = len(q)
        if n < self.min_candidates:
            return None, None, None, False, n
        best = max(range(n), key=lambda m: (q[m], -m))  # ties: the earliest
        mean = sum(q) // n
        mad = sum(abs(x - mean) for x in q) // n or 1
        limit = q[best] - (q[best] - mean) * self.peak_drop // 256
        lo = hi = best
        while lo > 0 and best - lo < self.k and q[lo - 1] >= limit:
            lo -= 1
        while hi + 1 < n and hi - best < self.k and q[hi + 1] >= limit:
            hi += 1
        score = (q[best] - mean) * 256 // mad
        return lowest + peak_centre(q[lo:hi + 1], q[best], limit) + lo, score, q[best] // self.k, \
            score >= self.min_score, n
