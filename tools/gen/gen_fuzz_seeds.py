#!/usr/bin/env python3
"""Write the seed corpora of the fuzz targets in tests/fuzz/corpus/ (committed).

    python tools/gen/gen_fuzz_seeds.py

persist: blobs of an empty memory and of a trained one (the committed
tests/data/memory_v1.bin is a seed too, passed by tools/fuzz.sh).
journal: flash images of one and two journal slots, assembled here from the
layout of include/hsart/journal.h. describe: the control bytes of
tests/fuzz/fuzz_describe.c for a few sizes and formats, then pixels.
"""
import pathlib
import struct
import sys
import zlib

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "python"))
import hsart  # noqa: E402

CORPUS = ROOT / "tests" / "fuzz" / "corpus"


def trained_memory(dim, n, seed):
    rng = np.random.default_rng(seed)
    mem = hsart.VisualMemory(dim, 32, 0.95, 0.01, 0.5)
    protos = rng.integers(0, 65536, (4, dim))
    for i in range(n):
        a = np.clip(protos[i % 4] + rng.integers(-2000, 2001, dim), 0, 65535).astype(np.uint16)
        mem.present(a)
    return mem


def journal_slot(blob, seq):
    record = b"HSJR" + struct.pack("<II", seq, len(blob))
    return record + struct.pack("<I", zlib.crc32(record)) + blob + b"HSJC" + struct.pack("<I", seq)


def main():
    for d in ("persist", "journal", "describe"):
        (CORPUS / d).mkdir(parents=True, exist_ok=True)
    empty = hsart.VisualMemory(8, 4, 0.9).to_bytes()
    small = trained_memory(8, 20, 1).to_bytes()
    (CORPUS / "persist" / "empty_dim8").write_bytes(empty)
    (CORPUS / "persist" / "trained_dim8").write_bytes(small)
    (CORPUS / "persist" / "trained_dim32").write_bytes(trained_memory(32, 30, 2).to_bytes())

    # Sector 16 << 2 = 64 bytes (data[0] = 2), slot 64 * (1 + 15) = 1024 bytes (data[1] = 15).
    slot = 1024
    one = journal_slot(small, 1)
    two = one.ljust(slot, b"\xff") + journal_slot(trained_memory(8, 25, 3).to_bytes(), 2)
    (CORPUS / "journal" / "one_slot").write_bytes(bytes([2, 15]) + one)
    (CORPUS / "journal" / "two_slots").write_bytes(bytes([2, 15]) + two)

    rng = np.random.default_rng(4)
    cases = {  # width, height, format, stride pad, shorten, nh, ns, gx, gy, step, norm, use_roi, roi x y w h, horizon
        "default_rgb_32x24": [32, 24, 0, 0, 0, 8, 4, 2, 2, 1, 0, 0, 0, 0, 0, 0, 255],
        "bgra_padded_roi": [40, 30, 3, 5, 0, 16, 2, 3, 2, 2, 1, 1, 4, 2, 30, 20, 0],
        "rgb565_step3": [63, 17, 4, 1, 0, 8, 4, 4, 1, 3, 0, 0, 0, 0, 0, 0, 9],
        "one_pixel": [1, 1, 0, 0, 0, 1, 1, 1, 1, 1, 0, 0, 0, 0, 0, 0, 255],
        "stride_too_short": [10, 10, 1, 0, 1, 8, 4, 2, 2, 1, 0, 0, 0, 0, 0, 0, 255],
    }
    for name, control in cases.items():
        pixels = rng.integers(0, 256, 512, dtype=np.uint8).tobytes()
        (CORPUS / "describe" / name).write_bytes(bytes(control) + pixels)
    print(f"wrote seeds in {CORPUS}")


if __name__ == "__main__":
    main()
