"""Loop-closure detection (include/hsart/loop.h) and the whole per-frame pipeline."""
import ctypes
from dataclasses import dataclass

import numpy as np

from . import _args
from ._lib import (LOOP_MAX_CONSISTENCY, SEQ_MAX_CELL_MEAN_WINDOW, SEQ_MAX_LENGTH, ArtResult, Loop, LoopCell,
                   LoopDecision, Seq, SeqCell, SeqDecision, check, lib, pointer)
from .memory import VisualMemory
from .vision import Describer

NO_FRAME = 2**32 - 1


SEQ_ONE = 256  # Q8 of seq.h
FILTERS = ("sequence", "chain")


@dataclass(frozen=True)
class Decision:
    """One frame: the memory's cell, the single-frame candidate and the filtered loop.

    candidate_*: the paper's single-frame view-cell re-activation (score in [0, 1]).
    best_frame: the temporal filter's best earlier frame, whether or not it is accepted;
    loop / matched_frame: accepted by the filter; score: the filter's score of best_frame
    (sequence: mean normalized match in deviations, see seq.h; chain: in [0, 1]).
    Frames are -1 for none.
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
    best_frame: int = -1


def _check_result(art_result):
    """ctypes would pass anything by reference: refuse what is not an hsart_art_result_t."""
    if not isinstance(art_result, ArtResult):
        raise TypeError(f"art_result must come from VisualMemory.present_raw, not {type(art_result).__name__}")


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
        _check_result(art_result)
        check(lib.hsart_loop_update(ctypes.byref(self._loop), ctypes.byref(art_result),
                                    ctypes.byref(self._decision)), "loop update")
        return self._decision

    def reset(self):
        check(lib.hsart_loop_reset(ctypes.byref(self._loop)), "reset")


class SequenceMatcher:
    """hsart_seq_t: sequence matching over the view cells (include/hsart/seq.h).

    cells: the memory's capacity; history: frames a loop can reach back;
    length: frames per sequence; exclusion_frames: as LoopDetector;
    min_score: mean normalized match (in mean absolute deviations) a loop needs;
    cell_mean_window: frames in each cell's mean match, which is subtracted from
    its match (against perceptual aliasing); 0 turns that off.
    """

    def __init__(self, cells, history=4096, length=12, exclusion_frames=10, min_score=2.0, cell_mean_window=256):
        self.cells = _args.integer("cells", cells, 0, 2**31 - 1)
        self.history = _args.integer("history", history, 1, 2**31 - 1)
        cfg = lib.hsart_seq_config_default()
        cfg.length = _args.integer("length", length, 1, SEQ_MAX_LENGTH)
        cfg.exclusion_frames = _args.integer("exclusion_frames", exclusion_frames, 0, 2**31)
        cfg.min_score = _args.q8("min_score", min_score)
        cfg.cell_mean_window = _args.integer("cell_mean_window", cell_mean_window, 0, SEQ_MAX_CELL_MEAN_WINDOW)
        self.config = cfg
        self._rows = np.zeros(max(1, cfg.length * self.cells), np.int16)
        self._cell_means = (SeqCell * max(1, self.cells))()
        self._history = np.zeros(self.history, np.uint32)
        self._seq = Seq()
        check(lib.hsart_seq_init(ctypes.byref(self._seq), ctypes.byref(cfg),
                                 pointer(self._rows, ctypes.c_int16), self._rows.size,
                                 self._cell_means, len(self._cell_means), self.cells,
                                 pointer(self._history, ctypes.c_uint32), self.history), "SequenceMatcher")
        self._decision = SeqDecision()

    def update(self, art_result, scores, scored):
        """Decide for one frame from VisualMemory.present_raw(..., scores=) and the memory's count."""
        _check_result(art_result)
        scored = _args.integer("scored", scored, 0, self.cells)
        _args.uint16_buffer("scores", scores, scored)
        check(lib.hsart_seq_update(ctypes.byref(self._seq), ctypes.byref(art_result),
                                   pointer(scores, ctypes.c_uint16), scored,
                                   ctypes.byref(self._decision)), "sequence update")
        return self._decision

    def reset(self):
        check(lib.hsart_seq_reset(ctypes.byref(self._seq)), "reset")


class Tracker:
    """The memory and the loop layers over descriptors: the per-frame decision after the descriptor.

    filter="sequence" (default): loops from SequenceMatcher (length, history, min_score, cell_mean_window);
    filter="chain": loops from LoopDetector's consistency chain (consistency, tolerance, max_gap).
    The single-frame candidate (the paper's method) is reported either way.
    """

    def __init__(self, dim, capacity=4096, vigilance=0.98, choice=0.001, learning_rate=1.0, exclusion_frames=10,
                 consistency=3, tolerance=2, min_match=0.0, max_gap=1, filter="sequence", length=12,
                 history=None, min_score=2.0, cell_mean_window=256):
        if filter not in FILTERS:
            raise ValueError(f"filter must be one of {list(FILTERS)}, got {filter!r}")
        self.filter = filter
        self.memory = VisualMemory(dim, capacity, vigilance, choice, learning_rate)
        self.detector = LoopDetector(capacity, exclusion_frames, consistency, tolerance, min_match, max_gap)
        self.matcher = None
        if filter == "sequence":
            self.matcher = SequenceMatcher(capacity, history or 4096, length, exclusion_frames, min_score,
                                           cell_mean_window)
            self._scores = np.zeros(max(1, capacity), np.uint16)

    def process_descriptor(self, descriptor):
        if self.matcher is None:
            r = self.memory.present_raw(descriptor, learn=True)
        else:
            r = self.memory.present_raw(descriptor, learn=True, scores=self._scores)
        d = self.detector.update(r)
        common = (int(r.frame), int(r.cell), bool(r.is_new), r.match / r.input_norm, bool(d.candidate),
                  _frame(d.candidate_frame), d.candidate_score / 65535)
        if self.matcher is None:
            return Decision(*common, bool(d.loop), _frame(d.matched_frame), d.score / 65535,
                            _frame(d.matched_frame))
        s = self.matcher.update(r, self._scores, len(self.memory))
        best = _frame(s.best_frame)
        return Decision(*common, bool(s.loop), _frame(s.matched_frame), s.best_score / SEQ_ONE if best >= 0 else 0.0,
                        best)


class Pipeline(Tracker):
    """Descriptor, memory and loop detector for frames of one size: what firmware runs per frame.

    Memory and detector parameters are Tracker's; the other keywords go to Describer.
    """

    def __init__(self, shape, capacity=4096, vigilance=0.98, choice=0.001, learning_rate=1.0,
                 exclusion_frames=10, consistency=3, tolerance=2, min_match=0.0, max_gap=1, filter="sequence",
                 length=12, history=None, min_score=2.0, cell_mean_window=256, pixel_format="rgb",
                 **describe_options):
        self.describer = Describer(shape, pixel_format=pixel_format, **describe_options)
        super().__init__(self.describer.length, capacity, vigilance, choice, learning_rate, exclusion_frames,
                         consistency, tolerance, min_match, max_gap, filter, length, history, min_score,
                         cell_mean_window)
        self._descriptor = np.empty(self.describer.length, np.uint16)

    def process(self, img):
        return self.process_descriptor(self.describer(img, self._descriptor))
