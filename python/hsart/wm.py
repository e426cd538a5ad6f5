"""A tracker with a bounded working memory (include/hsart/wm.h): at most `slots` view cells in RAM, the
others in a long-term store, read and written whole, that come back when the robot returns to their
stretch of route.

    store = CellStore()                                  # records by id, here in a dict
    tracker = WorkingMemoryTracker(128, slots=256, store=store)
    decision = tracker.process_descriptor(d)             # as Tracker's
    tracker.reads, tracker.writes                        # records moved so far
"""
from __future__ import annotations

import ctypes
from typing import Any, Dict, Optional

import numpy as np

from . import _args
from ._lib import STORE_READ, STORE_WRITE, CellStore as _CStore, HsartError, Wm, check, lib, pointer
from .loop import Tracker


class CellStore:
    """A long-term store in Python for WorkingMemoryTracker: each cell's record (bytes) by id, in a dict;
    `capacity` ids at most. A firmware's store writes the same records to flash or SD (wm.h)."""

    def __init__(self, capacity: int = 2**31 - 1) -> None:
        self.capacity = _args.integer("capacity", capacity, 1, 2**31 - 1)
        self.records: Dict[int, bytes] = {}

    def write(self, cell_id: int, record: bytes) -> None:
        """Keep one cell's record."""
        self.records[cell_id] = record

    def read(self, cell_id: int) -> bytes:
        """The record written for cell_id; KeyError when there is none."""
        return self.records[cell_id]


class WorkingMemoryTracker(Tracker):
    """Tracker (every keyword of it) over `slots` view cells in RAM, the other cells in `store`
    (CellStore, or any object with write(id, bytes), read(id) -> bytes and capacity). retrieve: how many
    cells after the frame's stretch (after a loop, its matched frame's cell; else the frame's own) are read
    back, or touched when in RAM, when that cell is not among the `retrieve` newest (1 to 64, default 16);
    anchors: the most cells kept while they are anchors, a sparse trace of the whole route (default half
    the slots; slots must be at least anchors + retrieve + 2). Decisions equal Tracker's while every
    cell fits, and a decision's cell is the cell's id; save(), load() and reset() are not offered."""

    def __init__(self, dim: int, slots: int, store: Any, retrieve: Optional[int] = None,
                 anchors: Optional[int] = None, **options: Any) -> None:
        if "taught_map" in options or options.get("learn", True) is not True:
            raise ValueError("a working memory learns, and starts empty: no taught_map, no learn=False")
        for name in ("write", "read", "capacity"):
            if not hasattr(store, name):
                raise TypeError(f"store must have write, read and capacity (see hsart.wm.CellStore); no {name}")
        defaults = lib.hsart_wm_config_default()
        self._wm_config = defaults
        if retrieve is not None:
            self._wm_config.retrieve = _args.integer("retrieve", retrieve, 1, 64)
        if anchors is not None:
            self._wm_config.anchors = _args.integer("anchors", anchors, 1, slots)
        self.store = store
        self._problem: Optional[BaseException] = None
        super().__init__(dim, capacity=slots, **options)

    def _start(self, cfg, taught_map):
        """hsart_wm_init over the store's callbacks, in an arena of its own."""
        self._write = STORE_WRITE(self._store_write)  # kept: C holds these pointers
        self._read = STORE_READ(self._store_read)
        c_store = _CStore(None, self._write, self._read, _args.integer("store.capacity", self.store.capacity, 1,
                                                                       2**31 - 1))
        words = ctypes.c_size_t()
        check(lib.hsart_wm_arena_words(ctypes.byref(cfg), ctypes.byref(words)), "WorkingMemoryTracker")
        self._arena = np.zeros(words.value, np.uint32)
        self._wm = Wm()
        check(lib.hsart_wm_init(ctypes.byref(self._wm), ctypes.byref(cfg), ctypes.byref(self._wm_config),
                                ctypes.byref(c_store), pointer(self._arena, ctypes.c_uint32), self._arena.size),
              "WorkingMemoryTracker")
        self._state = self._wm.tracker  # a view into self._wm

    def _store_write(self, _context, cell_id, record, length):
        try:
            self.store.write(int(cell_id), ctypes.string_at(record, length))
            return 0
        except Exception as exc:  # never into C: the call fails with HSART_ERR_FLASH, the error is kept
            self._problem = exc
            return -1

    def _store_read(self, _context, cell_id, record, length):
        try:
            data = self.store.read(int(cell_id))
            if len(data) != length:
                raise ValueError(f"the store's record of cell {cell_id} has {len(data)} bytes, not {length}")
            ctypes.memmove(record, data, length)
            return 0
        except Exception as exc:
            self._problem = exc
            return -1

    @property
    def slots(self) -> int:
        """Cells the working memory holds at most (one of them is always kept free)."""
        return int(self._wm.tracker.memory.config.capacity)

    @property
    def cells(self) -> int:
        """View cells committed since the start: in the working memory and in the store."""
        return int(self._wm.next_id)

    @property
    def resident(self) -> int:
        """Cells in the working memory now."""
        return int(self._wm.tracker.memory.count)

    @property
    def reads(self) -> int:
        """Records read back from the store so far."""
        return int(self._wm.reads)

    @property
    def writes(self) -> int:
        """Records written to the store so far."""
        return int(self._wm.writes)

    @property
    def record_bytes(self) -> int:
        """Bytes of one cell's record in the store (hsart_wm_record_bytes)."""
        size = ctypes.c_size_t()
        check(lib.hsart_wm_record_bytes(ctypes.byref(self.config), ctypes.byref(size)), "record_bytes")
        return size.value

    def process_descriptor(self, descriptor):
        """As Tracker.process_descriptor, then the working memory's moves (wm.h). When a move fails
        (HSART_ERR_FLASH: a store that raised, chained to its exception; HSART_ERR_CRC_MISMATCH,
        HSART_ERR_CORRUPT, HSART_ERR_CAPACITY) the frame was decided and counted all the same: the
        HsartError raised carries that Decision as .decision; do not present the frame again."""
        a = self.descriptor_array(descriptor)
        self._problem = None
        frame = self.frame
        status = lib.hsart_wm_descriptor(ctypes.byref(self._wm), pointer(a, ctypes.c_uint16), a.size,
                                         ctypes.byref(self._decision))
        try:
            check(status, "working memory")
        except HsartError as exc:
            exc.decision = self._decide() if self.frame == frame + 1 else None
            raise exc from self._problem
        return self._decide()

    def memory_blob(self) -> bytes:
        raise NotImplementedError("the working memory holds some cells only; the others are in the store")

    def save(self) -> bytes:
        raise NotImplementedError("a working-memory tracker is not saved as a snapshot (include/hsart/wm.h)")

    def load(self, blob) -> None:
        raise NotImplementedError("a working-memory tracker does not load a snapshot (include/hsart/wm.h)")

    def reset(self) -> None:
        raise NotImplementedError("a working-memory tracker has no reset; make a new one with a new store")
