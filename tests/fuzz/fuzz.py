"""Seeded mutation fuzzer over brachiate's inputs: scene files, animation inputs and `info`'s readers.

    python tests/fuzz/fuzz.py --cases 3000 --seed 19 --workers 2 --keep build/fuzz
    python tests/fuzz/fuzz.py --replay tests/fuzz/corpus/scene/*.json

Every case is made from (seed, target, index) alone, so a case can be made again anywhere. Cases run in
worker processes: a worker that dies (a segfault, an abort) is counted as a crash, one that does not
answer in time as a hang, and the input of either is kept (--keep) to become a regression case in
tests/fuzz/corpus/<target>/. In a worker, a case ends as

    accepted   read (and, for scenes and animation inputs, planned and animated) with finite output
    refused    a brachiate error (SceneError, IoError, InvalidArgument, ...)
    foreign    any other exception (UnicodeDecodeError, RuntimeError, ...): a bug
    nonfinite  NaN or infinity in an animation's frames: a bug
    invalid    an animation whose time runs backwards or starts below 0: a bug
    memory     MemoryError under the worker's address-space limit: unbounded memory, a bug

Exit status 1 if any case ended as crash, hang, foreign, nonfinite or memory (unless --tolerate names
the target and outcome, for known bugs being fixed elsewhere).
"""

from __future__ import annotations

import argparse
import collections
import io
import json
import os
import random
import re
import resource
import select
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from contextlib import redirect_stderr, redirect_stdout
from typing import Any, Dict, List, Optional, Tuple

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.dirname(os.path.dirname(HERE))
TARGETS = ("scene", "animate", "info")
FAILURES = ("crash", "hang", "foreign", "nonfinite", "invalid", "memory")
INFO_KINDS = ("glb", "gltf", "bvh", "json")
WORKER_MEMORY = 2 << 30  # address space of a worker; more is "unbounded memory"

SMALL_SCENE = {"format": "brachiate-scene", "version": 1, "start": 0, "goal": 3,
               "handholds": [{"id": 0, "position": [0.0, 0.0, 5.0]}, {"id": 1, "position": [1.0, 0.2, 5.1]},
                             {"id": 2, "position": [2.1, -0.1, 4.9]}, {"id": 3, "position": [3.0, 0.0, 5.0]}]}

# --- inputs -------------------------------------------------------------------------------------------

FLOATS = [0.0, -0.0, 1.0, -1.0, 0.5, 2.0, 1e-3, 1e-9, 1e-300, 5e-324, 1e6, 1e6 + 1, -1e6, 1e16, -1e16, 1e300,
          -1e300, 2.0**53, 2.0**63, 60.0, 1000.0, 1e9, 9.81, -9.81, 0.75, 1.5, 1.4999999, 1.5000001,
          float("nan"), float("inf"), float("-inf")]
NUMBER_TOKENS = [b"1e999", b"-1e400", b"1e308", b"1e16", b"1e300", b"-1e300", b"5e-324", b"0", b"-0", b"1e6",
                 b"99999999999999999999999", b"-9223372036854775809", b"18446744073709551616", b"0.1e-400",
                 b"1" + b"0" * 400, b"NaN", b"Infinity", b"-Infinity", b"1.5", b"-1", b"2", b"1e-9"]
BYTE_TOKENS = [b"\xff", b"\xfe\xff", b"\xc3", b"\xc3\x28", b"\xed\xa0\x80", b"\xc0\xaf", b"\xf4\x90\x80\x80",
               b"\x00", b'"', b"\\", b"[", b"]", b"{", b"}", b",", b":", b"\n", b"\\u0000", b"\\ud800", b"null",
               b"true", b'""', b"[]", b"{}"]


class Raw:
    """A token written into JSON text as it is (a number beyond double range, nesting, bad bytes)."""

    def __init__(self, text: bytes):
        self.text = text


class Dup:
    """An object written with one key twice."""

    def __init__(self, pairs: List[Tuple[str, Any]]):
        self.pairs = pairs


