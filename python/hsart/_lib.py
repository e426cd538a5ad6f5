"""Loading of the hsart shared library and the ctypes declarations of its C API.

This is the only module that touches ctypes' loader. The library is found
through the environment variable HSART_LIBRARY, else the package's own copy
(hsart/libhsart.so beside this file: what `pip install .` installs), else the
repository's build/ folder (build/src/libhsart.so next to python/: the
development shim), else the system loader. At
load the library's hsart_abi_version() must equal ABI_VERSION, the version of
include/hsart/version.h this shim was written for.
"""
import ctypes
import ctypes.util
import os
import pathlib

ABI_VERSION = 3

_PACKAGE = pathlib.Path(__file__).resolve().parent
_REPO = _PACKAGE.parent.parent
_NAMES = ("libhsart.so", "libhsart.dylib", "hsart.dll")


class HsartError(Exception):
    """A C function returned an error status; .status is the code, .name its C name."""

    def __init__(self, status: int, name: str, context: str = "") -> None:
        self.status = status
        self.name = name
        super().__init__(f"{context + ': ' if context else ''}{name} ({status})")


class LibraryNotFound(OSError):
    pass


def _candidates():
    env = os.environ.get("HSART_LIBRARY")
    if env:
        yield env
        return
    for folder in (_PACKAGE, _REPO / "build" / "src"):
        for name in _NAMES:
            path = folder / name
            if path.exists():
                yield str(path)
    found = ctypes.util.find_library("hsart")
    if found:
        yield found


def _load():
    tried = []
    for path in _candidates():
        try:
            return ctypes.CDLL(path)
        except OSError as exc:
            tried.append(f"{path}: {exc}")
    raise LibraryNotFound(
        "libhsart not found; set HSART_LIBRARY, install the package with its library (pip install .) or build "
        "the repository (meson setup build && ninja -C build). Tried: " + ("; ".join(tried) or "nothing"))


class Image(ctypes.Structure):
    """hsart_image_t"""
    _fields_ = [("data", ctypes.c_void_p), ("width", ctypes.c_uint32), ("height", ctypes.c_uint32),
                ("stride", ctypes.c_size_t), ("format", ctypes.c_uint32)]


class DescribeConfig(ctypes.Structure):
    """hsart_describe_config_t"""
    _fields_ = [("hue_bins", ctypes.c_uint32), ("sat_bins", ctypes.c_uint32),
                ("grid_cols", ctypes.c_uint32), ("grid_rows", ctypes.c_uint32),
                ("step", ctypes.c_uint32), ("norm", ctypes.c_uint32), ("use_roi", ctypes.c_bool),
                ("roi_x", ctypes.c_uint32), ("roi_y", ctypes.c_uint32),
                ("roi_width", ctypes.c_uint32), ("roi_height", ctypes.c_uint32),
                ("horizon", ctypes.c_uint32), ("table565", ctypes.c_void_p)]


class ArtConfig(ctypes.Structure):
    """hsart_art_config_t"""
    _fields_ = [("dim", ctypes.c_uint32), ("capacity", ctypes.c_uint32), ("vigilance", ctypes.c_uint16),
                ("choice", ctypes.c_uint16), ("learning_rate", ctypes.c_uint16), ("weight_bits", ctypes.c_uint16)]


class Cell(ctypes.Structure):
    """hsart_cell_t"""
    _fields_ = [("weight_sum", ctypes.c_uint32), ("activations", ctypes.c_uint32),
                ("first_frame", ctypes.c_uint32), ("last_frame", ctypes.c_uint32)]


class Art(ctypes.Structure):
    """hsart_art_t"""
    _fields_ = [("config", ArtConfig), ("weights", ctypes.POINTER(ctypes.c_uint16)),
                ("cells", ctypes.POINTER(Cell)), ("count", ctypes.c_uint32), ("frames", ctypes.c_uint32),
                ("initialized", ctypes.c_uint32), ("map", ctypes.c_void_p),
                ("map_blob", ctypes.c_void_p), ("map_cells", ctypes.c_uint32), ("restore_map", ctypes.c_void_p)]


