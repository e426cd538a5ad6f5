"""hs_quantize and describe against the numpy reference of docs/contract.md sections 2-3."""
import numpy as np
import pytest

import hsart
import reference as ref


def as_image(planes, order):
    """Stack R, G, B planes of 2^24 colours into a 4096x4096 image of the given channel order."""
    r, g, b = planes
    alpha = np.full_like(r, 77)
    channels = {"rgb": (r, g, b), "bgr": (b, g, r), "rgba": (r, g, b, alpha), "bgra": (b, g, r, alpha)}[order]
    return np.stack(channels, axis=-1).reshape(4096, 4096, len(channels))


@pytest.fixture(scope="module")
def expected_bins(all_colours):
    return ref.hs_bins(*all_colours).astype(np.uint8).reshape(4096, 4096)


@pytest.mark.parametrize("order", ["rgb", "bgr", "rgba", "bgra"])
def test_every_colour_matches_reference(all_colours, expected_bins, order):
    got = hsart.hs_quantize(as_image(all_colours, order), pixel_format=order)
    assert got.dtype == np.uint8
    np.testing.assert_array_equal(got, expected_bins)


@pytest.mark.parametrize("nh,ns", [(1, 1), (16, 2), (32, 16), (7, 3), (6, 5)])
def test_every_colour_other_bin_counts(all_colours, nh, ns):
    got = hsart.hs_quantize(as_image(all_colours, "rgb"), nh, ns)
    np.testing.assert_array_equal(got, ref.hs_bins(*all_colours, nh, ns).reshape(4096, 4096))
    assert got.dtype == (np.uint8 if nh * ns <= 256 else np.uint16)


def test_every_rgb565_value():
    words = np.arange(65536, dtype=np.uint16).reshape(256, 256)
    expected = ref.hs_bins(*ref.widen_rgb565(words))
    np.testing.assert_array_equal(hsart.hs_quantize(words, pixel_format="rgb565"), expected)
    big_endian = words.astype(">u2")
    np.testing.assert_array_equal(hsart.hs_quantize(big_endian, pixel_format="rgb565"), expected)


def test_opencv_float_hsv_differs_only_on_bin_edges(all_colours):
    cv2 = pytest.importorskip("cv2")
    img = as_image(all_colours, "rgb")
    hsv = cv2.cvtColor(img.astype(np.float32) / 255.0, cv2.COLOR_RGB2HSV)
    h = np.minimum(7, np.floor(hsv[..., 0] * 8 / 360.0)).astype(np.int64)
    s = np.minimum(3, np.floor(hsv[..., 1] * 4)).astype(np.int64)
    opencv = (h * 4 + s).ravel()
    ours = hsart.hs_quantize(img).ravel()
    differ = opencv != ours
    assert differ.any(), "float rounding should move some exact-edge colours"
    r, g, b = (p[differ] for p in all_colours)
    assert ref.on_boundary(r, g, b).all()
    print(f"OpenCV float HSV disagrees on {int(differ.sum())} colours, all on bin edges")


CONFIGS = [
    {},
    {"grid": (4, 2)},
    {"roi": "full"},
    {"step": 2},
    {"norm": "max"},
    {"hue_bins": 16, "sat_bins": 2},
    {"hue_bins": 32, "sat_bins": 16},  # over 64 bins: the plain counting loop on x86 hosts
    {"step": 3, "grid": (3, 5), "horizon": 200},
    {"roi": (37, 11, 301, 97), "grid": (5, 3), "step": 4},
]


def _resolve(cfg, img):
    cfg = dict(cfg)
    if cfg.get("roi") == "full":
        cfg["roi"] = (0, 0, img.shape[1], img.shape[0])
    return cfg


def _reference(img, cfg):
    return ref.describe(img, cfg.get("hue_bins", 8), cfg.get("sat_bins", 4), cfg.get("grid", (2, 2)),
                        cfg.get("roi"), cfg.get("horizon"), cfg.get("step", 1), cfg.get("norm", "sum"))


@pytest.mark.parametrize("cfg", CONFIGS, ids=[str(c) for c in CONFIGS])
def test_real_frames_match_reference(rtabmap_frames, cfg):
    for img in rtabmap_frames[::7]:
        c = _resolve(cfg, img)
        got = hsart.describe(img, **c)
        np.testing.assert_array_equal(got, _reference(img, c))


def test_default_descriptor_shape_and_sums(rtabmap_frames):
    d = hsart.describe(rtabmap_frames[0])
    assert d.dtype == np.uint16 and d.shape == (128,)
    sums = d.astype(np.int64).reshape(4, 32).sum(axis=1)
    assert np.all(np.abs(sums - 65535) <= 16)  # rounding of 32 elements, each within 1/2


