"""hsart: visual loop-closure detection (HS descriptor + Fuzzy ART), Python shim.

    import hsart
    d = hsart.describe(rgb_image)              # uint16 [128], unorm16 (65535 = 1.0)
    tracker = hsart.Tracker(len(d))
    decision = tracker.process_descriptor(d)   # one call per frame

Importing hsart loads numpy and the C library only. The evaluation harness is
in modules of its own, imported when asked for: hsart.eval (python -m
hsart.eval), hsart.dataset, hsart.metrics, hsart.synth, hsart.seqslam.
"""
from ._lib import ABI_VERSION, HsartError, LibraryNotFound, lib as _lib
from .loop import Decision, LoopDetector, Pipeline, SequenceMatcher, Tracker, take_back
from .memory import Result, VisualMemory
from .vision import Describer, describe, hs_quantize, rgb565_table

__all__ = ["ABI_VERSION", "HsartError", "LibraryNotFound", "Describer", "describe", "hs_quantize", "rgb565_table",
           "Result", "VisualMemory", "Decision", "LoopDetector", "Pipeline", "SequenceMatcher", "Tracker", "take_back",
           "library_path",
           "library_version"]
# The version of the C library loaded, written once in include/hsart/version.h; an installed package's
# metadata says the same (meson-python takes it from meson.build, which reads the header).
__version__: str = _lib.hsart_version_string().decode("ascii")


def library_path() -> str:
    """The file of the C library this shim loaded (HSART_LIBRARY, the package's own, or the build tree's)."""
    return str(_lib._name)


def library_version() -> str:
    """The loaded C library's version, HSART_VERSION_STRING of include/hsart/version.h."""
    return _lib.hsart_version_string().decode("ascii")