class ArtResult(ctypes.Structure):
    """hsart_art_result_t"""
    _fields_ = [("cell", ctypes.c_int32), ("is_new", ctypes.c_bool), ("match", ctypes.c_uint32),
                ("input_norm", ctypes.c_uint32), ("match_q", ctypes.c_uint16), ("frame", ctypes.c_uint32),
                ("previous_frame", ctypes.c_uint32), ("first_frame", ctypes.c_uint32)]


LOOP_MAX_CONSISTENCY = 32


class LoopConfig(ctypes.Structure):
    """hsart_loop_config_t"""
    _fields_ = [("exclusion_frames", ctypes.c_uint32), ("consistency", ctypes.c_uint32),
                ("tolerance", ctypes.c_uint32), ("min_match", ctypes.c_uint16), ("max_gap", ctypes.c_uint32)]


class LoopCell(ctypes.Structure):
    """hsart_loop_cell_t"""
    _fields_ = [("run_first", ctypes.c_uint32), ("run_last", ctypes.c_uint32), ("old_first", ctypes.c_uint32),
                ("old_last", ctypes.c_uint32)]


class LoopCandidate(ctypes.Structure):
    """hsart_loop_candidate_t"""
    _fields_ = [("frame", ctypes.c_uint32), ("matched", ctypes.c_uint32), ("score", ctypes.c_uint16)]


class Loop(ctypes.Structure):
    """hsart_loop_t"""
    _fields_ = [("config", LoopConfig), ("cells", ctypes.POINTER(LoopCell)), ("capacity", ctypes.c_uint32),
                ("chain", LoopCandidate * LOOP_MAX_CONSISTENCY), ("chain_length", ctypes.c_uint32),
                ("chain_head", ctypes.c_uint32), ("last_frame", ctypes.c_uint32), ("initialized", ctypes.c_uint32)]


class LoopDecision(ctypes.Structure):
    """hsart_loop_decision_t"""
    _fields_ = [("frame", ctypes.c_uint32), ("candidate", ctypes.c_bool), ("candidate_frame", ctypes.c_uint32),
                ("candidate_score", ctypes.c_uint16), ("loop", ctypes.c_bool), ("matched_frame", ctypes.c_uint32),
                ("score", ctypes.c_uint16)]


HS_TABLE565_BYTES = 65540
SEQ_MAX_LENGTH = 64
SEQ_MAX_CELL_MEAN_WINDOW = 65535
SEQ_MAX_SLOPES = 16
SEQ_MAX_SLOPE = 1024


class SeqConfig(ctypes.Structure):
    """hsart_seq_config_t"""
    _fields_ = [("length", ctypes.c_uint32), ("exclusion_frames", ctypes.c_uint32), ("min_score", ctypes.c_int32),
                ("cell_mean_window", ctypes.c_uint32), ("min_candidates", ctypes.c_uint32),
                ("peak_drop", ctypes.c_uint32), ("slope_count", ctypes.c_uint32),
                ("slopes", ctypes.c_uint16 * SEQ_MAX_SLOPES)]


class SeqCell(ctypes.Structure):
    """hsart_seq_cell_t"""
    _fields_ = [("mean", ctypes.c_int32), ("frames", ctypes.c_uint32)]


SEQ_DIAG_LENGTH = 16
SEQ_DIAG_SUMS = 96
SEQ_DIAG_TERMS = 40


class SeqDiagRow(ctypes.Structure):
    _fields_ = [("z", ctypes.c_void_p), ("scored", ctypes.c_uint32)]


