#!/usr/bin/env python3
"""An RGB565 bin table as a C source file, for a firmware that keeps it in flash (include/hsart/hs.h,
hsart_hs_table565; docs/firmware.md, "RGB565 by lookup").

    .venv/bin/python tools/table565.py [--hue-bins 8] [--sat-bins 4] [--name hsart_table565] --out table565.c

The table is made by the library itself (hsart.rgb565_table, which calls hsart_hs_table565): the bin of
each of the 65,536 RGB565 words, then the 4 bytes that name its bin counts, 65,540 bytes in all. Point
hsart_describe_config_t.table565 at the array; hsart_describe refuses it (HSART_ERR_BIN_TABLE) under other
bin counts.
"""
import argparse
import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent.parent / "python"))
import hsart  # noqa: E402


def c_source(table, name, hue_bins, sat_bins):
    """The table as a const array of HSART_HS_TABLE565_BYTES bytes, 24 a line."""
    lines = [f"/* RGB565 bin table for {hue_bins} x {sat_bins} bins: tools/table565.py --hue-bins {hue_bins} "
             f"--sat-bins {sat_bins} --name {name} */",
             "#include \"hsart/hs.h\"", "",
             f"const uint8_t {name}[HSART_HS_TABLE565_BYTES] = {{"]
    for i in range(0, len(table), 24):
        lines.append("    " + ", ".join(str(b) for b in table[i:i + 24]) + ",")
    lines.append("};")
    return "\n".join(lines) + "\n"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--hue-bins", type=int, default=8, help="1 to 32 (default 8)")
    ap.add_argument("--sat-bins", type=int, default=4, help="1 to 16 (default 4); hue x sat at most 256")
    ap.add_argument("--name", default="hsart_table565", help="the array's C name (default hsart_table565)")
    ap.add_argument("--out", type=pathlib.Path, required=True, help="the C file to write")
    a = ap.parse_args(argv)
    if not a.name.isidentifier():
        ap.error(f"--name {a.name!r} is not a C identifier")
    if a.hue_bins * a.sat_bins > 256:
        ap.error(f"{a.hue_bins} x {a.sat_bins} = {a.hue_bins * a.sat_bins} bins: a table holds at most 256, one byte a word")
    try:
        table = hsart.rgb565_table(a.hue_bins, a.sat_bins)
    except (ValueError, hsart.HsartError) as e:
        ap.error(str(e))
    a.out.write_text(c_source(table, a.name, a.hue_bins, a.sat_bins))
    print(f"wrote {a.out}: {len(table):,} bytes for {a.hue_bins} x {a.sat_bins} bins")
    return 0


if __name__ == "__main__":
    sys.exit(main())
