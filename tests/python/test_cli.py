"""The hsart command-line tool (tools/cli) against the Python shim, on the shared dataset."""
import csv
import io
import shutil
import subprocess
import sys

import numpy as np
import pytest

import hsart
from conftest import dataset_path
from data_paths import CLI, CLI_MISSING, REPO
from hsart.dataset import image_files

PARAMS = dict(vigilance=0.99, capacity=200, exclusion_frames=10, consistency=2, tolerance=2, max_gap=1, length=12,
              min_score=0.75, cell_mean_window=64)
CLI_PARAMS = ["--vigilance", "0.99", "--capacity", "200", "--exclusion", "10", "--consistency", "2",
              "--tolerance", "2", "--max-gap", "1", "--length", "12", "--min-score", "0.75", "--cell-mean-window", "64"]
EXIT = {"ok": 0, "library": 1, "usage": 2, "open": 3, "empty": 4, "decode": 5, "memory_file": 6}

pytestmark = pytest.mark.skipif(not CLI.exists(), reason=CLI_MISSING)
cv2 = pytest.importorskip("cv2")


def run(*args, check_exit=0):
    p = subprocess.run([str(CLI), *map(str, args)], capture_output=True, text=True, timeout=300)
    assert p.returncode == check_exit, f"exit {p.returncode}, stderr: {p.stderr}"
    return p


def rows(text):
    return list(csv.DictReader(io.StringIO(text)))


def cli_row(d):
    """A shim Decision formatted as the CLI prints it."""
    return {"frame": str(d.frame), "cell": str(d.cell), "new": str(int(d.is_new)), "loop": str(int(d.loop)),
            "matched_frame": str(d.matched_frame), "score": f"{d.score:.6f}",
            "candidate_frame": str(d.candidate_frame), "candidate_score": f"{d.candidate_score:.6f}",
            "best_frame": str(d.best_frame), "trajectory_match": f"{d.trajectory_match:.6f}",
            "recognised": str(d.recognised), "follow_match": f"{d.follow_match:.6f}",
            "followed": str(int(d.followed)), "held": str(int(d.held)), "taken_back": str(int(d.taken_back))}


def shim_rows(frames, filter="sequence", **options):
    """What the shim decides for RGB frames, with the frames its loops take back (hsart.take_back), formatted
    as the CLI prints it."""
    pipe = hsart.Pipeline(frames[0].shape, filter=filter, **PARAMS, **options)
    return [cli_row(d) for d in hsart.take_back([pipe.process(img) for img in frames])]


def test_run_through_a_stop_prints_the_evaluations_frames_csv(tmp_path):
    """A camera that stands still: at the defaults `run` holds the copies (held 1, each the row before it but
    for its number and new), as hsart.eval's frames.csv says, without calling the memory full; with --hold 0
    nothing is held."""
    import hsart.eval
    import hsart.retime
    stop = tmp_path / "stop"
    hsart.retime.write_retimed(dataset_path("rtabmap-samples"), stop, stop_revisit=8)
    for option in ([], ["--hold", "0"]):
        assert hsart.eval.main([str(stop), "--out", str(tmp_path / "out"), "--methods", "temporal", "--no-plots",
                                "--quiet", *option]) == 0
        p = run("run", stop, *option)
        assert p.stdout == (tmp_path / "out" / "frames.csv").read_text() and "memory is full" not in p.stderr
        got = rows(p.stdout)
        held = [i for i, r in enumerate(got) if r["held"] == "1"]
        if option:
            assert held == []
            continue
        assert len(held) == 8 and held == list(range(held[0], held[0] + 8))
        for i in held:
            assert {**got[i], "frame": "", "new": ""} == {**got[held[0] - 1], "frame": "", "new": "", "held": "1"}
        assert got[held[0] - 1]["loop"] == "1"  # the stop is on the revisit: its copies stay loops


