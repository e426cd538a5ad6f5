"""Jobs of python -m hsart.eval (hsart.jobs): serial by default, on Dask with --workers or --scheduler, the
same results either way; bad job options and a missing dask.distributed give clear errors."""
import json
import sys

import pytest

from hsart import eval as hsart_eval
from hsart import synth
from hsart.jobs import JobsError, Runner


def square_plus(x, y):
    return x * x + y


@pytest.fixture(scope="module")
def routes(tmp_path_factory):
    """Two small synthetic recordings of different lengths."""
    pytest.importorskip("cv2")
    tmp = tmp_path_factory.mktemp("routes")
    return [str(synth.write_dataset(tmp / "route-a", frames=120, width=64, height=48, seed=7)),
            str(synth.write_dataset(tmp / "route-b", frames=90, width=64, height=48, seed=3))]


def without_timing(summary):
    """summary.json less its timing: frames_per_second."""
    for metrics in summary.values():
        metrics.pop("frames_per_second")
    return summary


def test_serial_runner_keeps_job_order_and_counts_jobs(capsys):
    with Runner() as run:
        assert not run.distributed
        assert run.share([1, 2]) == [1, 2]
        assert run.map(square_plus, [(i, 1) for i in range(5)], "squares") == [1, 2, 5, 10, 17]
    assert "5/5" in capsys.readouterr().err


def test_several_recordings_one_command_one_summary_and_a_table(routes, tmp_path):
    """python -m hsart.eval A B --out DIR: each recording's own files, one summary.json and the table across them
    (summary.md, summary.csv: a row per recording and method)."""
    import csv
    methods = ["paper", "temporal"]  # the order of hsart.eval.METHODS
    assert hsart_eval.main(routes + ["--no-plots", "--quiet", "--methods", *methods, "--out", str(tmp_path)]) == 0
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert list(summary) == ["synthetic-route-seed7", "synthetic-route-seed3"]
    for name in summary:
        assert (tmp_path / name / "metrics.json").exists() and (tmp_path / name / "frames.csv").exists()
    rows = list(csv.DictReader(open(tmp_path / "summary.csv")))
    assert [(r["recording"], r["method"]) for r in rows] == [(n, m) for n in summary for m in methods]
    for r in rows:
        assert float(r["average_precision"]) == summary[r["recording"]]["methods"][r["method"]]["average_precision"]
    table = (tmp_path / "summary.md").read_text()
    assert table.count("| synthetic-route-seed") == 4


def test_a_two_worker_cluster_gives_the_serial_results(routes, tmp_path, capsys):
    """Evaluation (one job per recording) on a local cluster of two workers, and a sweep (one job per recording
    and configuration) on an existing cluster through --scheduler: summary.json and sweep.json equal the serial
    run's, timing aside; the progress bars count finished jobs."""
    distributed = pytest.importorskip("distributed", reason="dask.distributed is an optional extra "
                                                             "(pip install 'hsart[dask]')")
    common = routes + ["--no-plots", "--methods", "temporal", "paper", "chain", "nearest_neighbour"]
    assert hsart_eval.main(common + ["--quiet", "--out", str(tmp_path / "serial")]) == 0
    capsys.readouterr()
    assert hsart_eval.main(common + ["--out", str(tmp_path / "dask"), "--workers", "2"]) == 0
    assert "2/2" in capsys.readouterr().err.rsplit("evaluating", 1)[1]
    serial, dask = (json.loads((tmp_path / d / "summary.json").read_text()) for d in ("serial", "dask"))
    assert without_timing(dask) == without_timing(serial)
    assert (tmp_path / "dask" / "summary.md").read_text() == (tmp_path / "serial" / "summary.md").read_text()
    for name in serial:
        assert (tmp_path / "dask" / name / "frames.csv").read_bytes() == \
            (tmp_path / "serial" / name / "frames.csv").read_bytes()

    sweep = routes + ["--sweep", "--sweep-length", "8", "12", "--sweep-cell-mean-window", "0", "64", "256",
                      "--sweep-vigilance", "0.97", "0.98"]
    assert hsart_eval.main(sweep + ["--quiet", "--out", str(tmp_path / "sweep-serial")]) == 0
    capsys.readouterr()
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster:
        assert hsart_eval.main(sweep + ["--out", str(tmp_path / "sweep-dask"), "--scheduler",
                                        cluster.scheduler_address]) == 0
    assert "24/24" in capsys.readouterr().err.rsplit("sweeping", 1)[1]  # 2 recordings x 12 configurations
    assert (tmp_path / "sweep-dask" / "sweep.json").read_bytes() == \
        (tmp_path / "sweep-serial" / "sweep.json").read_bytes()


def test_workers_without_dask_is_a_clear_error(routes, tmp_path, monkeypatch, capsys):
    monkeypatch.setitem(sys.modules, "distributed", None)  # import distributed raises ImportError
    with pytest.raises(JobsError, match="not installed"):
        Runner(workers=2).__enter__()
    assert hsart_eval.main([routes[0], "--out", str(tmp_path / "x"), "--quiet", "--workers", "2"]) == 2
    err = capsys.readouterr().err
    assert "dask.distributed" in err and "pip install 'hsart[dask]'" in err


@pytest.mark.parametrize("args, word", [
    (["--workers", "0"], "--workers must be at least 1"),
    (["--workers", "2", "--scheduler", "tcp://127.0.0.1:1"], "not both"),
    (["--tolerance", "0.01"], "needs --compare"),
    (["--sweep", "--sweep-length", "8", "8"], "repeats"),
    (["--sweep-length", "8"], "--sweep-length is a grid of the sweep and needs --sweep"),
    (["--sweep-vigilance", "0.9"], "--sweep-vigilance is a grid of the sweep and needs --sweep"),
])
def test_bad_job_options(routes, tmp_path, capsys, args, word):
    assert hsart_eval.main([routes[0], "--out", str(tmp_path / "x"), "--quiet"] + args) == 2
    assert word in capsys.readouterr().err


def test_a_scheduler_address_distributed_cannot_parse_is_one_line(routes, tmp_path, capsys):
    pytest.importorskip("distributed")
    assert hsart_eval.main([routes[0], "--out", str(tmp_path / "x"), "--quiet", "--scheduler", "garbage"]) == 2
    assert "cannot start or reach scheduler garbage" in capsys.readouterr().err


def test_runner_refuses_bad_arguments():
    for kwargs in ({"workers": 0}, {"workers": True}, {"workers": 2, "scheduler": "tcp://x:1"}, {"scheduler": ""}):
        with pytest.raises(ValueError):
            Runner(**kwargs)


def test_a_sweep_over_one_recording_says_it_has_none_to_leave_out(routes, tmp_path, capsys):
    args = [routes[1], "--sweep", "--sweep-length", "8", "--sweep-cell-mean-window", "0", "--quiet"]
    assert hsart_eval.main(args + ["--out", str(tmp_path / "one")]) == 0
    assert "one recording: none to leave out" in capsys.readouterr().out
    assert json.loads((tmp_path / "one" / "sweep.json").read_text())["transfer"] == []
