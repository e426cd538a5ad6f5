"""The visual memory: Fuzzy ART view cells (docs/contract.md sections 4 and 10).

The arrays live in numpy (owned here), the arithmetic in the C core.
"""
from __future__ import annotations

import ctypes
import os
import pathlib
import tempfile
from dataclasses import dataclass
from typing import TYPE_CHECKING, Optional, Union

import numpy as np

from . import _args
from ._lib import Art, ArtConfig, ArtResult, Cell, check, lib, pointer

if TYPE_CHECKING:
    from numpy.typing import NDArray

MAX_DIM = 32768
MAX_CAPACITY = 2**31 - 1
CELL_DTYPE = np.dtype([("weight_sum", "<u4"), ("activations", "<u4"), ("first_frame", "<u4"),
                       ("last_frame", "<u4")])
assert CELL_DTYPE.itemsize == ctypes.sizeof(Cell)


@dataclass(frozen=True)
class Result:
    """One presentation: cell (-1 for none), is_new, match = S_J / |I| in [0, 1],
    match_q (its unorm16), frame index, the cell's previous_frame and first_frame."""
    cell: int
    is_new: bool
    match: float
    match_q: int
    frame: int
    previous_frame: int
    first_frame: int


def _readonly(array):
    view = array.view()
    view.flags.writeable = False
    return view


WEIGHT_BITS = (16, 8)


def weight_bits_arg(weight_bits) -> int:
    """weight_bits checked: 16 or 8 (TypeError for a non-integer, ValueError otherwise)."""
    if isinstance(weight_bits, bool) or not isinstance(weight_bits, (int, np.integer)):
        raise TypeError(f"weight_bits must be an int, not {type(weight_bits).__name__}")
    if int(weight_bits) not in WEIGHT_BITS:
        raise ValueError(f"weight_bits must be 16 or 8, got {weight_bits}")
    return int(weight_bits)


def art_config(dim, capacity, vigilance, choice, learning_rate, weight_bits=16):
    """hsart_art_config_t from the shim's units, every argument checked (TypeError/ValueError naming it)."""
    config = lib.hsart_art_config_default()
    config.dim = _args.integer("dim", dim, 1, MAX_DIM)
    config.capacity = _args.integer("capacity", capacity, 0, MAX_CAPACITY)
    config.vigilance = _args.fraction("vigilance", vigilance)
    config.choice = _args.fraction("choice", choice, low_open=True)
    config.learning_rate = _args.fraction("learning_rate", learning_rate, low_open=True)
    config.weight_bits = weight_bits_arg(weight_bits)
    return config


def narrow(descriptor: NDArray) -> NDArray:
    """The 8-bit descriptor of a unorm16 one (hsart_art_narrow): round(a * 255 / 65535), uint8."""
    a = np.require(descriptor, dtype=np.uint16, requirements=("C", "A"))
    out = np.empty(a.shape, np.uint8)
    check(lib.hsart_art_narrow(pointer(a, ctypes.c_uint16), a.size, pointer(out, ctypes.c_uint8)), "narrow")
    return out


SNAPSHOT_HEADER = 32  # a tracker snapshot's header; its memory blob follows (docs/storage-format.md section 3)
SNAPSHOT_VERSIONS = (2, 3)  # the tracker snapshot formats the library reads


def memory_of(data: bytes) -> bytes:
    """The version-1 memory blob in data: data itself, or the memory a tracker snapshot (version 2 or 3)
    holds (its length at offset 8, the blob at 32). Anything else is returned as it is, for the library to
    name."""
    version = int.from_bytes(data[4:6], "little")
    if len(data) >= SNAPSHOT_HEADER and data[:4] == b"HSAM" and version in SNAPSHOT_VERSIONS:
        return data[SNAPSHOT_HEADER:SNAPSHOT_HEADER + int.from_bytes(data[8:12], "little")]
    return data


def as_bytes(blob, name: str = "blob") -> bytes:
    """bytes of a bytes-like argument; TypeError naming it otherwise."""
    if not isinstance(blob, (bytes, bytearray, memoryview)):
        raise TypeError(f"{name} must be bytes, not {type(blob).__name__}")
    return bytes(blob)


