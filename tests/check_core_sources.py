#!/usr/bin/env python3
"""Fail when a core source calls an allocator or a libc function beyond
memcpy/memset, includes stdio/stdlib/math, or uses a floating-point type. Usage: check_core_sources.py SRC_DIR"""
import pathlib
import re
import sys

FORBIDDEN = [
    (re.compile(r"\b(malloc|calloc|realloc|free|alloca)\s*\("), "allocator call"),
    (re.compile(r"#\s*include\s*<(stdio|stdlib|math|float|malloc)\.h>"), "forbidden header"),
    (re.compile(r"\b(float|double)\b"), "floating-point type"),
    # Of <string.h>, only memcpy and memset: what every firmware libc has.
    (re.compile(r"\b(memcmp|memmove|memchr|str[a-z]+)\s*\("), "libc call beyond memcpy/memset"),
]
ALLOWED_HEADERS = {"stdint.h", "stddef.h", "stdbool.h", "string.h"}
# The host's vector intrinsics, in the one file that guards them by the
# compiler's own target macro (__SSE2__), HSART_NO_SIMD and HSART_NO_AVX2.
ALLOWED_ELSEWHERE = {"simd.h": {"emmintrin.h", "immintrin.h", "arm_acle.h"}}


def strip_comments(text):
    text = re.sub(r"/\*.*?\*/", lambda m: "\n" * m.group(0).count("\n"), text, flags=re.S)
    return re.sub(r"//[^\n]*", "", text)


def main(src):
    problems = []
    files = sorted(pathlib.Path(src).glob("*.[ch]"))
    for path in files:
        code = strip_comments(path.read_text())
        for lineno, line in enumerate(code.splitlines(), 1):
            for pattern, what in FORBIDDEN:
                if pattern.search(line):
                    problems.append(f"{path.name}:{lineno}: {what}: {line.strip()}")
            m = re.search(r"#\s*include\s*<([^>]+)>", line)
            if m and m.group(1) not in ALLOWED_HEADERS | ALLOWED_ELSEWHERE.get(path.name, set()):
                problems.append(f"{path.name}:{lineno}: system header <{m.group(1)}> outside "
                                f"{sorted(ALLOWED_HEADERS)}")
    for p in problems:
        print(p)
    print(f"{len(files)} core sources checked, {len(problems)} problems")
    return 1 if problems or not files else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
