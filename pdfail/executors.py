"""Where a study's runs execute (a local process pool, or dask.distributed) and the study loop itself.

Each task runs one case with :func:`pdfail.run.run_case`, extracts its crack path with
:func:`pdfail.postprocess.analyse_run` and returns a summary row; the parent rewrites summary.csv
atomically after every finished run, so an interrupted study keeps its finished work.
"""
from __future__ import annotations

import math
import os
import signal
import sys
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from multiprocessing import get_context
from pathlib import Path
from typing import Any, Callable

from .errors import ConfigError, PdfailError
from .io import read_json, write_json
from .study import METRIC_KEYS, RunSpec, Study

COMPLETE = ("ok", "unstable")
SCHEDULER_TIMEOUT_S = 5.0


def available_cores() -> int:
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # pragma: no cover - not Linux
        return max(1, os.cpu_count() or 1)


def split(cores: int, workers: int | None, tasks: int) -> tuple[int, int]:
    """(workers, numba threads per worker) so that workers x threads <= cores."""
    n = max(1, min(workers or cores, max(tasks, 1)))
    return n, max(1, cores // n)


# ---------------------------------------------------------------- the task
def _set_threads(threads: int | str | None) -> int | None:
    import numba

    if threads == "auto":  # on a dask worker: share the host's cores between its task threads
        try:
            from distributed import get_worker

            threads = max(1, available_cores() // max(1, get_worker().state.nthreads))
        except (ImportError, ValueError, AttributeError):
            threads = None
    if threads:
        numba.set_num_threads(max(1, min(int(threads), numba.config.NUMBA_NUM_THREADS)))
    return threads


def _one_line(exc: BaseException) -> str:
    text = str(exc) if isinstance(exc, PdfailError) else f"{type(exc).__name__}: {exc}"
    return " ".join(text.split())


def execute_run(spec: RunSpec, run_dir: str, mode: str = "run", threads: int | str | None = None) -> dict[str, Any]:
    """Run (``mode="run"``) or only re-analyse (``"analyse"``) one run; never raises for a bad run."""
    from .config import parse_case

    row = spec.base_row()
    try:
        _set_threads(threads)
        cfg = parse_case(spec.case_data, file=spec.case_file)
        rdir = Path(run_dir)
        if mode == "run":
            from .run import run_case

            extra = {"study": spec.study, "run_id": spec.run_id, "criterion_label": spec.label, "sweep": spec.sweep}
            man = run_case(cfg, rdir, file=spec.case_file, progress=False, extra_manifest=extra).manifest
        else:
            man = read_json(rdir / "manifest.json")
        row.update(nodes=man["nodes"], bonds=man["bonds"], steps=man["steps"], wall_s=man["wall_s"],
                   dx_mm=man["dx"] * 1e3, status=man["status"], error=" ".join(str(man.get("error", "")).split()))
        if row["status"] not in COMPLETE:
            return row
        try:
            from .postprocess import analyse_run

            _, metrics = analyse_run(rdir, cfg, spec.reference, threshold=spec.threshold)
            for k in METRIC_KEYS:
                if k in metrics and metrics[k] is not None:
                    row[k] = float(metrics[k])
        except Exception as exc:  # noqa: BLE001 - a failing analysis fails this run only
            if row["status"] == "ok":
                row["status"] = "failed"
            row["error"] = "; ".join(filter(None, [row["error"], f"path analysis: {_one_line(exc)}"]))
        write_json(rdir / "row.json", {"analysis_hash": spec.analysis_hash, "row": row})
    except KeyboardInterrupt:
        row.update(status="interrupted", error="interrupted by the user")
    except Exception as exc:  # noqa: BLE001 - never stop the other runs
        row.update(status="failed", error=_one_line(exc))
    return row


def plan_run(spec: RunSpec, run_dir: Path, resume: bool) -> tuple[str, dict[str, Any] | None]:
    """``skip`` (with the stored row), ``analyse`` (simulation up to date) or ``run``."""
    if not resume:
        return "run", None
    try:
        man = read_json(run_dir / "manifest.json")
    except (OSError, ValueError):
        return "run", None
    if man.get("config_hash") != spec.config_hash or man.get("status") not in COMPLETE:
        return "run", None
    if not (run_dir / "result.npz").is_file():
        return "run", None
    try:
        stored = read_json(run_dir / "row.json")
    except (OSError, ValueError):
        return "analyse", None
    row = stored.get("row", {})
    if stored.get("analysis_hash") != spec.analysis_hash or row.get("status") not in COMPLETE:
        return "analyse", None
    return "skip", {**spec.base_row(), **{k: row[k] for k in row if k in spec.base_row()}}


# ---------------------------------------------------------------- executors
def _ignore_sigint() -> None:
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the parent handles Ctrl-C


class LocalExecutor:
    """A spawn-context process pool; each worker gets cores // workers numba threads."""

    name = "local"

    def __init__(self, workers: int | None = None):
        self.requested = workers
        self.pool: ProcessPoolExecutor | None = None
        self.workers = self.threads = 0

    def start(self, tasks: int) -> None:
        self.workers, self.threads = split(available_cores(), self.requested, tasks)
        self.pool = ProcessPoolExecutor(self.workers, mp_context=get_context("spawn"), initializer=_ignore_sigint)

    def submit(self, spec: RunSpec, run_dir: str, mode: str):
        # spawned children import numba (via pdfail) before any initializer runs: give them the thread count
        # in the environment they inherit when submit() spawns them, and set it again inside the task
        old = os.environ.get("NUMBA_NUM_THREADS")
        os.environ["NUMBA_NUM_THREADS"] = str(self.threads)
        try:
            return self.pool.submit(execute_run, spec, run_dir, mode, self.threads)
        finally:
            if old is None:
                os.environ.pop("NUMBA_NUM_THREADS", None)
            else:
                os.environ["NUMBA_NUM_THREADS"] = old

    def as_completed(self, futures):
        return as_completed(futures)

    def close(self, cancel: bool = False) -> None:
        if self.pool is None:
            return
        if cancel:
            procs = list((self.pool._processes or {}).values())
            self.pool.shutdown(wait=False, cancel_futures=True)
            for p in procs:
                if p.is_alive():
                    p.terminate()
        else:
            self.pool.shutdown(wait=True)
        self.pool = None


class DaskExecutor:
    """dask.distributed: a client to ``scheduler`` when given, else a LocalCluster on this machine.

    The output folder must be visible to every worker (a shared file system on a cluster).
    """

    name = "dask"

    def __init__(self, workers: int | None = None, scheduler: str | None = None, processes: bool = True):
        self.requested, self.scheduler, self.processes = workers, scheduler, processes
        self.client = self.cluster = None
        self.workers = self.threads = 0

    def start(self, tasks: int) -> None:
        from dask.distributed import Client, LocalCluster

        if self.scheduler:
            try:
                self.client = Client(self.scheduler, timeout=f"{SCHEDULER_TIMEOUT_S}s")
            except (OSError, TimeoutError, ValueError) as exc:
                raise PdfailError(f"cannot reach the Dask scheduler at {self.scheduler} "
                                  f"within {SCHEDULER_TIMEOUT_S:g} s ({type(exc).__name__})") from None
            self.workers = len(self.client.scheduler_info().get("workers", {}))
            self.threads = "auto"
            return
        self.workers, threads = split(available_cores(), self.requested, tasks)
        kw: dict[str, Any] = {"env": {"NUMBA_NUM_THREADS": str(threads)}} if self.processes else {}
        self.cluster = LocalCluster(n_workers=self.workers, threads_per_worker=1, processes=self.processes,
                                    dashboard_address=None, silence_logs=40, **kw)
        self.client = Client(self.cluster)
        self.threads = threads

    def submit(self, spec: RunSpec, run_dir: str, mode: str):
        fut = self.client.submit(execute_run, spec, run_dir, mode, self.threads, pure=False,
                                 key=f"{spec.run_id}-{mode}-{time.time_ns()}")
        return fut

    def as_completed(self, futures):
        from dask.distributed import as_completed as dask_as_completed

        return dask_as_completed(futures)

    def close(self, cancel: bool = False) -> None:
        if self.client is not None:
            self.client.close()
        if self.cluster is not None:
            self.cluster.close()
        self.client = self.cluster = None


def make_executor(kind: str, *, workers: int | None = None, scheduler: str | None = None,
                  processes: bool = True):
    if kind == "local":
        if scheduler:
            raise PdfailError("--scheduler needs --executor dask")
        return LocalExecutor(workers)
    if kind == "dask":
        return DaskExecutor(workers, scheduler, processes)
    raise PdfailError(f"unknown executor {kind!r}; known: local, dask")


# ---------------------------------------------------------------- the study loop
def check_writable(out: str | Path) -> Path:
    """Create ``out`` and prove it can be written; a one-line ConfigError otherwise."""
    out = Path(out)
    try:
        out.mkdir(parents=True, exist_ok=True)
        probe = out / ".pdfail-write-probe"
        probe.write_bytes(b"")
        probe.unlink()
    except OSError as exc:
        raise ConfigError(f"output folder cannot be written ({exc.strerror or exc})", file=str(out)) from None
    return out


def _fmt_s(s: float) -> str:
    if not math.isfinite(s):
        return "?"
    s = int(round(s))
    return f"{s // 3600}:{s // 60 % 60:02d}:{s % 60:02d}" if s >= 3600 else f"{s // 60}:{s % 60:02d}"


def stderr_progress(msg: str) -> None:
    print(msg, file=sys.stderr, flush=True)


def run_study(study: Study, out: str | Path, *, executor: str = "local", workers: int | None = None,
              scheduler: str | None = None, resume: bool = False, processes: bool = True,
              progress: Callable[[str], None] | None = stderr_progress) -> dict[str, dict[str, Any]]:
    """Run (or resume) every run of ``study`` into ``out``; returns {run_id: summary row}.

    Raises KeyboardInterrupt after writing an incomplete summary if the user stops it.
    """
    from . import report

    say = progress or (lambda msg: None)
    out = check_writable(out)
    runs = {s.run_id: s for s in study.runs}
    rows: dict[str, dict[str, Any]] = {}
    todo: list[tuple[RunSpec, str]] = []
    for rid, spec in runs.items():
        mode, row = plan_run(spec, out / "runs" / rid, resume)
        rows[rid] = row if mode == "skip" else spec.base_row()
        if mode != "skip":
            todo.append((spec, mode))
    if resume:
        say(f"resume: {len(runs) - len(todo)} of {len(runs)} runs up to date, {len(todo)} to run")
    ex = make_executor(executor, workers=workers, scheduler=scheduler, processes=processes) if todo else None
    if ex is not None:
        ex.start(len(todo))
        say(f"{study.cfg.name}: {len(todo)} runs on {ex.name} executor "
            f"({ex.workers} workers x {ex.threads} numba threads)")
    report.write_progress(study, out, rows)
    try:
        if ex is not None:
            futs = {ex.submit(spec, str(out / "runs" / spec.run_id), mode): spec for spec, mode in todo}
            t0, done = time.monotonic(), 0
            for fut in ex.as_completed(list(futs)):
                spec = futs[fut]
                try:
                    row = fut.result()
                except Exception as exc:  # noqa: BLE001 - a lost worker fails one run, not the study
                    row = {**spec.base_row(), "status": "failed", "error": _one_line(exc)}
                rows[spec.run_id] = row
                done += 1
                el = time.monotonic() - t0
                report.write_progress(study, out, rows)
                say(f"[{done}/{len(todo)}] {spec.run_id}: {row['status']}"
                    f"{' - ' + row['error'] if row['error'] else ''} | elapsed {_fmt_s(el)}, "
                    f"ETA {_fmt_s(el / done * (len(todo) - done))}")
    except KeyboardInterrupt:
        if ex is not None:
            ex.close(cancel=True)
            ex = None
        report.write_progress(study, out, rows)
        raise
    finally:
        if ex is not None:
            ex.close()
    report.write_outputs(study, out, rows)
    return rows
