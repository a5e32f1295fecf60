"""Batch runs of many courses on this machine or a Dask cluster, resumable through a manifest.

    import brachiate.batch
    result = brachiate.batch.run("shots.toml")            # a local cluster on this machine's cores
    print(result.summary())
    table = brachiate.batch.read_manifest(result.folder)  # a pyarrow.Table, one row per run

A spec (TOML or JSON; see ``brachiate.batch_spec``) lists scenes (files, globs, or sampler
parameter grids with seed ranges), solvers, presets, weights, frame rates, output formats and a
folder. Each run is a pure task: its files depend on its inputs only, so a serial run, a local
cluster and a remote cluster write the same bytes. Outputs are written atomically (a temporary
file renamed into place), and the manifest records every finished run, so a rerun of the same spec
only does what is missing and a worker killed mid-run costs only its tasks, which run again.
Needs ``pip install brachiate[batch]`` (dask[distributed] and pyarrow).
"""

from __future__ import annotations

import dataclasses
import datetime
import hashlib
import logging
import math
import os
import sys
import time
from typing import Any, Dict, List, Optional, Sequence, TextIO, Union

import brachiate

from . import batch_manifest as manifest
from .batch_spec import Run, Spec, SpecError, load
from .progress import enabled as _progress_enabled
from .usd import MissingDependency

FLUSH_ROWS = 200
FLUSH_SECONDS = 2.0
CHUNK_RUNS = 16  # runs per Dask task at most: a course takes 5-50 ms, a task costs the scheduler a few


def require_batch(serial: bool = False) -> None:
    """Raises MissingDependency with the pip command when pyarrow (or, unless ``serial``,
    dask.distributed) is missing."""
    import importlib.util

    needed = (("pyarrow", "pyarrow"),) if serial else (("distributed", "dask[distributed]"), ("pyarrow", "pyarrow"))
    missing = [package for module, package in needed if importlib.util.find_spec(module) is None]
    if missing:
        raise MissingDependency(f"batch runs need {' and '.join(missing)}: pip install 'brachiate[batch]'")


# ---------------------------------------------------------------------------------------------
# One run: a pure function of its inputs (executed on a worker)


def _solver(solver: str, preset: Optional[str]) -> brachiate.SwingSolver:
    if solver == "keyframe":
        return brachiate.KeyframeSolver()
    if solver == "physics":
        return brachiate.PhysicsSolver(preset or "normal")
    return brachiate.BlendSolver(physics=brachiate.PhysicsSolver(preset or "normal"))


def _scene(run: Run, row: Dict[str, Any]) -> Optional[brachiate.Scene]:
    """The run's scene (read, or sampled: the next seeds too when ``regenerate`` > 1) and its path ids
    in ``row['_path']``; None with the failure in the row when no path joins start and goal."""
    inputs = run.inputs
    algorithm = inputs["algorithm"]
    if run.scene_text is not None:
        scene = brachiate.Scene.from_json(run.scene_text, source=inputs["scene_file"])
        row["handholds"] = len(scene)
        if scene.path is not None:
            row["_path"] = [int(i) for i in scene.path]
            return scene
        result = brachiate.plan_result(scene, algorithm=algorithm)
    else:
        p = inputs["sample"]
        for attempt in range(inputs["regenerate"]):
            seed = inputs["seed"] + attempt
            scene = brachiate.sample_scene(box_min=tuple(p["box_min"]), box_max=tuple(p["box_max"]),
                                           cell_size=p["cell_size"], empty_probability=p["empty_probability"],
                                           jitter=p["jitter"], seed=seed, handhold_radius=p["handhold_radius"])
            result = brachiate.plan_result(scene, algorithm=algorithm)
            if result.ok:
                break
        row["sampled_seed"] = seed
        row["handholds"] = len(scene)
    if result.path is None:
        row.update(status="failed", failure="no_path", diagnostic=result.no_path.message)
        return None
    row["_path"] = [int(i) for i in result.path.handholds]
    return scene


