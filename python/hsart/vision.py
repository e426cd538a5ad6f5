"""The vision module: HS binning and the HS descriptor (docs/contract.md sections 2, 3, 10).

Every number comes from the C core; this module checks arguments, wraps
numpy arrays without copying where it can, and turns statuses into errors.
"""
from __future__ import annotations

import ctypes
from typing import TYPE_CHECKING, Optional, Sequence, Tuple

import numpy as np

from . import _args
from ._lib import HS_TABLE565_BYTES, DescribeConfig, Image, check, lib, pointer

if TYPE_CHECKING:
    from numpy.typing import NDArray

PIXEL_FORMATS = {"rgb": 0, "bgr": 1, "rgba": 2, "bgra": 3, "rgb565": 4}
_CHANNELS = {"rgb": 3, "bgr": 3, "rgba": 4, "bgra": 4}
NORMS = {"sum": 0, "max": 1}
MAX_HUE_BINS = 32
MAX_SAT_BINS = 16
MAX_GRID = 16
MAX_SIDE = 65535


def image_view(img: NDArray, pixel_format: str) -> Tuple[Image, NDArray]:
    """Check an image array and describe it to C as an hsart_image_t.

    Returns (Image, array kept alive). Copies only when the pixels of a row
    are not packed (a column slice, a channel view, a negative row stride) or
    an rgb565 array is big-endian.
    """
    fmt = _args.choice("pixel_format", pixel_format, PIXEL_FORMATS)
    if not isinstance(img, np.ndarray):
        raise TypeError(f"img must be a numpy array, not {type(img).__name__}")
    if pixel_format == "rgb565":
        if img.dtype.kind != "u" or img.dtype.itemsize != 2:
            raise TypeError(f"img must be uint16 for rgb565, not {img.dtype}")
        if img.ndim != 2:
            raise ValueError(f"img must be [H, W] for rgb565, got shape {img.shape}")
        if img.dtype.byteorder == ">" or (img.dtype.byteorder == "=" and np.little_endian is False):
            img = img.astype("<u2")
        pixel_bytes = 2
    else:
        if img.dtype != np.uint8:
            raise TypeError(f"img must be uint8 for {pixel_format}, not {img.dtype}")
        channels = _CHANNELS[pixel_format]
        if img.ndim != 3 or img.shape[2] != channels:
            raise ValueError(f"img must be [H, W, {channels}] for {pixel_format}, got shape {img.shape}")
        pixel_bytes = channels
    height, width = img.shape[0], img.shape[1]
    if height == 0 or width == 0:
        raise ValueError(f"img is empty (shape {img.shape})")
    if height > MAX_SIDE or width > MAX_SIDE:
        raise ValueError(f"img sides must be at most {MAX_SIDE}, got shape {img.shape}")
    packed = img.strides[1] == pixel_bytes and (img.ndim == 2 or img.strides[2] == 1)
    if not packed or img.strides[0] < width * pixel_bytes or not img.flags.aligned:
        img = np.require(img, requirements=("C", "A"))  # C reads RGB565 as aligned uint16_t words
    view = Image(img.ctypes.data, width, height, img.strides[0], fmt)
    return view, img


def _config(hue_bins, sat_bins, grid=(2, 2), roi=None, horizon=None, step=1, norm="sum", shape=None):
    cfg = lib.hsart_describe_config_default()
    cfg.hue_bins = _args.integer("hue_bins", hue_bins, 1, MAX_HUE_BINS)
    cfg.sat_bins = _args.integer("sat_bins", sat_bins, 1, MAX_SAT_BINS)
    if not isinstance(grid, (tuple, list)) or len(grid) != 2:
        raise TypeError(f"grid must be a (columns, rows) pair, got {grid!r}")
    cfg.grid_cols = _args.integer("grid[0] (columns)", grid[0], 1, MAX_GRID)
    cfg.grid_rows = _args.integer("grid[1] (rows)", grid[1], 1, MAX_GRID)
    cfg.step = _args.integer("step", step, 1, 2**32 - 1)
    cfg.norm = _args.choice("norm", norm, NORMS)
    height, width = shape
    if roi is not None:
        if horizon is not None:
            raise ValueError("give roi or horizon, not both")
        if not isinstance(roi, (tuple, list)) or len(roi) != 4:
            raise TypeError(f"roi must be (x0, y0, w, h), got {roi!r}")
        x0, y0, w, h = (_args.integer(f"roi[{i}]", v, 0) for i, v in enumerate(roi))
        if w == 0 or h == 0 or x0 + w > width or y0 + h > height:
            raise ValueError(f"roi {tuple(roi)} is empty or outside the {width}x{height} image")
        cfg.use_roi = True
        cfg.roi_x, cfg.roi_y, cfg.roi_width, cfg.roi_height = x0, y0, w, h
    elif horizon is not None:
        cfg.horizon = _args.integer("horizon", horizon, 1)
        if cfg.horizon > height:
            raise ValueError(f"horizon {horizon} is below the image's {height} rows")
    return cfg


