"""The RGB565 bin table (hsart_hs_table565 through hsart.rgb565_table) and tools/table565.py."""
import pathlib
import subprocess
import sys

import numpy as np
import pytest

import hsart
from hsart._lib import HS_TABLE565_BYTES

ROOT = pathlib.Path(__file__).resolve().parents[2]


def test_table_is_the_binning_of_every_word():
    words = np.arange(65536, dtype=np.uint16).reshape(256, 256)
    for hue_bins, sat_bins in ((8, 4), (7, 3), (16, 16)):
        table = hsart.rgb565_table(hue_bins, sat_bins)
        assert len(table) == HS_TABLE565_BYTES
        bins = hsart.hs_quantize(words, hue_bins, sat_bins, pixel_format="rgb565")
        assert np.array_equal(np.frombuffer(table[:65536], dtype=np.uint8), bins.ravel())
        assert table[65536:] == bytes([hue_bins, sat_bins]) + b"HT"


def test_bad_bins_are_refused():
    with pytest.raises(hsart.HsartError, match="HSART_ERR_BIN_TABLE"):
        hsart.rgb565_table(32, 16)  # 512 bins do not fit a byte
    with pytest.raises(ValueError, match="hue_bins"):
        hsart.rgb565_table(0, 4)


def test_tool_writes_the_table_as_c(tmp_path):
    out = tmp_path / "table.c"
    subprocess.run([sys.executable, str(ROOT / "tools" / "table565.py"), "--hue-bins", "7", "--sat-bins", "3",
                    "--name", "route_table", "--out", str(out)], check=True, capture_output=True)
    text = out.read_text()
    assert "const uint8_t route_table[HSART_HS_TABLE565_BYTES] = {" in text
    body = text[text.index("{") + 1:text.rindex("}")]
    values = bytes(int(v) for v in body.replace("\n", " ").split(",") if v.strip())
    assert values == hsart.rgb565_table(7, 3)


def test_tool_refuses_bad_input(tmp_path):
    for args in (["--hue-bins", "32", "--sat-bins", "16"], ["--name", "not a name"]):
        p = subprocess.run([sys.executable, str(ROOT / "tools" / "table565.py"), *args, "--out",
                            str(tmp_path / "t.c")], capture_output=True, text=True)
        assert p.returncode == 2 and "error" in p.stderr
        assert not (tmp_path / "t.c").exists()