class SeqDiag(ctypes.Structure):
    """hsart_seq_diag_t (private to the C matcher; mirrored for the size of hsart_seq_t)"""
    _fields_ = [("usable", ctypes.c_uint8), ("width", ctypes.c_uint8), ("dmax", ctypes.c_uint8),
                ("kept", ctypes.c_uint8), ("length", ctypes.c_uint8), ("codelet", ctypes.c_uint8),
                ("kept_at", ctypes.c_uint8 * SEQ_DIAG_LENGTH),
                ("adds", ctypes.c_uint8 * SEQ_MAX_SLOPES), ("subs", ctypes.c_uint8 * SEQ_MAX_SLOPES),
                ("at", ctypes.c_uint8 * SEQ_DIAG_TERMS),
                ("row_of", SeqDiagRow * SEQ_DIAG_LENGTH),
                ("sums", ctypes.c_int32 * SEQ_DIAG_SUMS)]


class Seq(ctypes.Structure):
    """hsart_seq_t"""
    _fields_ = [("config", SeqConfig), ("rows", ctypes.POINTER(ctypes.c_int16)),
                ("cell_means", ctypes.POINTER(SeqCell)), ("capacity", ctypes.c_uint32), ("cells_seen", ctypes.c_uint32),
                ("history", ctypes.POINTER(ctypes.c_uint32)), ("history_width", ctypes.c_uint32),
                ("candidate_scores", ctypes.POINTER(ctypes.c_int32)), ("history_frames", ctypes.c_uint32),
                ("candidate_mean", ctypes.c_int32), ("candidate_mad", ctypes.c_int32), ("scored", ctypes.c_uint32 * SEQ_MAX_LENGTH), ("start", ctypes.c_uint32), ("next", ctypes.c_uint32),
                ("seen", ctypes.c_uint32), ("initialized", ctypes.c_uint32), ("score_candidates", ctypes.c_void_p),
                ("diag", SeqDiag)]


class SeqDecision(ctypes.Structure):
    """hsart_seq_decision_t"""
    _fields_ = [("frame", ctypes.c_uint32), ("best_frame", ctypes.c_uint32), ("best_score", ctypes.c_int32),
                ("sequence_score", ctypes.c_int32), ("candidates", ctypes.c_uint32), ("loop", ctypes.c_bool),
                ("matched_frame", ctypes.c_uint32)]


class TrackerConfig(ctypes.Structure):
    """hsart_tracker_config_t"""
    _fields_ = [("describe", DescribeConfig), ("memory", ArtConfig), ("candidate", LoopConfig),
                ("sequence", SeqConfig), ("history", ctypes.c_uint32), ("learn", ctypes.c_uint32),
                ("min_trajectory_match", ctypes.c_uint32), ("min_recognised", ctypes.c_uint32),
                ("min_follow_score", ctypes.c_int32), ("min_follow_match", ctypes.c_uint32), ("hold", ctypes.c_uint32),
                ("backfill", ctypes.c_uint32), ("keep_path", ctypes.c_uint32)]


class TrackerDecision(ctypes.Structure):
    """hsart_tracker_decision_t"""
    _fields_ = [("frame", ctypes.c_uint32), ("cell", ctypes.c_int32), ("is_new", ctypes.c_uint8),
                ("learned", ctypes.c_uint8), ("match_q", ctypes.c_uint16), ("candidate", LoopDecision),
                ("sequence", SeqDecision), ("trajectory_match", ctypes.c_uint32),
                ("recognised", ctypes.c_uint32), ("follow_match", ctypes.c_uint32), ("followed", ctypes.c_uint32),
                ("backfilled", ctypes.c_uint32), ("held", ctypes.c_uint32)]


