#!/usr/bin/env python3
"""Print hsart's version, MAJOR.MINOR.PATCH, read from include/hsart/version.h.

The header is the one place the version number is written: meson.build's
project version comes from this script, the Python package's metadata from
meson, and hsart.__version__ from the loaded library.
    python3 tools/version.py
"""
import pathlib
import re
import sys

HEADER = pathlib.Path(__file__).resolve().parent.parent / "include" / "hsart" / "version.h"


def version(header=HEADER):
    """MAJOR.MINOR.PATCH from the header's HSART_VERSION_MAJOR, _MINOR and _PATCH macros."""
    text = pathlib.Path(header).read_text(encoding="ascii")
    parts = []
    for name in ("MAJOR", "MINOR", "PATCH"):
        found = re.search(rf"^#define HSART_VERSION_{name} (\d+)$", text, re.M)
        if not found:
            raise ValueError(f"{header}: no '#define HSART_VERSION_{name} <number>' line")
        parts.append(found.group(1))
    return ".".join(parts)


if __name__ == "__main__":
    try:
        print(version())
    except (OSError, ValueError) as e:
        sys.exit(f"version.py: {e}")
