"""The SeqSLAM baseline (hsart.seqslam): each step against a written-out loop,
and detection on synthetic routes that revisit themselves."""
import math

import numpy as np
import pytest

pytest.importorskip("cv2")
from hsart import seqslam as sq  # noqa: E402
from hsart.metrics import evaluate  # noqa: E402


def patches(img, p):
    h, w = img.shape
    return img.reshape(h // p, p, w // p, p).transpose(0, 2, 1, 3).reshape(-1, p * p)


def test_preprocess_patches_are_standardised():
    rng = np.random.default_rng(1)
    img = rng.integers(0, 256, (128, 256, 3)).astype(np.uint8)   # 4x the 64x32 output
    img[32:64, 64:96] = (90, 140, 30)     # exactly output patch (row 1, column 2): flat
    out = sq.preprocess(img)
    assert out.shape == (32, 64) and out.dtype == np.float32
    blocks = patches(out, 8).reshape(4, 8, 64)
    np.testing.assert_array_equal(blocks[1, 2], 0)
    others = np.delete(blocks.reshape(32, 64), 1 * 8 + 2, axis=0)
    np.testing.assert_allclose(others.mean(axis=1), 0, atol=1e-5)
    np.testing.assert_allclose(others.std(axis=1), 1, atol=1e-4)


def test_preprocess_other_size_and_grey_input():
    rng = np.random.default_rng(2)
    out = sq.preprocess(rng.integers(0, 256, (100, 150)).astype(np.uint8), size=(48, 24), patch=6)
    assert out.shape == (24, 48)
    np.testing.assert_allclose(patches(out, 6).std(axis=1), 1, atol=1e-4)


def test_preprocess_ignores_a_gain_and_offset_per_patch():
    # Grey float input already at 64x32, so the resize is the identity; a
    # different gain and offset in every patch must vanish, which a global
    # normalisation would not do.
    rng = np.random.default_rng(3)
    img = rng.uniform(50, 100, (32, 64)).astype(np.float32)
    gain = np.kron(rng.uniform(0.3, 2.0, (4, 8)), np.ones((8, 8)))
    offset = np.kron(rng.uniform(-40, 80, (4, 8)), np.ones((8, 8)))
    np.testing.assert_allclose(sq.preprocess((img * gain + offset).astype(np.float32)), sq.preprocess(img),
                               atol=1e-4)


def loop_difference(pre):
    n = len(pre)
    return np.array([[np.mean(np.abs(pre[t].astype(np.float64) - pre[r])) for r in range(n)] for t in range(n)])


@pytest.mark.parametrize("block_elements", [None, 40, 300])   # default, one row per block, two rows
def test_difference_matrix_matches_loop(monkeypatch, block_elements):
    if block_elements:
        monkeypatch.setattr(sq, "_BLOCK_ELEMENTS", block_elements)
    pre = np.random.default_rng(4).normal(size=(7, 4, 5)).astype(np.float32)
    D = sq.difference_matrix(pre)
    assert D.shape == (7, 7)
    np.testing.assert_array_equal(D, D.T)
    np.testing.assert_array_equal(np.diag(D), 0)
    np.testing.assert_allclose(D, loop_difference(pre), rtol=1e-6)


def loop_enhance(D, window, exclusion):
    n = len(D)
    out = np.full((n, n), np.nan)
    for t in range(n):
        for r in range(t - exclusion):
            ref = D[t, max(0, r - window):min(t - exclusion, r + window + 1)]
            out[t, r] = (D[t, r] - ref.mean()) / max(ref.std(), sq.STD_FLOOR)
    return out


@pytest.mark.parametrize("window,exclusion,rows", [(3, 4, None), (1, 0, None), (50, 2, None), (3, 4, 7)])
def test_enhance_matches_loop(monkeypatch, window, exclusion, rows):
    if rows:
        monkeypatch.setattr(sq, "_ROWS", rows)
    D = np.random.default_rng(5).uniform(0.5, 1.5, (30, 30))
    np.testing.assert_allclose(sq.enhance(D, window, exclusion), loop_enhance(D, window, exclusion),
                               rtol=1e-9, atol=1e-9)


def loop_sequence(Dh, length, slopes):
    n = len(Dh)
    S = np.full((n, n), np.inf)
    for t in range(n):
        for r in range(n):
            for v in slopes:
                cells = [(t - i, r - math.floor(v * i + 0.5)) for i in range(length)]
                if all(a >= 0 and b >= 0 for a, b in cells):
                    total = sum(Dh[a, b] for a, b in cells)
                    if not math.isnan(total):
                        S[t, r] = min(S[t, r], total)
    return S


def test_sequence_scores_match_loop():
    D = np.random.default_rng(6).uniform(0.5, 1.5, (25, 25))
    Dh = sq.enhance(D, 3, 2)
    slopes = (0.8, 1.0, 1.25)
    S = sq.sequence_scores(Dh, 4, slopes)
    np.testing.assert_allclose(S, loop_sequence(Dh, 4, slopes), rtol=1e-12)
    assert np.isinf(S[:3]).all()        # fewer than length frames before t
    assert np.isinf(S[np.triu_indices(25, -2)]).all()   # r >= t - 2: excluded


def textured(rng, n):
    """n unrelated places: coarse random colour texture, 96x192."""
    return [np.kron(rng.integers(0, 256, (24, 48, 3)), np.ones((4, 4, 1))).astype(np.uint8) for _ in range(n)]


def noisy(rng, frame, sigma=12.0):
    return np.clip(frame + rng.normal(0.0, sigma, frame.shape), 0, 255).astype(np.uint8)


EXCLUSION = 5


def check_valid(det, n, length=10):
    ts = [t for t, _, _ in det]
    assert len(ts) == len(set(ts)) and all(length - 1 <= t < n for t in ts)
    assert all(0 <= m < t - EXCLUSION for t, m, _ in det)


def test_detect_revisit_at_same_speed():
    rng = np.random.default_rng(7)
    base = textured(rng, 60)
    frames = base + [noisy(rng, base[k]) for k in range(10, 50)]   # frame 60 + j revisits 10 + j
    det = sq.detect(iter(frames), EXCLUSION)
    check_valid(det, len(frames))
    found = {t: (m, s) for t, m, s in det}
    revisits = range(60 + 9, 100)        # the whole 10-frame sequence lies in the revisit
    correct = [t for t in revisits if t in found and abs(found[t][0] - (t - 50)) <= 1]
    assert len(correct) >= 0.9 * len(revisits)
    others = [s for t, (m, s) in found.items() if t < 60]
    assert others and min(found[t][1] for t in correct) > max(others)


def slow_revisit(seed):
    """60 places, then 10..49 again at 0.8 reference frames per query frame (some frames twice)."""
    rng = np.random.default_rng(seed)
    base = textured(rng, 60)
    truth = [10 + math.floor(0.8 * j + 0.5) for j in range(50)]
    frames = base + [noisy(rng, base[k]) for k in truth]
    gt = np.zeros((len(frames), len(frames)), bool)
    for j, k in enumerate(truth):
        gt[60 + j, max(0, k - 2):k + 3] = True
    return frames, truth, gt


def test_detect_slow_revisit_needs_the_slope_search():
    frames, truth, gt = slow_revisit(8)
    pre = np.stack([sq.preprocess(f) for f in frames])
    runs = {}
    for slopes in [(0.8, 0.9, 1.0, 1.1, 1.25), (1.0,)]:
        det = sq.detect_preprocessed(pre, EXCLUSION, slopes=slopes)
        check_valid(det, len(frames))
        found = {t: (m, s) for t, m, s in det}
        queries = range(60 + 9, len(frames))
        correct = sum(t in found and abs(found[t][0] - truth[t - 60]) <= 2 for t in queries)
        runs[slopes] = correct, np.mean([found[t][1] for t in queries if t in found]), evaluate(det, gt)
    (c_all, s_all, e_all), (c_one, s_one, e_one) = runs.values()
    assert c_all >= 0.9 * len(range(69, len(frames)))
    assert c_all >= c_one
    # A slope-1 trajectory drifts off the true one by 0.2 frames per query frame:
    # fewer of its frames match, so its margin over the rest is clearly smaller.
    # (Its matched frames are as often right here, and its average precision is
    # not reliably lower, so neither is asserted.)
    assert s_all > 1.5 * s_one
    assert e_all.recall_at_100_precision > 0.8


def test_detect_empty_and_short_inputs():
    assert sq.detect([], 0) == []
    rng = np.random.default_rng(9)
    assert sq.detect(textured(rng, 9), 0) == []        # t < length - 1 = 9 for every frame
    # Uniqueness needs two scored candidates more than window = 10 frames apart;
    # a 3-frame trajectory ending at r needs r - round(2 v) >= 0, r >= 2 for
    # v = 0.8, so the earliest pair is (2, 13), scored from query 14 on.
    det = sq.detect(textured(rng, 30), 0, length=3)
    assert det and min(t for t, _, _ in det) >= 14


def detect_on_matrices(pre, exclusion, length, window, slopes):
    """detect_preprocessed as the module's steps define it: the whole [N, N] matrices, then each row's
    best and the best outside its window."""
    S = sq.sequence_scores(sq.enhance(sq.difference_matrix(pre), window, exclusion), length, slopes)
    n = len(S)
    finite = np.isfinite(S)
    r_best = np.argmin(np.where(finite, S, np.inf), axis=1)
    best = S[np.arange(n), r_best]
    near = np.abs(np.arange(n)[None, :] - r_best[:, None]) <= window
    second = np.where(finite & ~near, S, np.inf).min(axis=1)
    ok = np.isfinite(best) & np.isfinite(second)
    return [(int(t), int(r_best[t]), float((second[t] - best[t]) / length)) for t in np.flatnonzero(ok)]


@pytest.mark.parametrize("n,exclusion,length,window,slopes", [
    (1, 0, 10, 10, (1.0,)),
    (6, 0, 3, 1, (1.0,)),
    (40, 2, 4, 2, (0.5, 1.0, 2.0)),
    (130, 10, 10, 10, (0.8, 0.9, 1.0, 1.1, 1.25)),
    (60, 0, 1, 3, (3.0,)),
    (30, 40, 5, 5, (1.0,)),            # an exclusion longer than the recording: no candidate
    (50, 3, 60, 4, (1.0,)),            # a sequence longer than the recording
])
def test_detect_row_by_row_equals_the_matrices(n, exclusion, length, window, slopes):
    rng = np.random.default_rng(n + length)
    pre = rng.normal(size=(n, 8, 4)).astype(np.float32)
    pre[n // 2:] = pre[:n - n // 2] + 0.1 * rng.normal(size=(n - n // 2, 8, 4)).astype(np.float32)  # a revisit
    got = sq.detect_preprocessed(pre, exclusion, length, window, slopes)
    assert got == detect_on_matrices(pre, exclusion, length, window, slopes)
    # one frame, no candidate, or a sequence longer than the recording: nothing, the other cases detect
    assert (got == []) == (n == 1 or exclusion >= n or length > n)


def test_detect_takes_a_stack_of_frames_only():
    with pytest.raises(ValueError, match="stack"):
        sq.detect_preprocessed(np.arange(30.0), 0)


def test_detect_holds_no_frames_by_frames_matrix():
    import tracemalloc
    n = 2000
    pre = np.random.default_rng(4).normal(size=(n, 8, 4)).astype(np.float32)
    tracemalloc.start()
    try:
        sq.detect_preprocessed(pre, 10)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    # One [N, N] float64 matrix is 32 MB here; the matrices' way held four of them.
    assert peak < n * n * 8 / 4, peak


FRAME = [np.zeros((32, 64, 3), np.uint8)]


@pytest.mark.parametrize("kwargs,name", [
    (dict(length=0), "length"),
    (dict(patch=0), "patch"),
    (dict(patch=7), "patch"),          # does not divide 64x32
    (dict(patch=64), "patch"),         # exceeds the height
    (dict(window=0), "window"),
    (dict(slopes=()), "slopes"),
    (dict(slopes=(1.0, -0.5)), "slopes"),
    (dict(slopes=(0.0,)), "slopes"),
    (dict(slopes=(float("nan"),)), "slopes"),
    (dict(exclusion_frames=-1), "exclusion_frames"),
    (dict(size=(64,)), "size"),
    (dict(size=(0, 32)), "size"),
])
def test_detect_rejects_bad_arguments(kwargs, name):
    args = dict(dict(exclusion_frames=0), **kwargs)
    with pytest.raises(ValueError, match=name):
        sq.detect(FRAME, **args)


def test_step_functions_reject_bad_arguments():
    D = np.ones((5, 5))
    with pytest.raises(ValueError, match="window"):
        sq.enhance(D, 0, 0)
    with pytest.raises(ValueError, match="exclusion"):
        sq.enhance(D, 1, -1)
    with pytest.raises(ValueError, match="D must be a square"):
        sq.enhance(np.ones((4, 5)), 1, 0)
    with pytest.raises(ValueError, match="length"):
        sq.sequence_scores(D, 0)
    with pytest.raises(ValueError, match="img"):
        sq.preprocess(np.zeros((32, 64, 4), np.uint8))
    with pytest.raises(ValueError, match="pre"):
        sq.difference_matrix(np.zeros((0, 3)))