def _sha256(path: str) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def _measure(scene: brachiate.Scene, path: List[int], anim: brachiate.Animation, row: Dict[str, Any]) -> None:
    where = {h.id: h.position for h in scene.handholds}
    length = sum(math.dist(where[a], where[b]) for a, b in zip(path, path[1:]))
    durations = [float(s.duration) for s in anim.swings]
    travel = sum(durations)
    t = anim.quality().total
    row.update(
        path_handholds=len(path), path_length_m=length, swings=len(anim.swings),
        swings_reached=sum(bool(s.diagnostics.reached) for s in anim.swings),
        retries=sum(int(s.diagnostics.retries) for s in anim.swings), frames=anim.frame_count,
        duration_s=float(anim.end_time), travel_s=travel, speed_m_s=length / travel if travel > 0 else None,
        swing_durations_s=durations,
        quality_ok=bool(t.ok), max_hand_foot_speed_m_s=t.max_hand_foot_speed, max_head_hips_speed_m_s=t.max_head_hips_speed,
        max_torso_turn_deg=t.max_torso_turn, max_joint_step_m=t.max_joint_step, bone_length_error_m=t.bone_length_error,
        locked_hand_error_m=t.locked_hand_error, limb_detachment_m=t.limb_detachment,
        velocity_jump_at_grasp_m_s=t.boundary_velocity_jump, grasp_speed_m_s=t.grasp_speed,
        loop_arounds=int(t.loop_arounds), hover_s=t.hover_time, broken=list(t.broken),
    )


def _worker_name() -> str:
    try:
        from distributed import get_worker

        return str(get_worker().address)
    except (ImportError, ValueError):
        return "local"


def run_one(run: Run) -> Dict[str, Any]:
    """Plans, animates and exports one run; returns its manifest row.

    A failure of the run's own scene (no path, a missed hold, a broken scene file, a sampler value
    the core refuses) is a row with ``status = "failed"`` and the diagnostic; the files of an
    animation that missed a hold are still written. Anything else (a disk that is full, a bug)
    raises, and the run gets no row, so the next run of the spec tries it again."""
    t0 = time.perf_counter()
    inputs = run.inputs
    row: Dict[str, Any] = {"run_id": run.id, "index": run.index, "label": run.stem, "status": "done",
                           "files": [], "file_sha256": [], "file_bytes": [], "worker": _worker_name()}
    for k in ("scene_file", "scene_sha256", "seed", "regenerate", "solver", "preset", "weight", "fps", "settle",
              "first_hand", "algorithm", "formats"):
        row[k] = inputs.get(k)
    if "sample" in inputs:
        import json

        row["sample"] = json.dumps(inputs["sample"], sort_keys=True)
    try:
        scene = _scene(run, row)
        if scene is not None:
            path = row.pop("_path")
            anim = brachiate.animate(scene, path, _solver(inputs["solver"], inputs["preset"]), fps=inputs["fps"],
                                     first_leading=inputs["first_hand"], default_weight=inputs["weight"] or 0.0,
                                     settle=inputs["settle"])
            _measure(scene, path, anim, row)
            os.makedirs(run.folder, exist_ok=True)
            for name in run.outputs():
                target = os.path.join(run.folder, name)
                brachiate.export(anim, target, scene)  # each exporter writes a temporary and renames it
                row["files"].append(name)
                row["file_sha256"].append(_sha256(target))
                row["file_bytes"].append(os.path.getsize(target))
            if not anim.complete:
                row.update(status="failed", failure="missed", diagnostic=anim.swings[-1].diagnostics.message)
    except brachiate.SceneError as e:
        row.update(status="failed", failure="scene", diagnostic=str(e))
    except brachiate.InvalidArgument as e:
        row.update(status="failed", failure="invalid", diagnostic=str(e))
    row.pop("_path", None)
    row["compute_s"] = time.perf_counter() - t0
    row["finished_at"] = datetime.datetime.now(datetime.timezone.utc)
    return row


