"""Loop-closure detection (include/hsart/loop.h) and the whole per-frame pipeline."""
import ctypes
from dataclasses import dataclass

import numpy as np

from . import _args
from ._lib import LOOP_MAX_CONSISTENCY, Loop, LoopCell, LoopDecision, check, lib
from .memory import VisualMemory
from .vision import Describer

NO_FRAME = 2**32 - 1


@dataclass(frozen=True)
class Decision:
    """One frame: the memory's cell, the single-frame candidate and the filtered loop.

    matched_frame / candidate_frame are -1 for none; scores are in [0, 1].
    """
    frame: int
    cell: int
    is_new: bool
    match: float
    candidate: bool
    candidate_frame: int
    candidate_score: float
    loop: bool
    matched_frame: int
    score: float


def _frame(value):
    return -1 if value == NO_FRAME else int(value)


class LoopDetector:
    """hsart_loop_t over a VisualMemory's learning results.

    exclusion_frames: matches must be older than t - exclusion_frames;
    consistency: consecutive consistent candidates needed (1 = single frame);
    tolerance: frames of slack between consecutive matched frames;
    min_match: candidates with a memory match below it are dropped;
    max_gap: a chain continues from a candidate at most max_gap frames back.
    """

    def __init__(self, capacity, exclusion_frames=10, consistency=3, tolerance=2, min_match=0.0, max_gap=1):
        self.capacity = _args.integer("capacity", capacity, 0, 2**31 - 1)
        cfg = lib.hsart_loop_config_default()
        cfg.exclusion_frames = _args.integer("exclusion_frames", exclusion_frames, 0, 2**31)
        cfg.consistency = _args.integer("consistency", consistency, 1, LOOP_MAX_CONSISTENCY)
        cfg.tolerance = _args.integer("tolerance", tolerance, 0, 1000)
        cfg.min_match = _args.fraction("min_match", min_match)
        cfg.max_gap = _args.integer("max_gap", max_gap, 1, 1000)
        self.config = cfg
        self._cells = (LoopCell * max(1, self.capacity))()
        self._loop = Loop()
        check(lib.hsart_loop_init(ctypes.byref(self._loop), ctypes.byref(cfg), self._cells, self.capacity),
              "LoopDetector")
        self._decision = LoopDecision()

    def update(self, art_result):
        """Decide for one frame from VisualMemory.present_raw's result; returns the C decision (reused)."""
        check(lib.hsart_loop_update(ctypes.byref(self._loop), ctypes.byref(art_result),
                                    ctypes.byref(self._decision)), "loop update")
        return self._decision

    def reset(self):
        check(lib.hsart_loop_reset(ctypes.byref(self._loop)), "reset")


class Tracker:
    """The memory and the loop detector over descriptors: the per-frame decision after the descriptor."""

    def __init__(self, dim, capacity=4096, vigilance=0.98, choice=0.001, learning_rate=1.0, exclusion_frames=10,
                 consistency=3, tolerance=2, min_match=0.0, max_gap=1):
        self.memory = VisualMemory(dim, capacity, vigilance, choice, learning_rate)
        self.detector = LoopDetector(capacity, exclusion_frames, consistency, tolerance, min_match, max_gap)

    def process_descriptor(self, descriptor):
        r = self.memory.present_raw(descriptor, learn=True)
        d = self.detector.update(r)
        return Decision(int(r.frame), int(r.cell), bool(r.is_new), r.match / r.input_norm, bool(d.candidate),
                        _frame(d.candidate_frame), d.candidate_score / 65535, bool(d.loop),
                        _frame(d.matched_frame), d.score / 65535)


class Pipeline(Tracker):
    """Descriptor, memory and loop detector for frames of one size: what firmware runs per frame.

    Memory and detector parameters are Tracker's; the other keywords go to Describer.
    """

    def __init__(self, shape, capacity=4096, vigilance=0.98, choice=0.001, learning_rate=1.0,
                 exclusion_frames=10, consistency=3, tolerance=2, min_match=0.0, max_gap=1, pixel_format="rgb",
                 **describe_options):
        self.describer = Describer(shape, pixel_format=pixel_format, **describe_options)
        super().__init__(self.describer.length, capacity, vigilance, choice, learning_rate, exclusion_frames,
                         consistency, tolerance, min_match, max_gap)
        self._descriptor = np.empty(self.describer.length, np.uint16)

    def process(self, img):
        return self.process_descriptor(self.describer(img, self._descriptor))
