"""A batch spec (TOML or JSON) checked field by field and expanded into runs, each named by a hash.

Every field is checked before any work starts; a bad one is refused with its place named
(``batch.toml: solvers[1] must be one of 'keyframe', 'physics', 'blend', not 'phisics'``). A run is
one scene (a file, or a sampled course with its seed) animated with one solver configuration at one
frame rate; its id is the SHA-256 of everything that decides its output files, so the same spec
gives the same ids and the same file names on every machine.
"""

from __future__ import annotations

import dataclasses
import difflib
import glob
import hashlib
import itertools
import json
import math
import os
import re
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import brachiate

SOLVERS = ("keyframe", "physics", "blend")
PRESETS = ("lethargic", "normal", "vigorous")
FORMATS = ("glb", "gltf", "bvh", "csv", "json", "usda", "usdc", "usdz")
USD_FORMATS = ("usda", "usdc", "usdz")
HANDS = ("left", "right")
ALGORITHMS = ("astar", "dijkstra")
MAX_SEEDS = 10_000_000

# Top-level fields: name -> what it holds (for messages and the docs).
TOP_FIELDS = {
    "output": "folder for the outputs and the manifest (relative to the spec file)",
    "scenes": "array of scene sources: {files = [...]} or {sample = {...}, seeds = ...}",
    "solvers": "array of 'keyframe', 'physics', 'blend' (default ['keyframe'])",
    "presets": "physics presets for physics and blend runs (default ['normal'])",
    "weights": "blend weights in [0, 1] for blend runs (default [0.5])",
    "fps": "frame rates in [1, 1000] (default [60])",
    "formats": "output formats: glb, gltf, bvh, csv, json, usda, usdc, usdz (default ['glb']; [] for the manifest only)",
    "settle": "seconds the gibbon hangs at the goal (default 1.5)",
    "first_hand": "'left' or 'right' (default 'left')",
    "algorithm": "'astar' or 'dijkstra' (default 'astar')",
    "workers": "local cluster size (default: this machine's cores)",
}
SCENE_FIELDS = ("name", "files", "sample", "seeds", "regenerate")
SAMPLE_FIELDS = ("box_min", "box_max", "cell_size", "empty_probability", "jitter", "handhold_radius")
SAMPLE_DEFAULTS: Dict[str, Any] = {"box_min": (0.0, 0.0, 3.0), "box_max": (16.0, 5.0, 6.0), "cell_size": 0.9,
                                   "empty_probability": 0.0, "jitter": 1.0, "handhold_radius": 0.03}


class SpecError(brachiate.InvalidArgument):
    """A batch spec that cannot run: the message names the file and the field."""


@dataclasses.dataclass(frozen=True)
class Run:
    """One run: a scene, a solver configuration, a frame rate, the formats to write.

    ``inputs`` is what the id hashes (and what the manifest records); ``scene_text`` carries a
    scene file's JSON to the worker, so a worker needs no access to the spec's folder."""

    id: str
    index: int
    label: str
    inputs: Mapping[str, Any]
    folder: str
    scene_text: Optional[str] = None

    @property
    def stem(self) -> str:
        return f"{self.label}-{self.id[:12]}"

    def outputs(self) -> List[str]:
        """The file names this run writes into ``folder`` (one per format, in the spec's order)."""
        return [f"{self.stem}.{fmt}" for fmt in self.inputs["formats"]]


@dataclasses.dataclass(frozen=True)
class Spec:
    source: str
    folder: str
    runs: Tuple[Run, ...]
    workers: Optional[int]
    duplicates: int  # runs the spec lists twice (same id): run once


def _excerpt(value: Any, limit: int = 40) -> str:
    text = repr(value)
    return text if len(text) <= limit else text[:limit] + "..."