def dump(v: Any) -> bytes:
    """JSON text of v; Raw and Dup go in through placeholders, so the rest is written at json's C speed."""
    raws: List[bytes] = []

    def placeholder(o: Any) -> str:
        if isinstance(o, Raw):
            raws.append(o.text)
        elif isinstance(o, Dup):
            raws.append(b"{" + b",".join(json.dumps(k).encode() + b":" + dump(x) for k, x in o.pairs) + b"}")
        else:
            raise TypeError(type(o).__name__)
        return f"\x00RAW{len(raws) - 1}\x00"

    text = json.dumps(v, default=placeholder, separators=(",", ":")).encode()
    if not raws:
        return text
    return re.sub(rb'"\\u0000RAW(\d+)\\u0000"', lambda m: raws[int(m.group(1))], text)


def nested(rng: random.Random) -> Raw:
    depth = rng.choice([2, 4, 63, 64, 65, 100, 1000, 50_000, 100_000])
    if rng.random() < 0.5:
        return Raw(b"[" * depth + b"]" * depth)
    return Raw(b'{"a":' * depth + b"1" + b"}" * depth)


def interesting_value(rng: random.Random) -> Any:
    r = rng.random()
    if r < 0.35:
        return Raw(rng.choice(NUMBER_TOKENS))
    if r < 0.55:
        return rng.choice(FLOATS)
    if r < 0.65:
        return nested(rng)
    if r < 0.72:
        return "x" * rng.choice([0, 1, 40, 1000, 600_000])
    if r < 0.78:
        return Raw(b'"' + rng.choice(BYTE_TOKENS) + b'"')
    if r < 0.86:
        return rng.choice([None, True, False, [], {}, "brachiate-scene", [0, 0], [0, 0, 0, 0]])
    if r < 0.93:
        return rng.randint(-2**70, 2**70)
    return [rng.choice(FLOATS) for _ in range(3)]


def slots(doc: Any, out: List[Tuple[Any, Any]], depth: int = 0) -> None:
    """(container, key) of every value in doc."""
    if depth > 8:
        return
    if isinstance(doc, dict):
        for k in doc:
            out.append((doc, k))
            slots(doc[k], out, depth + 1)
    elif isinstance(doc, list):
        for i in range(len(doc)):
            out.append((doc, i))
            slots(doc[i], out, depth + 1)


