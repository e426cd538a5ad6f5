"""Loop-closure detection (include/hsart/loop.h) and the whole per-frame pipeline."""
from __future__ import annotations

import ctypes
import dataclasses
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Optional, Sequence, Tuple, Union

import numpy as np

from . import _args
from ._lib import (LOOP_MAX_CONSISTENCY, SEQ_MAX_CELL_MEAN_WINDOW, SEQ_MAX_LENGTH, SEQ_MAX_SLOPE, SEQ_MAX_SLOPES,
                   ArtConfig, ArtResult, Loop, LoopCell, LoopDecision, Seq, SeqCell, SeqDecision, TrackerDecision,
                   TrackerState, check, lib, pointer)
from .memory import art_config, as_bytes, in_place, memory_of, weight_bits_arg
from .vision import Describer, image_view

if TYPE_CHECKING:
    from numpy.typing import NDArray
    from ._lib import DescribeConfig

NO_FRAME = 2**32 - 1


SEQ_ONE = 256  # Q8 of seq.h
FOLLOW_TOLERANCE = 2  # frames from the predicted one a followed frame's best may lie (HSART_TRACKER_FOLLOW_TOLERANCE)
FILTERS = ("sequence", "chain")


@dataclass(frozen=True)
class Decision:
    """One frame: the memory's cell, the single-frame candidate and the filtered loop.

    candidate_*: the paper's single-frame view-cell re-activation (score in [0, 1]).
    best_frame: the temporal filter's best earlier frame, whether or not it is accepted;
    loop / matched_frame: accepted by the filter; score: the filter's score of best_frame
    (sequence: how far it stands above the frame's other candidates, in their mean absolute
    deviations, see seq.h; chain: in [0, 1]); sequence_score: the mean normalized match along
    the best trajectory; candidates: the frames it was compared with (sequence only);
    trajectory_match: in [0, 1], how well the cells of the last `length` frames match those of the
    best frame's trajectory at its best slope (tracker.h; a loop needs it at least
    min_trajectory_match, unless at least min_recognised of those frames are recognised);
    recognised: of the last `length` frames, those filed under a cell already seen at least
    exclusion_frames before them (tracker.h); follow_match: in [0, 1], how well the newest frame's cell
    matches best_frame's (matched_frame's for a loop the path kept); followed: the loop follows the path of
    an earlier loop (min_follow_score, min_follow_match; tracker.h), at its best_frame or, kept on the path
    (keep_path), at a matched_frame that is not; backfill: the (frame, matched_frame) pairs, newest
    first, of the frames just before this one that its loop takes back as loops, when it starts a path
    (tracker.h, backfilled; a consumer marks those that are no loop yet); taken_back: a loop only because
    a later frame's loop took it back (take_back); held: the camera stood still since the last
    kept frame, whose decision this one repeats (hold; tracker.h).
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
    sequence_score: float = 0.0
    candidates: int = 0
    learned: bool = True
    trajectory_match: float = 0.0
    recognised: int = 0
    follow_match: float = 0.0
    followed: bool = False
    held: bool = False
    backfill: Tuple[Tuple[int, int], ...] = ()
    taken_back: bool = False


def take_back(decisions: Sequence[Decision]) -> list:
    """The decisions of consecutive frames with every frame a later loop took back (Decision.backfill) that is
    no loop yet made a loop, matched to the frame the backfill names, with taken_back True: the rows a
    consumer keeps once their frames are final (`hsart run` prints them so, `backfill` frames late). A new
    list; the decisions themselves do not change."""
    out = list(decisions)
    at = {d.frame: i for i, d in enumerate(out)}
    for d in decisions:
        for frame, matched in d.backfill:
            i = at.get(frame)
            if i is not None and not out[i].loop:
                out[i] = dataclasses.replace(out[i], loop=True, matched_frame=matched, taken_back=True)
    return out


def _check_result(art_result):
    """ctypes would pass anything by reference: refuse what is not an hsart_art_result_t."""
    if not isinstance(art_result, ArtResult):
        raise TypeError(f"art_result must come from VisualMemory.present_raw, not {type(art_result).__name__}")


def _frame(value):
    return -1 if value == NO_FRAME else int(value)


class LoopDetector:
    """hsart_loop_t over a VisualMemory's learning results.

    capacity: the memory's, in cells (0 to 2^31 - 1);
    exclusion_frames: matches must be older than t - exclusion_frames (0 to 2^31);
    consistency: consecutive consistent candidates needed, 1 (single frame) to 32;
    tolerance: frames of slack between consecutive matched frames, 0 to 1000;
    min_match: candidates with a memory match below it (in [0, 1]) are dropped;
    max_gap: a chain continues from a candidate at most max_gap frames back, 1 to 1000.
    """

    def __init__(self, capacity: int, exclusion_frames: int = 10, consistency: int = 3, tolerance: int = 2,
                 min_match: float = 0.0, max_gap: int = 1) -> None:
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

    def update(self, art_result: ArtResult) -> LoopDecision:
        """Decide for one frame from VisualMemory.present_raw's result; returns the C decision (reused)."""
        _check_result(art_result)
        check(lib.hsart_loop_update(ctypes.byref(self._loop), ctypes.byref(art_result),
                                    ctypes.byref(self._decision)), "loop update")
        return self._decision

    def reset(self) -> None:
        check(lib.hsart_loop_reset(ctypes.byref(self._loop)), "reset")