class _Checker:
    """Field checks that raise SpecError naming ``source: place``."""

    def __init__(self, source: str) -> None:
        self.source = source

    def fail(self, where: str, problem: str) -> SpecError:
        return SpecError(f"{self.source}: {where} {problem}" if where else f"{self.source}: {problem}")

    def table(self, v: Any, where: str, allowed: Sequence[str]) -> Dict[str, Any]:
        if not isinstance(v, dict):
            raise self.fail(where or "the spec", f"must be a table (an object), not {_excerpt(v)}")
        for k in v:
            if k not in allowed:
                near = difflib.get_close_matches(str(k), allowed, n=1)
                hint = f" (did you mean {near[0]!r}?)" if near else f"; the fields are {', '.join(allowed)}"
                raise self.fail(f"{where}.{k}" if where else str(k), f"is not a field of {where or 'a batch spec'}{hint}")
        return v

    def number(self, v: Any, where: str, lo: float, hi: float, lo_open: bool = False) -> float:
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            raise self.fail(where, f"must be a number, not {_excerpt(v)}")
        if v < lo or v > hi or (lo_open and v == lo):
            low = f"above {lo:g}" if lo_open else f"at least {lo:g}"
            raise self.fail(where, f"must be {low} and at most {hi:g}, not {v!r}")
        return float(v)

    def integer(self, v: Any, where: str, lo: int, hi: int) -> int:
        if isinstance(v, bool) or not isinstance(v, int):
            raise self.fail(where, f"must be an integer, not {_excerpt(v)}")
        if not lo <= v <= hi:
            raise self.fail(where, f"must be from {lo} to {hi}, not {v}")
        return v

    def choice(self, v: Any, where: str, choices: Sequence[str]) -> str:
        if v not in choices or not isinstance(v, str):
            names = ", ".join(repr(c) for c in choices)
            raise self.fail(where, f"must be one of {names}, not {_excerpt(v)}")
        return v

    def many(self, v: Any, where: str, default: List[Any], one: Any, allow_empty: bool = False) -> List[Any]:
        """An array of values (a single value is an array of one), each checked by ``one(v, where)``."""
        if v is None:
            return default
        items = v if isinstance(v, list) else [v]
        if not items and not allow_empty:
            raise self.fail(where, "is empty; give at least one value or leave the field out")
        out = [one(x, f"{where}[{i}]" if isinstance(v, list) else where) for i, x in enumerate(items)]
        seen = set()
        for i, x in enumerate(out):
            if x in seen:
                raise self.fail(f"{where}[{i}]", f"repeats {x!r}")
            seen.add(x)
        return out

    def text(self, v: Any, where: str) -> str:
        if not isinstance(v, str) or not v:
            raise self.fail(where, f"must be a file name or a glob, not {_excerpt(v)}")
        return v

    def triple(self, v: Any, where: str) -> Tuple[float, float, float]:
        if not isinstance(v, list) or len(v) != 3:
            raise self.fail(where, f"must be three numbers [x, y, z], not {_excerpt(v)}")
        x, y, z = (self.number(c, f"{where}[{i}]", -1e6, 1e6) for i, c in enumerate(v))
        return x, y, z


def read_spec(spec: Union[str, os.PathLike, Mapping[str, Any]]) -> Tuple[Dict[str, Any], str, str]:
    """(the spec as a dict, its name for messages, the folder its relative paths start from)."""
    if isinstance(spec, Mapping):
        return dict(spec), "spec", os.getcwd()
    path = os.fspath(spec)
    try:
        with open(path, "rb") as fh:
            data = fh.read()
    except FileNotFoundError:
        raise SpecError(f"{path}: no such file") from None
    except IsADirectoryError:
        raise SpecError(f"{path}: is a folder; name a .toml or .json batch spec") from None
    except OSError as e:
        raise SpecError(f"{path}: cannot be read ({e.strerror or e})") from None
    base = os.path.dirname(os.path.abspath(path))
    if path.lower().endswith(".json"):
        from .cli import _parse_json  # the JSON reader of `info`: line and column, duplicates refused

        try:
            doc = _parse_json(path, data)
        except brachiate.SceneError as e:
            raise SpecError(str(e)) from None
    elif path.lower().endswith(".toml"):
        try:
            import tomllib  # Python 3.11 on; `import brachiate` works without it
        except ImportError:
            raise SpecError(f"{path}: reading TOML needs Python 3.11 or later; write the spec as JSON") from None
        try:
            doc = tomllib.loads(data.decode("utf-8"))
        except UnicodeDecodeError as e:
            raise SpecError(f"{path}: is not UTF-8 text (byte offset {e.start})") from None
        except tomllib.TOMLDecodeError as e:
            raise SpecError(f"{path}: is not valid TOML: {e}") from None
    else:
        raise SpecError(f"{path}: a batch spec is a .toml or a .json file")
    if not isinstance(doc, dict):
        raise SpecError(f"{path}: must hold a table (an object) at the top level")
    return doc, path, base