def test_strided_views_match_and_do_not_need_copies(rtabmap_frames):
    img = rtabmap_frames[3]
    padded = np.zeros((img.shape[0], img.shape[1] + 13, 3), np.uint8)
    padded[:, :img.shape[1]] = img
    view = padded[:, :img.shape[1]]  # row stride > width * 3: no copy needed
    assert not view.flags.c_contiguous
    np.testing.assert_array_equal(hsart.describe(view), ref.describe(img))
    sub = img[10:300:3, 5:400:2]       # pixel stride 6: copied, same result as a packed copy
    np.testing.assert_array_equal(hsart.describe(sub), ref.describe(np.ascontiguousarray(sub)))
    bgr = img[:, :, ::-1]             # negative channel stride: copied
    np.testing.assert_array_equal(hsart.describe(bgr, pixel_format="bgr"), ref.describe(img))


def test_image_view_copies_only_when_needed(rtabmap_frames):
    from hsart.vision import image_view
    img = rtabmap_frames[0]
    padded = np.zeros((img.shape[0], img.shape[1] + 5, 3), np.uint8)[:, :img.shape[1]]
    _, kept = image_view(padded, "rgb")
    assert kept is padded
    _, kept = image_view(img[:, ::2], "rgb")
    assert kept is not img and kept.flags.c_contiguous


def test_other_formats_give_the_same_descriptor(rtabmap_frames):
    img = rtabmap_frames[5]
    expected = hsart.describe(img)
    alpha = np.full(img.shape[:2] + (1,), 9, np.uint8)
    np.testing.assert_array_equal(hsart.describe(np.ascontiguousarray(img[:, :, ::-1]), pixel_format="bgr"),
                                  expected)
    np.testing.assert_array_equal(hsart.describe(np.concatenate([img, alpha], 2), pixel_format="rgba"), expected)
    np.testing.assert_array_equal(
        hsart.describe(np.concatenate([img[:, :, ::-1], alpha], 2), pixel_format="bgra"), expected)
    r5, g6, b5 = (img[..., 0] >> 3).astype(np.uint16), (img[..., 1] >> 2).astype(np.uint16), \
        (img[..., 2] >> 3).astype(np.uint16)
    words = (r5 << 11) | (g6 << 5) | b5
    widened = np.stack(ref.widen_rgb565(words), axis=-1).astype(np.uint8)
    np.testing.assert_array_equal(hsart.describe(words, pixel_format="rgb565"), ref.describe(widened))


def test_grey_image_is_all_bin_zero():
    grey = np.full((8, 8, 3), 128, np.uint8)
    d = hsart.describe(grey)
    assert d.reshape(4, 32)[:, 0].tolist() == [65535] * 4 and d.reshape(4, 32)[:, 1:].sum() == 0


BAD_ARGUMENTS = [
    (dict(img=np.zeros((4, 4, 3), np.float32)), TypeError, "img"),
    (dict(img=[[1, 2, 3]]), TypeError, "img"),
    (dict(img=np.zeros((4, 4), np.uint8)), ValueError, "img"),
    (dict(img=np.zeros((4, 4, 4), np.uint8)), ValueError, "img"),
    (dict(img=np.zeros((0, 4, 3), np.uint8)), ValueError, "empty"),
    (dict(pixel_format="yuyv"), ValueError, "pixel_format"),
    (dict(hue_bins=0), ValueError, "hue_bins"),
    (dict(hue_bins=33), ValueError, "hue_bins"),
    (dict(sat_bins=17), ValueError, "sat_bins"),
    (dict(hue_bins=8.0), TypeError, "hue_bins"),
    (dict(grid=(0, 2)), ValueError, "grid"),
    (dict(grid=3), TypeError, "grid"),
    (dict(step=0), ValueError, "step"),
    (dict(norm="l2"), ValueError, "norm"),
    (dict(roi=(0, 0, 9, 2)), ValueError, "roi"),
    (dict(roi=(3, 0, 6, 2)), ValueError, "roi"),
    (dict(roi=(0, 0, 0, 2)), ValueError, "roi"),
    (dict(roi=(-1, 0, 2, 2)), ValueError, "roi"),
    (dict(horizon=9), ValueError, "horizon"),
    (dict(horizon=0), ValueError, "horizon"),
]


@pytest.mark.parametrize("kwargs,exc,word", BAD_ARGUMENTS, ids=[str(a[0]) for a in BAD_ARGUMENTS])
def test_bad_arguments_name_what_is_wrong(kwargs, exc, word):
    args = {"img": np.zeros((8, 8, 3), np.uint8)}
    args.update(kwargs)
    with pytest.raises(exc, match=word):
        hsart.describe(**args)


def test_c_status_becomes_exception_with_its_name():
    with pytest.raises(hsart.HsartError) as info:
        hsart.describe(np.zeros((8, 8, 3), np.uint8), grid=(16, 2))  # 16 columns over 8 pixels
    assert info.value.name == "HSART_ERR_EMPTY_PATCH" and info.value.status < 0
    with pytest.raises(hsart.HsartError, match="HSART_ERR_HORIZON"):
        hsart.describe(np.zeros((1, 8, 3), np.uint8))  # no row above the middle of a 1-row image


def test_one_by_one_image_with_full_roi():
    d = hsart.describe(np.array([[[255, 0, 0]]], np.uint8), roi=(0, 0, 1, 1), grid=(1, 1))
    assert d[0 * 4 + 3] == 65535 and d.sum() == 65535  # pure red: h = 0, s = 3