def sequence_defaults() -> dict:
    """The sequence matcher's defaults, read from C (hsart_seq_config_default), in the shim's units:
    length, exclusion_frames, min_score (mean absolute deviations), cell_mean_window, min_candidates,
    peak_drop (a fraction) and slopes (reference frames per query frame)."""
    c = lib.hsart_seq_config_default()
    return {"length": c.length, "exclusion_frames": c.exclusion_frames, "min_score": c.min_score / SEQ_ONE,
            "cell_mean_window": c.cell_mean_window, "min_candidates": c.min_candidates,
            "peak_drop": c.peak_drop / SEQ_ONE, "slopes": tuple(c.slopes[i] / SEQ_ONE for i in range(c.slope_count))}


def _slopes(values):
    """Slopes (reference frames per query frame) as the Q8 integers of seq.h, floor(v * 256 + 0.5)."""
    try:
        values = tuple(values)
    except TypeError:
        raise TypeError(f"slopes must be a sequence of numbers, not {type(values).__name__}") from None
    if not 1 <= len(values) <= SEQ_MAX_SLOPES:
        raise ValueError(f"slopes must hold 1 to {SEQ_MAX_SLOPES} values, got {len(values)}")
    out = []
    for v in values:
        q = _args.q8("slopes", v)
        if not 1 <= q <= SEQ_MAX_SLOPE:
            raise ValueError(f"slopes must lie in [1/256, {SEQ_MAX_SLOPE // SEQ_ONE}], got {v}")
        out.append(q)
    return out