def test_run_over_a_folder_longer_than_the_history_reaches_its_first_frame(tmp_path):
    """Without --history, a folder of more frames than the default history (4096) takes its frame count, as
    hsart.eval keeps the whole recording: the two print the same rows. --history 4096 still bounds it, and
    then the rows past frame 4096 differ (fewer candidates, other scores); a --load'ed snapshot's history
    wins over both."""
    import hsart.eval
    history = hsart.loop.tracker_defaults()["history"]
    frames = history + 150
    rng = np.random.default_rng(3)
    places = rng.integers(0, 256, (150, 2, 2, 3))  # a route of 150 places, driven again and again
    (tmp_path / "route" / "images").mkdir(parents=True)
    for t in range(frames):
        block = np.clip(places[t % len(places)] + rng.integers(-6, 7, (2, 2, 3)), 0, 255).astype(np.uint8)
        cv2.imwrite(str(tmp_path / "route" / "images" / f"{t:05d}.png"), np.kron(block, np.ones((6, 8, 1), np.uint8)))
    (tmp_path / "route" / "loops.csv").write_text(
        "query,reference\n" + "".join(f"{t},{t - len(places)}\n" for t in range(len(places), frames)))
    assert hsart.eval.main([str(tmp_path / "route"), "--out", str(tmp_path / "out"), "--methods", "temporal",
                            "--no-plots", "--quiet"]) == 0
    evaluated = (tmp_path / "out" / "frames.csv").read_text()
    assert run("run", tmp_path / "route").stdout == evaluated
    bounded = rows(run("run", tmp_path / "route", "--history", history).stdout)
    assert bounded[:history] == rows(evaluated)[:history]
    assert bounded[history:] != rows(evaluated)[history:]
    # A loaded snapshot keeps the history it was saved with: neither the folder's count nor --history changes it.
    run("run", tmp_path / "route", "--history", 300, "--save", tmp_path / "saved.bin")
    resumed = run("run", tmp_path / "route", "--load", tmp_path / "saved.bin").stdout
    assert resumed == run("run", tmp_path / "route", "--load", tmp_path / "saved.bin", "--history", history).stdout
    assert resumed == run("run", tmp_path / "route", "--load", tmp_path / "saved.bin", "--history", 300).stdout


def read_rgb(folder):
    return [cv2.cvtColor(cv2.imread(str(f)), cv2.COLOR_BGR2RGB) for f in image_files(folder)]


@pytest.mark.parametrize("name", ["rtabmap-samples", "corridor"])
def test_run_at_the_defaults_prints_the_evaluations_frames_csv(tmp_path, name):
    """docs/cli.md: with no option given, `run` over a dataset folder (taking its dataset.json's
    exclusion_frames, 10 and 20 here) prints hsart.eval's frames.csv byte for byte, the columns that say why
    a frame is a loop or not among them."""
    import hsart.eval
    path = dataset_path(name)
    assert hsart.eval.main([str(path), "--out", str(tmp_path), "--methods", "temporal", "--no-plots",
                            "--quiet"]) == 0
    printed = run("run", path).stdout
    assert printed == (tmp_path / "frames.csv").read_text()
    assert printed.splitlines()[0].split(",") == hsart.eval.FRAMES_COLUMNS
    decided = [r for r in rows(printed) if r["best_frame"] != "-1"]
    # a frame the trajectory test and the recognised frames took back: a best candidate, but no loop
    assert any(r["loop"] == "0" and float(r["score"]) >= hsart.loop.sequence_defaults()["min_score"]
               for r in decided)
    assert all(r["matched_frame"] in ("-1", r["best_frame"]) or r["followed"] == "1"
               for r in decided if r["taken_back"] == "0")
    # a loop matched to another frame than its best is one its path kept (keep_path): followed, matched
    # beyond 2 frames of its best (the path's frame, which its best frame left)
    kept = [r for r in decided if r["loop"] == "1" and r["taken_back"] == "0" and r["matched_frame"] != r["best_frame"]]
    assert all(r["followed"] == "1" and abs(int(r["matched_frame"]) - int(r["best_frame"])) > 2 for r in kept)
    if name == "corridor":  # the revisit's frames 199 to 209, whose best frames are its own run's 50 before
        assert [int(r["frame"]) for r in kept] == list(range(199, 210))
    # frames before the revisit's first loop, taken back by it: loops matched along its trajectory
    taken = [r for r in rows(printed) if r["taken_back"] == "1"]
    assert taken and all(r["loop"] == "1" and r["matched_frame"] != "-1" and r["followed"] == "0" for r in taken)
    if name == "rtabmap-samples":  # docs/cli.md quotes rows of frames 43 to 47, 60 to 62 and 67
        guide = (REPO / "docs" / "cli.md").read_text()
        quoted = [line for block in guide.split("```text\n")[1:] for line in block.split("```")[0].splitlines()
                  if line[:1].isdigit() and line.count(",") == len(hsart.eval.FRAMES_COLUMNS) - 1]
        assert sorted(q.split(",")[0] for q in quoted) == ["43", "44", "45", "46", "47", "60", "61", "62", "67"]
        assert all(q in printed.splitlines() for q in quoted)