def run_chunk(runs: Sequence[Run]) -> List[Dict[str, Any]]:
    """``run_one`` over a few runs (one Dask task, so the scheduler's cost per task is shared):
    a row for each, or ``{"run_id", "error"}`` for a run that raised (the others still count)."""
    out: List[Dict[str, Any]] = []
    for r in runs:
        try:
            out.append(run_one(r))
        except Exception as e:  # noqa: BLE001  (a disk that is full, a bug: reported, retried next time)
            out.append({"run_id": r.id, "error": f"{type(e).__name__}: {str(e) or type(e).__name__}"})
    return out


# ---------------------------------------------------------------------------------------------
# The run of a whole spec


@dataclasses.dataclass
class Failure:
    """A run that failed (``kind`` no_path, missed, scene, invalid) or did not finish (``kind`` error)."""

    label: str
    run_id: str
    kind: str
    diagnostic: str
    index: int = 0  # the run's place in the spec


@dataclasses.dataclass
class BatchResult:
    """What ``run`` did: counts, the failures with their diagnostics, where the manifest is.

    ``runs`` in the spec; ``skipped`` finished by an earlier run (``skipped_failed`` of them had
    failed); ``done`` finished now with every swing reached; ``failed`` finished now but failed for
    a reason of the scene's own (no path, a missed hold, a broken scene file: in the manifest too);
    ``errors`` not finished (a worker lost too often, a full disk: the next run retries them);
    ``ok`` when nothing failed now or before; ``summary()`` the lines the CLI prints."""

    folder: str
    runs: int            # runs in the spec
    skipped: int         # finished by an earlier run of the spec (left as they are)
    done: int            # finished now, every swing reached
    failed: List[Failure]  # finished now, failed for a reason of the scene's own (the manifest has them)
    errors: List[Failure]  # not finished (a worker lost too often, a full disk): the next run retries them
    skipped_failed: int  # of ``skipped``, how many had failed
    elapsed_s: float
    workers: int
    duplicates: int = 0

    @property
    def ok(self) -> bool:
        """True when every run of the spec is finished and none failed, now or before."""
        return not self.failed and not self.errors and not self.skipped_failed

    @property
    def manifest(self) -> str:
        return manifest.folder_of(self.folder)

    def summary(self, max_listed: int = 20) -> str:
        """A few lines: the counts, the rate, then the failures with their diagnostics."""
        ran = self.done + len(self.failed)
        rate = ran / self.elapsed_s if self.elapsed_s > 0 else 0.0
        lines = [f"batch      {self.runs} runs: {self.done} done, {len(self.failed)} failed, "
                 f"{len(self.errors)} not finished, {self.skipped} finished before"
                 + (f" ({self.skipped_failed} of them failed)" if self.skipped_failed else "")]
        if ran:
            lines.append(f"time       {self.elapsed_s:.1f} s, {rate:.1f} runs/s on {self.workers} "
                         f"worker{'s' if self.workers != 1 else ''}")
        lines.append(f"manifest   {self.manifest}")
        for title, items in (("failed", self.failed), ("not done", self.errors)):
            for f in items[:max_listed]:
                lines.append(f"{title:10s} {f.label}: {' '.join(f.diagnostic.split())}")
            if len(items) > max_listed:
                lines.append(f"{title:10s} ... and {len(items) - max_listed} more"
                             + (" (the manifest lists them)" if title == "failed" else ""))
        return "\n".join(lines)


class _Progress:
    """``batch [#####.....] 412/1000 runs, 3 failed, 12.3/s, 48 s left`` on a terminal; nothing in a log."""

    def __init__(self, total: int, stream: Optional[TextIO], on: Optional[bool]) -> None:
        self.total = total
        self.stream = stream or sys.stderr
        self.on = _progress_enabled(self.stream) if on is None else on
        self.t0 = time.perf_counter()
        self.last = 0.0
        self.drawn = False

    def start(self) -> None:
        """Starts the clock of the rate and the time left (once the workers are there)."""
        self.t0 = time.perf_counter()

    def __call__(self, done: int, failed: int, force: bool = False) -> None:
        now = time.perf_counter()
        if not self.on or (now - self.last < 0.1 and not force):
            return
        self.last = now
        finished = done + failed
        rate = finished / (now - self.t0) if now > self.t0 else 0.0
        left = f"{(self.total - finished) / rate:.0f} s left" if rate > 0 and finished < self.total else ""
        width = 30
        filled = int(width * finished / self.total) if self.total else width
        self.stream.write(f"\rbatch [{'#' * filled}{'.' * (width - filled)}] {finished}/{self.total} runs, "
                          f"{failed} failed, {rate:.1f}/s{', ' + left if left else ''}\033[K")
        self.stream.flush()
        self.drawn = True

    def close(self) -> None:
        if self.drawn:
            self.stream.write("\n")
            self.stream.flush()


