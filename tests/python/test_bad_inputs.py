"""One test per row of the README's table of bad inputs (the Python side;
the C side of each row is named in the table)."""
import re
import struct

import numpy as np
import pytest

import hsart


def img(h=8, w=8, value=0):
    return np.full((h, w, 3), value, np.uint8)


# --- NULL pointers / None ---------------------------------------------------------
@pytest.mark.parametrize("call", [
    lambda: hsart.describe(None), lambda: hsart.hs_quantize(None),
    lambda: hsart.VisualMemory(8, 4, 0.9).present(None), lambda: hsart.VisualMemory.from_bytes(None),
])
def test_none_is_a_type_error(call):
    with pytest.raises(TypeError):
        call()


# --- zero and huge sizes, overflow in the size functions and strides ----------------
@pytest.mark.parametrize("call,exc,word", [
    (lambda: hsart.describe(np.zeros((0, 4, 3), np.uint8)), ValueError, "empty"),
    (lambda: hsart.describe(np.zeros((4, 0, 3), np.uint8)), ValueError, "empty"),
    (lambda: hsart.describe(np.zeros((70000, 1, 3), np.uint8)), ValueError, "at most 65535"),
    (lambda: hsart.VisualMemory(0, 4, 0.9), ValueError, "dim"),
    (lambda: hsart.VisualMemory(32769, 4, 0.9), ValueError, "dim"),
    (lambda: hsart.VisualMemory(8, 2**31, 0.9), ValueError, "capacity"),
    (lambda: hsart.VisualMemory(8, -1, 0.9), ValueError, "capacity"),
])
def test_sizes_out_of_range(call, exc, word):
    with pytest.raises(exc, match=word):
        call()


# --- parameters out of range: NaN, negative, above 1 ----------------------------------
@pytest.mark.parametrize("name", ["vigilance", "choice", "learning_rate"])
@pytest.mark.parametrize("value", [float("nan"), -0.01, 1.01, float("inf")])
def test_memory_parameters_out_of_range(name, value):
    kwargs = dict(vigilance=0.9, choice=0.001, learning_rate=1.0)
    kwargs[name] = value
    with pytest.raises(ValueError, match=name):
        hsart.VisualMemory(8, 4, **kwargs)


@pytest.mark.parametrize("name,value", [("choice", 0.0), ("learning_rate", 0.0), ("choice", 1e-6)])
def test_open_interval_parameters_refuse_zero(name, value):
    with pytest.raises(ValueError, match=name):
        hsart.VisualMemory(8, 4, 0.9, **{name: value})


@pytest.mark.parametrize("value", [float("nan"), -1.0, 2.0])
def test_loop_min_match_out_of_range(value):
    with pytest.raises(ValueError, match="min_match"):
        hsart.LoopDetector(4, min_match=value)


# --- a full memory, recognise-only on an empty memory --------------------------------
def test_full_memory_and_empty_recognise_only():
    mem = hsart.VisualMemory(4, 1, 1.0)
    mem.present(np.array([1, 2, 3, 4], np.uint16))
    before = mem.to_bytes()
    with pytest.raises(hsart.HsartError) as info:
        mem.present(np.array([9, 9, 9, 9], np.uint16))
    assert info.value.name == "HSART_ERR_MEMORY_FULL" and mem.to_bytes() == before
    empty = hsart.VisualMemory(4, 8, 0.9)
    r = empty.present(np.array([1, 2, 3, 4], np.uint16), learn=False)
    assert (r.cell, r.is_new, r.match, len(empty), empty.frames) == (-1, False, 0.0, 0, 0)


# --- corrupt, truncated and wrong-endian blobs ------------------------------------------
def _blob():
    mem = hsart.VisualMemory(4, 8, 0.9)
    for a in ([1, 2, 3, 4], [60000, 2, 3, 4], [1, 2, 3, 4]):
        mem.present(np.array(a, np.uint16))
    return mem.to_bytes()


def test_wrong_endian_blob_is_refused():
    blob = _blob()
    # What a big-endian writer casting its struct would produce: every field byte-swapped.
    fields = struct.unpack_from("<4sHHIIHHHHIIII", blob)
    swapped = struct.pack(">4sHHIIHHHHIIII", *fields) + blob[40:]
    with pytest.raises(hsart.HsartError, match="HSART_ERR_UNSUPPORTED_VERSION"):
        hsart.VisualMemory.from_bytes(swapped)


@pytest.mark.parametrize("edit,name", [(lambda b: b[:20], "HSART_ERR_TRUNCATED"),
                                       (lambda b: b[:-4] + b"\0\0\0\0", "HSART_ERR_CRC_MISMATCH"),
                                       (lambda b: bytes(len(b)), "HSART_ERR_BAD_MAGIC")])
def test_corrupt_and_truncated_blobs(edit, name):
    with pytest.raises(hsart.HsartError, match=name):
        hsart.VisualMemory.from_bytes(edit(_blob()))