def _label(text: str) -> str:
    """A file-name-safe label: letters, digits, '.', '_' and '-' only."""
    return re.sub(r"[^A-Za-z0-9._-]+", "_", text).strip("._") or "scene"


def _seeds(c: _Checker, v: Any, where: str) -> List[int]:
    if isinstance(v, dict):
        c.table(v, where, ("first", "count"))
        if "count" not in v:
            raise c.fail(where, "needs count (and first, default 1): seeds = {first = 1, count = 100}")
        first = c.integer(v.get("first", 1), f"{where}.first", 0, 2**31 - 1)
        count = c.integer(v["count"], f"{where}.count", 1, MAX_SEEDS)
        if first + count - 1 > 2**32 - 1:
            raise c.fail(where, "runs past seed 4294967295")
        return list(range(first, first + count))
    if isinstance(v, list) and len(v) > MAX_SEEDS:
        raise c.fail(where, f"lists more than {MAX_SEEDS:,} seeds")
    return c.many(v, where, [], lambda x, w: c.integer(x, w, 0, 2**32 - 1))


def _grid(c: _Checker, table: Dict[str, Any], where: str) -> List[Dict[str, Any]]:
    """Every combination of the sampler parameters given as arrays (a grid), in field order."""
    axes: List[List[Any]] = []
    for k in SAMPLE_FIELDS:
        w = f"{where}.{k}"
        v = table.get(k)
        if k in ("box_min", "box_max"):
            if v is None:
                values: List[Any] = [SAMPLE_DEFAULTS[k]]
            elif isinstance(v, list) and v and all(isinstance(x, list) for x in v):
                values = c.many(v, w, [], c.triple)
            else:
                values = [c.triple(v, w)]
        elif k == "cell_size":
            values = c.many(v, w, [SAMPLE_DEFAULTS[k]], lambda x, ww: c.number(x, ww, 0.05, 100.0))
        elif k == "empty_probability":
            values = c.many(v, w, [SAMPLE_DEFAULTS[k]], lambda x, ww: c.number(x, ww, 0.0, 0.95))
        elif k == "jitter":
            values = c.many(v, w, [SAMPLE_DEFAULTS[k]], lambda x, ww: c.number(x, ww, 0.0, 1.0))
        else:
            values = c.many(v, w, [SAMPLE_DEFAULTS[k]], lambda x, ww: c.number(x, ww, 0.0, 1.0, lo_open=True))
        axes.append(values)
    points = [dict(zip(SAMPLE_FIELDS, combo)) for combo in itertools.product(*axes)]
    for p in points:
        lo, hi = p["box_min"], p["box_max"]
        for axis in range(3):
            if hi[axis] <= lo[axis]:
                raise c.fail(f"{where}.box_max[{axis}]", f"({hi[axis]:g}) must be above box_min[{axis}] ({lo[axis]:g})")
        cells = math.prod(max(1, math.ceil((hi[a] - lo[a]) / p["cell_size"])) for a in range(3))
        if cells > 2_000_000:
            raise c.fail(f"{where}.cell_size", f"{p['cell_size']:g} m makes {cells:,} cells in the box; "
                                               f"at most 2,000,000 (a larger cell, or a smaller box)")
    return points


