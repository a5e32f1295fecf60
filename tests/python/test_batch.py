"""Batch runs (issue 17): a spec refused with its bad field named before any work; a local Dask
cluster of 2 workers writes the bytes a serial run writes; a real `dask scheduler` with two
`dask worker` processes on 127.0.0.1 loses one to SIGKILL mid-run and the run still completes,
every output once and whole; a rerun does nothing; failures are listed with their diagnostic."""

from __future__ import annotations

import json
import os
import pathlib
import pty
import select
import signal
import struct
import subprocess
import sys
import time

import pytest

import brachiate
import brachiate.batch as batch

pytest.importorskip("distributed")
pytest.importorskip("pyarrow")

DEADLINE_S = 90  # any one batch here finishes in a few seconds; a hang fails instead of blocking ctest


def tiny_spec(folder, count=6, **extra):
    """Small sampled courses (about 5 swings each) at 20 fps: quick on two shared cores."""
    spec = {
        "output": str(folder),
        "solvers": ["keyframe", "physics"],
        "fps": 20,
        "settle": 0.5,
        "formats": ["glb", "csv"],
        "scenes": [{"name": "tiny", "sample": {"box_min": [0, 0, 3], "box_max": [4.5, 1.8, 4], "cell_size": 0.9},
                    "seeds": {"first": 1, "count": count}, "regenerate": 20}],
    }
    spec.update(extra)
    return spec


def outputs(folder):
    """name -> bytes of every output file (the manifest and the lock aside)."""
    return {p.name: p.read_bytes() for p in pathlib.Path(folder).iterdir()
            if p.is_file() and not p.name.startswith(".")}


def hidden(folder):
    return sorted(p.name for p in pathlib.Path(folder).iterdir() if p.name.startswith(".") and p.name != ".batch.lock")


def check_valid(folder, names):
    for name in names:
        data = (pathlib.Path(folder) / name).read_bytes()
        if name.endswith(".glb"):
            magic, version, length = struct.unpack_from("<4sII", data)
            assert (magic, version, length) == (b"glTF", 2, len(data)), name
            n, kind = struct.unpack_from("<II", data, 12)
            assert kind == 0x4E4F534A and json.loads(data[20:20 + n])["animations"], name
        elif name.endswith(".csv"):
            lines = data.decode().splitlines()
            assert lines[0].startswith("frame,time,Hips.x") and len(lines) > 20, name
            assert len({len(line.split(",")) for line in lines}) == 1, name


def check_manifest(folder, spec):
    """One row per run of the spec, each listing its files with the hashes and sizes on disk."""
    import hashlib

    rows = batch.read_manifest(folder).to_pylist()
    assert sorted(r["run_id"] for r in rows) == sorted(r.id for r in spec.runs)
    for row in rows:
        assert row["status"] == "done", row["diagnostic"]
        assert row["swings"] >= 2 and row["swings"] == row["swings_reached"]
        assert row["path_length_m"] > 1.0 and 0.2 < row["speed_m_s"] < 10.0
        assert len(row["swing_durations_s"]) == row["swings"] and row["quality_ok"] in (True, False)
        for name, digest, size in zip(row["files"], row["file_sha256"], row["file_bytes"]):
            data = (pathlib.Path(folder) / name).read_bytes()
            assert (hashlib.sha256(data).hexdigest(), len(data)) == (digest, size), name
    return rows


def cli(*args, env=None, timeout=DEADLINE_S):
    return subprocess.run([sys.executable, "-m", "brachiate", "batch", *map(str, args)], capture_output=True,
                          text=True, timeout=timeout, env={**os.environ, **(env or {})})


# --- the spec ----------------------------------------------------------------------------------

