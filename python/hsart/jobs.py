"""Independent jobs of the evaluation harness, run one after the other or on a Dask cluster.

    with Runner(workers=2) as run:              # a local cluster of two worker processes
        data = run.share(descriptors)           # sent to each worker once
        results = run.map(job, [(data, c) for c in configs], "sweeping")

With neither workers nor a scheduler the jobs run here, serially, and need
nothing beyond numpy. A cluster needs dask.distributed (pip install
'hsart[dask]'): `workers=N` starts a local one (N processes of one thread),
`scheduler=ADDRESS` joins an existing one, whose workers must have the same
hsart installed. Results come back in job order whatever order the jobs finish
in, so a run on a cluster returns what the serial run returns. Jobs are sent
in a few chunks per worker (a Dask task costs about a millisecond, more than
some jobs); the progress bar counts finished jobs.
"""
import sys
import time


class JobsError(RuntimeError):
    """A cluster that cannot be had: dask.distributed missing, a bad address, workers of another version."""


class Progress:
    """A one-line progress bar on stderr (silent when quiet): call it with the count done so far."""

    def __init__(self, label, total, quiet=False):
        self.label, self.total, self.quiet = label, total, quiet
        self.start = time.perf_counter()
        self.shown = -1

    def __call__(self, done):
        if self.quiet:
            return
        pct = int(100 * done / max(1, self.total))
        if pct == self.shown and done != self.total:
            return
        self.shown = pct
        bar = "#" * (pct // 4) + "-" * (25 - pct // 4)
        rate = done / max(1e-9, time.perf_counter() - self.start)
        sys.stderr.write(f"\r{self.label:<22} [{bar}] {done}/{self.total} {rate:7.1f}/s")
        if done == self.total:
            sys.stderr.write("\n")
        sys.stderr.flush()


def _distributed():
    try:
        import distributed
    except ImportError:
        raise JobsError("--workers and --scheduler run the jobs on dask.distributed, which is not installed "
                        "(pip install 'hsart[dask]', or pip install distributed); without them jobs run "
                        "serially") from None
    return distributed


SHARE_INLINE_BYTES = 1 << 20


def _nbytes(value):
    """Bytes of the numpy arrays in value, or in the tuple or list value."""
    items = value if isinstance(value, (tuple, list)) else (value,)
    return sum(getattr(v, "nbytes", 0) for v in items)


def _run_chunk(fn, chunk):
    """A Dask task: several jobs, one after the other."""
    return [fn(*args) for args in chunk]


def _worker_identity():
    import hsart
    return hsart.__version__, hsart.library_version(), hsart.ABI_VERSION


class Runner:
    """Runs jobs serially (the default), on a local cluster of `workers` processes, or on the cluster whose
    scheduler is at `scheduler` (an address such as tcp://10.0.0.5:8786). A context manager: the cluster
    starts on entry and stops on exit. chunks_per_worker: Dask tasks per worker that map() makes."""

    def __init__(self, workers=None, scheduler=None, quiet=False, chunks_per_worker=2):
        if workers is not None and scheduler is not None:
            raise ValueError("give workers (a local cluster) or scheduler (an existing one), not both")
        if workers is not None and (isinstance(workers, bool) or not isinstance(workers, int) or workers < 1):
            raise ValueError(f"workers must be an int >= 1, got {workers!r}")
        if scheduler is not None and (not isinstance(scheduler, str) or not scheduler):
            raise ValueError(f"scheduler must be an address such as tcp://host:8786, got {scheduler!r}")
        self.workers, self.scheduler, self.quiet = workers, scheduler, quiet
        self.chunks_per_worker = chunks_per_worker
        self.client = self.cluster = None

    @property
    def distributed(self):
        return self.workers is not None or self.scheduler is not None

    def __enter__(self):
        if not self.distributed:
            return self
        dd = _distributed()
        try:
            if self.workers is not None:
                import dask
                # No dashboard, and no statistical profiler: it samples the running job's stack every 10 ms.
                with dask.config.set({"distributed.worker.profile.enabled": False}):
                    self.cluster = dd.LocalCluster(n_workers=self.workers, threads_per_worker=1, processes=True,
                                                   dashboard_address=None)
                self.client = dd.Client(self.cluster)
            else:
                self.client = dd.Client(self.scheduler, timeout="10s")
        except (OSError, TimeoutError, ValueError) as exc:  # ValueError: an address distributed cannot parse
            self.close()
            where = f"a local cluster of {self.workers} workers" if self.workers else f"scheduler {self.scheduler}"
            raise JobsError(f"cannot start or reach {where}: {exc}") from None
        try:
            self._check_workers()
        except BaseException:
            self.close()
            raise
        return self

    def _check_workers(self):
        mine = _worker_identity()
        theirs = self.client.run(_worker_identity)
        if not theirs:
            raise JobsError(f"the cluster at {self.client.scheduler.address} has no workers")
        for address, identity in sorted(theirs.items()):
            if tuple(identity) != mine:
                raise JobsError(f"worker {address} runs hsart {identity[0]} (library {identity[1]}, ABI "
                                f"{identity[2]}), this process {mine[0]} (library {mine[1]}, ABI {mine[2]})")

    def close(self):
        if self.client is not None:
            self.client.close()
        if self.cluster is not None:
            self.cluster.close()
        self.client = self.cluster = None

    def __exit__(self, *exc):
        self.close()

    def share(self, value):
        """value as jobs should take it: itself when serial or small (arrays of less than SHARE_INLINE_BYTES
        travel inside each task, cheaper than a broadcast), else a handle to a copy on every worker."""
        if self.client is None or _nbytes(value) < SHARE_INLINE_BYTES:
            return value
        return self.client.scatter(value, broadcast=True)

    def map(self, fn, jobs, label="jobs"):
        """[fn(*job) for job in jobs], in that order; fn must be a module-level function."""
        jobs = list(jobs)
        progress = Progress(label[:22], len(jobs), self.quiet)
        if self.client is None:
            out = []
            for args in jobs:
                out.append(fn(*args))
                progress(len(out))
            return out
        dd = _distributed()
        workers = max(1, len(self.client.scheduler_info()["workers"]))
        count = max(1, min(len(jobs), self.chunks_per_worker * workers))
        chunks = [list(range(i, len(jobs), count)) for i in range(count)]  # interleaved: similar costs
        futures = {self.client.submit(_run_chunk, fn, [jobs[i] for i in chunk], pure=False): chunk
                   for chunk in chunks}
        out, done = [None] * len(jobs), 0
        for future in dd.as_completed(futures):
            for i, result in zip(futures[future], future.result()):
                out[i] = result
            done += len(futures[future])
            progress(done)
        return out