def _scene_sources(c: _Checker, doc: Dict[str, Any], base: str) -> List[Tuple[str, Dict[str, Any], Optional[str]]]:
    """[(label, scene inputs, scene JSON text or None)] for every scene the spec names, in order."""
    scenes = doc.get("scenes")
    if scenes is None:
        raise c.fail("", "has no scenes; add [[scenes]] with files = [...] or sample = {...} and seeds")
    if isinstance(scenes, dict):
        scenes = [scenes]
    if not isinstance(scenes, list) or not scenes:
        raise c.fail("scenes", "must be a non-empty array of tables ([[scenes]] in TOML)")
    out: List[Tuple[str, Dict[str, Any], Optional[str]]] = []
    for i, entry in enumerate(scenes):
        where = f"scenes[{i}]"
        c.table(entry, where, SCENE_FIELDS)
        name = entry.get("name")
        if name is not None and (not isinstance(name, str) or not name.strip()):
            raise c.fail(f"{where}.name", f"must be a non-empty string, not {_excerpt(name)}")
        if ("files" in entry) == ("sample" in entry):
            raise c.fail(where, "needs either files = [...] (scene files or globs) or sample = {...} with seeds")
        if "files" in entry:
            for k in ("seeds", "regenerate"):
                if k in entry:
                    raise c.fail(f"{where}.{k}", "applies to sampled scenes only (sample = {...})")
            patterns = c.many(entry["files"], f"{where}.files", [], c.text)
            seen: set = set()
            for j, pattern in enumerate(patterns):
                w = f"{where}.files[{j}]" if isinstance(entry["files"], list) else f"{where}.files"
                full = pattern if os.path.isabs(pattern) else os.path.join(base, pattern)
                matches = sorted(glob.glob(full, recursive=True)) if glob.has_magic(pattern) else [full]
                matches = [m for m in matches if os.path.isfile(m)]
                if not matches:
                    raise c.fail(f"{w}:", f"{pattern!r} {'matches no file' if glob.has_magic(pattern) else 'is not a file'}"
                                    f" (looked in {os.path.dirname(full) or '.'})")
                for m in matches:
                    m = os.path.abspath(m)
                    if m in seen:
                        continue
                    seen.add(m)
                    try:
                        with open(m, "rb") as fh:
                            data = fh.read()
                    except OSError as e:
                        raise c.fail(f"{w}:", f"{m}: cannot be read ({e.strerror or e})") from None
                    stem = os.path.splitext(os.path.basename(m))[0]
                    label = _label(f"{name}-{stem}" if name else stem)
                    inputs = {"scene_file": os.path.relpath(m, base), "scene_sha256": hashlib.sha256(data).hexdigest()}
                    out.append((label, inputs, data.decode("utf-8", "replace")))
        else:
            sample = c.table(entry["sample"], f"{where}.sample", SAMPLE_FIELDS)
            if "seeds" not in entry:
                raise c.fail(where, "samples courses but has no seeds; add seeds = {first = 1, count = 100}")
            seeds = _seeds(c, entry["seeds"], f"{where}.seeds")
            regenerate = c.integer(entry.get("regenerate", 1), f"{where}.regenerate", 1, 1000)
            points = _grid(c, sample, f"{where}.sample")
            for g, point in enumerate(points):
                params = {k: list(v) if isinstance(v, tuple) else v for k, v in point.items()}
                grid = f"-g{g}" if len(points) > 1 else ""
                for seed in seeds:
                    label = _label(f"{name or 'sample'}{grid}-s{seed}")
                    out.append((label, {"sample": params, "seed": seed, "regenerate": regenerate}, None))
    return out


