"""Write a taught map for a firmware's flash (include/hsart/map.h).

    python -m hsart.flashmap SNAPSHOT [--image MAP.bin] [--c MAP.c] [--name NAME]

SNAPSHOT is a memory blob (format version 1, hsart.VisualMemory.to_bytes) or a
tracker snapshot (format version 3, or 2 of earlier releases: `hsart run --save`, hsart.Tracker.save),
whose memory is taken. The memory is checked by the C library (every check of
hsart_persist_check) and written as:

- --image MAP.bin: the memory blob itself, to program into memory-mapped flash
  at an even address and pass to hsart_art_init_map;
- --c MAP.c: the same bytes as a C array to link into a firmware, aligned to 4
  bytes, with MAP.h beside it declaring `NAME` (the bytes) and `NAME_size`.

The map's 16-bit weights are read in place, so the firmware must be little-endian
(every Cortex-M and RISC-V core hsart targets is) and the blob at an even
address; 8-bit weights (a memory of weight_bits 8) are bytes, read anywhere. Prints the map's cells,
bytes and the RAM its cells then need (16 bytes each).
"""
import argparse
import ctypes
import pathlib
import re
import struct
import sys

from ._lib import ArtConfig, HsartError, check, lib
from .memory import SNAPSHOT_HEADER, SNAPSHOT_VERSIONS, memory_of


def memory_blob(data: bytes) -> bytes:
    """The version-1 memory blob of data: data itself, or the memory embedded in a tracker snapshot
    (version 2 or 3). Raises ValueError for data that is neither, HsartError for a blob the library
    refuses."""
    if len(data) < 8 or data[:4] != b"HSAM":
        raise ValueError("not an hsart blob (no HSAM magic)")
    version = struct.unpack_from("<H", data, 4)[0]
    if version in SNAPSHOT_VERSIONS and len(data) < SNAPSHOT_HEADER:
        raise ValueError("a truncated tracker snapshot (shorter than its 32-byte header)")
    if version != 1 and version not in SNAPSHOT_VERSIONS:
        raise ValueError(f"format version {version}: neither a memory (1) nor a tracker snapshot (2 or 3)")
    blob = memory_of(data)
    check(lib.hsart_persist_check(blob, len(blob)), "flashmap")
    return blob


def c_source(blob: bytes, name: str, source: str, header_name: str) -> tuple:
    """(MAP.c text, MAP.h text) holding blob as the aligned array `name` and its size `name_size`; the .c
    includes header_name."""
    rows = [", ".join(f"0x{b:02x}" for b in blob[i:i + 16]) for i in range(0, len(blob), 16)]
    guard = re.sub(r"[^A-Z0-9]", "_", name.upper()) + "_H"
    header = (f"/* A taught hsart map: the memory blob of {source} (python -m hsart.flashmap). */\n"
              f"#ifndef {guard}\n#define {guard}\n\n#include <stddef.h>\n#include <stdint.h>\n\n"
              f"/* {len(blob)} bytes, aligned to 4: pass {name}, {name}_size to hsart_art_init_map. */\n"
              f"extern const uint8_t *const {name};\nextern const size_t {name}_size;\n\n#endif\n")
    body = (f"/* A taught hsart map: the memory blob of {source} (python -m hsart.flashmap). */\n"
            f"#include \"{header_name}\"\n\n"
            f"/* A union aligns the bytes (hsart_art_init_map reads 16-bit weights in place). */\n"
            f"static const union {{\n    uint32_t align;\n    uint8_t bytes[{len(blob)}];\n}} {name}_blob = "
            "{.bytes = {\n    " + ",\n    ".join(rows) + "\n}};\n\n"
            f"const uint8_t *const {name} = {name}_blob.bytes;\nconst size_t {name}_size = {len(blob)};\n")
    return body, header


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m hsart.flashmap", description=__doc__.split("\n\n")[0])
    parser.add_argument("snapshot", type=pathlib.Path, help="a memory blob or a tracker snapshot")
    parser.add_argument("--image", type=pathlib.Path, help="write the memory blob here (flash image)")
    parser.add_argument("--c", dest="c_file", type=pathlib.Path, help="write a C array here, and its .h beside it")
    parser.add_argument("--name", default="hsart_taught_map", help="the C array's name (default hsart_taught_map)")
    args = parser.parse_args(argv)
    if not re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*", args.name):
        parser.error(f"--name {args.name!r} is not a C identifier")
    if args.c_file is not None and args.c_file.suffix != ".c":
        parser.error(f"--c {args.c_file} must end in .c (its header is written beside it as .h)")
    try:
        blob = memory_blob(args.snapshot.read_bytes())
    except OSError as e:
        parser.exit(2, f"flashmap: cannot read {args.snapshot}: {e.strerror}\n")
    except (ValueError, HsartError) as e:
        parser.exit(2, f"flashmap: {args.snapshot}: {e}\n")
    config, count = ArtConfig(), ctypes.c_uint32()
    check(lib.hsart_persist_peek(blob, len(blob), ctypes.byref(config), ctypes.byref(count)), "flashmap")
    if args.image is not None:
        args.image.write_bytes(blob)
    if args.c_file is not None:
        body, header = c_source(blob, args.name, args.snapshot.name, args.c_file.with_suffix(".h").name)
        args.c_file.write_text(body)
        args.c_file.with_suffix(".h").write_text(header)
    print(f"map: {count.value} cells of dim {config.dim}, {len(blob)} bytes of flash; "
          f"{16 * count.value} bytes of RAM for their metadata (hsart_cell_t)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