class SequenceMatcher:
    """hsart_seq_t: sequence matching over the view cells (include/hsart/seq.h).

    cells: the memory's capacity (0 to 2^31 - 1); history: frames a loop can
    reach back (1 to 2^31 - 1). Every other parameter defaults to C's
    (sequence_defaults()):
    length: frames per sequence, 1 to 64; exclusion_frames: as LoopDetector;
    min_score: how far the best candidate must stand above the frame's other
    candidates, in their mean absolute deviations (finite, Q8: 1/256 steps),
    to be a loop;
    cell_mean_window: frames in each cell's mean match, which is subtracted
    from its match (against perceptual aliasing), 0 turns that off (0 to 65535);
    min_candidates: candidates a decision needs (>= 2); peak_drop: the fraction
    of the best score's height that bounds its peak, in [0, 1] (the matched
    frame is the peak's centre); slopes: 1 to 16 values of reference frames
    per query frame searched, each in [1/256, 4].
    """

    INTEGER_RANGES = {"length": (1, SEQ_MAX_LENGTH), "exclusion_frames": (0, 2**31),
                      "cell_mean_window": (0, SEQ_MAX_CELL_MEAN_WINDOW), "min_candidates": (2, 2**31)}

    def __init__(self, cells: int, history: int = 4096, length: Optional[int] = None,
                 exclusion_frames: Optional[int] = None, min_score: Optional[float] = None,
                 cell_mean_window: Optional[int] = None, min_candidates: Optional[int] = None,
                 peak_drop: Optional[float] = None, slopes: Optional[Sequence[float]] = None) -> None:
        self.cells = _args.integer("cells", cells, 0, 2**31 - 1)
        self.history = _args.integer("history", history, 1, 2**31 - 1)
        cfg = lib.hsart_seq_config_default()
        given = {"length": length, "exclusion_frames": exclusion_frames, "cell_mean_window": cell_mean_window,
                 "min_candidates": min_candidates}
        for name, value in given.items():
            if value is not None:
                setattr(cfg, name, _args.integer(name, value, *self.INTEGER_RANGES[name]))
        if min_score is not None:
            cfg.min_score = _args.q8("min_score", min_score)
        if peak_drop is not None:
            cfg.peak_drop = _args.q8_fraction("peak_drop", peak_drop)
        if slopes is not None:
            q = _slopes(slopes)
            cfg.slope_count = len(q)
            for i, v in enumerate(q):
                cfg.slopes[i] = v
        self.config = cfg
        self._rows = np.zeros(max(1, cfg.length * self.cells), np.int16)
        self._cell_means = (SeqCell * max(1, self.cells))()
        # The history ring: uint16 cell indices up to 65,536 cells (seq.h, HSART_SEQ_HISTORY_WORDS).
        self._history = np.zeros((self.history + 1) // 2 if self.cells <= 65536 else self.history, np.uint32)
        self._candidates = np.zeros(self.history, np.int32)
        self._seq = Seq()
        check(lib.hsart_seq_init(ctypes.byref(self._seq), ctypes.byref(cfg), self.cells, self.history,
                                 pointer(self._rows, ctypes.c_int16), self._rows.size,
                                 self._cell_means, len(self._cell_means),
                                 pointer(self._history, ctypes.c_uint32), self._history.size,
                                 pointer(self._candidates, ctypes.c_int32), self._candidates.size),
                  "SequenceMatcher")
        self._decision = SeqDecision()

    def update(self, art_result: ArtResult, scores: NDArray, scored: int) -> SeqDecision:
        """Decide for one frame from VisualMemory.present_raw(..., scores=) and the memory's count."""
        _check_result(art_result)
        scored = _args.integer("scored", scored, 0, self.cells)
        _args.uint16_buffer("scores", scores, scored)
        check(lib.hsart_seq_update(ctypes.byref(self._seq), ctypes.byref(art_result),
                                   pointer(scores, ctypes.c_uint16), scored,
                                   ctypes.byref(self._decision)), "sequence update")
        return self._decision

    def reset(self) -> None:
        check(lib.hsart_seq_reset(ctypes.byref(self._seq)), "reset")


SEQUENCE_OPTIONS = ("length", "min_score", "cell_mean_window", "min_candidates", "peak_drop", "slopes")


def _peek(data):
    """(hsart_art_config_t, cells) of a memory blob's header (hsart_persist_peek); HsartError naming a bad one."""
    taught, count = ArtConfig(), ctypes.c_uint32()
    check(lib.hsart_persist_peek(data, len(data), ctypes.byref(taught), ctypes.byref(count)), "Tracker")
    return taught, count


def _or(value, default):
    return default if value is None else value


def tracker_defaults() -> dict:
    """The tracker's defaults, read from C (hsart_tracker_config_default): capacity, vigilance, choice,
    learning_rate, exclusion_frames, consistency, tolerance, min_match, max_gap, history,
    min_trajectory_match (in [0, 1]), min_recognised (frames), min_follow_score (deviations; 0: off),
    min_follow_match (in [0, 1]), hold (in [0, 1]; 0: no frame held), backfill (frames; 0: none taken
    back) and keep_path (bool)."""
    c = lib.hsart_tracker_config_default()
    return {"capacity": c.memory.capacity, "vigilance": c.memory.vigilance / 65535, "choice": c.memory.choice / 65535,
            "learning_rate": c.memory.learning_rate / 65535, "exclusion_frames": c.sequence.exclusion_frames,
            "consistency": c.candidate.consistency, "tolerance": c.candidate.tolerance,
            "min_match": c.candidate.min_match / 65535, "max_gap": c.candidate.max_gap, "history": c.history,
            "min_trajectory_match": c.min_trajectory_match / 65535, "min_recognised": c.min_recognised,
            "min_follow_score": c.min_follow_score / SEQ_ONE, "min_follow_match": c.min_follow_match / 65535,
            "hold": c.hold / SEQ_ONE, "backfill": c.backfill, "keep_path": bool(c.keep_path)}


class Tracker:
    """hsart_tracker_t (include/hsart/tracker.h) over descriptors of length dim: the memory, the
    single-frame candidate and the sequence matcher, one C call per frame.

    Every keyword left out (None) is C's default (tracker_defaults(), sequence_defaults()).
    filter="sequence" (default): loops from the sequence matcher (keywords SEQUENCE_OPTIONS);
    filter="chain": loops from the single-frame candidates' consistency chain (consistency,
    tolerance, max_gap, min_match). The single-frame candidate (the paper's method) is reported
    either way. learn=False: recognise only against the memory as it is, which never changes (load a
    map with load()). taught_map=blob: a tracker over a taught map (a memory blob or the memory of a
    snapshot, include/hsart/map.h), whose
    cells stay in the blob, recognise and never learn; capacity counts them too. weight_bits=8: the
    memory's 8-bit weight format (docs/contract.md section 4.6; half the RAM a cell), 16 by default or the
    taught map's. save() and load() keep the whole tracker across a power cycle.
    Frames are counted by the tracker, one per call, whatever the memory did: a full
    memory files frames under their best cell and loop detection goes on. hold (in [0, 1], rounded
    to 1/256): a frame whose descriptor lies closer to the last kept frame's than hold times the
    mean distance between consecutive kept frames is held, not presented (a camera standing still),
    and repeats the last kept frame's decision (Decision.held); 0 holds none. backfill (frames, 0 to
    SEQ_MAX_LENGTH - 1, and never more than length - 1 taken): at most this many frames before a loop that
    starts a path (not followed, after a kept frame that was no loop) are taken back as loops
    (Decision.backfill, take_back); 0 takes none back. keep_path (bool): a frame whose best frame leaves
    the path of an earlier loop is followed all the same at the path's own frame (Decision.matched_frame,
    not best_frame) when that frame stands min_follow_score out and its cell matches min_follow_match;
    False ends the path there.
    """

    def __init__(self, dim: int, capacity: Optional[int] = None, vigilance: Optional[float] = None,
                 choice: Optional[float] = None, learning_rate: Optional[float] = None,
                 exclusion_frames: Optional[int] = None, consistency: Optional[int] = None,
                 tolerance: Optional[int] = None, min_match: Optional[float] = None, max_gap: Optional[int] = None,
                 filter: str = "sequence", history: Optional[int] = None, learn: bool = True,
                 describe_config: Optional[DescribeConfig] = None, taught_map: Optional[bytes] = None,
                 weight_bits: Optional[int] = None, min_trajectory_match: Optional[float] = None,
                 min_recognised: Optional[int] = None, min_follow_score: Optional[float] = None,
                 min_follow_match: Optional[float] = None, hold: Optional[float] = None,
                 backfill: Optional[int] = None, keep_path: Optional[bool] = None, **sequence: Any) -> None:
        if filter not in FILTERS:
            raise ValueError(f"filter must be one of {list(FILTERS)}, got {filter!r}")
        unknown = sorted(set(sequence) - set(SEQUENCE_OPTIONS))
        if unknown:
            raise TypeError(f"unknown keyword {unknown[0]!r}; the sequence matcher takes {list(SEQUENCE_OPTIONS)}")
        _args.flag("learn", learn)
        if keep_path is not None:  # None: C's default
            _args.flag("keep_path", keep_path)
        self.filter = filter
        cfg = lib.hsart_tracker_config_default()
        if describe_config is not None:
            cfg.describe = describe_config
        m = cfg.memory
        memory = art_config(dim, capacity if capacity is not None else m.capacity,
                            vigilance if vigilance is not None else m.vigilance / 65535,
                            choice if choice is not None else m.choice / 65535,
                            learning_rate if learning_rate is not None else m.learning_rate / 65535)
        for unset, name in ((vigilance, "vigilance"), (choice, "choice"), (learning_rate, "learning_rate")):
            if unset is None:  # C's own unorm16, not a round trip through a float
                setattr(memory, name, getattr(m, name))
        if weight_bits is None and taught_map is not None:
            weight_bits = _peek(memory_of(as_bytes(taught_map, "taught_map")))[0].weight_bits
        memory.weight_bits = weight_bits_arg(16 if weight_bits is None else weight_bits)
        cfg.memory = memory
        c = cfg.candidate
        chain = LoopDetector(0, _or(exclusion_frames, c.exclusion_frames), _or(consistency, c.consistency),
                             _or(tolerance, c.tolerance), _or(min_match, c.min_match / 65535), _or(max_gap, c.max_gap))
        cfg.candidate = chain.config  # the options checked by LoopDetector's rules
        self.history = _args.integer("history", history, 1, 2**31 - 1) if history is not None else cfg.history
        matcher = SequenceMatcher(0, 1, exclusion_frames=exclusion_frames, **sequence)  # checks the options
        cfg.sequence = matcher.config
        cfg.history = self.history
        cfg.learn = int(learn)
        if min_trajectory_match is not None:
            cfg.min_trajectory_match = _args.fraction("min_trajectory_match", min_trajectory_match)
        if min_recognised is not None:
            cfg.min_recognised = _args.integer("min_recognised", min_recognised, 0, SEQ_MAX_LENGTH)
        if min_follow_score is not None:
            cfg.min_follow_score = _args.q8("min_follow_score", min_follow_score)  # rounded to 1/256
            if min_follow_score < 0:
                raise ValueError(f"min_follow_score must be >= 0 (0: no following), got {min_follow_score}")
        if min_follow_match is not None:
            cfg.min_follow_match = _args.fraction("min_follow_match", min_follow_match)
        if hold is not None:
            cfg.hold = _args.q8_fraction("hold", hold)
        if backfill is not None:
            cfg.backfill = _args.integer("backfill", backfill, 0, SEQ_MAX_LENGTH - 1)
        if keep_path is not None:
            cfg.keep_path = int(keep_path)
        self.config = cfg
        self._start(cfg, taught_map)
        self._decision = TrackerDecision()
        self.dim = dim

    def _start(self, cfg, taught_map):
        """The C tracker of cfg in an arena of its own (hsart_tracker_init), or over a taught map."""
        self._state = TrackerState()
        if taught_map is None:
            words = ctypes.c_size_t()
            check(lib.hsart_tracker_arena_words(ctypes.byref(cfg), ctypes.byref(words)), "Tracker")
            self._arena = np.zeros(words.value, np.uint32)
            check(lib.hsart_tracker_init(ctypes.byref(self._state), ctypes.byref(cfg),
                                         pointer(self._arena, ctypes.c_uint32), self._arena.size), "Tracker")
        else:
            self._map_over(taught_map, cfg)

    def _map_over(self, blob, cfg):
        """hsart_tracker_init_map: the memory starts from the taught map blob (include/hsart/map.h), kept
        read-only here as a firmware keeps it in flash; the arena holds everything but its weights."""
        data = memory_of(as_bytes(blob, "taught_map"))
        self._map = in_place(data)
        words = ctypes.c_size_t()
        _, count = _peek(data)
        check(lib.hsart_tracker_map_arena_words(ctypes.byref(cfg), count, ctypes.byref(words)), "Tracker")
        self._arena = np.zeros(max(1, words.value), np.uint32)
        check(lib.hsart_tracker_init_map(ctypes.byref(self._state), ctypes.byref(cfg), self._map.ctypes.data,
                                         self._map.size, pointer(self._arena, ctypes.c_uint32), self._arena.size),
              "Tracker")

    @property
    def map_cells(self) -> int:
        """Cells of the taught map the tracker was made over (taught_map=...), which never learn; 0 without one."""
        return int(self._state.memory.map_cells)

    @property
    def cells(self) -> int:
        """View cells committed."""
        return int(self._state.memory.count)

    @property
    def frame(self) -> int:
        """The next frame's index: frames processed since the start or the last reset."""
        return int(self._state.frame)

    def memory_blob(self) -> bytes:
        """The memory as a version-1 blob (include/hsart/persist.h), bytes."""
        size = ctypes.c_size_t()
        check(lib.hsart_persist_size(ctypes.byref(self._state.memory), ctypes.byref(size)), "memory_blob")
        out = ctypes.create_string_buffer(size.value)
        check(lib.hsart_persist_save(ctypes.byref(self._state.memory), out, size.value, ctypes.byref(size)),
              "memory_blob")
        return out.raw[: size.value]

    def save(self) -> bytes:
        """A snapshot of the whole tracker (format version 3, include/hsart/snapshot.h), bytes: loaded into a
        tracker of the same configuration, every later decision equals this tracker's."""
        size = ctypes.c_size_t()
        check(lib.hsart_snapshot_size(ctypes.byref(self._state), ctypes.byref(size)), "save")
        out = ctypes.create_string_buffer(size.value)
        check(lib.hsart_snapshot_save(ctypes.byref(self._state), out, size.value, ctypes.byref(size)), "save")
        return out.raw[: size.value]

    def load(self, blob: Union[bytes, bytearray, memoryview]) -> None:
        """Resume from save()'s snapshot, or load a version-1 memory blob (a map: frames and sequences start
        again). A blob that does not load raises HsartError and changes nothing."""
        data = as_bytes(blob)
        check(lib.hsart_snapshot_load(ctypes.byref(self._state), data, len(data)), "load")

    def reset(self) -> None:
        check(lib.hsart_tracker_reset(ctypes.byref(self._state)), "reset")

    def _decide(self):
        d = self._decision
        common = (int(d.frame), int(d.cell), bool(d.is_new), d.match_q / 65535, bool(d.candidate.candidate),
                  _frame(d.candidate.candidate_frame), d.candidate.candidate_score / 65535)
        if self.filter == "chain":
            c = d.candidate
            return Decision(*common, bool(c.loop), _frame(c.matched_frame), c.score / 65535, _frame(c.matched_frame),
                            learned=bool(d.learned), held=bool(d.held))
        s = d.sequence
        best = _frame(s.best_frame)
        return Decision(*common, bool(s.loop), _frame(s.matched_frame), s.best_score / SEQ_ONE if best >= 0 else 0.0,
                        best, s.sequence_score / SEQ_ONE if best >= 0 else 0.0, int(s.candidates),
                        learned=bool(d.learned), trajectory_match=d.trajectory_match / 65535,
                        recognised=int(d.recognised), follow_match=d.follow_match / 65535,
                        followed=bool(d.followed), held=bool(d.held), backfill=self._backfill(int(d.backfilled)))

    def _backfill(self, count):
        """The last decision's backfilled frames and their matched frames (hsart_tracker_backfill)."""
        if count == 0:
            return ()
        frames, matched, written = (ctypes.c_uint32 * count)(), (ctypes.c_uint32 * count)(), ctypes.c_size_t()
        check(lib.hsart_tracker_backfill(ctypes.byref(self._state), frames, matched, count, ctypes.byref(written)),
              "backfill")
        return tuple((int(frames[i]), int(matched[i])) for i in range(written.value))

    def descriptor_array(self, descriptor: NDArray) -> NDArray:
        """descriptor checked (uint16 [dim]), contiguous and aligned for C's uint16_t reads."""
        a = np.require(descriptor, requirements=("C", "A"))
        if a.dtype != np.uint16 or a.shape != (self.dim,):
            raise ValueError(f"descriptor must be a uint16 array of {self.dim} elements")
        return a

    def process_descriptor(self, descriptor: NDArray) -> Decision:
        """Decide for one frame given its descriptor (uint16 [dim], unorm16), the next frame of the tracker."""
        a = self.descriptor_array(descriptor)
        check(lib.hsart_tracker_descriptor(ctypes.byref(self._state), pointer(a, ctypes.c_uint16), a.size,
                                           ctypes.byref(self._decision)), "tracker")
        return self._decide()


class Pipeline(Tracker):
    """Descriptor, memory and loop detector for frames of one size: what firmware runs per frame
    (hsart_tracker_frame). Memory and detector parameters are Tracker's; the describe keywords
    (hue_bins, sat_bins, grid, roi, horizon, step, norm) go to Describer.
    """

    DESCRIBE_OPTIONS = ("hue_bins", "sat_bins", "grid", "roi", "horizon", "step", "norm")

    def __init__(self, shape: Sequence[int], capacity: Optional[int] = None, vigilance: Optional[float] = None,
                 choice: Optional[float] = None, learning_rate: Optional[float] = None,
                 exclusion_frames: Optional[int] = None, consistency: Optional[int] = None,
                 tolerance: Optional[int] = None, min_match: Optional[float] = None, max_gap: Optional[int] = None,
                 filter: str = "sequence", history: Optional[int] = None, pixel_format: str = "rgb",
                 learn: bool = True, **options: Any) -> None:
        describe = {k: options.pop(k) for k in self.DESCRIBE_OPTIONS if k in options}
        self.describer = Describer(shape, pixel_format=pixel_format, **describe)
        super().__init__(self.describer.length, capacity, vigilance, choice, learning_rate, exclusion_frames,
                         consistency, tolerance, min_match, max_gap, filter, history, learn,
                         self.describer.config, **options)

    def process(self, img: NDArray) -> Decision:
        """Describe one camera frame (of this Pipeline's shape and pixel format, see hs_quantize) and decide."""
        view, keep = image_view(img, self.describer.pixel_format)
        if (view.height, view.width) != self.describer.shape:
            raise ValueError(f"img is {view.height}x{view.width}, this Pipeline is for {self.describer.shape}")
        check(lib.hsart_tracker_frame(ctypes.byref(self._state), ctypes.byref(view), ctypes.byref(self._decision)),
              "tracker")
        del keep
        return self._decide()
