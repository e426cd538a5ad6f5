#!/usr/bin/env python3
"""Every public header in include/hsart/ is in include/meson.build's install_headers (an installed hsart.h
includes them all), and no listed one is missing.

    python3 tests/check_installed_headers.py INCLUDE_DIR
"""
import pathlib
import re
import sys


def main():
    include = pathlib.Path(sys.argv[1])
    listed = set(re.findall(r"'hsart/([a-z_0-9]+\.h)'", (include / "meson.build").read_text()))
    present = {p.name for p in (include / "hsart").glob("*.h")}
    umbrella = set(re.findall(r'#include "hsart/([a-z_0-9]+\.h)"', (include / "hsart" / "hsart.h").read_text()))
    problems = [f"include/hsart/{h} is not installed" for h in sorted(present - listed)]
    problems += [f"include/meson.build installs {h}, which does not exist" for h in sorted(listed - present)]
    problems += [f"hsart.h does not include {h}" for h in sorted(present - umbrella - {"hsart.h", "api.h"})]
    for p in problems:
        print(p)
    print(f"{len(present)} headers, {len(problems)} problems")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
