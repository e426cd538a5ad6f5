"""hsart.eval's command line: a parameter the library refuses is one line naming its option, exit 2,
before any frame is read or any file written."""
import json
import os
import shutil

import pytest

from conftest import dataset_path
from hsart import eval as hsart_eval
from hsart.loop import SequenceMatcher


@pytest.mark.parametrize("args, message", [
    (["--length", "0"], "--length must be in [1, 64], got 0"),
    (["--vigilance", "1.5"], "--vigilance must be in [0, 1], got 1.5"),
    (["--min-candidates", "1"], "--min-candidates must be in [2, 2147483648], got 1"),
    (["--slopes", "1", "0"], "--slopes must lie in [1/256, 4], got 0.0"),
    (["--cell-mean-window", "-1"], "--cell-mean-window must be in [0, 65535], got -1"),
    (["--capacity", "-3"], "--capacity must be in [1, 2147483647], got -3"),
    (["--capacity", "0"], "--capacity must be in [1, 2147483647], got 0"),  # 0 used to mean the default
    (["--min-score", "nan"], "--min-score must be a finite number within +-2^22, got nan"),
    (["--choice", "0"], "--choice must be in (0, 1], got 0.0"),
    (["--exclusion", "-1"], "--exclusion must be in [0, 2147483648], got -1"),
    (["--hue-bins", "0"], "--hue-bins must be in [1, 32], got 0"),
    (["--grid", "2", "17"], "--grid (rows) must be in [1, 16], got 17"),
    (["--step", "0"], "--step must be in [1, 4294967295], got 0"),
    (["--horizon", "0"], "--horizon must be at least 1 row, got 0"),
    (["--consistency", "0"], "--consistency must be in [1, 32], got 0"),
    (["--chain-tolerance", "-1"], "--chain-tolerance must be in [0, 1000], got -1"),
    (["--peak-drop", "-0.001"], "--peak-drop must be in [0, 1], got -0.001"),   # rounds to 0, refused
    (["--peak-drop", "1.001"], "--peak-drop must be in [0, 1], got 1.001"),     # rounds to 1, refused
    (["--capacity", "2147483648"], "--capacity must be in [1, 2147483647], got 2147483648"),
    (["--hue-bins", "32", "--sat-bins", "16", "--grid", "16", "16"],
     "the descriptor's length (--hue-bins x --sat-bins x both --grid) must be in [1, 32768], got 131072"),
    (["--gt-radius", "nan"], "--gt-radius must be a finite number of metres above 0, got nan"),
    (["--gt-radius", "0"], "--gt-radius must be a finite number of metres above 0, got 0.0"),
    (["--sweep", "--sweep-length", "8", "0"], "--sweep-length: length must be in [1, 64], got 0"),
    (["--sweep", "--sweep-vigilance", "2"], "--sweep-vigilance: vigilance must be in [0, 1], got 2.0"),
])
def test_a_refused_parameter_names_its_option(tmp_path, capsys, args, message):
    out = tmp_path / "out"
    assert hsart_eval.main([str(dataset_path("rtabmap-samples")), "--out", str(out), "--quiet"] + args) == 2
    assert capsys.readouterr().err == f"hsart.eval: {message}\n"
    assert not out.exists()


def test_the_shim_refuses_a_peak_drop_outside_0_1_before_rounding():
    for value in (-0.001, 1.001):
        with pytest.raises(ValueError, match="peak_drop must be in"):
            SequenceMatcher(4, 8, peak_drop=value)
    SequenceMatcher(4, 8, peak_drop=1.0)


def copy_of(src, dst, name=None):
    """dst: a copy of recording src (its images linked, not copied), with dataset.json's name set when given."""
    shutil.copytree(src, dst, copy_function=os.symlink)
    (dst / "dataset.json").unlink(missing_ok=True)
    if name is not None:
        (dst / "dataset.json").write_text(json.dumps({"name": name, "exclusion_frames": 10}))
    return dst


@pytest.mark.parametrize("where, message", [
    ("a file", "--out {out}: exists and is not a folder"),
    ("under a file", "--out {out}: {parent} is not a folder"),
    ("in images", "--out {out}: writes into {images}, whose images are the recording's frames"),
])
def test_an_output_folder_that_cannot_hold_the_results_is_refused_before_any_frame(tmp_path, capsys, where, message):
    rec = copy_of(dataset_path("rtabmap-samples"), tmp_path / "rec")
    (tmp_path / "afile").write_text("mine")
    out = {"a file": tmp_path / "afile", "under a file": tmp_path / "afile" / "sub",
           "in images": rec / "images" / "results"}[where]
    assert hsart_eval.main([str(rec), "--out", str(out), "--quiet", "--no-plots"]) == 2
    expected = message.format(out=out, parent=tmp_path / "afile", images=rec / "images")
    assert capsys.readouterr().err == f"hsart.eval: {expected}\n"
    assert (tmp_path / "afile").read_text() == "mine" and not (rec / "images" / "results").exists()


@pytest.mark.parametrize("name", ["../escaped", "", "..", "a/b", "/abs"])
def test_with_several_recordings_a_name_that_is_no_folder_name_is_refused(tmp_path, capsys, name):
    a = copy_of(dataset_path("rtabmap-samples"), tmp_path / "a")
    b = copy_of(dataset_path("rtabmap-samples"), tmp_path / "b", name=name)
    out = tmp_path / "out"
    assert hsart_eval.main([str(a), str(b), "--out", str(out), "--quiet", "--no-plots"]) == 2
    assert "must be one folder name under --out" in capsys.readouterr().err
    assert not out.exists() and not (tmp_path / "escaped").exists()


def test_the_results_may_go_beside_a_recordings_images(tmp_path):
    rec = copy_of(dataset_path("rtabmap-samples"), tmp_path / "rec")
    assert hsart_eval.main([str(rec), "--out", str(rec), "--quiet", "--no-plots", "--methods", "temporal"]) == 0
    assert (rec / "metrics.json").is_file()


def test_a_recordings_folder_under_out_that_is_a_file_is_refused_before_any_frame(tmp_path, capsys):
    a = copy_of(dataset_path("rtabmap-samples"), tmp_path / "a")
    b = copy_of(dataset_path("rtabmap-samples"), tmp_path / "b")
    out = tmp_path / "out"
    out.mkdir()
    (out / "b").write_text("mine")
    assert hsart_eval.main([str(a), str(b), "--out", str(out), "--quiet", "--no-plots"]) == 2
    assert capsys.readouterr().err == f"hsart.eval: --out {out}: {out / 'b'} exists and is not a folder\n"
    assert sorted(p.name for p in out.iterdir()) == ["b"] and (out / "b").read_text() == "mine"


def test_a_folder_name_that_is_not_utf8_is_a_folder_name(tmp_path):
    assert hsart_eval.is_folder_name(os.fsdecode(b"b\xff")) and not hsart_eval.is_folder_name("x" * 256)


def test_a_frame_that_is_no_regular_file_is_refused_not_read(tmp_path, capsys):
    rec = copy_of(dataset_path("rtabmap-samples"), tmp_path / "rec")
    os.mkfifo(rec / "images" / "0000x.jpg")  # imread would block on it
    assert hsart_eval.main([str(rec), "--out", str(tmp_path / "o"), "--quiet", "--no-plots"]) == 2
    assert "0000x.jpg: not a regular file" in capsys.readouterr().err