BAD_SPECS = [
    ({"solvers": ["keyframe", "phisics"]}, "solvers[1] must be one of 'keyframe', 'physics', 'blend', not 'phisics'"),
    ({"fps": [30, 0]}, "fps[1] must be at least 1 and at most 1000, not 0"),
    ({"weights": [1.5]}, "weights[0] must be at least 0 and at most 1, not 1.5"),
    ({"formats": ["glb", "fbx"]}, "formats[1] must be one of 'glb'"),
    ({"solver": ["keyframe"]}, "solver is not a field of a batch spec (did you mean 'solvers'?)"),
    ({"presets": "sluggish"}, "presets must be one of 'lethargic', 'normal', 'vigorous', not 'sluggish'"),
    ({"scenes": [{"sample": {"cell_size": 0.9}}]}, "scenes[0] samples courses but has no seeds"),
    ({"scenes": [{"sample": {"cel_size": 0.9}, "seeds": [1]}]}, "scenes[0].sample.cel_size is not a field"),
    ({"scenes": [{"sample": {"box_min": [0, 0, 3], "box_max": [8, 0, 5]}, "seeds": [1]}]},
     "scenes[0].sample.box_max[1] (0) must be above box_min[1] (0)"),
    ({"scenes": [{"sample": {"empty_probability": [0, "x"]}, "seeds": [1]}]},
     "scenes[0].sample.empty_probability[1] must be a number, not 'x'"),
    ({"scenes": [{"sample": {}, "seeds": {"first": 1, "count": 0}}]}, "scenes[0].seeds.count must be from 1 to"),
    ({"scenes": [{"files": ["no/such/*.json"]}]}, "scenes[0].files[0]: 'no/such/*.json' matches no file"),
    ({"scenes": [{"files": "a.json", "sample": {}}]}, "scenes[0] needs either files"),
    ({"scenes": [{"files": ["x.json"], "seeds": [1]}]}, "scenes[0].seeds applies to sampled scenes only"),
    ({"scenes": []}, "scenes must be a non-empty array"),
    ({"settle": -1}, "settle must be at least 0"),
    ({"workers": 0}, "workers must be from 1 to 4096, not 0"),
]


@pytest.mark.parametrize("change,message", BAD_SPECS, ids=[m.split(" ")[0] for _, m in BAD_SPECS])
def test_a_bad_spec_is_refused_naming_the_field_before_any_work(tmp_path, change, message):
    spec = tiny_spec(tmp_path / "out")
    spec.update(change)
    with pytest.raises(batch.SpecError) as e:
        batch.run(spec, serial=True)
    assert message in str(e.value)
    assert not (tmp_path / "out").exists()  # nothing was made


def test_the_cli_refuses_a_bad_spec_file_in_one_line_naming_the_file_and_field(tmp_path):
    bad = tmp_path / "shots.toml"
    bad.write_text('output = "out"\nsolvers = ["keyframe"]\nfps = 30\n\n[[scenes]]\nfiles = ["*.json"]\n')
    r = cli(bad)
    assert r.returncode == 1 and r.stdout == ""
    assert r.stderr.strip() == (f"brachiate: {bad}: scenes[0].files[0]: '*.json' matches no file "
                                f"(looked in {tmp_path})")
    broken = tmp_path / "broken.toml"
    broken.write_text('output = "out"\nfps = 30 30\n')
    r = cli(broken)
    assert r.returncode == 1 and f"{broken}: is not valid TOML" in r.stderr and "line 2" in r.stderr
    assert not (tmp_path / "out").exists()


def test_toml_and_json_specs_give_the_same_runs_and_the_same_ids(tmp_path):
    spec = tiny_spec("out", count=3)
    (tmp_path / "a.json").write_text(json.dumps(spec))
    (tmp_path / "a.toml").write_text(
        'output = "out"\nsolvers = ["keyframe", "physics"]\nfps = 20\nsettle = 0.5\nformats = ["glb", "csv"]\n'
        '[[scenes]]\nname = "tiny"\nregenerate = 20\nseeds = { first = 1, count = 3 }\n'
        'sample = { box_min = [0, 0, 3], box_max = [4.5, 1.8, 4], cell_size = 0.9 }\n')
    a, b = batch.load(tmp_path / "a.json"), batch.load(tmp_path / "a.toml")
    assert [r.id for r in a.runs] == [r.id for r in b.runs] and len(a.runs) == 6
    assert a.folder == b.folder == str(tmp_path / "out")  # relative to the spec's folder
    assert len({r.stem for r in a.runs}) == 6 and a.runs[1].stem.startswith("tiny-s1-physics-normal-20fps-")


# --- running -------------------------------------------------------------------------------------