def test_frames_of_another_size_are_described_at_their_own_as_run_does(tmp_path):
    """A recording whose frames differ in size: hsart.eval describes each at its own size, as `run` does,
    and prints the same frames.csv; a frame it cannot read or describe is refused by name (exit 2)."""
    import hsart.eval
    d = tmp_path / "mixed"
    (d / "images").mkdir(parents=True)
    for i, f in enumerate(image_files(dataset_path("rtabmap-samples"))[:40]):
        img = cv2.imread(str(f))
        if i % 7 == 0:  # frame 0 among them: a later, smaller frame is the one a large --horizon fails
            img = cv2.resize(img, (img.shape[1] * 3 // 2, img.shape[0] * 3 // 2), interpolation=cv2.INTER_AREA)
        cv2.imwrite(str(d / "images" / f"{i:04d}.png"), img)
    (d / "loops.csv").write_text("query,reference\n30,2\n")
    out = tmp_path / "out"
    assert hsart.eval.main([str(d), "--out", str(out), "--methods", "temporal", "--no-plots", "--quiet"]) == 0
    assert run("run", d).stdout == (out / "frames.csv").read_text()

    def refused(*args):
        p = subprocess.run([sys.executable, "-m", "hsart.eval", str(d), "--out", str(tmp_path / "none"), *args,
                            "--quiet", "--no-plots"], capture_output=True, text=True, timeout=300)
        assert p.returncode == 2 and p.stderr.startswith("hsart.eval: ") and "Traceback" not in p.stderr, p.stderr
        assert not (tmp_path / "none").exists()  # nothing written for a recording refused
        return p.stderr
    assert "0001.png: horizon 500 is below the image's 384 rows" in refused("--horizon", "500")  # 0000 has 576
    assert "0001.png: describe: HSART_ERR_EMPTY_PATCH" in refused("--grid", "16", "16", "--step", "16")
    (d / "images" / "0012.png").write_bytes(b"not a png")
    assert refused() == f"hsart.eval: {d / 'images' / '0012.png'}: OpenCV cannot read this image\n"


@pytest.mark.parametrize("filter", ["sequence", "chain"])
def test_run_equals_the_shim_on_the_dataset(rtabmap_frames, filter):
    got = rows(run("run", dataset_path("rtabmap-samples"), *CLI_PARAMS, "--filter", filter).stdout)
    want = shim_rows(rtabmap_frames, filter)
    assert len(got) == len(want) == 84
    assert got == want
    assert any(r["loop"] == "1" for r in got)  # the comparison covers loop closures too


def test_describe_equals_the_shim(rtabmap_frames):
    files = image_files(dataset_path("rtabmap-samples"))[:6]
    for cli_args, kwargs in [([], {}), (["--grid", "4x2", "--step", "2", "--hue-bins", "16", "--sat-bins", "2",
                                          "--norm", "max"],
                                         dict(grid=(4, 2), step=2, hue_bins=16, sat_bins=2, norm="max")),
                             (["--roi", "10,20,300,100"], dict(roi=(10, 20, 300, 100))),
                             (["--horizon", "100"], dict(horizon=100))]:
        got = rows(run("describe", *files, *cli_args).stdout)
        for f, row in zip(files, got):
            img = cv2.cvtColor(cv2.imread(str(f)), cv2.COLOR_BGR2RGB)
            want = hsart.describe(img, **kwargs)
            assert row["image"] == str(f)
            np.testing.assert_array_equal([int(row[f"d{k}"]) for k in range(len(want))], want)
    import json
    line = run("describe", files[0], "--format", "json").stdout.splitlines()[0]
    assert json.loads(line)["descriptor"] == hsart.describe(rtabmap_frames[0]).tolist()


def test_a_video_gives_the_same_results_as_its_frames(tmp_path, rtabmap_frames):
    video = tmp_path / "route.avi"
    h, w = rtabmap_frames[0].shape[:2]
    writer = cv2.VideoWriter(str(video), cv2.VideoWriter_fourcc(*"MJPG"), 10, (w, h))
    assert writer.isOpened()
    for img in rtabmap_frames:
        writer.write(cv2.cvtColor(img, cv2.COLOR_RGB2BGR))
    writer.release()
    # The frames exactly as the video decodes them, as a folder of lossless PNGs.
    folder = tmp_path / "decoded"
    (folder / "images").mkdir(parents=True)
    cap = cv2.VideoCapture(str(video))
    n = 0
    while True:
        ok, bgr = cap.read()
        if not ok:
            break
        cv2.imwrite(str(folder / "images" / f"{n}.png"), bgr)
        n += 1
    assert n == len(rtabmap_frames)
    from_video = run("run", video, *CLI_PARAMS).stdout
    assert from_video == run("run", folder, *CLI_PARAMS).stdout
    assert rows(from_video) == shim_rows(read_rgb(folder))
    # MJPG re-encodes (lossy): with a lossless codec (FFV1) the video carries
    # the folder's own pixels, and the results are the folder's exactly.
    lossless = tmp_path / "route_ffv1.avi"
    writer = cv2.VideoWriter(str(lossless), cv2.VideoWriter_fourcc(*"FFV1"), 10, (w, h))
    assert writer.isOpened()
    for img in rtabmap_frames:
        writer.write(cv2.cvtColor(img, cv2.COLOR_RGB2BGR))
    writer.release()
    assert run("run", lossless, *CLI_PARAMS).stdout == run("run", dataset_path("rtabmap-samples"), *CLI_PARAMS).stdout


def test_json_lines(tmp_path):
    import json
    src = image_files(dataset_path("rtabmap-samples"))[:3]
    for f in src:
        shutil.copy(f, tmp_path)
    lines = [json.loads(x) for x in run("run", tmp_path, "--format", "json").stdout.splitlines()]
    assert [x["frame"] for x in lines] == [0, 1, 2]
    assert [x["name"] for x in lines] == [f.name for f in src]
    assert set(lines[0]) == {"frame", "name", "cell", "new", "loop", "matched_frame", "score", "candidate_frame",
                             "candidate_score", "best_frame", "trajectory_match", "recognised", "follow_match",
                             "followed", "held", "taken_back"}


BACKFILL = hsart.loop.tracker_defaults()["backfill"]
SPLIT_GROUPS = 4  # the split points k = group, group + 4, ...: four tests a parallel runner can share out


@pytest.fixture(scope="module")
def uninterrupted_run():
    """The rows of one run of the CLI over all of rtabmap-samples."""
    whole = rows(run("run", dataset_path("rtabmap-samples"), *CLI_PARAMS).stdout)
    assert any(r["loop"] == "1" for r in whole)
    return whole


@pytest.mark.parametrize("group", range(SPLIT_GROUPS))
def test_save_then_load_resumes_exactly(tmp_path, rtabmap_frames, uninterrupted_run, group):
    """For every split point k (this group's share of them): frames 0..k-1 with --save, the rest with --load:
    every column of every row equals one uninterrupted run's. The snapshot's memory equals the shim's."""
    files = image_files(dataset_path("rtabmap-samples"))
    whole = uninterrupted_run
    blob = tmp_path / "tracker.hsart"
    for k in range(1 + group, len(files), SPLIT_GROUPS):
        first, second = tmp_path / f"first{k}", tmp_path / f"second{k}"
        for part, chosen in ((first, files[:k]), (second, files[k:])):
            part.mkdir()
            for f in chosen:  # links: the frames of a part, in their order
                (part / f.name).symlink_to(f.resolve())
        head = rows(run("run", first, *CLI_PARAMS, "--save", blob).stdout)
        resumed = rows(run("run", second, *CLI_PARAMS, "--load", blob).stdout)
        # The first run printed its last --backfill lines as final: a loop after the split takes none of them
        # back (docs/cli.md). Every other line is the uninterrupted run's.
        for i in range(max(0, k - BACKFILL), k):
            if whole[i]["taken_back"] == "1" and head[i] != whole[i]:
                assert head[i] == {**whole[i], "loop": "0", "matched_frame": "-1", "taken_back": "0"}, f"split at {k}"
                head[i] = whole[i]
        assert head + resumed == whole, f"split at {k}"
        if k == 40:
            saved = hsart.Tracker(128, capacity=200, vigilance=0.99, history=4096, length=12)
            saved.load(blob.read_bytes())
            shim = hsart.VisualMemory(128, 200, 0.99)
            for img in rtabmap_frames[:k]:
                shim.present(hsart.describe(img))
            np.testing.assert_array_equal(hsart.VisualMemory.from_bytes(saved.memory_blob()).weights, shim.weights)
            # A version-1 memory is a map: frames and sequences start again.
            v1 = tmp_path / "map.hsart"
            v1.write_bytes(shim.to_bytes())
            mapped = rows(run("run", second, *CLI_PARAMS, "--load", v1).stdout)
            assert [r["frame"] for r in mapped] == [str(i) for i in range(len(files) - k)]


def test_bad_inputs_get_a_message_and_an_exit_code(tmp_path):
    files = image_files(dataset_path("rtabmap-samples"))[:6]
    p = run("run", tmp_path / "missing", check_exit=EXIT["open"])
    assert "no such file, folder or camera" in p.stderr
    empty = tmp_path / "empty"
    empty.mkdir()
    (empty / "notes.txt").write_text("no images here")
    p = run("run", empty, check_exit=EXIT["empty"])
    assert "holds no image" in p.stderr
    p = run("describe", tmp_path / "nope.jpg", check_exit=EXIT["open"])
    assert "no such file" in p.stderr
    bad = tmp_path / "bad.jpg"
    bad.write_bytes(b"\xff\xd8 this is not a JPEG" * 10)
    p = run("describe", bad, check_exit=EXIT["decode"])
    assert "bad.jpg: cannot be decoded" in p.stderr
    text = tmp_path / "notes.csv"
    text.write_text("query,reference\n")
    p = run("run", text, check_exit=EXIT["open"])
    assert f"hsart: {text}: OpenCV cannot open this video\n" in p.stderr  # without OpenCV's own page of warnings
    assert "[ WARN:" not in p.stderr and "[ERROR:" not in p.stderr
    p = run("run", bad, check_exit=EXIT["empty"])  # OpenCV opens it as a video of no readable frame
    assert "no frame could be read" in p.stderr
    assert p.stdout == ""  # no header either: the columns come with the first row
    # A corrupt JPEG in the middle of a sequence: reported, then skipped (default) or stopped.
    seq = tmp_path / "seq"
    seq.mkdir()
    for f in files:
        shutil.copy(f, seq)
    (seq / files[3].name).write_bytes(b"\xff\xd8\xff\xe0 garbage" * 50)
    p = run("run", seq)
    assert f"{files[3].name}: cannot be decoded, skipped" in p.stderr
    assert len(rows(p.stdout)) == 5
    p = run("run", seq, "--on-error", "stop", check_exit=EXIT["decode"])
    assert "stopping" in p.stderr and len(rows(p.stdout)) == 3
    # A memory file that is not one.
    junk = tmp_path / "junk.hsart"
    junk.write_bytes(b"HSAM" + bytes(60))
    p = run("run", seq, "--load", junk, check_exit=EXIT["memory_file"])
    assert "not a valid memory: HSART_ERR_" in p.stderr
    p = run("run", seq, "--save", tmp_path / "no" / "dir" / "m.hsart", check_exit=EXIT["memory_file"])
    assert "cannot write" in p.stderr
    # A full memory is said once, and the run goes on: every frame filed under the one cell.
    p = run("run", seq, "--capacity", "1", "--vigilance", "1")
    assert p.stderr.count("the memory is full (1 cells)") == 1
    assert [r["cell"] for r in rows(p.stdout)] == ["0"] * 5


def test_memory_files_are_regular_files_and_a_save_is_checked_before_the_first_frame(tmp_path):
    import os
    seq = tmp_path / "seq"
    seq.mkdir()
    for f in image_files(dataset_path("rtabmap-samples"))[:4]:
        shutil.copy(f, seq)
    fifo = tmp_path / "fifo"
    os.mkfifo(fifo)
    # A FIFO is neither read (it would block) nor replaced by the save's rename; no frame is run first.
    p = run("run", seq, "--load", fifo, check_exit=EXIT["memory_file"])
    assert "--load" in p.stderr and "not a regular file" in p.stderr
    p = run("run", seq, "--save", fifo, check_exit=EXIT["memory_file"])
    assert "exists and is not a regular file" in p.stderr and p.stdout == "" and fifo.is_fifo()
    p = run("run", seq, "--save", tmp_path / "no" / "m.hsart", check_exit=EXIT["memory_file"])
    assert "cannot write into" in p.stderr and "No such file or directory" in p.stderr and p.stdout == ""
    p = run("run", seq, "--save", "", check_exit=EXIT["memory_file"])
    assert "--save needs a file name" in p.stderr and p.stdout == ""
    (tmp_path / "dangling").symlink_to(tmp_path / "nothing")
    p = run("run", seq, "--save", tmp_path / "dangling", check_exit=EXIT["memory_file"])
    assert "a link to nothing" in p.stderr and p.stdout == ""
    # A link to a regular file is written through: the link stays, its target takes the state.
    target, link = tmp_path / "robot.hsart", tmp_path / "current.hsart"
    target.write_bytes(b"old")
    link.symlink_to(target.name)
    run("run", seq, "--save", link)
    assert link.is_symlink() and target.read_bytes()[:4] != b"old" and len(target.read_bytes()) > 100
    # A snapshot of more cells than --capacity is named so; describe tells a folder from a missing file.
    full = tmp_path / "full.hsart"
    run("run", seq, "--save", full)
    cells = len({r["cell"] for r in rows(run("run", seq).stdout)})
    p = run("run", seq, "--load", full, "--capacity", "1", check_exit=EXIT["memory_file"])
    assert f"--load {full}: {cells} cells do not fit --capacity 1" in p.stderr
    p = run("describe", seq, check_exit=EXIT["open"])
    assert f"{seq}: a folder, not an image" in p.stderr
    # A run the library stops early still saves what it had, and says so.
    tiny = seq / "9999.png"
    assert cv2.imwrite(str(tiny), np.zeros((1, 1, 3), np.uint8))
    saved = tmp_path / "partial.hsart"
    p = run("run", seq, "--save", saved, check_exit=EXIT["library"])
    assert f"--save {saved}: saved the state after 4 frames" in p.stderr and saved.stat().st_size > 100


def test_names_are_quoted_in_csv_and_valid_utf8_in_json_and_odd_entries_are_reported(tmp_path):
    import json
    import os
    frame = image_files(dataset_path("rtabmap-samples"))[0]
    names = ['a,b "c".jpg', "x\udcff.jpg"]  # a comma and quotes; a byte that is not UTF-8 (surrogate-escaped)
    folder = tmp_path / "odd"
    folder.mkdir()
    for name in names:
        shutil.copy(frame, os.path.join(os.fsencode(folder), os.fsencode(name)))
    paths = sorted(os.path.join(os.fsencode(folder), os.fsencode(n)) for n in names)
    out = subprocess.run([str(CLI), "describe", *paths], capture_output=True, timeout=60, check=True).stdout
    table = list(csv.reader(io.StringIO(out.decode("utf-8", "surrogateescape"))))
    assert [len(r) for r in table] == [129, 129, 129]
    assert sorted(os.path.basename(r[0]) for r in table[1:]) == sorted(names)
    out = subprocess.run([str(CLI), "describe", "--format", "json", *paths], capture_output=True, timeout=60,
                         check=True).stdout
    images = sorted(os.path.basename(json.loads(line.decode("utf-8"))["image"]) for line in out.splitlines())
    assert images == sorted(['a,b "c".jpg', "x\ufffd.jpg"])  # the stray byte as U+FFFD: JSON holds text
    # Entries with an image's name that are no regular file are frames that cannot be decoded, reported as such.
    (folder / "b-link.jpg").symlink_to(tmp_path / "nothing")
    os.mkfifo(folder / "c-fifo.png")
    (folder / "d-folder.jpg").mkdir()
    p = run("run", folder)
    for name in ("b-link.jpg", "c-fifo.png", "d-folder.jpg"):
        assert f"{name}: cannot be decoded, skipped" in p.stderr
    assert len(rows(p.stdout)) == 2


def test_an_image_too_small_for_the_options_is_named_with_its_size(tmp_path):
    tiny = tmp_path / "tiny.png"
    assert cv2.imwrite(str(tiny), np.zeros((1, 1, 3), np.uint8))
    p = run("describe", tiny, check_exit=EXIT["library"])
    assert "describe: HSART_ERR_HORIZON (a 1x1 image: no row above the horizon (--horizon))" in p.stderr
    wide = tmp_path / "wide.png"
    assert cv2.imwrite(str(wide), np.zeros((8, 100, 3), np.uint8))
    p = run("describe", wide, "--grid", "2x8", check_exit=EXIT["library"])
    assert "HSART_ERR_EMPTY_PATCH (a 100x8 image: a patch of the grid with no pixel" in p.stderr


@pytest.mark.parametrize("args,word", [
    (["run"], "exactly one SOURCE"), (["describe"], "at least one IMAGE"), (["fly"], "unknown command"),
    (["run", "x", "--vigilance", "1.5"], "[0, 1]"), (["run", "x", "--vigilance", "nan"], "[0, 1]"),
    (["run", "x", "--choice", "0"], "(0, 1]"), (["run", "x", "--grid", "2by2"], "COLSxROWS"),
    (["run", "x", "--hue-bins", "33"], "[1, 32]"), (["run", "x", "--consistency", "-1"], "whole number"),
    (["run", "x", "--format", "xml"], "csv or json"), (["run", "x", "--bogus"], "unknown option"),
    (["run", "x", "--capacity"], "needs a value"), ([], "usage"), (["run", "x", "--filter", "best"], "sequence or chain"),
    (["run", "x", "--length", "65"], "[1, 64]"), (["run", "x", "--min-score", "inf"], "finite"),
    (["run", "x", "--cell-mean-window", "65536"], "[0, 65535]"), (["run", "x", "--weight-bits", "12"], "16 or 8"),
    (["run", "x", "--weight-bits", "32"], "[8, 16]"),
    (["run", "x", "--peak-drop", "-0.001"], "--peak-drop -0.001: expected a number in [0, 1]"),  # rounds to 0
    (["run", "x", "--peak-drop", "1.001"], "--peak-drop 1.001: expected a number in [0, 1]"),  # rounds to 1
    (["run", "x", "--peak-drop", "nan"], "--peak-drop nan: expected a number in [0, 1]"),
    (["run", "x", "--hold", "-0.001"], "--hold -0.001: expected a number in [0, 1]"),
    (["run", "x", "--hold", "1.5"], "--hold 1.5: expected a number in [0, 1]"),
    (["run", "x", "--hold", "abc"], "--hold abc: expected a number in [0, 1]"),
    (["run", "x", "--backfill", "64"], "--backfill 64: expected a whole number in [0, 63]"),
    (["run", "x", "--backfill", "-1"], "--backfill -1: expected a whole number in [0, 63]"),
    (["run", "x", "--keep-path", "2"], "--keep-path 2: expected a whole number in [0, 1]"),
    (["describe", "x.png", "--backfill", "3"], "--backfill is an option of run"),
    (["run", "x", "--grid", "2x2x2"], "--grid 2x2x2: expected COLSxROWS, whole numbers in [1, 16]"),
    (["run", "x", "--grid", "0x2"], "--grid 0x2: expected COLSxROWS, whole numbers in [1, 16]"),
    (["run", "x", "--roi", "1,2,3,4,5"], "--roi 1,2,3,4,5: expected X,Y,W,H, whole numbers of pixels"),
    (["describe", "x.png", "--save", "m"], "--save is an option of run"),
    (["describe", "x.png", "--exclusion", "3"], "--exclusion is an option of run"),
    (["run", "x", "--save", "a", "--save", "b"], "--save given twice"),
])
def test_bad_command_lines(args, word):
    p = run(*args, check_exit=EXIT["usage"])
    assert word in p.stderr


def test_help_documents_every_option_and_exit_code():
    text = run("--help").stdout
    for option in ["--hue-bins", "--sat-bins", "--grid", "--step", "--norm", "--roi", "--horizon", "--vigilance",
                   "--choice", "--learning-rate", "--capacity", "--exclusion", "--consistency", "--tolerance",
                   "--min-match", "--max-gap", "--format", "--load", "--save", "--on-error", "--stats", "--filter",
                   "--length", "--history", "--min-score", "--cell-mean-window", "--weight-bits", "--backfill"]:
        assert option in text
    for code in range(7):
        assert f"{code} " in text.split("exit status:")[1]


def test_help_states_c_s_defaults():
    """The defaults the usage text states are the library's (hsart_tracker_config_default): the CLI starts
    from that struct, and its help text must not drift from it."""
    import re
    text = run("--help").stdout
    stated = {m.group(1): m.group(2) for m in re.finditer(r"--([a-z-]+) .*?\(default ([^;,)]+(?:,[0-9.]+)*)",
                                                            text.replace("\n                        ", " "))}
    t, s = hsart.loop.tracker_defaults(), hsart.loop.sequence_defaults()
    numbers = {"vigilance": t["vigilance"], "choice": t["choice"], "learning-rate": t["learning_rate"],
               "capacity": 65536, "exclusion": t["exclusion_frames"], "history": t["history"],  # the tool's own
               "consistency": t["consistency"], "tolerance": t["tolerance"], "max-gap": t["max_gap"],
               "min-match": t["min_match"], "length": s["length"], "min-score": s["min_score"],
               "min-candidates": s["min_candidates"], "peak-drop": s["peak_drop"],
               "cell-mean-window": s["cell_mean_window"], "min-trajectory-match": t["min_trajectory_match"],
               "min-recognised": t["min_recognised"], "min-follow-score": t["min_follow_score"],
               "min-follow-match": t["min_follow_match"], "hold": t["hold"], "backfill": t["backfill"]}
    for name, value in numbers.items():
        step = 1 / 256 if name in ("peak-drop", "min-score", "min-follow-score", "hold") else 1 / 65535  # Q8, unorm16
        step = 5e-4 if name == "min-trajectory-match" else step  # stated to three decimals
        assert float(stated[name].split()[0]) == pytest.approx(value, rel=2e-3, abs=step), name
    assert [float(v) for v in stated["slopes"].split(",")] == pytest.approx(list(s["slopes"]), rel=5e-3)


def test_run_over_a_taught_map_equals_the_shim(tmp_path, rtabmap_frames):
    """--map: the first pass taught (--save), the rest run over its memory read in place, row for row as
    the shim's Pipeline(taught_map=...); a memory blob and the snapshot holding it give the same rows."""
    from hsart.flashmap import memory_blob
    files = image_files(dataset_path("rtabmap-samples"))
    first, second = tmp_path / "first", tmp_path / "second"
    for part, chosen in ((first, files[:40]), (second, files[40:])):
        part.mkdir()
        for f in chosen:
            (part / f.name).symlink_to(f.resolve())
    snapshot = tmp_path / "taught.hsart"
    run("run", first, *CLI_PARAMS, "--save", snapshot)
    got = rows(run("run", second, *CLI_PARAMS, "--map", snapshot).stdout)
    blob = memory_blob(snapshot.read_bytes())
    (tmp_path / "map.bin").write_bytes(blob)
    assert rows(run("run", second, *CLI_PARAMS, "--map", tmp_path / "map.bin").stdout) == got
    want = shim_rows(rtabmap_frames[40:], taught_map=blob)
    assert got == want and len(got) == len(files) - 40
    map_cells = hsart.VisualMemory.from_map(blob).map_cells
    assert any(0 <= int(r["cell"]) < map_cells for r in got)  # frames won by the map's cells
    p = run("run", second, "--map", tmp_path / "missing.hsart", check_exit=EXIT["memory_file"])
    assert "--map" in p.stderr and "cannot read the file" in p.stderr
    p = run("run", second, "--map", snapshot, "--load", snapshot, check_exit=EXIT["usage"])
    assert "not both" in p.stderr
    p = run("run", second, *CLI_PARAMS, "--capacity", "3", "--map", snapshot, check_exit=EXIT["memory_file"])
    assert "do not fit --capacity 3" in p.stderr


def test_run_with_8_bit_weights_equals_the_shim(tmp_path, rtabmap_frames):
    """--weight-bits 8: row for row as Pipeline(weight_bits=8); its snapshot resumes with the format it
    has, and contradicting it is named."""
    got = rows(run("run", dataset_path("rtabmap-samples"), *CLI_PARAMS, "--weight-bits", "8").stdout)
    assert got == shim_rows(rtabmap_frames, weight_bits=8)
    snapshot = tmp_path / "eight.hsart"
    run("run", dataset_path("rtabmap-samples"), *CLI_PARAMS, "--weight-bits", "8", "--save", snapshot)
    again = hsart.Tracker(128, capacity=200, history=4096, weight_bits=8)
    again.load(snapshot.read_bytes())
    assert again.cells == len({r["cell"] for r in got})
    first = image_files(dataset_path("rtabmap-samples"))[:5]
    seq = tmp_path / "five"
    seq.mkdir()
    for f in first:
        (seq / f.name).symlink_to(f.resolve())
    assert len(rows(run("run", seq, "--load", snapshot).stdout)) == 5  # the saved format, with no option
    for option in ("--load", "--map"):
        p = run("run", seq, option, snapshot, "--weight-bits", "16", check_exit=EXIT["memory_file"])
        assert "the memory has 8-bit weights, --weight-bits 16" in p.stderr