class TrackerState(ctypes.Structure):
    """hsart_tracker_t"""
    _fields_ = [("config", TrackerConfig), ("memory", Art), ("candidate", Loop), ("sequence", Seq),
                ("descriptor", ctypes.POINTER(ctypes.c_uint16)), ("scores", ctypes.POINTER(ctypes.c_uint16)),
                ("scratch", ctypes.POINTER(ctypes.c_uint32)), ("scratch_len", ctypes.c_size_t),
                ("reference", ctypes.POINTER(ctypes.c_uint16)), ("camera", ctypes.POINTER(ctypes.c_uint32)),
                ("frame", ctypes.c_uint32), ("follow", ctypes.c_uint32), ("kept", ctypes.c_uint32),
                ("hold_frames", ctypes.c_uint32), ("hold_mean", ctypes.c_uint32), ("held_frames", ctypes.c_uint32),
                ("back_best", ctypes.c_uint32), ("back_slope", ctypes.c_uint32), ("last", TrackerDecision),
                ("initialized", ctypes.c_uint32)]


# The working memory's store callbacks (include/hsart/wm.h): (context, id, record, length) -> 0 on success.
STORE_WRITE = ctypes.CFUNCTYPE(ctypes.c_int, ctypes.c_void_p, ctypes.c_uint32, ctypes.POINTER(ctypes.c_uint8),
                               ctypes.c_size_t)
STORE_READ = ctypes.CFUNCTYPE(ctypes.c_int, ctypes.c_void_p, ctypes.c_uint32, ctypes.POINTER(ctypes.c_uint8),
                              ctypes.c_size_t)


class CellStore(ctypes.Structure):
    """hsart_cell_store_t"""
    _fields_ = [("context", ctypes.c_void_p), ("write", STORE_WRITE), ("read", STORE_READ),
                ("capacity", ctypes.c_uint32)]


class WmConfig(ctypes.Structure):
    """hsart_wm_config_t"""
    _fields_ = [("retrieve", ctypes.c_uint32), ("anchors", ctypes.c_uint32)]


class Wm(ctypes.Structure):
    """hsart_wm_t"""
    _fields_ = [("tracker", TrackerState), ("config", WmConfig), ("store", CellStore),
                ("ids", ctypes.POINTER(ctypes.c_uint32)), ("touched", ctypes.POINTER(ctypes.c_uint32)),
                ("dirty", ctypes.POINTER(ctypes.c_uint8)), ("frame_ids", ctypes.POINTER(ctypes.c_uint32)),
                ("record", ctypes.POINTER(ctypes.c_uint8)), ("next_id", ctypes.c_uint32),
                ("anchor_step", ctypes.c_uint32), ("reads", ctypes.c_uint64), ("writes", ctypes.c_uint64),
                ("initialized", ctypes.c_uint32)]


_u8p = ctypes.POINTER(ctypes.c_uint8)
_u16p = ctypes.POINTER(ctypes.c_uint16)
_u32p = ctypes.POINTER(ctypes.c_uint32)
_c = ctypes

