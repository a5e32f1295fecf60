"""The manifest of a batch folder: Parquet files of finished runs, one row per run, never rewritten.

``FOLDER/manifest/`` holds ``part-NNNNNN.parquet`` files; each is written once, atomically (a
hidden temporary file renamed into place), with the rows that finished since the last one. The
folder reads as one table with ``pyarrow.parquet.read_table`` or ``pandas.read_parquet``.
A run has a row once it finished: done, or failed for a reason of its own scene (no path, a
missed hold, a broken scene file), which a rerun would only repeat. A run whose worker or disk
failed has none, so the next run of the spec does it again.
"""

from __future__ import annotations

import os
import re
import shutil
import tempfile
from typing import Any, Dict, Iterable, List, Optional

import brachiate

MANIFEST = "manifest"
LOCK = ".batch.lock"


def _schema() -> Any:
    import pyarrow as pa

    f64, i64, s = pa.float64(), pa.int64(), pa.string()
    return pa.schema([
        ("run_id", s), ("index", i64), ("label", s),
        # inputs
        ("scene_file", s), ("scene_sha256", s), ("sample", s), ("seed", i64), ("regenerate", i64),
        ("solver", s), ("preset", s), ("weight", f64), ("fps", f64), ("settle", f64), ("first_hand", s),
        ("algorithm", s), ("formats", pa.list_(s)),
        # outcome
        ("status", s), ("failure", s), ("diagnostic", s),
        ("files", pa.list_(s)), ("file_sha256", pa.list_(s)), ("file_bytes", pa.list_(i64)),
        # the course and its motion
        ("sampled_seed", i64), ("handholds", i64), ("path_handholds", i64), ("path_length_m", f64),
        ("swings", i64), ("swings_reached", i64), ("retries", i64), ("frames", i64), ("duration_s", f64),
        ("travel_s", f64), ("speed_m_s", f64), ("swing_durations_s", pa.list_(f64)),
        # Animation.quality().total
        ("quality_ok", pa.bool_()), ("max_hand_foot_speed_m_s", f64), ("max_head_hips_speed_m_s", f64),
        ("max_torso_turn_deg", f64), ("max_joint_step_m", f64), ("bone_length_error_m", f64),
        ("locked_hand_error_m", f64), ("limb_detachment_m", f64), ("velocity_jump_at_grasp_m_s", f64),
        ("grasp_speed_m_s", f64), ("loop_arounds", i64), ("hover_s", f64), ("broken", pa.list_(s)),
        # where and how long (these differ between runs of the same spec; the files do not)
        ("compute_s", f64), ("worker", s), ("finished_at", pa.timestamp("ms", tz="UTC")),
    ])


def columns() -> List[str]:
    """The manifest's column names, in order."""
    return list(_schema().names)


def folder_of(folder: str) -> str:
    return os.path.join(folder, MANIFEST)


def _parts(folder: str) -> List[str]:
    d = folder_of(folder)
    if not os.path.isdir(d):
        return []
    return sorted(os.path.join(d, n) for n in os.listdir(d) if re.fullmatch(r"part-\d{6}\.parquet", n))


def read(folder: str, columns: Optional[List[str]] = None) -> Any:
    """The manifest of a batch output folder as a ``pyarrow.Table``, ordered by the run's index.

    Empty (with every column) when nothing has finished yet."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    schema = _schema()
    parts = _parts(folder)
    try:
        tables = [pq.read_table(p, columns=columns, schema=schema) for p in parts]
    except (OSError, pa.ArrowException) as e:
        raise brachiate.IoError(f"{folder_of(folder)}: a manifest part cannot be read: {e}") from None
    if not tables:
        empty = schema.empty_table()
        return empty.select(columns) if columns else empty
    table = pa.concat_tables(tables)
    return table.sort_by("index") if "index" in table.column_names else table


def finished_ids(folder: str) -> Dict[str, str]:
    """run_id -> status of every run the manifest holds."""
    t = read(folder, ["run_id", "status"])
    return dict(zip(t.column("run_id").to_pylist(), t.column("status").to_pylist()))


def append(folder: str, rows: Iterable[Dict[str, Any]]) -> Optional[str]:
    """Writes the rows as the next part file (atomically); returns its path, None for no rows."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    rows = list(rows)
    if not rows:
        return None
    d = folder_of(folder)
    os.makedirs(d, exist_ok=True)
    parts = _parts(folder)
    n = int(os.path.basename(parts[-1])[5:11]) + 1 if parts else 0
    target = os.path.join(d, f"part-{n:06d}.parquet")
    schema = _schema()
    table = pa.Table.from_pylist([{k: r.get(k) for k in schema.names} for r in rows], schema=schema)
    fd, temp = tempfile.mkstemp(dir=d, prefix=".part-", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as fh:
            pq.write_table(table, fh, compression="zstd")
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(temp, target)
    except BaseException:
        if os.path.exists(temp):
            os.unlink(temp)
        raise
    return target


class Lock:
    """An exclusive lock on a batch folder, so two batches never write one manifest at once."""

    def __init__(self, folder: str) -> None:
        self.folder = folder
        self.fd: Optional[int] = None

    def __enter__(self) -> "Lock":
        import fcntl

        os.makedirs(self.folder, exist_ok=True)
        self.fd = os.open(os.path.join(self.folder, LOCK), os.O_RDWR | os.O_CREAT, 0o644)
        try:
            fcntl.flock(self.fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            os.close(self.fd)
            self.fd = None
            raise brachiate.IoError(f"{self.folder}: another brachiate batch is writing here (it holds {LOCK}); "
                                    f"wait for it, or give this spec another output") from None
        return self

    def __exit__(self, *exc: Any) -> None:
        if self.fd is not None:
            import fcntl

            fcntl.flock(self.fd, fcntl.LOCK_UN)
            os.close(self.fd)
            self.fd = None


# What a writer killed mid-file leaves: the exporters' hidden temporaries (.NAME.tmp-XXXXXX),
# USD's work folders and the manifest's own.
_STALE = re.compile(r"^\.(.+\.tmp-[A-Za-z0-9]{6}|brachiate-usd-.+)$")


def remove_stale_temporaries(folder: str, names: Iterable[str]) -> int:
    """Deletes the temporaries of interrupted writes of ``names`` (and USD work folders); the count."""
    wanted = set(names)
    removed = 0
    if not os.path.isdir(folder):
        return 0
    for n in os.listdir(folder):
        m = _STALE.match(n)
        if not m:
            continue
        full = os.path.join(folder, n)
        if n.startswith(".brachiate-usd-") and os.path.isdir(full):
            shutil.rmtree(full, ignore_errors=True)
            removed += 1
        elif n[1:].rsplit(".tmp-", 1)[0] in wanted and os.path.isfile(full):
            os.unlink(full)
            removed += 1
    d = folder_of(folder)
    if os.path.isdir(d):
        for n in os.listdir(d):
            if n.startswith(".part-") and n.endswith(".tmp"):
                os.unlink(os.path.join(d, n))
                removed += 1
    return removed