class _Recorder:
    """Collects finished rows and writes them to the manifest every few seconds or rows."""

    def __init__(self, folder: str, progress: _Progress) -> None:
        self.folder = folder
        self.progress = progress
        self.rows: List[Dict[str, Any]] = []
        self.flushed = time.perf_counter()
        self.done = 0
        self.failed: List[Failure] = []
        self.errors: List[Failure] = []

    def row(self, row: Dict[str, Any]) -> None:
        self.rows.append(row)
        if row["status"] == "done":
            self.done += 1
        else:
            self.failed.append(Failure(row["label"], row["run_id"], row["failure"], row["diagnostic"], row["index"]))
        if len(self.rows) >= FLUSH_ROWS or time.perf_counter() - self.flushed > FLUSH_SECONDS:
            self.flush()
        self.progress(self.done, len(self.failed))

    def error(self, run: Run, message: str) -> None:
        self.errors.append(Failure(run.stem, run.id, "error", message, run.index))

    def results(self, runs: Sequence[Run], results: Sequence[Dict[str, Any]]) -> None:
        for r, result in zip(runs, results):
            if "error" in result:
                self.error(r, result["error"])
            else:
                self.row(result)

    def flush(self) -> None:
        manifest.append(self.folder, self.rows)
        self.rows = []
        self.flushed = time.perf_counter()


def _serial(todo: Sequence[Run], rec: _Recorder) -> int:
    for r in todo:
        rec.results([r], run_chunk([r]))
    return 1


def _chunks(todo: Sequence[Run], workers: int) -> List[List[Run]]:
    """Consecutive runs in groups of up to CHUNK_RUNS, small enough that every worker gets
    several groups (so the last ones finish together and a lost worker costs little)."""
    size = max(1, min(CHUNK_RUNS, math.ceil(len(todo) / (8 * max(1, workers)))))
    return [list(todo[i:i + size]) for i in range(0, len(todo), size)]


def _cores() -> int:
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:
        return os.cpu_count() or 1


def local_client(workers: Optional[int] = None) -> Any:
    """A ``dask.distributed.Client`` of a new local cluster: ``workers`` processes (default: the
    cores) of one thread each, no dashboard, quiet logs; what ``run`` starts when given no client.
    Closing the client stops the cluster. For several runs on one cluster: ``run(spec, client)``."""
    import dask
    from distributed import Client

    require_batch()
    if workers is not None and (isinstance(workers, bool) or not isinstance(workers, int) or workers < 1):
        raise brachiate.InvalidArgument(f"batch: workers must be a whole number of processes, 1 or more, not {workers!r}")
    # Dask's workers set MALLOC_TRIM_THRESHOLD_ to hand freed memory back at once, which turns
    # every exporter buffer into an mmap and page faults: 10-20% slower here, and no data is held.
    # The scheduler serves HTTP (health, metrics) even without a dashboard, on 8787 unless told: on
    # a port of its own, so a dashboard or another batch there is no warning on stderr.
    with dask.config.set({"distributed.nanny.pre-spawn-environ.MALLOC_TRIM_THRESHOLD_": None}):
        return Client(n_workers=workers or _cores(), threads_per_worker=1, processes=True, host="127.0.0.1",
                      dashboard_address=None, scheduler_kwargs={"dashboard": False, "dashboard_address": "127.0.0.1:0"},
                      silence_logs=logging.ERROR)