def test_a_local_cluster_of_two_workers_writes_what_a_serial_run_writes_and_a_rerun_does_nothing(tmp_path):
    serial_spec = tiny_spec(tmp_path / "serial")
    done = batch.run(serial_spec, serial=True, progress=False)
    assert (done.done, done.failed, done.errors, done.skipped) == (12, [], [], 0)

    spec_file = tmp_path / "cluster.json"
    spec_file.write_text(json.dumps(tiny_spec(tmp_path / "cluster")))
    import socket

    dashboard = socket.socket()  # Dask's dashboard port taken (a notebook's cluster): still no word of it
    try:
        dashboard.bind(("127.0.0.1", 8787))
        dashboard.listen()
    except OSError:
        pass  # taken already
    try:
        r = cli(spec_file, "--workers", "2")  # the CLI's stderr is a pipe: quiet, no bar and no Dask log
    finally:
        dashboard.close()
    assert r.returncode == 0, r.stdout + r.stderr
    assert r.stderr == ""
    assert "12 runs: 12 done, 0 failed" in r.stdout and "on 2 workers" in r.stdout

    a, b = outputs(tmp_path / "serial"), outputs(tmp_path / "cluster")
    assert len(a) == 24 and sorted(a) == sorted(b)
    assert [n for n in a if a[n] != b[n]] == []  # byte for byte
    spec = batch.load(spec_file)
    rows = check_manifest(tmp_path / "cluster", spec)
    assert len({r["worker"] for r in rows}) == 2  # both workers took runs
    check_valid(tmp_path / "cluster", b)

    parts = sorted((tmp_path / "cluster" / "manifest").iterdir())
    stamps = {p: p.stat().st_mtime_ns for p in (tmp_path / "cluster").iterdir()}
    again = batch.run(spec, workers=2)  # no cluster is even started: nothing is left to do
    assert (again.done, again.failed, again.skipped, again.ok) == (0, [], 12, True)
    assert sorted((tmp_path / "cluster" / "manifest").iterdir()) == parts
    assert {p: p.stat().st_mtime_ns for p in (tmp_path / "cluster").iterdir()} == stamps


def test_failures_are_listed_with_their_diagnostic_kept_in_the_manifest_and_not_rerun(tmp_path, source_dir):
    (tmp_path / "broken.json").write_text('{"format": "brachiate-scene", "version": 1, "handholds": 3}')
    spec = {
        "output": "out", "fps": 20, "formats": ["csv"],
        "scenes": [{"files": ["broken.json", str(source_dir / "examples" / "scenes" / "default.json")]},
                   # one handhold a metre apart on average, most seeds leave the goal out of reach
                   {"name": "sparse", "sample": {"box_min": [0, 0, 3], "box_max": [6, 2, 4],
                                                 "empty_probability": 0.6}, "seeds": [1, 2, 3]}],
    }
    (tmp_path / "spec.json").write_text(json.dumps(spec))
    r = cli(tmp_path / "spec.json", "--serial")
    assert r.returncode == 3, r.stdout + r.stderr
    assert "Traceback" not in r.stdout + r.stderr
    failed = [line for line in r.stdout.splitlines() if line.startswith("failed ")]
    assert any("broken-keyframe-20fps-" in line and "broken.json: handholds must be an array" in line
               for line in failed), r.stdout
    assert any("sparse-s" in line and "no path: goal" in line for line in failed), r.stdout
    rows = batch.read_manifest(tmp_path / "out").to_pylist()
    by_kind = {}
    for row in rows:
        by_kind.setdefault(row["failure"], []).append(row)
    assert len(by_kind["scene"]) == 1 and by_kind["scene"][0]["files"] == []
    assert len(by_kind[None]) >= 1 and all(row["status"] == "done" for row in by_kind[None])
    assert len(rows) == 5 and len(failed) == len(rows) - len(by_kind[None])

    again = cli(tmp_path / "spec.json", "--serial")
    assert again.returncode == 3  # the batch still holds failed runs...
    assert f"5 runs: 0 done, 0 failed, 0 not finished, 5 finished before ({len(failed)} of them failed)" in again.stdout
    assert len(batch.read_manifest(tmp_path / "out")) == 5  # ...which were not run again


