"""The example firmware (examples/firmware/main.c) against the shim: the same frames, the same configuration,
the same loops, row for row."""
import os
import pathlib
import re
import subprocess

import numpy as np
import pytest

import hsart
from data_paths import REPO

HOST = pathlib.Path(os.environ.get("HSART_FIRMWARE_HOST", REPO / "build" / "tests" / "firmware_host"))


def firmware_frames():
    """demo_frames of examples/firmware/frames.h as uint16 [frames, height, width] (RGB565 words)."""
    text = (REPO / "examples" / "firmware" / "frames.h").read_text()
    count, width, height = (int(re.search(rf"#define DEMO_{k} (\d+)u", text).group(1))
                            for k in ("FRAMES", "WIDTH", "HEIGHT"))
    body = text[text.index("demo_frames[DEMO_FRAMES]"):]
    body = body[body.index("{") + 1:]
    words = [int(x, 16) for x in re.findall(r"0x([0-9A-Fa-f]{4})", body[: body.rindex("};")])]  # not the comments
    return np.array(words, np.uint16).reshape(count, height, width)


@pytest.mark.skipif(not HOST.exists(), reason=f"{HOST} not built")
def test_firmware_loops_equal_the_shims():
    frames = firmware_frames()
    printed = subprocess.run([str(HOST)], capture_output=True, text=True, check=True, timeout=60).stdout
    want = [tuple(map(int, m)) for m in re.findall(r"frame (\d+): loop with frame (\d+), score (-?\d+)/256", printed)]
    assert want, "the example firmware reports no loop"
    # main.c's configuration, in the shim's units
    pipe = hsart.Pipeline(frames.shape[1:], pixel_format="rgb565", capacity=64, vigilance=64000 / 65535,
                          consistency=1, exclusion_frames=3, length=4, min_score=1.0, min_candidates=4,
                          history=len(frames))
    decisions = [pipe.process(img) for img in frames]
    got = [(d.frame, d.matched_frame, round(d.score * 256)) for d in decisions if d.loop]
    assert got == want
    # the frames the loops take back, as hsart.take_back marks them
    taken = [tuple(map(int, m)) for m in re.findall(r"frame (\d+): taken back, loop with frame (\d+)", printed)]
    assert sorted(taken) == [(d.frame, d.matched_frame) for d in hsart.take_back(decisions) if d.taken_back]
    assert f"loops {len(want)} taken back {len(taken)} failures 0" in printed