def _distributed(todo: Sequence[Run], rec: _Recorder, client: Any, workers: Optional[int]) -> int:
    from distributed import Client, as_completed

    own = None
    if client is None:
        own = client = local_client(workers)
    elif isinstance(client, str):
        own = client = Client(client, timeout="30s")
    try:
        n_workers = len(client.scheduler_info().get("workers", {})) or (workers or 1)
        rec.progress.start()
        chunks = {}
        for chunk in _chunks(todo, n_workers):
            digest = hashlib.sha256("".join(r.id for r in chunk).encode()).hexdigest()
            chunks[f"brachiate-runs-{digest[:32]}"] = chunk
        futures = [client.submit(run_chunk, chunk, key=key) for key, chunk in chunks.items()]
        for future in as_completed(futures):
            chunk = chunks[future.key]
            if future.status == "error":  # a worker lost too often with the task (KilledWorker), ...
                exc = future.exception()
                for r in chunk:
                    rec.error(r, f"{type(exc).__name__}: {str(exc) or type(exc).__name__}")
            else:
                rec.results(chunk, future.result())
            future.release()
        return n_workers
    finally:
        if own is not None:
            own.close()


def run(spec: Union[str, os.PathLike, Dict[str, Any], Spec], client: Any = None, *, workers: Optional[int] = None,
        serial: bool = False, progress: Optional[bool] = None, stream: Optional[TextIO] = None) -> BatchResult:
    """Runs every run of ``spec`` that the manifest does not hold yet; returns a BatchResult.

    ``spec`` is a .toml or .json file, a dict of the same fields (its relative paths start from
    the current folder, a file's from the file's folder), or a spec from ``load``; it is checked
    in full before any work (SpecError names the field). ``client`` is a ``dask.distributed.Client``, a scheduler address (``"tcp://host:8786"``)
    or None for a local cluster of ``workers`` processes (default: the spec's ``workers``, else this
    machine's cores); ``serial=True`` runs in this process without Dask. On a cluster the workers
    write into the spec's output folder, which they must see at the same path. ``progress`` draws a
    bar on ``stream`` (default stderr) when None and it is a terminal, always when True."""
    loaded = spec if isinstance(spec, Spec) else load(spec)
    if workers is not None and (isinstance(workers, bool) or not isinstance(workers, int) or workers < 1):
        raise brachiate.InvalidArgument(f"batch: workers must be a whole number of processes, 1 or more, not {workers!r}")
    require_batch(serial)
    folder = loaded.folder
    t0 = time.perf_counter()
    with manifest.Lock(folder):
        names = [n for r in loaded.runs for n in r.outputs()]
        manifest.remove_stale_temporaries(folder, names)
        finished = manifest.finished_ids(folder)
        todo = [r for r in loaded.runs if r.id not in finished]
        skipped = len(loaded.runs) - len(todo)
        skipped_failed = sum(1 for r in loaded.runs if finished.get(r.id) == "failed")
        bar = _Progress(len(todo), stream, progress)
        rec = _Recorder(folder, bar)
        n_workers = 0
        try:
            if todo:
                if serial:
                    n_workers = _serial(todo, rec)
                else:
                    n_workers = _distributed(todo, rec, client, workers or loaded.workers)
        finally:
            rec.flush()
            bar(rec.done, len(rec.failed), force=True)
            bar.close()
            manifest.remove_stale_temporaries(folder, names)
    return BatchResult(folder=folder, runs=len(loaded.runs), skipped=skipped, done=rec.done,
                       failed=sorted(rec.failed, key=lambda f: f.index), errors=sorted(rec.errors, key=lambda f: f.index),
                       skipped_failed=skipped_failed, elapsed_s=time.perf_counter() - t0, workers=n_workers,
                       duplicates=loaded.duplicates)


def read_manifest(folder: Union[str, os.PathLike], columns: Optional[List[str]] = None) -> Any:
    """The manifest of a batch output folder as a ``pyarrow.Table`` (one row per finished run,
    ordered as the spec lists the runs); ``columns`` picks some. ``.to_pylist()`` gives dicts."""
    return manifest.read(os.fspath(folder), columns)


__all__ = ["BatchResult", "Failure", "Run", "Spec", "SpecError", "load", "local_client", "read_manifest", "require_batch", "run",
           "run_chunk", "run_one"]