def mutate_json(rng: random.Random, doc: Any) -> Any:
    """One structure-aware change to a parsed document (changed in place; may return a new root)."""
    places: List[Tuple[Any, Any]] = []
    slots(doc, places)
    if not places:
        return interesting_value(rng)
    parent, key = rng.choice(places)
    op = rng.random()
    if op < 0.45:
        parent[key] = interesting_value(rng)
    elif op < 0.55:
        del parent[key]
    elif op < 0.62 and isinstance(parent, dict):
        pairs = list(parent.items()) + [(key, interesting_value(rng) if rng.random() < 0.5 else parent[key])]
        rng.shuffle(pairs)
        replacement = Dup(pairs)
        grand = [(p, k) for p, k in places if p is not parent and not isinstance(p, (Raw, Dup)) and p[k] is parent]
        if grand:
            gp, gk = grand[0]
            gp[gk] = replacement
        else:
            return replacement
    elif op < 0.68 and isinstance(parent, dict):
        parent[rng.choice(["colour", "x" * 300, "", "format", "\u00e9", "plan", "editor"])] = interesting_value(rng)
    elif op < 0.76 and isinstance(parent, list) and parent:
        n = rng.choice([2, 10, 200, 2000])
        item = json.dumps(parent[rng.randrange(len(parent))], default=str)
        # Grown no further than a case is cut to: three nested extends of 2000 once built
        # gigabytes in the worker before the cut (its time counted as a hang, its memory 7.5 GiB).
        n = max(1, min(n, MAX_CASE_BYTES // (len(item) + 1)))
        parent.extend(json.loads(item) for _ in range(n))
    elif op < 0.84 and isinstance(parent[key], (int, float)) and not isinstance(parent[key], bool):
        parent[key] = parent[key] * rng.choice([-1, 0, 1e-300, 1e-9, 1e3, 1e16, 1e300]) + rng.choice([0, 1e-12, 1])
    elif op < 0.92:
        parent[key] = [parent[key]] if rng.random() < 0.5 else str(parent[key])[:50]
    else:
        parent[key] = nested(rng)
    return doc


def mutate_bytes(rng: random.Random, data: bytes) -> bytes:
    b = bytearray(data)
    for _ in range(rng.choice([1, 1, 2, 3, 8])):
        if not b:
            b += rng.choice(BYTE_TOKENS)
            continue
        i = rng.randrange(len(b))
        op = rng.randrange(8)
        if op == 0:
            b[i] ^= 1 << rng.randrange(8)
        elif op == 1:
            b[i] = rng.randrange(256)
        elif op == 2:
            b[i:i] = bytes(rng.randrange(256) for _ in range(rng.randint(1, 8)))
        elif op == 3:
            del b[i:i + rng.randint(1, 64)]
        elif op == 4:
            j = rng.randrange(len(b))
            b[j:j] = b[i:i + rng.randint(1, 256)]
        elif op == 5:
            del b[i:]
        elif op == 6:
            b[i:i] = rng.choice(BYTE_TOKENS + NUMBER_TOKENS)
        else:  # a number token in place of a run of digits
            j = i
            while j < len(b) and chr(b[j]) in "0123456789.-+eE":
                j += 1
            b[i:j] = rng.choice(NUMBER_TOKENS)
    return bytes(b)


def mutate_text(rng: random.Random, data: bytes) -> bytes:
    """JSON-aware changes when the text parses, byte changes otherwise (or sometimes anyway)."""
    if rng.random() < 0.6:
        try:
            doc = json.loads(data)
        except ValueError:
            doc = None
        if doc is not None:
            for _ in range(rng.choice([1, 1, 2, 3])):
                doc = mutate_json(rng, doc)
                if isinstance(doc, (Raw, Dup)):
                    break
            return dump(doc)
    return mutate_bytes(rng, data)


def make_seeds(folder: str) -> None:
    """The files the mutations start from: bundled and small scenes, and an animation in every format."""
    import brachiate

    os.makedirs(folder, exist_ok=True)
    with open(os.path.join(SOURCE, "examples", "scenes", "default.json"), "rb") as fh:
        default = fh.read()
    small = json.dumps(SMALL_SCENE, indent=1).encode()
    scene = brachiate.Scene.from_json(small.decode())
    planned = brachiate.Scene.from_json(small.decode())
    planned.path = [0, 1, 2, 3]
    full = json.loads(planned.to_json())
    full["world"]["bounds"] = {"min": [0, -1, 4], "max": [3, 1, 6]}
    full["handholds"][1]["branch"] = 2
    seeds = {"scene-default.json": default, "scene-small.json": small,
             "scene-full.json": json.dumps(full, indent=1).encode()}
    anim = brachiate.animate(scene, [0, 1, 2, 3], fps=5)
    for kind in INFO_KINDS:
        path = os.path.join(folder, f"anim.{kind}")
        if kind in ("glb", "gltf"):
            brachiate.export_gltf(anim, path, scene)
        elif kind == "bvh":
            brachiate.export_bvh(anim, path)
        else:
            brachiate.export_json(anim, path)
        with open(path, "rb") as fh:
            seeds[f"info-{kind}"] = fh.read()
        os.unlink(path)
    for name, data in seeds.items():
        with open(os.path.join(folder, name), "wb") as fh:
            fh.write(data)


def load_seeds(folder: str) -> Dict[str, bytes]:
    out = {}
    for name in sorted(os.listdir(folder)):
        with open(os.path.join(folder, name), "rb") as fh:
            out[name] = fh.read()
    return out


def animate_spec(rng: random.Random, seeds: Dict[str, bytes]) -> Dict[str, Any]:
    """Animation inputs: a small scene (perhaps changed), a solver, its settings, the call's arguments."""
    doc = json.loads(seeds["scene-small.json"])
    spec: Dict[str, Any] = {"solver": rng.choice(["keyframe", "physics", "blend"]), "fps": 30.0,
                            "first_leading": "left", "weights": [], "default_weight": 0.5,
                            "keyframe": {}, "physics": {}, "path": None}
    for _ in range(rng.choice([1, 1, 2, 3])):
        r = rng.random()
        if r < 0.3:  # move a hold: exact two-reach gaps, coincident holds, far holds
            h = rng.choice(doc["handholds"])
            k = rng.randrange(3)
            base = doc["handholds"][max(0, doc["handholds"].index(h) - 1)]["position"][k]
            h["position"][k] = rng.choice([base, base + 1.5, base - 1.5, base + 1.4999999999, base + 1e-12,
                                           base + 2.9, base + rng.uniform(-2, 2), rng.choice(FLOATS)])
        elif r < 0.4:
            doc.setdefault("world", {})["gravity"] = [rng.choice(FLOATS) if rng.random() < 0.3 else 0.0,
                                                     0.0, rng.choice([-9.81, -0.1, -100, -1e-12, 9.81, -1.62])]
        elif r < 0.5:
            g = doc.setdefault("gibbon", {})
            g[rng.choice(["mass", "arm_length", "upper_arm_length", "forearm_length", "shoulder_width",
                          "torso_length", "leg_length"])] = rng.choice(FLOATS + [0.01, 0.3, 5.0])
        elif r < 0.6:
            spec["fps"] = rng.choice(FLOATS + [1.0, 24.0, 999.0, 1001.0])
        elif r < 0.7:
            spec["weights"] = [rng.choice(FLOATS + [0.0, 0.25, 1.0]) for _ in range(rng.randint(0, 5))]
            spec["default_weight"] = rng.choice(FLOATS + [0.0, 1.0])
        elif r < 0.78:
            spec["keyframe"][rng.choice(["lateral_corrective", "arm_mass_fraction"])] = rng.choice(FLOATS)
        elif r < 0.9:
            spec["physics"][rng.choice(["time_step", "arm_extension_time", "arrival_speed", "bias", "body_spring",
                                        "capture_radius", "grasp_time", "hand_damping", "hand_mass_fraction",
                                        "hand_spring", "lateral_damping", "near_radius", "retry_energy",
                                        "max_retries"])] = rng.choice(FLOATS + [-0.001, 1e-9, 0.01])
        elif r < 0.93:  # through the API, where animate() is given a scene no file could hold
            spec.setdefault("move", []).append([rng.randrange(4), [rng.choice(FLOATS) if k == rng.randrange(3)
                                                                  else 1.0 * k for k in range(3)]])
        elif r < 0.96:
            spec["path"] = rng.choice([[0, 3], [0, 1, 2, 3], [0, 0, 3], [3, 0], [0, 99], [0], [],
                                       [0, 2**62, 3], [0, 1, 0, 1, 2, 3]])
        else:
            spec["first_leading"] = rng.choice(["right", "", "both"])
    spec["scene"] = dump(doc).decode()
    return spec


MAX_CASE_BYTES = 4 << 20  # repeated array growth made inputs of 360 MB: slow to read, not more telling


def make_case(target: str, seed: int, index: int, seeds: Dict[str, bytes]) -> Tuple[bytes, str]:
    """The input of case `index` of `target` and its file extension (cut to MAX_CASE_BYTES)."""
    data, ext = _make_case(target, seed, index, seeds)
    return data[:MAX_CASE_BYTES], ext


def _make_case(target: str, seed: int, index: int, seeds: Dict[str, bytes]) -> Tuple[bytes, str]:
    rng = random.Random(f"{seed}:{target}:{index}")
    if target == "scene":
        base = seeds[rng.choice(["scene-default.json", "scene-small.json", "scene-small.json", "scene-full.json"])]
        return mutate_text(rng, base), "json"
    if target == "info":
        kind = rng.choice(INFO_KINDS)
        data = seeds[f"info-{kind}"]
        if kind == "glb" and rng.random() < 0.6:  # change the JSON chunk and write a consistent header
            n = int.from_bytes(data[12:16], "little")
            chunk = mutate_text(rng, data[20:20 + n])
            chunk += b" " * (-len(chunk) % 4)
            rest = data[20 + n:]
            data = (b"glTF" + (2).to_bytes(4, "little") + (20 + len(chunk) + len(rest)).to_bytes(4, "little")
                    + len(chunk).to_bytes(4, "little") + b"JSON" + chunk + rest)
        elif kind in ("gltf", "json"):
            data = mutate_text(rng, data)
        else:
            data = mutate_bytes(rng, data)
        return data, kind
    spec = animate_spec(rng, seeds)
    return json.dumps(spec).encode(), "json"


# --- running one case (in a worker) ---------------------------------------------------------------------

def check_animation(anim) -> Optional[Tuple[str, str]]:
    import numpy as np

    if anim.frame_count > 0:
        if not np.isfinite(anim.positions).all() or not np.isfinite(anim.times).all():
            return "nonfinite", f"non-finite frames ({'complete' if anim.complete else 'incomplete'})"
        t = anim.times
        if t[0] < 0 or (np.diff(t) <= 0).any():
            return "invalid", f"times from {t[0]:g} to {t[-1]:g} s do not increase from 0"
    durations = [s.duration for s in anim.swings] + [anim.end_time]
    if not all(d == d and 0 <= d < float("inf") for d in durations):
        return "invalid", f"a swing or the animation lasts {min(durations, key=lambda d: d if d == d else -1):g} s"
    return None


def run_scene(data: bytes, scratch: str) -> Tuple[str, str]:
    import brachiate

    try:
        if len(data) % 4 == 0:  # a quarter through the file reader, as `brachiate validate` reads it
            path = os.path.join(scratch, "case.json")
            with open(path, "wb") as fh:
                fh.write(data)
            scene = brachiate.Scene.load(path)
        else:
            scene = brachiate.Scene.from_json(data, "fuzz.json")
    except brachiate.Error:
        return "refused", ""
    if len(scene) > 400:
        return "accepted", "not animated (large)"
    result = brachiate.plan_result(scene)
    if not result.ok or result.path.swing_count > 40:
        return "accepted", "not animated (no path or long)"
    try:
        anim = brachiate.animate(scene, result.path, fps=30)
    except brachiate.Error:
        return "refused", "animate"
    return check_animation(anim) or ("accepted", "")


def solver_of(spec: Dict[str, Any]):
    import brachiate

    def settings(obj, values):
        for k, v in values.items():
            setattr(obj, k, int(v) if k == "max_retries" and v == v and abs(v) < 2**62 else v)
        return obj

    kf = brachiate.KeyframeSolver(settings(brachiate.KeyframeSettings(), spec["keyframe"]))
    ph = brachiate.PhysicsSolver(settings(brachiate.PhysicsSettings(), spec["physics"]))
    return {"keyframe": kf, "physics": ph}.get(spec["solver"]) or brachiate.BlendSolver(keyframe=kf, physics=ph)


def run_animate(data: bytes, scratch: str) -> Tuple[str, str]:
    import brachiate

    spec = json.loads(data)
    try:
        scene = brachiate.Scene.from_json(spec["scene"], "fuzz.json")
        for hold, position in spec.get("move", []):
            scene.move_handhold(hold, tuple(position))
        solver = solver_of(spec)
        path = spec["path"]
        if path is None:
            result = brachiate.plan_result(scene)
            if not result.ok:
                return "refused", "no path"
            path = [int(i) for i in result.path.handholds]
        anim = brachiate.animate(scene, path, solver, fps=spec["fps"], first_leading=spec["first_leading"],
                                 weights=spec["weights"], default_weight=spec["default_weight"])
        bad = check_animation(anim)
        if bad:
            return bad
        for t in (float("nan"), -1.0, anim.end_time * 0.5, 1e300):
            try:
                pose = anim.sample(t)
            except brachiate.Error:
                continue
            if "nan" in repr(pose).lower():
                return "nonfinite", f"sample({t})"
    except brachiate.Error:
        return "refused", ""
    except TypeError as e:  # a value the binding's signature does not take (an int too large): the caller's
        if "incompatible function arguments" in str(e) or "incompatible constructor arguments" in str(e):
            return "refused", "type"
        raise
    return "accepted", ""


def run_info(data: bytes, ext: str, scratch: str) -> Tuple[str, str]:
    """`brachiate info FILE --json` without the argument parser: refused is what main() prints in one line."""
    import brachiate
    from brachiate import cli

    path = os.path.join(scratch, f"case.{ext}")
    with open(path, "wb") as fh:
        fh.write(data)
    out = io.StringIO()
    try:
        with redirect_stdout(out), redirect_stderr(out):
            cli._cmd_info(argparse.Namespace(file=path, json=True))
    except (brachiate.Error, OSError):
        return "refused", ""
    return "accepted", ""


def run_one(target: str, data: bytes, ext: str, scratch: str) -> Tuple[str, str]:
    try:
        if target == "scene":
            return run_scene(data, scratch)
        if target == "animate":
            return run_animate(data, scratch)
        return run_info(data, ext, scratch)
    except MemoryError:
        return "memory", ""
    except Exception as e:  # noqa: BLE001 - every other exception type is what the fuzzer looks for
        return "foreign", f"{type(e).__name__}: {str(e)[:160]}"


def worker_main(seeds_dir: str, seed: int, scratch: str) -> None:
    """Answers "case TARGET INDEX" and "file TARGET PATH" lines with "OUTCOME\\tDETAIL" lines."""
    resource.setrlimit(resource.RLIMIT_AS, (WORKER_MEMORY, WORKER_MEMORY))
    answers = os.fdopen(os.dup(1), "w", buffering=1)
    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, 1)  # what the library prints goes nowhere; the protocol has its own descriptor
    os.dup2(devnull, 2)
    import brachiate  # noqa: F401 - imported once, before the first case is timed

    seeds = load_seeds(seeds_dir)
    for line in sys.stdin:
        kind, target, arg = line.rstrip("\n").split(" ", 2)
        if kind == "case":
            data, ext = make_case(target, seed, int(arg), seeds)
        else:
            with open(arg, "rb") as fh:
                data = fh.read()
            ext = arg.rsplit(".", 1)[-1]
        outcome, detail = run_one(target, data, ext, scratch)
        answers.write(f"{outcome}\t{' '.join(detail.split())}\n")


# --- the parent: workers, timeouts, counts ------------------------------------------------------------

class Worker:
    def __init__(self, seeds_dir: str, seed: int):
        env = dict(os.environ, PYTHONFAULTHANDLER="")
        # The parent makes and removes the worker's scratch folder: a killed worker cleans up nothing.
        self.scratch = tempfile.mkdtemp(prefix="brachiate-fuzz-", dir="/dev/shm" if os.path.isdir("/dev/shm") else None)
        self.proc = subprocess.Popen([sys.executable, os.path.abspath(__file__), "--worker", seeds_dir, str(seed),
                                      self.scratch],
                                     stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL,
                                     env=env, text=True, bufsize=1)
        self.job: Optional[Tuple[str, str, Any]] = None
        self.deadline = 0.0
        self.started = 0.0

    def send(self, job: Tuple[str, str, Any], timeout: float) -> None:
        self.job = job
        self.started = time.monotonic()
        self.deadline = self.started + timeout
        self.proc.stdin.write(f"{job[0]} {job[1]} {job[2]}\n")
        self.proc.stdin.flush()

    def kill(self) -> None:
        self.proc.kill()
        self.close()

    def close(self) -> None:
        self.proc.wait()
        shutil.rmtree(self.scratch, ignore_errors=True)


def describe_death(proc: subprocess.Popen) -> str:
    code = proc.wait()
    if code < 0:
        return f"signal {signal.Signals(-code).name}"
    return f"exit status {code}"


def run_jobs(jobs: List[Tuple[str, str, Any]], seeds_dir: str, seed: int, workers: int, timeout: float,
             on_result) -> None:
    pending = list(reversed(jobs))
    pool = [Worker(seeds_dir, seed) for _ in range(min(workers, len(jobs)))]
    busy: Dict[int, Worker] = {}
    # The first case of a worker includes its start-up (importing the library): more time for it.
    for w in pool:
        if pending:
            w.send(pending.pop(), timeout + 10)
            busy[w.proc.stdout.fileno()] = w
    while busy:
        now = time.monotonic()
        wait = max(0.0, min(w.deadline for w in busy.values()) - now)
        ready, _, _ = select.select(list(busy), [], [], wait)
        now = time.monotonic()
        finished: List[Tuple[Worker, str, str, bool]] = []
        for fd in ready:
            w = busy[fd]
            line = w.proc.stdout.readline()
            if line:
                outcome, _, detail = line.rstrip("\n").partition("\t")
                finished.append((w, outcome, detail, True))
            else:
                finished.append((w, "crash", describe_death(w.proc), False))
                w.close()
        for fd, w in list(busy.items()):
            if w.deadline <= now and all(f[0] is not w for f in finished):
                w.kill()
                finished.append((w, "hang", f"no answer in {timeout:g} s", False))
        for w, outcome, detail, alive in finished:
            del busy[w.proc.stdout.fileno()]
            on_result(w.job, outcome, detail, now - w.started)
            if not alive:
                w = Worker(seeds_dir, seed)
                extra = 10
            else:
                extra = 0
            if pending:
                w.send(pending.pop(), timeout + extra)
                busy[w.proc.stdout.fileno()] = w
            else:
                w.proc.stdin.close()
                w.close()


def split_cases(total: int, weights: Dict[str, float]) -> Dict[str, int]:
    s = sum(weights.values())
    counts = {t: int(total * w / s) for t, w in weights.items()}
    counts[max(weights, key=weights.get)] += total - sum(counts.values())
    return counts


def main(argv: Optional[List[str]] = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--cases", type=int, default=3000, help="number of cases over all targets")
    p.add_argument("--seed", type=int, default=19)
    p.add_argument("--workers", type=int, default=os.cpu_count() or 2)
    p.add_argument("--timeout", type=float, default=5.0, help="seconds a case may take before it is a hang")
    p.add_argument("--mix", default="scene=5,animate=2,info=3", help="share of each target")
    p.add_argument("--keep", help="folder where the input of every failing case is written")
    p.add_argument("--tolerate", default="", help="TARGET:OUTCOME,... counted and kept but not failing")
    p.add_argument("--replay", nargs="*", help="run these files (target from the folder name) instead")
    p.add_argument("--verbose", action="store_true", help="print the outcome of every case")
    p.add_argument("--worker", nargs=3, help=argparse.SUPPRESS)
    args = p.parse_args(argv)
    if args.worker:
        worker_main(args.worker[0], int(args.worker[1]), args.worker[2])
        return 0

    tolerated = {tuple(t.split(":", 1)) for t in args.tolerate.split(",") if t}
    seeds_dir = tempfile.mkdtemp(prefix="brachiate-fuzz-seeds-")
    try:
        make_seeds(seeds_dir)
        seeds = load_seeds(seeds_dir)
        return fuzz(args, p, seeds_dir, seeds, tolerated)
    finally:
        shutil.rmtree(seeds_dir, ignore_errors=True)


def fuzz(args: argparse.Namespace, p: argparse.ArgumentParser, seeds_dir: str, seeds: Dict[str, bytes],
         tolerated: set) -> int:
    if args.replay is not None:
        jobs = []
        for f in args.replay:
            target = os.path.basename(os.path.dirname(os.path.abspath(f)))
            if target not in TARGETS:
                p.error(f"{f}: its folder must be one of {', '.join(TARGETS)}")
            jobs.append(("file", target, os.path.abspath(f)))
    else:
        weights = {k: float(v) for k, v in (kv.split("=") for kv in args.mix.split(","))}
        counts = split_cases(args.cases, weights)
        per = [[("case", t, i) for i in range(n)] for t, n in counts.items()]
        jobs = [j for group in zip(*[g + [None] * (max(map(len, per)) - len(g)) for g in per]) for j in group if j]

    counts_by: Dict[str, collections.Counter] = collections.defaultdict(collections.Counter)
    found: List[str] = []
    slowest: Dict[str, float] = collections.defaultdict(float)
    bad_total = 0

    def on_result(job, outcome, detail, seconds):
        nonlocal bad_total
        _, target, arg = job
        counts_by[target][outcome] += 1
        slowest[target] = max(slowest[target], seconds)
        if args.verbose:
            print(f"{target:8s} {outcome:9s} {arg}  {detail}", flush=True)
        if outcome not in FAILURES:
            return
        where = arg
        if args.keep and job[0] == "case":
            data, ext = make_case(target, args.seed, arg, seeds)
            os.makedirs(os.path.join(args.keep, target), exist_ok=True)
            where = os.path.join(args.keep, target, f"{outcome}-s{args.seed}-{arg}.{ext}")
            with open(where, "wb") as fh:
                fh.write(data)
        if (target, outcome) not in tolerated:
            bad_total += 1
        found.append(f"{target:8s} {outcome:9s} {where}  {detail}")

    t0 = time.monotonic()
    run_jobs(jobs, seeds_dir, args.seed, args.workers, args.timeout, on_result)
    elapsed = time.monotonic() - t0

    cols = ["accepted", "refused"] + list(FAILURES)
    print(f"{'target':8s} {'cases':>7s} " + " ".join(f"{c:>9s}" for c in cols) + f" {'slowest':>9s}")
    for t in TARGETS:
        c = counts_by.get(t)
        if c:
            print(f"{t:8s} {sum(c.values()):7d} " + " ".join(f"{c[k]:9d}" for k in cols) + f" {slowest[t]:8.2f}s")
    total = sum(sum(c.values()) for c in counts_by.values())
    print(f"{total} cases in {elapsed:.1f} s with {args.workers} workers: {total / max(elapsed, 1e-9):.0f} cases/s "
          f"(seed {args.seed})")
    for line in found:
        print(line)
    if found and args.keep:
        print(f"failing inputs kept in {args.keep}; copy them to tests/fuzz/corpus/<target>/ as regression cases")
    return 1 if bad_total else 0


if __name__ == "__main__":
    sys.exit(main())