def hs_quantize(img: NDArray, hue_bins: int = 8, sat_bins: int = 4, pixel_format: str = "rgb") -> NDArray:
    """Bin index k = h * sat_bins + s of every pixel (docs/contract.md section 2).

    img: uint8 [H, W, 3 or 4] in pixel_format ("rgb", "bgr", "rgba", "bgra"),
    or uint16 [H, W] for "rgb565"; sides 1 to 65535 pixels. hue_bins in
    [1, 32], sat_bins in [1, 16]. Returns a [H, W] array of bins in
    [0, hue_bins * sat_bins): uint8 when hue_bins * sat_bins <= 256, else uint16.
    """
    hue_bins = _args.integer("hue_bins", hue_bins, 1, MAX_HUE_BINS)
    sat_bins = _args.integer("sat_bins", sat_bins, 1, MAX_SAT_BINS)
    view, keep = image_view(img, pixel_format)
    out = np.empty((view.height, view.width), dtype=np.uint16)
    check(lib.hsart_hs_quantize(ctypes.byref(view), hue_bins, sat_bins, pointer(out, ctypes.c_uint16),
                                out.size), "hs_quantize")
    del keep
    return out.astype(np.uint8) if hue_bins * sat_bins <= 256 else out


def rgb565_table(hue_bins: int = 8, sat_bins: int = 4) -> bytes:
    """The RGB565 bin table of hsart_hs_table565 (include/hsart/hs.h): HS_TABLE565_BYTES bytes, the bin of
    each of the 65,536 RGB565 words, then 4 bytes naming the bin counts. A firmware points
    hsart_describe_config_t.table565 at it (tools/table565.py writes it as a C array for flash) and bins
    RGB565 pixels by lookup, to the same descriptor. hue_bins * sat_bins at most 256."""
    hue_bins = _args.integer("hue_bins", hue_bins, 1, MAX_HUE_BINS)
    sat_bins = _args.integer("sat_bins", sat_bins, 1, MAX_SAT_BINS)
    out = (ctypes.c_uint8 * HS_TABLE565_BYTES)()
    check(lib.hsart_hs_table565(hue_bins, sat_bins, out, HS_TABLE565_BYTES), "rgb565_table")
    return bytes(out)


def frame_shape(shape) -> Tuple[int, int]:
    """(height, width) of an image shape (height, width[, channels]), each a whole number in [1, 65535]."""
    if isinstance(shape, (str, bytes)) or not hasattr(shape, "__len__") or len(shape) < 2:
        raise TypeError(f"shape must be (height, width) or an image's shape, got {shape!r}")
    return (_args.integer("shape[0] (height)", shape[0], 1, MAX_SIDE), _args.integer("shape[1] (width)", shape[1], 1, MAX_SIDE))


class Describer:
    """A descriptor configuration checked once, reused for many frames.

    `describe(img, ...)` is `Describer(img.shape, ...)(img)`; a harness that
    describes a whole sequence builds one Describer per frame size. The
    arguments are describe()'s; `length` is the descriptor's length,
    grid columns x rows x hue_bins x sat_bins.
    """

    def __init__(self, shape: Sequence[int], hue_bins: int = 8, sat_bins: int = 4, grid: Sequence[int] = (2, 2),
                 roi: Optional[Sequence[int]] = None, horizon: Optional[int] = None, step: int = 1,
                 norm: str = "sum", pixel_format: str = "rgb") -> None:
        self.shape = frame_shape(shape)
        self.pixel_format = pixel_format
        _args.choice("pixel_format", pixel_format, PIXEL_FORMATS)
        self.config = _config(hue_bins, sat_bins, grid, roi, horizon, step, norm, self.shape)
        self.length = lib.hsart_describe_length(ctypes.byref(self.config))
        self._scratch = np.empty(lib.hsart_describe_scratch_length(ctypes.byref(self.config)), np.uint32)

    def __call__(self, img: NDArray, out: Optional[NDArray] = None) -> NDArray:
        """The descriptor of img (of this Describer's shape), uint16 [length], written into out when given."""
        view, keep = image_view(img, self.pixel_format)
        if (view.height, view.width) != self.shape:
            raise ValueError(f"img is {view.height}x{view.width}, this Describer is for {self.shape}")
        if out is None:
            out = np.empty(self.length, dtype=np.uint16)
        elif out.dtype != np.uint16 or out.shape != (self.length,) or not out.flags.c_contiguous:
            raise ValueError(f"out must be a contiguous uint16 array of {self.length}")
        else:
            _args.uint16_buffer("out", out, self.length)  # writeable and aligned
        check(lib.hsart_describe(ctypes.byref(view), ctypes.byref(self.config),
                                 pointer(self._scratch, ctypes.c_uint32), self._scratch.size,
                                 pointer(out, ctypes.c_uint16), out.size), "describe")
        del keep
        return out


def describe(img: NDArray, hue_bins: int = 8, sat_bins: int = 4, grid: Sequence[int] = (2, 2),
             roi: Optional[Sequence[int]] = None, horizon: Optional[int] = None, step: int = 1, norm: str = "sum",
             pixel_format: str = "rgb") -> NDArray:
    """The HS descriptor of an image (docs/contract.md section 3): uint16 [gx*gy*hue_bins*sat_bins].

    img as for hs_quantize; hue_bins in [1, 32], sat_bins in [1, 16]; grid is
    (columns, rows), each in [1, 16]; roi (x0, y0, w, h) in pixels, inside the
    image, or horizon (rows above it, 1 to H; default H // 2) give the window;
    step: every step-th pixel of every step-th row (>= 1). Elements are unorm16
    (65535 = 1.0), patches row-major, bin k = h * sat_bins + s within a patch;
    norm "sum":
    each patch's histogram sums to about 65535, "max": its largest bin is 65535.
    """
    if not isinstance(img, np.ndarray):
        raise TypeError(f"img must be a numpy array, not {type(img).__name__}")
    try:
        describer = Describer(img.shape, hue_bins, sat_bins, grid, roi, horizon, step, norm, pixel_format)
    except (TypeError, ValueError):
        image_view(img, pixel_format)  # the image's own fault (empty, too large, ...), when it has one, first
        raise
    return describer(img)