# name: (restype, argtypes) for every exported function the shim uses.
_SIGNATURES = {
    "hsart_abi_version": (_c.c_uint32, []),
    "hsart_version_string": (_c.c_char_p, []),
    "hsart_status_str": (_c.c_char_p, [_c.c_int]),
    "hsart_pixel_size": (_c.c_size_t, [_c.c_int]),
    "hsart_image_validate": (_c.c_int, [_c.POINTER(Image)]),
    "hsart_hs_bin": (_c.c_uint32, [_c.c_uint8, _c.c_uint8, _c.c_uint8, _c.c_uint32, _c.c_uint32]),
    "hsart_hs_quantize": (_c.c_int, [_c.POINTER(Image), _c.c_uint32, _c.c_uint32, _u16p, _c.c_size_t]),
    "hsart_hs_table565": (_c.c_int, [_c.c_uint32, _c.c_uint32, _c.POINTER(_c.c_uint8), _c.c_size_t]),
    "hsart_describe_config_default": (DescribeConfig, []),
    "hsart_describe_length": (_c.c_size_t, [_c.POINTER(DescribeConfig)]),
    "hsart_describe_scratch_length": (_c.c_size_t, [_c.POINTER(DescribeConfig)]),
    "hsart_describe_validate": (_c.c_int, [_c.POINTER(Image), _c.POINTER(DescribeConfig)]),
    "hsart_describe": (_c.c_int, [_c.POINTER(Image), _c.POINTER(DescribeConfig), _u32p, _c.c_size_t,
                                  _u16p, _c.c_size_t]),
    "hsart_art_config_default": (ArtConfig, []),
    "hsart_art_buffer_lengths": (_c.c_int, [_c.POINTER(ArtConfig), _c.POINTER(_c.c_size_t),
                                            _c.POINTER(_c.c_size_t)]),
    "hsart_art_init": (_c.c_int, [_c.POINTER(Art), _c.POINTER(ArtConfig), _u16p, _c.c_size_t,
                                  _c.POINTER(Cell), _c.c_size_t]),
    "hsart_art_reset": (_c.c_int, [_c.POINTER(Art)]),
    "hsart_art_init_map": (_c.c_int, [_c.POINTER(Art), _c.POINTER(ArtConfig), _c.c_void_p, _c.c_size_t, _u16p,
                                      _c.c_size_t, _c.POINTER(Cell), _c.c_size_t]),
    "hsart_art_present": (_c.c_int, [_c.POINTER(Art), _u16p, _c.c_size_t, _c.c_bool, _c.POINTER(ArtResult)]),
    "hsart_art_cell_weights": (_u16p, [_c.POINTER(Art), _c.c_uint32]),
    "hsart_art_present_scores": (_c.c_int, [_c.POINTER(Art), _u16p, _c.c_size_t, _c.c_bool, _c.POINTER(ArtResult),
                                            _u16p, _c.c_size_t]),
    "hsart_art_present8": (_c.c_int, [_c.POINTER(Art), _u8p, _c.c_size_t, _c.c_bool, _c.POINTER(ArtResult)]),
    "hsart_art_present_scores8": (_c.c_int, [_c.POINTER(Art), _u8p, _c.c_size_t, _c.c_bool, _c.POINTER(ArtResult),
                                             _u16p, _c.c_size_t]),
    "hsart_art_narrow": (_c.c_int, [_u16p, _c.c_size_t, _u8p]),
    "hsart_seq_config_default": (SeqConfig, []),
    "hsart_seq_init": (_c.c_int, [_c.POINTER(Seq), _c.POINTER(SeqConfig), _c.c_uint32, _c.c_uint32,
                                  _c.POINTER(_c.c_int16), _c.c_size_t, _c.POINTER(SeqCell), _c.c_size_t, _u32p,
                                  _c.c_size_t, _c.POINTER(_c.c_int32), _c.c_size_t]),
    "hsart_seq_reset": (_c.c_int, [_c.POINTER(Seq)]),
    "hsart_seq_update": (_c.c_int, [_c.POINTER(Seq), _c.POINTER(ArtResult), _u16p, _c.c_uint32,
                                    _c.POINTER(SeqDecision)]),
    "hsart_persist_size": (_c.c_int, [_c.POINTER(Art), _c.POINTER(_c.c_size_t)]),
    "hsart_persist_save": (_c.c_int, [_c.POINTER(Art), _c.c_char_p, _c.c_size_t, _c.POINTER(_c.c_size_t)]),
    "hsart_persist_peek": (_c.c_int, [_c.c_char_p, _c.c_size_t, _c.POINTER(ArtConfig), _u32p]),
    "hsart_persist_check": (_c.c_int, [_c.c_char_p, _c.c_size_t]),
    "hsart_persist_load": (_c.c_int, [_c.POINTER(Art), _c.c_char_p, _c.c_size_t]),
    "hsart_loop_config_default": (LoopConfig, []),
    "hsart_loop_init": (_c.c_int, [_c.POINTER(Loop), _c.POINTER(LoopConfig), _c.POINTER(LoopCell), _c.c_uint32]),
    "hsart_loop_reset": (_c.c_int, [_c.POINTER(Loop)]),
    "hsart_loop_update": (_c.c_int, [_c.POINTER(Loop), _c.POINTER(ArtResult), _c.POINTER(LoopDecision)]),
    "hsart_tracker_config_default": (TrackerConfig, []),
    "hsart_tracker_arena_words": (_c.c_int, [_c.POINTER(TrackerConfig), _c.POINTER(_c.c_size_t)]),
    "hsart_tracker_init": (_c.c_int, [_c.POINTER(TrackerState), _c.POINTER(TrackerConfig), _u32p, _c.c_size_t]),
    "hsart_tracker_map_arena_words": (_c.c_int, [_c.POINTER(TrackerConfig), _c.c_uint32, _c.POINTER(_c.c_size_t)]),
    "hsart_tracker_init_map": (_c.c_int, [_c.POINTER(TrackerState), _c.POINTER(TrackerConfig), _c.c_void_p,
                                          _c.c_size_t, _u32p, _c.c_size_t]),
    "hsart_tracker_reset": (_c.c_int, [_c.POINTER(TrackerState)]),
    "hsart_tracker_descriptor": (_c.c_int, [_c.POINTER(TrackerState), _u16p, _c.c_size_t,
                                            _c.POINTER(TrackerDecision)]),
    "hsart_tracker_frame": (_c.c_int, [_c.POINTER(TrackerState), _c.POINTER(Image), _c.POINTER(TrackerDecision)]),
    "hsart_tracker_backfill": (_c.c_int, [_c.POINTER(TrackerState), _u32p, _u32p, _c.c_size_t,
                                          _c.POINTER(_c.c_size_t)]),
    "hsart_snapshot_size": (_c.c_int, [_c.POINTER(TrackerState), _c.POINTER(_c.c_size_t)]),
    "hsart_snapshot_save": (_c.c_int, [_c.POINTER(TrackerState), _c.c_char_p, _c.c_size_t, _c.POINTER(_c.c_size_t)]),
    "hsart_snapshot_load": (_c.c_int, [_c.POINTER(TrackerState), _c.c_char_p, _c.c_size_t]),
    "hsart_wm_config_default": (WmConfig, []),
    "hsart_wm_record_bytes": (_c.c_int, [_c.POINTER(TrackerConfig), _c.POINTER(_c.c_size_t)]),
    "hsart_wm_arena_words": (_c.c_int, [_c.POINTER(TrackerConfig), _c.POINTER(_c.c_size_t)]),
    "hsart_wm_init": (_c.c_int, [_c.POINTER(Wm), _c.POINTER(TrackerConfig), _c.POINTER(WmConfig),
                                 _c.POINTER(CellStore), _u32p, _c.c_size_t]),
    "hsart_wm_descriptor": (_c.c_int, [_c.POINTER(Wm), _u16p, _c.c_size_t, _c.POINTER(TrackerDecision)]),
}


def _declare(lib, signatures):
    for name, (restype, argtypes) in signatures.items():
        fn = getattr(lib, name)
        fn.restype = restype
        fn.argtypes = argtypes


lib = _load()
_declare(lib, _SIGNATURES)
if lib.hsart_abi_version() != ABI_VERSION:
    raise ImportError(f"libhsart ABI {lib.hsart_abi_version()} at {lib._name}, "
                      f"this shim needs ABI {ABI_VERSION}")


def declare(signatures):
    """Declare more functions (used by the modules of later layers)."""
    _declare(lib, signatures)


def status_name(status):
    return lib.hsart_status_str(status).decode("ascii") or f"status {status}"


def check(status, context=""):
    """Raise HsartError for a negative status; return it otherwise."""
    if status < 0:
        raise HsartError(status, status_name(status), context)
    return status


def pointer(array, ctype):
    """A ctypes pointer to the first element of a numpy array."""
    return array.ctypes.data_as(ctypes.POINTER(ctype))