def test_a_stale_temporary_of_an_interrupted_write_is_removed(tmp_path):
    spec = batch.load(tiny_spec(tmp_path / "out", count=1, solvers=["keyframe"], formats=["csv"]))
    name = spec.runs[0].outputs()[0]
    (tmp_path / "out").mkdir()
    (tmp_path / "out" / f".{name}.tmp-Ab12Cd").write_bytes(b"frame,ti")  # what a SIGKILL mid-write leaves
    (tmp_path / "out" / ".notes.txt").write_text("keep")  # not ours
    batch.run(spec, serial=True)
    assert hidden(tmp_path / "out") == [".notes.txt"]
    assert sorted(outputs(tmp_path / "out")) == [name]


def test_the_progress_bar_is_drawn_on_a_terminal(tmp_path):
    (tmp_path / "spec.json").write_text(json.dumps(tiny_spec(tmp_path / "out", count=3)))
    master, slave = pty.openpty()
    try:
        p = subprocess.Popen([sys.executable, "-m", "brachiate", "batch", str(tmp_path / "spec.json"), "--serial"],
                             stdout=subprocess.PIPE, stderr=slave, text=True)
        os.close(slave)
        seen = b""
        deadline = time.monotonic() + DEADLINE_S
        while time.monotonic() < deadline:
            ready, _, _ = select.select([master], [], [], 1.0)
            if ready:
                try:
                    chunk = os.read(master, 4096)
                except OSError:  # the child closed the terminal
                    break
                if not chunk:
                    break
                seen += chunk
            elif p.poll() is not None:
                break
        out, _ = p.communicate(timeout=DEADLINE_S)
    finally:
        os.close(master)
    text = seen.decode()
    assert p.returncode == 0, out + text
    assert "batch [" in text and "6/6 runs, 0 failed" in text and "/s" in text
    assert "6 runs: 6 done" in out


# --- a real cluster: `dask scheduler` and two `dask worker` processes -----------------------------

@pytest.fixture
def cluster(tmp_path):
    """A scheduler and two single-threaded workers (no nanny: a killed worker stays dead) on
    127.0.0.1, on ports the system picks; every process is killed at the end, pass or fail."""
    procs = []
    log = open(tmp_path / "dask.log", "w")

    def start(*args):
        p = subprocess.Popen([sys.executable, "-m", "dask", *args], stdout=log, stderr=subprocess.STDOUT,
                             start_new_session=True)
        procs.append(p)
        return p

    try:
        info_file = tmp_path / "scheduler.json"
        start("scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard", "--scheduler-file", str(info_file))
        deadline = time.monotonic() + 30
        while not info_file.exists() or not info_file.read_text().strip():
            assert time.monotonic() < deadline, (tmp_path / "dask.log").read_text()
            time.sleep(0.1)
        address = json.loads(info_file.read_text())["address"]
        workers = [start("worker", address, "--host", "127.0.0.1", "--nthreads", "1", "--no-nanny", "--no-dashboard",
                         "--death-timeout", "30") for _ in range(2)]
        from distributed import Client

        with Client(address, timeout="30s") as c:
            c.wait_for_workers(2, timeout=30)
        yield address, workers
    finally:
        for p in procs:
            if p.poll() is None:
                os.killpg(p.pid, signal.SIGKILL)
            p.wait(timeout=30)
        log.close()


