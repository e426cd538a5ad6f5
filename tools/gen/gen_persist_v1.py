#!/usr/bin/env python3
"""Write the committed version-1 memory blob that every later build must still load.

    python tools/gen/gen_persist_v1.py            # writes tests/data/memory_v1.bin and .json
    python tools/gen/gen_persist_v1.py --check    # the C library still writes those bytes

The blob is history, not a golden vector to refresh: the script refuses to
overwrite it unless --force is given. It holds a memory of dim 16 that learned
60 seeded descriptors around a few prototypes with learning rate 0.5, so that
cells, weights, activations and frames all vary. The .json beside it records
what the blob holds, for the tests to compare an independent parse against.
"""
import hashlib
import pathlib
import sys

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "python"))
import hsart  # noqa: E402
import committed  # noqa: E402  (tools/gen, beside this file)

OUT = ROOT / "tests" / "data" / "memory_v1"


def build_memory():
    # A small LCG rather than numpy's generators, so that the stream is the same on any numpy.
    state = 20261213
    def rand():
        nonlocal state
        state = (state * 1103515245 + 12345) % 2**31
        return state >> 8
    prototypes = [[rand() % 65536 for _ in range(16)] for _ in range(5)]
    mem = hsart.VisualMemory(16, 40, vigilance=0.965, choice=0.01, learning_rate=0.5)
    for _ in range(60):
        p = prototypes[rand() % 5]
        a = np.array([min(65535, max(0, v + rand() % 6001 - 3000)) for v in p], dtype=np.uint16)
        mem.present(a)
    return mem


def summary(mem, blob):
    return {
        "format_version": 1, "dim": mem.dim, "capacity": mem.capacity, "vigilance_q": mem.vigilance_q,
        "choice_q": mem.choice_q, "learning_rate_q": mem.learning_rate_q, "count": len(mem),
        "frames": mem.frames, "activations": mem.cells["activations"].tolist(),
        "first_frame": mem.cells["first_frame"].tolist(), "last_frame": mem.cells["last_frame"].tolist(),
        "weights_sha256": hashlib.sha256(mem.weights.astype("<u2").tobytes()).hexdigest(),
        "blob_bytes": len(blob), "blob_sha256": hashlib.sha256(blob).hexdigest(),
    }


def main():
    args = committed.arguments(__doc__.splitlines()[0], "blob")
    mem = build_memory()
    blob = mem.to_bytes()
    return committed.publish(args, OUT, blob, summary(mem, blob), f"{len(mem)} cells")


if __name__ == "__main__":
    sys.exit(main())