def _solver_configs(c: _Checker, doc: Dict[str, Any]) -> List[Dict[str, Any]]:
    solvers = c.many(doc.get("solvers"), "solvers", ["keyframe"], lambda x, w: c.choice(x, w, SOLVERS))
    presets = c.many(doc.get("presets"), "presets", ["normal"], lambda x, w: c.choice(x, w, PRESETS))
    weights = c.many(doc.get("weights"), "weights", [0.5], lambda x, w: c.number(x, w, 0.0, 1.0))
    configs: List[Dict[str, Any]] = []
    for s in solvers:
        if s == "keyframe":
            configs.append({"solver": s, "preset": None, "weight": None})
        elif s == "physics":
            configs += [{"solver": s, "preset": p, "weight": None} for p in presets]
        else:
            configs += [{"solver": s, "preset": p, "weight": w} for p in presets for w in weights]
    return configs


def run_id(inputs: Mapping[str, Any]) -> str:
    """SHA-256 (hex) of the run's inputs as canonical JSON, with the package version."""
    text = json.dumps({"brachiate": brachiate.__version__, **inputs}, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()


def load(spec: Union[str, os.PathLike, Mapping[str, Any]]) -> Spec:
    """Reads and checks a spec (a .toml or .json file, or a dict) and expands it into its runs.

    Raises SpecError naming the field for anything wrong, before any work is done."""
    doc, source, base = read_spec(spec)
    c = _Checker(source)
    c.table(doc, "", tuple(TOP_FIELDS))
    output = doc.get("output")
    if not isinstance(output, str) or not output:
        raise c.fail("output" if "output" in doc else "", "must name the output folder: output = \"out/batch\""
                     if "output" not in doc else f"must be a folder name, not {_excerpt(output)}")
    folder = os.path.abspath(output if os.path.isabs(output) else os.path.join(base, output))
    if os.path.exists(folder) and not os.path.isdir(folder):
        raise c.fail("output", f"{output!r} is a file, not a folder")
    fps_list = c.many(doc.get("fps"), "fps", [60.0], lambda x, w: c.number(x, w, 1.0, 1000.0))
    formats = c.many(doc.get("formats"), "formats", ["glb"], lambda x, w: c.choice(x, w, FORMATS), allow_empty=True)
    settle = c.number(doc.get("settle", 1.5), "settle", 0.0, 60.0)
    first_hand = c.choice(doc.get("first_hand", "left"), "first_hand", HANDS)
    algorithm = c.choice(doc.get("algorithm", "astar"), "algorithm", ALGORITHMS)
    workers = None if doc.get("workers") is None else c.integer(doc["workers"], "workers", 1, 4096)
    configs = _solver_configs(c, doc)
    usd = [f for f in formats if f in USD_FORMATS]
    if usd:
        try:
            brachiate.usd.require_usd()
        except brachiate.MissingDependency as e:
            raise c.fail(f"formats[{formats.index(usd[0])}]", f"{usd[0]!r}: {e}") from None
    sources = _scene_sources(c, doc, base)

    runs: List[Run] = []
    seen: set = set()
    duplicates = 0
    for (label, scene, text), fps, config in itertools.product(sources, fps_list, configs):
        inputs = {**scene, **config, "fps": fps, "settle": settle, "first_hand": first_hand, "algorithm": algorithm,
                  "formats": list(formats)}
        rid = run_id(inputs)
        if rid in seen:
            duplicates += 1
            continue
        seen.add(rid)
        parts = [label, config["solver"]]
        if config["preset"] is not None:
            parts.append(config["preset"])
        if config["weight"] is not None:
            parts.append(f"w{config['weight']:g}")
        parts.append(f"{fps:g}fps")
        runs.append(Run(id=rid, index=len(runs), label=_label("-".join(parts)), inputs=inputs, folder=folder,
                        scene_text=text))
    return Spec(source=source, folder=folder, runs=tuple(runs), workers=workers, duplicates=duplicates)


__all__ = ["FORMATS", "PRESETS", "SOLVERS", "Run", "Spec", "SpecError", "load", "read_spec", "run_id"]