def test_a_worker_killed_mid_run_loses_nothing_and_leaves_no_half_written_file(tmp_path, cluster):
    address, workers = cluster
    # 40 runs of about a tenth of a second each: the kill lands with most of them still to do.
    spec_dict = tiny_spec(tmp_path / "out", count=20, fps=30, settle=1.0)
    spec_dict["scenes"][0]["sample"]["box_max"] = [9, 2.7, 4.5]
    (tmp_path / "spec.json").write_text(json.dumps(spec_dict))
    spec = batch.load(tmp_path / "spec.json")
    expected = sorted(n for r in spec.runs for n in r.outputs())

    run = subprocess.Popen([sys.executable, "-m", "brachiate", "batch", str(tmp_path / "spec.json"),
                            "--scheduler", address], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.monotonic() + DEADLINE_S
        def written():
            folder = tmp_path / "out"
            return [n for n in os.listdir(folder) if n[0] != "." and n != "manifest"] if folder.exists() else []

        while len(written()) < 6:
            assert run.poll() is None and time.monotonic() < deadline, run.communicate()
            time.sleep(0.01)
        os.kill(workers[0].pid, signal.SIGKILL)
        killed_at = len(written())
        assert run.poll() is None and killed_at < len(expected)  # killed mid-run
        out, err = run.communicate(timeout=DEADLINE_S)
    finally:
        if run.poll() is None:
            run.kill()
            run.wait()
    assert workers[0].wait(timeout=10) == -signal.SIGKILL
    assert run.returncode == 0, out + err
    assert "40 runs: 40 done, 0 failed, 0 not finished" in out and "Traceback" not in err

    assert sorted(outputs(tmp_path / "out")) == expected  # every output, once
    assert hidden(tmp_path / "out") == []  # no temporary of the killed writer
    check_valid(tmp_path / "out", expected)
    check_manifest(tmp_path / "out", spec)

    stamps = {n: (tmp_path / "out" / n).stat().st_mtime_ns for n in expected}
    again = subprocess.run([sys.executable, "-m", "brachiate", "batch", str(tmp_path / "spec.json"),
                            "--scheduler", address], capture_output=True, text=True, timeout=DEADLINE_S)
    assert again.returncode == 0 and "0 done, 0 failed, 0 not finished, 40 finished before" in again.stdout
    assert {n: (tmp_path / "out" / n).stat().st_mtime_ns for n in expected} == stamps

    # A Client of one's own works as the address does: the cluster has one worker left.
    from distributed import Client

    with Client(address, timeout="30s") as client:
        mine = batch.run(tiny_spec(tmp_path / "client", count=2, solvers=["keyframe"]), client)
    assert (mine.done, mine.workers, mine.failed, mine.errors) == (2, 1, [], [])

    # The same spec run serially writes the same bytes as the cluster that lost a worker.
    serial = batch.run({**spec_dict, "output": str(tmp_path / "serial")}, serial=True)
    assert serial.done == 40
    a, b = outputs(tmp_path / "out"), outputs(tmp_path / "serial")
    assert sorted(a) == sorted(b) and [n for n in a if a[n] != b[n]] == []


def test_run_takes_a_client_and_reports_missing_extras_plainly():
    assert callable(batch.run) and batch.run.__doc__ and "client" in batch.run.__doc__
    batch.require_batch()  # installed here; without them: MissingDependency with the pip command
    assert issubclass(batch.SpecError, brachiate.InvalidArgument)


def test_the_example_runs_sampled_courses_per_preset_and_plots_them(source_dir, tmp_path):
    args = [sys.executable, str(source_dir / "examples" / "batch_courses.py"), "--courses", "8", "--workers", "1",
            "--out", str(tmp_path)]
    r = subprocess.run(args, capture_output=True, text=True, timeout=DEADLINE_S, env={**os.environ, "MPLBACKEND": "Agg"})
    assert r.returncode == 0, r.stdout + r.stderr
    for preset in ("lethargic", "normal", "vigorous"):
        assert any(line.startswith(f"{preset} ") and " 8 " in line for line in r.stdout.splitlines()), r.stdout
    png = (tmp_path / "batch_courses.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and struct.unpack(">II", png[16:24]) == (1000, 360)
    assert len(batch.read_manifest(tmp_path / "batch_courses")) == 24
    again = subprocess.run(args, capture_output=True, text=True, timeout=DEADLINE_S)  # only plots
    assert "0 done, 0 failed, 0 not finished, 24 finished before" in again.stdout


# --- the schema in docs/ and the README's spec ----------------------------------------------------

@pytest.fixture
def schema(source_dir):
    import jsonschema

    doc = json.loads((source_dir / "docs" / "batch.schema.json").read_text())
    jsonschema.Draft202012Validator.check_schema(doc)
    return jsonschema.Draft202012Validator(doc)


def readme_spec(source_dir):
    import re
    import tomllib

    readme = (source_dir / "README.md").read_text()
    section = readme.split("## Batch runs", 1)[1].split("\n## ", 1)[0]
    return tomllib.loads(re.search(r"```toml\n(.*?)```", section, flags=re.S).group(1))


def test_the_schema_describes_what_the_loader_takes_and_refuses(schema, source_dir):
    for good in (tiny_spec("out"), readme_spec(source_dir), {"output": "o", "scenes": {"files": "a.json"}}):
        errors = list(schema.iter_errors(good))
        assert not errors, errors[0].message
    # what only the loader can check: the files on disk, one axis against another
    beyond = ("matches no file", "must be above box_min")
    for change, message in BAD_SPECS:
        spec = tiny_spec("out")
        spec.update(change)
        refused = bool(list(schema.iter_errors(spec)))
        assert refused != any(b in message for b in beyond), message


def test_the_readme_spec_runs_as_it_says(source_dir, tmp_path):
    (tmp_path / "scenes").mkdir()
    (tmp_path / "scenes" / "shot1.json").write_bytes((source_dir / "examples" / "scenes" / "default.json").read_bytes())
    (tmp_path / "shots.toml").write_text(
        (source_dir / "README.md").read_text().split("```toml\n", 1)[1].split("```", 1)[0])
    spec = batch.load(tmp_path / "shots.toml")
    # (1 file + 2 sampler grid points x 500 seeds) x (keyframe + blend x 2 presets) x 2 frame rates
    assert len(spec.runs) == 1001 * 3 * 2 and spec.folder == str(tmp_path / "out" / "shots")
    assert spec.runs[0].stem.startswith("shot1-keyframe-24fps-") and spec.runs[0].outputs()[1].endswith(".bvh")
    r = cli(tmp_path / "shots.toml", "--dry-run")
    assert r.returncode == 0 and "6006 runs, 0 finished, 6006 to do" in r.stdout
    assert not (tmp_path / "out").exists()


def test_an_interrupted_batch_keeps_what_finished_and_the_rerun_does_the_rest(tmp_path):
    (tmp_path / "spec.json").write_text(json.dumps(tiny_spec(tmp_path / "out", count=20, fps=30, settle=1.0,
                                                             formats=["csv"])))
    run = subprocess.Popen([sys.executable, "-m", "brachiate", "batch", str(tmp_path / "spec.json"), "--serial"],
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.monotonic() + DEADLINE_S
        while len([n for n in os.listdir(tmp_path / "out") if n.endswith(".csv")] if (tmp_path / "out").exists()
                  else []) < 5:
            assert run.poll() is None and time.monotonic() < deadline, run.communicate()
            time.sleep(0.01)
        run.send_signal(signal.SIGINT)  # Ctrl+C
        out, err = run.communicate(timeout=DEADLINE_S)
    finally:
        if run.poll() is None:
            run.kill()
            run.wait()
    assert run.returncode == 130 and err.strip().endswith("brachiate: interrupted"), out + err
    kept = len(batch.read_manifest(tmp_path / "out"))
    # The runs finished before Ctrl+C are in the manifest: at least the 5 whose files were seen,
    # less the one (a serial batch runs one at a time) whose file may be written and its row not yet.
    assert 4 <= kept < 40
    again = cli(tmp_path / "spec.json", "--serial")
    assert again.returncode == 0, again.stdout + again.stderr
    assert f"40 runs: {40 - kept} done, 0 failed, 0 not finished, {kept} finished before" in again.stdout
    rows = batch.read_manifest(tmp_path / "out").to_pylist()
    assert len(rows) == len({r["run_id"] for r in rows}) == 40
    assert hidden(tmp_path / "out") == []


def test_usd_outputs_are_written_and_hashed_like_the_others(tmp_path):
    pytest.importorskip("pxr")
    r = batch.run(tiny_spec(tmp_path / "out", count=1, solvers=["keyframe"], formats=["usdc", "usda"]), serial=True)
    assert r.done == 1
    row = batch.read_manifest(tmp_path / "out").to_pylist()[0]
    assert [n.rsplit(".", 1)[1] for n in row["files"]] == ["usdc", "usda"]
    assert (tmp_path / "out" / row["files"][1]).read_text().startswith("#usda 1.0")
    assert hidden(tmp_path / "out") == []  # no USD work folder left behind