# --- 1 x 1 images ------------------------------------------------------------------------
def test_one_by_one_image():
    one = img(1, 1, 200)
    # The default window is the rows above the horizon at H/2 = 0: no row; named.
    with pytest.raises(hsart.HsartError, match="HSART_ERR_HORIZON"):
        hsart.describe(one)
    d = hsart.describe(one, grid=(1, 1), roi=(0, 0, 1, 1))
    assert d.sum() == 65535 and d[0] == 65535  # one grey pixel: all in bin 0
    with pytest.raises(hsart.HsartError, match="HSART_ERR_EMPTY_PATCH"):
        hsart.describe(one, grid=(2, 2), roi=(0, 0, 1, 1))
    assert hsart.hs_quantize(one).shape == (1, 1)


# --- grey images: a documented result, not an error ----------------------------------------
@pytest.mark.parametrize("value", [0, 77, 255])
def test_grey_images_fill_bin_zero(value):
    d = hsart.describe(img(16, 16, value)).reshape(4, 32)
    assert (d[:, 0] == 65535).all() and (d[:, 1:] == 0).all()


# --- non-contiguous numpy arrays and wrong dtypes ------------------------------------------
def test_views_and_dtypes():
    rng = np.random.default_rng(3)
    base = rng.integers(0, 256, (40, 60, 3), dtype=np.uint8)
    want = hsart.describe(np.ascontiguousarray(base[::2, ::3]))
    np.testing.assert_array_equal(hsart.describe(base[::2, ::3]), want)      # strided rows and columns
    np.testing.assert_array_equal(hsart.describe(base[::-1][::-1]), hsart.describe(base))
    with pytest.raises(TypeError, match="uint8"):
        hsart.describe(base.astype(np.float64))
    with pytest.raises(TypeError, match="uint8"):
        hsart.describe(base.astype(np.int16))
    with pytest.raises(ValueError):
        hsart.describe(base[:, :, :2])                                       # two channels
    mem = hsart.VisualMemory(4, 4, 0.9)
    with pytest.raises(TypeError, match="uint16"):
        mem.present(np.zeros(4, np.float32))
    with pytest.raises(ValueError, match="shape"):
        mem.present(np.zeros(5, np.uint16))
    r = mem.present(np.zeros(8, np.uint16)[::2])                             # a strided descriptor is fine
    assert r.is_new
    with pytest.raises(TypeError):
        mem.present([0, 0, 0, 0])                                            # a list, not an array


def test_c_writes_only_into_writeable_aligned_buffers():
    from hsart.vision import Describer
    image = img(48, 64)
    describer = Describer(image.shape)
    frozen = bytes(2 * describer.length)
    unaligned = np.frombuffer(bytearray(2 * describer.length + 1), np.uint16, describer.length, 1)
    for out in (np.frombuffer(frozen, np.uint16), unaligned):
        with pytest.raises(ValueError, match="writeable, aligned"):
            describer(image, out=out)
    assert frozen == bytes(2 * describer.length)
    memory = hsart.VisualMemory(describer.length, 4, 0.9)
    with pytest.raises(ValueError, match="scores must be a writeable, aligned array"):
        memory.present_raw(describer(image), scores=np.frombuffer(bytes(8), np.uint16))


@pytest.mark.parametrize("shape, exc, word", [
    ((48,), TypeError, "shape must be (height, width)"), (None, TypeError, "shape must be (height, width)"),
    ("ab", TypeError, "shape must be (height, width)"), ((-48, 64), ValueError, "shape[0] (height) must be in [1, 65535]"),
    ((48, 0), ValueError, "shape[1] (width) must be in [1, 65535]"), ((48.0, 64), TypeError, "must be an int"),
    ((48, 70000), ValueError, "shape[1] (width) must be in [1, 65535]"),
])
def test_a_pipeline_or_describer_for_no_frame_size_is_refused_at_once(shape, exc, word):
    from hsart.vision import Describer
    for make in (hsart.Pipeline, Describer):
        with pytest.raises(exc, match=re.escape(word)):
            make(shape)
    assert hsart.Pipeline((48, 64, 3)).describer.shape == (48, 64)  # an image's shape: its channels aside


def test_a_memory_too_large_for_this_machine_says_what_to_lower(monkeypatch):
    # The allocation refused as numpy refuses one the machine cannot give (a real one of 2.8e14 bytes would abort
    # under AddressSanitizer's allocator instead of raising).
    from hsart import memory

    def refuse(*args, **kwargs):
        raise MemoryError("Unable to allocate")
    monkeypatch.setattr(memory.np, "zeros", refuse)
    with pytest.raises(MemoryError, match=re.escape("for 2147483647 cells of dim 32768 (281509.3 GB)")
                       + ".*a smaller capacity"):
        hsart.VisualMemory(32768, 2**31 - 1, 0.9)