def in_place(data: bytes) -> NDArray:
    """A read-only, aligned copy of data that the C library reads in place, as a firmware reads a map in
    flash (numpy's buffers are aligned)."""
    array = np.frombuffer(data, dtype=np.uint8).copy()
    array.flags.writeable = False
    return array


def _checked_blob(data, capacity, what):
    """(data, hsart_art_config_t, cells) of a memory blob the library has checked whole, before its header
    sizes any allocation; the configuration's capacity is `capacity` when given (at least the blob's cells)."""
    config, count = ArtConfig(), ctypes.c_uint32()
    check(lib.hsart_persist_check(data, len(data)), what)
    check(lib.hsart_persist_peek(data, len(data), ctypes.byref(config), ctypes.byref(count)), what)
    if capacity is not None:
        config.capacity = _args.integer("capacity", capacity, count.value, MAX_CAPACITY)
    return data, config, count.value


class VisualMemory:
    """A Fuzzy ART memory of at most `capacity` view cells over descriptors of length `dim`.

    dim in [1, 32768] (descriptor elements); capacity in [0, 2^31 - 1] cells,
    each 4 * dim bytes of weights (2 * dim with weight_bits=8); vigilance in
    [0, 1], choice and learning_rate in (0, 1]; each becomes the unorm16
    floor(x * 65535 + 0.5) of docs/contract.md section 4. weight_bits=8: 8-bit
    weights and descriptors (section 4.6); descriptors are still given as
    unorm16 (the library rounds them) or as their uint8 narrow().
    """

    def __init__(self, dim: int, capacity: int, vigilance: float, choice: float = 0.001,
                 learning_rate: float = 1.0, weight_bits: int = 16) -> None:
        self._bind(art_config(dim, capacity, vigilance, choice, learning_rate, weight_bits))

    def _buffers(self, config, learned_cells):
        """The weights (for learned_cells cells, uint16 or uint8 by the format) and cell arrays of config."""
        self.dim, self.capacity, self.weight_bits = config.dim, config.capacity, config.weight_bits
        dtype = np.uint8 if self.weight_bits == 8 else np.uint16
        try:
            self._weights = np.zeros((learned_cells, 2 * self.dim), dtype=dtype)
            self._cells = np.zeros(self.capacity, dtype=CELL_DTYPE)
        except MemoryError:
            need = learned_cells * 2 * self.dim * np.dtype(dtype).itemsize + self.capacity * CELL_DTYPE.itemsize
            raise MemoryError(f"not enough memory for {self.capacity} cells of dim {self.dim} ({need / 1e9:.1f} GB); "
                              "a smaller capacity (a blob's saved one too: capacity=)") from None
        self._art = Art()
        self._result = ArtResult()
        # The C library takes the weights as uint16_t elements whatever the format (art.h).
        return pointer(self._weights, ctypes.c_uint16), self._weights.nbytes // 2

    def _bind(self, config):
        """Allocate the buffers for a validated hsart_art_config_t and init the C memory."""
        weights_len, cells_len = ctypes.c_size_t(), ctypes.c_size_t()
        check(lib.hsart_art_buffer_lengths(ctypes.byref(config), ctypes.byref(weights_len),
                                           ctypes.byref(cells_len)), "VisualMemory")
        weights, length = self._buffers(config, config.capacity)
        check(lib.hsart_art_init(ctypes.byref(self._art), ctypes.byref(config), weights, length,
                                 self._cells.ctypes.data_as(ctypes.POINTER(Cell)), self._cells.size),
              "VisualMemory")

    # --- persistence (include/hsart/persist.h) ---------------------------------------

    def to_bytes(self) -> bytes:
        """The memory as a version-1 blob: little-endian, CRC-32 checked (persist.h)."""
        size = ctypes.c_size_t()
        check(lib.hsart_persist_size(ctypes.byref(self._art), ctypes.byref(size)), "to_bytes")
        out = ctypes.create_string_buffer(size.value)
        check(lib.hsart_persist_save(ctypes.byref(self._art), out, size.value, None), "to_bytes")
        return out.raw

    @classmethod
    def from_bytes(cls, blob: Union[bytes, bytearray, memoryview], capacity: Optional[int] = None) -> VisualMemory:
        """A memory loaded from a blob of to_bytes, with the saved capacity or `capacity`.

        Raises TypeError for a non-bytes argument, and HsartError naming the
        status (HSART_ERR_CRC_MISMATCH, HSART_ERR_TRUNCATED, ...) for a bad blob.
        """
        data, config, _ = _checked_blob(as_bytes(blob), capacity, "from_bytes")
        memory = cls.__new__(cls)
        memory._bind(config)
        check(lib.hsart_persist_load(ctypes.byref(memory._art), data, len(data)), "from_bytes")
        return memory

    @classmethod
    def from_map(cls, blob: Union[bytes, bytearray, memoryview], capacity: Optional[int] = None) -> VisualMemory:
        """A memory whose first cells are a taught map (include/hsart/map.h): the blob of to_bytes (or the
        memory of a tracker snapshot, Tracker.save or hsart run --save), kept
        read-only and used in place, as a firmware uses one in flash; the cells learned after it go to a
        buffer of capacity - map cells (capacity: the saved one by default). The map's cells recognise and
        win but never learn.

        Raises TypeError for a non-bytes argument, and HsartError naming the status for a bad blob.
        """
        data, config, count = _checked_blob(memory_of(as_bytes(blob)), capacity, "from_map")
        memory = cls.__new__(cls)
        memory._map = in_place(data)
        weights, length = memory._buffers(config, config.capacity - count)
        check(lib.hsart_art_init_map(ctypes.byref(memory._art), ctypes.byref(config), memory._map.ctypes.data,
                                     memory._map.size, weights, length,
                                     memory._cells.ctypes.data_as(ctypes.POINTER(Cell)), memory._cells.size),
              "from_map")
        return memory

    @property
    def map_cells(self) -> int:
        """Cells of the taught map (from_map), which never learn; 0 without a map."""
        return self._art.map_cells

    def save(self, path: Union[str, os.PathLike]) -> None:
        """Write to_bytes() to path atomically: a temporary file in the same folder, then a rename. Raises
        ValueError for a path that names no file, and the OSError of a folder that is missing or cannot be
        written, naming path."""
        if isinstance(path, str) and not path:
            raise ValueError("path must name a file, got ''")
        path = pathlib.Path(path)
        if path.name in ("", ".", "..") or path.is_dir():
            raise ValueError(f"path must name a file, got {str(path)!r}")
        blob = self.to_bytes()
        try:
            fd, tmp = tempfile.mkstemp(prefix=path.name + ".", suffix=".tmp", dir=path.parent)
        except OSError as exc:  # the folder: name the file asked for, not the temporary one
            raise type(exc)(exc.errno, f"cannot write {path}: {exc.strerror}") from None
        try:
            with os.fdopen(fd, "wb") as f:
                f.write(blob)
                f.flush()
                os.fsync(f.fileno())
            os.replace(tmp, path)
        except BaseException:
            os.unlink(tmp)
            raise

    @classmethod
    def load(cls, path: Union[str, os.PathLike], capacity: Optional[int] = None) -> VisualMemory:
        """from_bytes of the file at path."""
        return cls.from_bytes(pathlib.Path(path).read_bytes(), capacity)

    @property
    def vigilance_q(self) -> int:
        """The vigilance as C holds it, unorm16 (65535 = 1.0)."""
        return self._art.config.vigilance

    @property
    def choice_q(self) -> int:
        """The choice parameter, unorm16."""
        return self._art.config.choice

    @property
    def learning_rate_q(self) -> int:
        """The learning rate, unorm16."""
        return self._art.config.learning_rate

    def __len__(self) -> int:
        return self._art.count

    @property
    def frames(self) -> int:
        """Presentations with learning so far (the next frame's index)."""
        return self._art.frames

    @property
    def weights(self) -> NDArray:
        """Read-only [cells, 2 * dim] of the committed weights, uint16 (uint8 with weight_bits=8): a view, or
        with a map a copy of the map's weights followed by the learned cells'."""
        if self._art.map_cells == 0:
            return _readonly(self._weights[: self._art.count])
        n = self._art.map_cells
        ctype = ctypes.c_uint8 if self.weight_bits == 8 else ctypes.c_uint16
        taught = np.ctypeslib.as_array(ctypes.cast(self._art.map, ctypes.POINTER(ctype)),  # where C reads them
                                       shape=(n, 2 * self.dim))
        return _readonly(np.concatenate([taught, self._weights[: self._art.count - n]]))

    @property
    def cells(self) -> NDArray:
        """Read-only per-cell metadata: weight_sum, activations, first_frame, last_frame."""
        return _readonly(self._cells[: self._art.count])

    def descriptor_array(self, descriptor: NDArray) -> NDArray:
        """descriptor checked (a uint16 numpy array of shape (dim,), or uint8 for 8-bit weights) and
        C-contiguous: what the memory takes, narrowed for 8-bit weights."""
        if not isinstance(descriptor, np.ndarray):
            raise TypeError(f"descriptor must be a numpy array, not {type(descriptor).__name__}")
        if descriptor.dtype == np.uint8 and self.weight_bits == 8 and descriptor.shape == (self.dim,):
            return np.require(descriptor, requirements=("C",))
        if descriptor.dtype != np.uint16:
            accepted = "uint16 (unorm16) or uint8 (unorm8)" if self.weight_bits == 8 else "uint16 (unorm16)"
            raise TypeError(f"descriptor must be {accepted}, not {descriptor.dtype}")
        if descriptor.shape != (self.dim,):
            raise ValueError(f"descriptor must have shape ({self.dim},), got {descriptor.shape}")
        # C-contiguous and aligned: an array unpickled from a byte buffer (Dask) may start at an odd address,
        # and the C library reads uint16_t elements.
        a = np.require(descriptor, requirements=("C", "A"))
        return narrow(a) if self.weight_bits == 8 else a

    def present(self, descriptor: NDArray, learn: bool = True) -> Result:
        """Present one descriptor; learn=False recognises only and changes nothing.

        Raises HsartError(HSART_ERR_MEMORY_FULL) when a new cell is needed and
        the memory holds `capacity` cells; the memory is then unchanged.
        """
        return self._wrap(self.present_raw(descriptor, learn))

    def present_raw(self, descriptor: NDArray, learn: bool = True, scores: Optional[NDArray] = None) -> ArtResult:
        """As present, but returns the C hsart_art_result_t (reused by the next call), for the loop layers.

        With scores (a uint16 array of at least capacity elements), the match
        of every cell is written into it (hsart_art_present_scores).
        """
        _args.flag("learn", learn)
        a = self.descriptor_array(descriptor)
        eight = self.weight_bits == 8
        data = pointer(a, ctypes.c_uint8 if eight else ctypes.c_uint16)
        if scores is None:
            present = lib.hsart_art_present8 if eight else lib.hsart_art_present
            check(present(ctypes.byref(self._art), data, a.size, learn, ctypes.byref(self._result)), "present")
        else:
            _args.uint16_buffer("scores", scores, self.capacity)
            present = lib.hsart_art_present_scores8 if eight else lib.hsart_art_present_scores
            check(present(ctypes.byref(self._art), data, a.size, learn, ctypes.byref(self._result),
                          pointer(scores, ctypes.c_uint16), scores.size), "present")
        return self._result

    def scores(self, descriptor: NDArray) -> NDArray:
        """The match of every committed cell with descriptor, unorm16 [cells]; recognise-only, nothing changes."""
        out = np.zeros(max(1, self.capacity), np.uint16)
        self.present_raw(descriptor, learn=False, scores=out)
        return out[: len(self)].copy()

    @staticmethod
    def _wrap(r):
        return Result(r.cell, bool(r.is_new), r.match / r.input_norm, r.match_q, r.frame, r.previous_frame,
                      r.first_frame)

    def reset(self) -> None:
        """Forget every cell and the frame count; with a map, go back to the map as it was attached."""
        check(lib.hsart_art_reset(ctypes.byref(self._art)), "reset")
