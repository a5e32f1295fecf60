"""The ``brachiate`` command line: sample, plan, animate, export, render, info, validate, batch,
forest, geometry.

Exit codes: 0 done; 1 a bad input file, value or output (one line on stderr); 2 a command-line
usage error, or a goal out of reach; 3 a swing missed its hold (the files are still written).
"""

from __future__ import annotations

import argparse
import json
import math
import os
import struct
import sys
import tempfile
import textwrap
import time
from typing import Any, Dict, List, NoReturn, Optional, Sequence, Tuple

import brachiate

from .progress import Bar, Busy

EXIT_ERROR = 1
EXIT_USAGE = 2
EXIT_NO_PATH = 2
EXIT_MISSED = 3

EXPORT_FORMATS = ("glb", "gltf", "bvh", "csv", "json", "usda", "usdc", "usdz", "usd")
USD_FORMATS = ("usda", "usdc", "usdz", "usd")


class _Parser(argparse.ArgumentParser):
    """argparse, but a usage error is one line (the usage text stays behind --help)."""

    def error(self, message: str) -> NoReturn:
        self.exit(EXIT_USAGE, f"{self.prog}: {message} (see {self.prog} --help)\n")


def _triple(text: str) -> Tuple[float, float, float]:
    parts = text.split(",")
    try:
        if len(parts) == 3:
            x, y, z = (float(p) for p in parts)
            return x, y, z
    except ValueError:
        pass
    raise argparse.ArgumentTypeError(f"expected X,Y,Z (three numbers), got {text!r}")


def _weights(text: str) -> List[float]:
    try:
        return [float(w) for w in text.split(",")]
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected comma-separated numbers in [0, 1] such as 0,0.5,1, got {text!r}") from None


# --- gaits (issue 14): per-swing gaits, as --weights are per-swing weights
_GAITS = ("continuous", "ricochetal", "auto")


def _gaits(text: str) -> List[str]:
    gaits = [g.strip() for g in text.split(",")]
    for i, g in enumerate(gaits):
        if g not in _GAITS:
            raise argparse.ArgumentTypeError(f"gait {i} is {g!r}; each gait is continuous, ricochetal or auto "
                                             f"(comma separated, one per swing), got {text!r}")
    return gaits
# --- end gaits


def _size(text: str) -> Tuple[int, int]:
    try:
        w, h = (int(v) for v in text.lower().split("x"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected WIDTHxHEIGHT such as 1280x720, got {text!r}") from None
    return w, h


def _parent_dir(path: str) -> None:
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)


def _check_writable(path: str) -> None:
    """Refuses an output that cannot be written, before any work or any other file is written.

    Tries a temporary file in the nearest folder that exists (the one the output's missing folders
    would be made in): permissions, a read-only disk and a file in the way all show up as they
    will when the output is written."""
    target = os.path.abspath(path)
    if os.path.isdir(target):
        raise brachiate.IoError(f"{path}: is a folder; name a file to write")
    folder = os.path.dirname(target)
    while not os.path.exists(folder):
        folder = os.path.dirname(folder)
    if not os.path.isdir(folder):
        raise brachiate.IoError(f"{path}: cannot be written: {folder} is a file, not a folder")
    try:
        fd, probe = tempfile.mkstemp(dir=folder, prefix=".brachiate-check-")
    except OSError as e:
        raise brachiate.IoError(f"{path}: cannot be written in {folder}: {e.strerror or e}") from None
    os.close(fd)
    os.unlink(probe)


def _format_of(path: str, forced: Optional[str]) -> str:
    if forced:
        return forced
    ext = path.lower().rsplit(".", 1)[-1] if "." in os.path.basename(path) else ""
    if ext not in EXPORT_FORMATS:
        raise brachiate.InvalidArgument(f"{path}: cannot tell the format from the extension; "
                                        f"use .glb, .gltf, .bvh, .csv, .json, .usda, .usdc or .usdz, or --format")
    return ext


def _cmd_sample(args: argparse.Namespace) -> int:
    _check_writable(args.out)
    t0 = time.perf_counter()
    with Busy(f"sampling (up to {args.regenerate} seeds)"):
        r = brachiate.sample_until_path(
            box_min=args.box_min,
            box_max=args.box_max,
            cell_size=args.cell,
            empty_probability=args.empty,
            seed=args.seed,
            max_attempts=args.regenerate,
        )
    scene = r.scene
    _parent_dir(args.out)
    scene.save(args.out)
    dt = time.perf_counter() - t0
    if not r.ok:
        print(f"brachiate: wrote {args.out}, but {r.result.no_path.message} "
              f"(tried seeds {args.seed}..{r.seed})", file=sys.stderr)
        return EXIT_NO_PATH
    assert r.result.path is not None
    print(f"sampled {len(scene)} handholds with seed {r.seed} ({r.attempts} attempt(s)), "
          f"path of {r.result.path.swing_count} swings; wrote {args.out} in {dt:.2f} s")
    return 0


def _cmd_plan(args: argparse.Namespace) -> int:
    if args.out:
        _check_writable(args.out)
    t0 = time.perf_counter()
    scene = brachiate.Scene.load(args.scene)
    t1 = time.perf_counter()
    with Busy("building the reach graph"):
        # --- gait (issue 14): auto and ricochetal add flight edges up to gibbon.leap_limit
        if args.gait != "continuous":
            graph = brachiate.flight_graph(scene, max_gap=args.max_gap)
        else:
            graph = brachiate.ReachGraph(scene, max_gap=args.max_gap)
    t2 = time.perf_counter()
    with Busy("planning"):
        result = brachiate.plan_result(graph, scene.start, scene.goal, algorithm=args.algorithm)
    t3 = time.perf_counter()
    print(f"scene      {args.scene}")
    print(f"handholds  {len(scene)}")
    print(f"edges      {graph.edge_count} (max gap {graph.max_gap:.2f} m = 2 x arm length "
          f"{scene.gibbon.arm_length:.2f} m)" if args.max_gap is None else
          f"edges      {graph.edge_count} (max gap {graph.max_gap:.2f} m)")
    if not result.ok:
        print(f"brachiate: {result.no_path.message}", file=sys.stderr)
        return EXIT_NO_PATH
    path = result.path
    assert path is not None
    print(f"path       {len(path)} handholds, {path.swing_count} swings, {path.length:.2f} m "
          f"(start {scene.start} -> goal {scene.goal}, {args.algorithm})")
    if args.gait != "continuous":  # --- gait (issue 14)
        flights = path.swing_count if args.gait == "ricochetal" else path.flight_count
        print(f"gait       {args.gait}: {flights} of {path.swing_count} swings fly "
              f"({graph.flight_edge_count} flight edges up to {graph.leap_limit:.2f} m)")
    print(f"time       load {1e3 * (t1 - t0):.1f} ms, graph {1e3 * (t2 - t1):.1f} ms, "
          f"plan {1e3 * (t3 - t2):.2f} ms")
    if args.out:
        scene.path = list(path.handholds)
        _parent_dir(args.out)
        scene.save(args.out)
        print(f"wrote      {args.out} (the scene with its planned path)")
    return 0


def _solver(args: argparse.Namespace) -> brachiate.SwingSolver:
    if args.solver == "keyframe":
        return brachiate.KeyframeSolver()
    if args.solver == "physics":
        return brachiate.PhysicsSolver(args.preset)
    return brachiate.BlendSolver(physics=brachiate.PhysicsSolver(args.preset))


def _path_of(scene: brachiate.Scene, args: argparse.Namespace) -> Tuple[Optional[List[int]], str]:
    """The scene's stored path (from `brachiate plan --out`), or a new plan; (None, message) if none."""
    if scene.path is not None and not args.replan:
        return list(scene.path), "the scene's stored path"
    with Busy("planning"):
        result = brachiate.plan_result(scene, algorithm=args.algorithm, gait=getattr(args, "gait", "continuous"))
    if not result.ok:
        return None, result.no_path.message
    assert result.path is not None
    return [int(i) for i in result.path.handholds], "planned"


def _animation(args: argparse.Namespace) -> Tuple[Optional[brachiate.Scene], Optional[brachiate.Animation], int]:
    """Loads, plans (unless the scene holds a path) and animates; prints the one-line summary."""
    t0 = time.perf_counter()
    scene = brachiate.Scene.load(args.scene)
    path, how = _path_of(scene, args)
    if path is None:
        print(f"brachiate: {how}", file=sys.stderr)
        return None, None, EXIT_NO_PATH
    solver = _solver(args)
    with Busy(f"animating {len(path) - 1} swings ({solver.name})"):
        anim = brachiate.animate(scene, path, solver, fps=args.fps, first_leading=args.first_hand,
                                 weights=args.weights or [], default_weight=args.weight,
                             gaits=getattr(args, "gaits", None),
                             default_gait=getattr(args, "gait", "continuous"))  # issue 14
    t1 = time.perf_counter()
    durations = [s.duration for s in anim.swings] or [0.0]
    print(f"animated   {len(anim.swings)} swings ({how}) with the {solver.name} solver: {anim.frame_count} frames "
          f"at {args.fps:g} fps, {anim.end_time:.2f} s (swings {min(durations):.2f}-{max(durations):.2f} s) "
          f"in {1e3 * (t1 - t0):.0f} ms")
    stats = brachiate.flight_stats(anim)  # --- gait (issue 14)
    if stats.flights:
        print(f"flights    {stats.flights} of {stats.swings} swings, {100 * stats.flight_fraction:.0f}% of the time "
              f"in the air, {stats.speed:.2f} m/s along the holds")
    return scene, anim, 0


def _write(anim: brachiate.Animation, scene: brachiate.Scene, outs: Sequence[str], args: argparse.Namespace) -> None:
    forced = getattr(args, "format", None)
    formats = [_format_of(out, forced) for out in outs]  # refuse a bad name before writing anything
    bar = Bar("exporting")
    mesh = None  # issue 16: the scene's geometry, loaded once for every glTF --out with --mesh
    for i, (out, fmt) in enumerate(zip(outs, formats)):
        bar(i, len(outs))
        _parent_dir(out)
        if fmt in ("glb", "gltf"):
            if forced and not out.lower().endswith("." + fmt):
                raise brachiate.InvalidArgument(f"{out}: a {fmt} file must end in .{fmt} (the exporter picks "
                                                f"binary or JSON by the extension)")
            # --- branch mesh (issue 16): --mesh adds the scene's geometry as bark, bending at its holds
            if getattr(args, "mesh", False) and mesh is None:
                if not scene.geometry:
                    raise brachiate.InvalidArgument(f"{args.scene}: --mesh, but the scene stands in no mesh")
                mesh = scene.load_geometry(args.scene)
            # --- end branch mesh
            brachiate.export_gltf(anim, out, scene, handholds=not getattr(args, "no_handholds", False),
                                  path_only=getattr(args, "path_only", False),
                                  skinned=not getattr(args, "rigid", False), geometry=mesh)
        elif fmt in USD_FORMATS:
            if forced and not out.lower().endswith("." + fmt):
                raise brachiate.InvalidArgument(f"{out}: a {fmt} file must end in .{fmt} (usd-core picks "
                                                f"text, binary or package by the extension)")
            written = brachiate.export_usd(anim, out, scene, separate_animation=getattr(args, "anim_layer", False),
                                           handholds=not getattr(args, "no_handholds", False),
                                           path_only=getattr(args, "path_only", False))
            for layer in written[1:]:
                print(f"wrote      {layer} (the animation layer {out} references, "
                      f"{os.path.getsize(layer) / 1024:.0f} KiB)")
        elif fmt == "bvh":  # with the scene: its compliant holds' tracks too (none: the same file)
            brachiate.export_bvh(anim, scene, out)
        elif fmt == "csv":
            brachiate.export_csv(anim, scene, out)
        else:
            brachiate.export_json(anim, scene, out)
        bar(i + 1, len(outs))
        print(f"wrote      {out} ({fmt}, {os.path.getsize(out) / 1024:.0f} KiB)")


def _finish(anim: brachiate.Animation) -> int:
    if not anim.complete:
        print(f"brachiate: {anim.swings[-1].diagnostics.message}", file=sys.stderr)
        return EXIT_MISSED
    return 0


def _cmd_animate(args: argparse.Namespace) -> int:
    """`animate` and `export`: export has --format and needs an --out, animate may have none."""
    outs = args.out or []
    for out in outs:
        _format_of(out, getattr(args, "format", None))  # a bad name is refused before the solve
    if any(_format_of(out, getattr(args, "format", None)) in USD_FORMATS for out in outs):
        brachiate.usd.require_usd()  # no usd-core: say how to get it before the solve
    for out in outs:
        _check_writable(out)  # so no --out is written when a later one cannot be
    scene, anim, code = _animation(args)
    if anim is None or scene is None:
        return code
    _write(anim, scene, outs, args)
    return _finish(anim)


RENDER_KINDS = ".png (a still), .mp4 (a video) or a folder of PNG frames (a name without an extension)"


def _render_kind(out: str) -> str:
    """png, mp4 or folder; anything else is refused before rendering (r.gif was a folder of PNGs)."""
    lower = out.lower()
    if lower.endswith(".png"):
        return "png"
    if lower.endswith(".mp4"):
        return "mp4"
    ext = os.path.splitext(os.path.basename(out.rstrip("/")))[1]
    if ext and not os.path.isdir(out):
        raise brachiate.InvalidArgument(f"{out}: render writes {RENDER_KINDS}, not {ext}")
    if os.path.exists(out) and not os.path.isdir(out):
        raise brachiate.IoError(f"{out}: is a file; a PNG sequence goes into a folder")
    return "folder"


def _cmd_render(args: argparse.Namespace) -> int:
    from . import view

    kind = _render_kind(args.out)
    if kind == "folder":
        _check_writable(os.path.join(args.out, "frame_00000.png"))
    else:
        _check_writable(args.out)
    scene = brachiate.Scene.load(args.scene)
    result = brachiate.plan_result(scene)
    if not result.ok:
        print(f"brachiate: {result.no_path.message}", file=sys.stderr)
        return EXIT_NO_PATH
    assert result.path is not None
    scene.path = [int(i) for i in result.path.handholds]
    anim = brachiate.animate(scene, result.path, fps=args.fps)
    w, h = args.size
    out = args.out
    _parent_dir(out)
    if kind == "mp4":
        view.render_mp4(scene, anim, out, fps=args.fps, width=w, height=h, camera=args.camera)
    elif kind == "png":
        view.save_png(view.render(scene, anim, time=args.time, width=w, height=h, camera=args.camera), out)
    else:
        view.render_pngs(scene, anim, out, fps=args.fps, width=w, height=h, camera=args.camera)
    print(f"wrote      {out}")
    return 0


def _scene_info(scene: brachiate.Scene) -> Dict[str, Any]:
    pos = scene.positions
    lo, hi = pos.min(axis=0), pos.max(axis=0)
    return {
        "kind": "scene",
        "handholds": len(scene),
        "start": scene.start,
        "goal": scene.goal,
        "extent_m": [round(float(v), 3) for v in (hi - lo)],
        "arm_length_m": scene.gibbon.arm_length,
        "mass_kg": scene.gibbon.mass,
        "planned_path": None if scene.path is None else len(scene.path),
    }


# The readers of `info` refuse with the place named, like the scene reader, and with the same
# nesting limit; any other failure of a reader on a broken file is still a brachiate error.
MAX_JSON_NESTING = 64
MAX_INFO_BYTES = 1 << 30
_READER_ERRORS = (KeyError, TypeError, ValueError, IndexError, AttributeError, OverflowError, ZeroDivisionError,
                  RecursionError, struct.error)


def _excerpt(value: Any, limit: int = 40) -> str:
    text = value if isinstance(value, str) else repr(value)
    text = text.encode("utf-8", "backslashreplace").decode("utf-8")
    return text if len(text) <= limit else f"{text[:limit]}... ({len(text)} characters)"


def _refuse_constant(name: str) -> NoReturn:
    raise ValueError(f"{name} is not JSON; write numbers")


def _no_duplicates(pairs: List[Tuple[str, Any]]) -> Dict[str, Any]:
    doc: Dict[str, Any] = {}
    for k, v in pairs:
        if k in doc:
            raise ValueError(f"the field {_excerpt(k)!r} appears twice; each field may be given once")
        doc[k] = v
    return doc


def _nesting(doc: Any) -> int:
    deepest, todo = 0, [(doc, 1)]
    while todo:
        v, d = todo.pop()
        if isinstance(v, (list, dict)):
            deepest = max(deepest, d)
            todo.extend((c, d + 1) for c in (v.values() if isinstance(v, dict) else v))
    return deepest


def _parse_json(path: str, data: bytes) -> Any:
    """JSON text (UTF-8) as Python values; SceneError naming the line and column otherwise."""
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as e:
        raise brachiate.SceneError(f"{path}: is not valid JSON: byte 0x{data[e.start]:02x} at offset {e.start} "
                                   f"is not UTF-8 (JSON is UTF-8 text)") from None
    try:
        doc = json.loads(text, object_pairs_hook=_no_duplicates, parse_constant=_refuse_constant)
    except json.JSONDecodeError as e:
        raise brachiate.SceneError(f"{path}: is not valid JSON at line {e.lineno}, column {e.colno}: {e.msg}") from None
    except RecursionError:
        raise brachiate.SceneError(f"{path}: is nested deeper than {MAX_JSON_NESTING} levels") from None
    except ValueError as e:
        raise brachiate.SceneError(f"{path}: is not valid JSON: {_excerpt(str(e), 120)}") from None
    if _nesting(doc) > MAX_JSON_NESTING:
        raise brachiate.SceneError(f"{path}: is nested deeper than {MAX_JSON_NESTING} levels")
    return doc


class _Bad(ValueError):
    """A field of a file `info` reads that is missing or of the wrong type; the reader says which file kind."""


_KIND_NAMES = {list: "an array", dict: "an object", str: "a string", int: "an integer", float: "a number",
               bool: "a boolean"}


def _field(doc: Any, key: str, kind: type, where: str, default: Any = None) -> Any:
    """doc[key], which must be a `kind`; default (if given) when it is absent."""
    if not isinstance(doc, dict):
        raise _Bad(f"{where or 'the top level'} must be an object, not {_excerpt(doc)}")
    if key not in doc:
        if default is not None:
            return default
        raise _Bad(f"{where or 'the top level'} is missing the field {key!r}")
    v = doc[key]
    numbers = (int, float) if kind is float else (kind,)
    if not isinstance(v, numbers) or isinstance(v, bool) and kind is not bool:
        raise _Bad(f"{f'{where}.{key}' if where else key} must be {_KIND_NAMES[kind]}, not {_excerpt(v)}")
    return v


def _hold(swing: Dict[str, Any], key: str) -> Any:
    v = swing.get(key)
    return v if isinstance(v, int) else _excerpt(v)


def _animation_info(doc: Dict[str, Any], source: str) -> Dict[str, Any]:
    """Summary of an animation written by export_json (the file is read with the json module)."""
    try:
        swings = _field(doc, "swings", list, "")
        frames = _field(doc, "frames", list, "")
        joints = _field(doc, "joints", list, "")
        events = _field(doc, "events", list, "", default=[])
        fps = _field(doc, "fps", float, "")
        durations, solvers, retries, errors, missed = [], set(), 0, [], 0
        for i, s in enumerate(swings):
            w = f"swings[{i}]"
            durations.append(float(_field(s, "duration", float, w)))
            solvers.add(_excerpt(_field(s, "solver", str, w)))
            missed += not _field(s, "reached", bool, w, default=True)
            retries += int(_field(s, "retries", int, w, default=0))
            errors.append(float(_field(s, "max_constraint_error", float, w, default=0.0)))
        end = float(_field(frames[-1], "time", float, f"frames[{len(frames) - 1}]")) if frames else 0.0
        values = durations + errors + [end, float(fps)]
        if not all(math.isfinite(v) for v in values):
            raise brachiate.SceneError(f"{source}: holds a number that is not finite (a duration, time or fps)")
        return {
            "kind": "animation",
            "fps": fps,
            "frames": len(frames),
            "duration_s": round(end, 4),
            "joints": len(joints),
            "swings": len(swings),
            "solvers": sorted(solvers),
            "swing_s": [round(min(durations), 3), round(max(durations), 3)] if durations else None,
            "retries": retries,
            "events": len(events),
            "max_constraint_error_m": max(errors, default=0.0),
            "complete": not missed,
            "holds": [_hold(swings[0], "from"), _hold(swings[-1], "to")] if swings else None,
        }
    except _READER_ERRORS as e:
        if isinstance(e, brachiate.Error):
            raise
        why = str(e) if isinstance(e, _Bad) else f"{type(e).__name__}: {_excerpt(str(e), 80)}"
        raise brachiate.SceneError(f"{source}: not a brachiate animation ({why})") from None


def _gltf_info(doc: Any, size: int, kind: str, source: str) -> Dict[str, Any]:
    if not isinstance(doc, dict):
        raise brachiate.SceneError(f"{source}: the glTF JSON is {type(doc).__name__}; a glTF document is an object")
    try:
        anims = _field(doc, "animations", list, "", default=[])
        accessors = _field(doc, "accessors", list, "", default=[])
        duration = 0.0
        for i, a in enumerate(anims):
            for j, smp in enumerate(_field(a, "samplers", list, f"animations[{i}]", default=[])):
                w = f"animations[{i}].samplers[{j}]"
                index = _field(smp, "input", int, w)
                if not 0 <= index < len(accessors):
                    raise brachiate.SceneError(f"{source}: {w}.input is accessor {index}, but the file has "
                                               f"{len(accessors)} accessors")
                top = _field(accessors[index], "max", list, f"accessors[{index}]", default=[0.0])
                t = float(top[0]) if top and isinstance(top[0], (int, float)) else 0.0
                if not math.isfinite(t):
                    raise brachiate.SceneError(f"{source}: accessors[{index}].max[0] is {t}; a time must be finite")
                duration = max(duration, t)
        asset = _field(doc, "asset", dict, "", default={})
        generator = asset.get("generator")
        return {
            "kind": kind,
            "bytes": size,
            "generator": None if generator is None else _excerpt(generator, 80),
            "nodes": len(_field(doc, "nodes", list, "", default=[])),
            "meshes": len(_field(doc, "meshes", list, "", default=[])),
            "skins": len(_field(doc, "skins", list, "", default=[])),
            "animations": len(anims),
            "duration_s": round(duration, 4),
        }
    except _READER_ERRORS as e:
        if isinstance(e, brachiate.Error):
            raise
        why = str(e) if isinstance(e, _Bad) else f"{type(e).__name__}: {_excerpt(str(e), 80)}"
        raise brachiate.SceneError(f"{source}: not a glTF file ({why})") from None


def _read_glb_json(path: str, data: bytes) -> Any:
    if len(data) < 20 or data[:4] != b"glTF":
        raise brachiate.SceneError(f"{path}: not a binary glTF (no glTF magic)")
    version, length = struct.unpack_from("<II", data, 4)
    chunk_len, chunk_type = struct.unpack_from("<II", data, 12)
    if version != 2 or length != len(data) or chunk_type != 0x4E4F534A:
        raise brachiate.SceneError(f"{path}: broken glb header (version {version}, length {length} of {len(data)})")
    if chunk_len > len(data) - 20:
        raise brachiate.SceneError(f"{path}: broken glb: the JSON chunk of {chunk_len} bytes runs past the end "
                                   f"of the {len(data)}-byte file")
    return _parse_json(path, data[20:20 + chunk_len])


def _bvh_info(path: str, data: bytes) -> Dict[str, Any]:
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as e:
        raise brachiate.SceneError(f"{path}: not a BVH file: byte 0x{data[e.start]:02x} at offset {e.start} "
                                   f"is not UTF-8") from None
    lines = text.splitlines()
    joints = sum(1 for line in lines if line.split()[:1] in (["ROOT"], ["JOINT"]))
    frames, frame_time = None, None
    for n, raw in enumerate(lines, 1):
        line = raw.strip()
        if line.startswith("Frames:"):
            parts = line.split()
            try:
                frames = int(parts[1])
            except (IndexError, ValueError):
                frames = -1
            if not 0 <= frames < 2**31:
                raise brachiate.SceneError(f"{path}: line {n}: 'Frames:' must be followed by a whole number of "
                                           f"frames (0 or more), not {_excerpt(line[7:].strip())!r}")
        elif line.startswith("Frame Time:"):
            parts = line.split()
            try:
                frame_time = float(parts[2])
            except (IndexError, ValueError):
                frame_time = math.nan
            if not (math.isfinite(frame_time) and frame_time > 0):
                raise brachiate.SceneError(f"{path}: line {n}: Frame Time must be a positive number of seconds, "
                                           f"not {_excerpt(line[11:].strip())!r}")
            break
    if frames is None or frame_time is None:
        raise brachiate.SceneError(f"{path}: not a BVH file (no MOTION header)")
    fps = 1.0 / frame_time
    if not math.isfinite(fps):
        raise brachiate.SceneError(f"{path}: Frame Time {frame_time:g} s is too short for a frame rate")
    return {"kind": "bvh", "joints": joints, "frames": frames, "fps": round(fps, 3),
            "duration_s": round(max(frames - 1, 0) * frame_time, 4)}


def _read_bytes(path: str) -> bytes:
    try:
        size = os.path.getsize(path)
        if size > MAX_INFO_BYTES:
            raise brachiate.IoError(f"{path}: is {size >> 20} MiB, larger than the {MAX_INFO_BYTES >> 20} MiB "
                                    f"limit of info")
        with open(path, "rb") as fh:
            return fh.read()
    except FileNotFoundError:
        raise brachiate.IoError(f"{path}: no such file") from None
    except IsADirectoryError:
        raise brachiate.IoError(f"{path}: is a folder, not a file") from None
    except OSError as e:
        if isinstance(e, brachiate.Error):
            raise
        raise brachiate.IoError(f"{path}: cannot be read ({e.strerror or e})") from None


def _info(path: str) -> Dict[str, Any]:
    lower = path.lower()
    if lower.endswith(".glb"):
        data = _read_bytes(path)
        return _gltf_info(_read_glb_json(path, data), len(data), "glb", path)
    if lower.endswith(".bvh"):
        return _bvh_info(path, _read_bytes(path))
    if lower.endswith(".gltf"):
        data = _read_bytes(path)
        return _gltf_info(_parse_json(path, data), len(data), "gltf", path)
    if lower.endswith(".json"):
        data = _read_bytes(path)
        try:
            doc = _parse_json(path, data)
        except brachiate.SceneError:
            doc = None  # the scene reader below says what is wrong, by line and column
        if isinstance(doc, dict) and doc.get("format") == "brachiate-animation":
            return _animation_info(doc, path)
        if isinstance(doc, dict) and "asset" in doc and "format" not in doc:
            return _gltf_info(doc, len(data), "gltf", path)
    return _scene_info(brachiate.Scene.load(path))  # its errors name the field


def _quality_info(args: argparse.Namespace) -> Dict[str, Any]:
    """The motion-quality report of a scene's path, animated with the animation options."""
    scene = brachiate.Scene.load(args.file)
    mesh = None
    geometry = getattr(args, "geometry", None)
    if geometry == "scene":
        if not scene.geometry:
            raise brachiate.InvalidArgument(f"{args.file}: --geometry scene, but the scene stands in no mesh")
        mesh = scene.load_geometry(args.file)
    elif geometry:
        mesh = brachiate.Geometry.load(geometry)
    if mesh is not None and (scene.path is None or args.replan):
        found, how = _clear_path(scene, mesh, _solver(args), args)
        if found is None:
            raise brachiate.InvalidArgument(how)
        path: List[int] = found
    else:
        got, how = _path_of(scene, args)
        if got is None:
            raise brachiate.InvalidArgument(how)
        path = got
    anim = brachiate.animate(scene, path, _solver(args), fps=args.fps, first_leading=args.first_hand,
                             weights=args.weights or [], default_weight=args.weight,
                             gaits=getattr(args, "gaits", None),
                             default_gait=getattr(args, "gait", "continuous"))  # issue 14
    q = anim.quality()
    t = q.total
    clearance = {} if mesh is None else {("mesh_" + k if not k.startswith("mesh") else k): v
                                         for k, v in _mesh_clearance_info(anim, mesh).items()}
    return {
        "file": args.file, "path": how, "solver": _solver(args).name, "fps": q.fps, "swings": len(q.swings),
        "complete": anim.complete, "quality_ok": q.ok,
        "max_hand_foot_speed_m_s": round(t.max_hand_foot_speed, 4),
        "max_head_hips_speed_m_s": round(t.max_head_hips_speed, 4),
        "max_torso_turn_deg_per_120th": round(t.max_torso_turn, 4),
        "max_joint_step_m_per_120th": round(t.max_joint_step, 5),
        "bone_length_error_m": t.bone_length_error, "locked_hand_error_m": t.locked_hand_error,
        "limb_detachment_m": round(t.limb_detachment, 5),
        "velocity_jump_at_grasp_m_s": round(t.boundary_velocity_jump, 4),
        "grasp_speed_m_s": round(t.grasp_speed, 4), "loop_arounds": t.loop_arounds,
        "hover_s": round(t.hover_time, 3),
        "swing_durations_s": [round(s.duration, 3) for s in q.swings],
        "broken": list(t.broken),
        **clearance,
    }


def _cmd_info(args: argparse.Namespace) -> int:
    if getattr(args, "geometry", None) and not getattr(args, "quality", False):
        raise brachiate.InvalidArgument("info: --geometry measures the animated path's clearance; give --quality too")
    info = _quality_info(args) if getattr(args, "quality", False) else _info(args.file)
    if args.json:
        print(json.dumps(info))
    else:
        for k, v in info.items():
            if isinstance(v, list):
                v = ", ".join(str(x) for x in v)
            print(f"{k:22s} {v}")
    return 0


def _cmd_validate(args: argparse.Namespace) -> int:
    brachiate.Scene.load(args.scene)
    print(f"{args.scene}: valid brachiate scene")
    return 0


def _animation_options() -> _Parser:
    a = _Parser(add_help=False)
    g = a.add_argument_group("animation")
    g.add_argument("--fps", type=float, default=60.0, help="frame rate, 1 to 1000 (default 60)")
    g.add_argument("--first-hand", choices=["left", "right"], default="left", help="hand of the first grasp")
    g.add_argument("--solver", choices=["keyframe", "physics", "blend"], default="keyframe",
                   help="keyframe (key-based), physics, or blend of the two per swing (default keyframe)")
    g.add_argument("--preset", choices=["lethargic", "normal", "vigorous"], default="normal",
                   help="physics character (default normal)")
    g.add_argument("--weight", type=float, default=0.5,
                   help="blend weight of every swing, 0 key-based to 1 physics (default 0.5)")
    g.add_argument("--weights", type=_weights, metavar="W0,W1,...",
                   help="per-swing blend weights, comma separated (the rest take --weight)")
    g.add_argument("--replan", action="store_true",
                   help="plan again even when the scene holds a path (from brachiate plan --out)")
    g.add_argument("--algorithm", choices=["astar", "dijkstra"], default="astar")
    g.add_argument("--gait", choices=["continuous", "ricochetal", "auto"], default="continuous",  # issue 14
                   help="continuous contact; ricochetal (every swing flies); auto (flies the gaps beyond two "
                   "reaches, up to gibbon.leap_limit). Default continuous")
    g.add_argument("--gaits", type=_gaits, metavar="G0,G1,...",  # issue 14
                   help="per-swing gaits, comma separated: continuous, ricochetal or auto (the rest take --gait)")
    return a


EPILOG = """examples:
  brachiate sample --box-min 0,0,3 --box-max 16,5,6 --cell 0.9 --seed 1 --out forest.json
  brachiate plan forest.json --out planned.json
  brachiate plan gaps.json --gait auto && brachiate animate gaps.json --gait auto --out leaps.glb
  brachiate animate planned.json --fps 30 --out forest.glb --out forest.bvh
  brachiate export planned.json --solver blend --weights 0,0.5,1 --out forest.glb --out forest.csv
  brachiate export planned.json --out anim.json && brachiate info anim.json
  xvfb-run -a brachiate render forest.json --out forest.mp4 --size 1280x720 --fps 30 --camera follow
  brachiate info forest.json
  brachiate validate forest.json

exit codes: 0 done, 1 bad input or output, 2 usage error or goal out of reach,
3 a swing missed its hold (the files are still written)"""


def _wrap(text: str) -> str:
    return textwrap.fill(text, 88)

# --- batch (issue 17): brachiate batch SPEC ---------------------------------------------------
BATCH_EPILOG = """examples:
  brachiate batch shots.toml                          # a local Dask cluster on this machine's cores
  brachiate batch shots.toml --workers 2
  brachiate batch shots.toml --scheduler tcp://farm-head:8786   # an existing cluster
  brachiate batch shots.toml --dry-run                # check the spec, count the runs left
  brachiate batch shots.toml --serial                 # one process, no Dask

A rerun of the same spec does only the runs its manifest (OUTPUT/manifest/) does not hold.
exit codes: 0 every run done, 1 a bad spec or runs not finished (rerun to retry them),
3 some runs failed for a reason of their scene (listed, and in the manifest)"""


def _cmd_batch(args: argparse.Namespace) -> int:
    import logging

    from . import batch, batch_manifest

    spec = batch.load(args.spec)
    if args.dry_run:
        batch.require_batch(serial=True)  # the manifest is Parquet
        finished = batch_manifest.finished_ids(spec.folder) if os.path.isdir(spec.folder) else {}
        left = sum(1 for r in spec.runs if r.id not in finished)
        print(f"spec       {args.spec}: {len(spec.runs)} runs, {len(spec.runs) - left} finished, {left} to do"
              + (f" ({spec.duplicates} listed twice, run once)" if spec.duplicates else ""))
        print(f"output     {spec.folder}")
        return 0
    logging.getLogger("distributed").setLevel(logging.ERROR)  # a lost worker is in the summary, not the log
    result = batch.run(spec, args.scheduler, workers=args.workers, serial=args.serial)
    print(result.summary())
    if result.errors:
        return EXIT_ERROR
    return 0 if result.ok else EXIT_MISSED


def _add_batch_parser(sub: Any, raw: Any) -> None:
    b = sub.add_parser("batch", help="run a spec of many courses on Dask (resumable, with a Parquet manifest)",
                       formatter_class=raw, epilog=BATCH_EPILOG,
                       description=_wrap("Runs every scene x solver x frame rate of a TOML or JSON spec on a Dask "
                       "cluster (a local one by default), writes each run's files atomically into the spec's "
                       "output folder and records it in a Parquet manifest; needs pip install brachiate[batch]."))
    b.add_argument("spec", metavar="SPEC", help="a .toml or .json batch spec")
    b.add_argument("--scheduler", metavar="tcp://HOST:PORT", help="an existing Dask scheduler (default: a local cluster)")
    b.add_argument("--workers", type=int, metavar="N", help="local cluster size (default: the spec's, else the cores)")
    b.add_argument("--serial", action="store_true", help="run in this process, one run after another, without Dask")
    b.add_argument("--dry-run", action="store_true", help="check the spec and count the runs to do; run nothing")
    b.set_defaults(func=_cmd_batch)
# --- end of batch -----------------------------------------------------------------------------


# --- geometry (issue 15): brachiate forest, brachiate geometry --------------------------------
FOREST_EPILOG = """examples:
  brachiate forest --trees 4 --seed 1 --out forest.obj
  brachiate forest --trees 9 --seed 7 --out trees/forest.obj --scene forest.json   # and a scene on it"""

GEOMETRY_EPILOG = """examples:
  brachiate geometry tree.obj                          # triangles, bounds, repairs made
  brachiate geometry tree.glb --scene tree.json        # handholds on the branches of its skeleton
  brachiate geometry tree.stl --scale 0.01 --allow-open"""

CLEARANCE_EPILOG = """examples:
  brachiate clearance examples/scenes/forest.json                      # key-based, the scene's meshes
  brachiate clearance forest.json --solver physics --json
  brachiate clearance planned.json --mesh trees.obj --solver blend --weight 0.5"""


def _scene_on(mesh_path: str, scene_path: str, branches: List[Any], mesh: Any, args: argparse.Namespace,
              transform: Any = None, allow_open: bool = False) -> str:
    """Writes a scene whose handholds are sampled on `branches`, referencing the mesh relative to it."""
    _check_writable(scene_path)
    scene = brachiate.Scene()
    scene.place_handholds_on_branches(branches, mesh, spacing=args.spacing, seed=args.seed)
    scene.attach_geometry(mesh_path, scene_file=scene_path, transform=transform, allow_open=allow_open)
    _parent_dir(scene_path)
    scene.save(scene_path)
    return f"{len(scene)} handholds on {len(branches)} branches in {scene_path}"


def _cmd_forest(args: argparse.Namespace) -> int:
    _check_writable(args.out)
    t0 = time.perf_counter()
    with Busy(f"growing {args.trees} trees"):
        forest = brachiate.generate_forest(trees=args.trees, seed=args.seed, spacing=args.tree_spacing,
                                           sides=args.sides)
    _parent_dir(args.out)
    forest.mesh.save_obj(args.out)
    also = ""
    if args.scene:
        also = "; " + _scene_on(args.out, args.scene, forest.branches, forest.mesh, args)
    print(f"grew {args.trees} trees with seed {args.seed}: {forest.mesh.triangle_count} triangles, "
          f"{len(forest.branches)} branches; wrote {args.out}{also} in {time.perf_counter() - t0:.2f} s")
    return 0


def _cmd_geometry(args: argparse.Namespace) -> int:
    transform = None
    if args.scale != 1.0:
        transform = [[args.scale, 0, 0, 0], [0, args.scale, 0, 0], [0, 0, args.scale, 0], [0, 0, 0, 1]]
    t0 = time.perf_counter()
    mesh = brachiate.Geometry.load(args.mesh, transform=transform, repair=not args.no_repair,
                                   allow_open=args.allow_open)
    lo, hi = mesh.bounds
    print(f"mesh       {args.mesh}: {mesh.triangle_count} triangles, {mesh.vertex_count} vertices, "
          f"{'closed' if mesh.closed else 'open'}, area {mesh.area:.3f} m^2")
    print(f"bounds     ({lo[0]:.3f}, {lo[1]:.3f}, {lo[2]:.3f}) to ({hi[0]:.3f}, {hi[1]:.3f}, {hi[2]:.3f}) m")
    for w in mesh.warnings:
        print(f"repaired   {w}")
    if args.scene:
        with Busy("skeleton (mean curvature flow)"):
            branches = brachiate.skeleton_branches(mesh)
        print(f"scene      {_scene_on(args.mesh, args.scene, branches, mesh, args, transform, args.allow_open)}"
              f" ({time.perf_counter() - t0:.2f} s)")
    return 0


def _cmd_clearance(args: argparse.Namespace) -> int:
    scene = brachiate.Scene.load(args.scene)
    if args.mesh:
        mesh = brachiate.Geometry.load(args.mesh)
    elif scene.geometry:
        mesh = scene.load_geometry(args.scene)
    else:
        raise brachiate.InvalidArgument(f"{args.scene}: stands in no mesh; give one with --mesh MESH")
    solver = _solver(args)
    if scene.path is not None and not args.replan:
        path, how = [int(i) for i in scene.path], "the scene's stored path"
    elif args.model_only:
        with Busy("planning round the mesh"):
            result = brachiate.plan_result(brachiate.ReachGraph(scene, geometry=mesh), scene.start, scene.goal,
                                            algorithm=args.algorithm)
        if not result.ok:
            print(f"brachiate: {result.no_path.message}", file=sys.stderr)
            return EXIT_NO_PATH
        assert result.path is not None
        path, how = [int(i) for i in result.path.handholds], "planned round the mesh's model path"
    else:
        found, how = _clear_path(scene, mesh, solver, args)
        if found is None:
            print(f"brachiate: {how}", file=sys.stderr)
            return EXIT_NO_PATH
        path = found
    with Busy(f"animating {len(path) - 1} swings ({solver.name})"):
        anim = brachiate.animate(scene, path, solver, fps=args.fps, first_leading=args.first_hand,
                                 weights=args.weights or [], default_weight=args.weight,
                             gaits=getattr(args, "gaits", None),
                             default_gait=getattr(args, "gait", "continuous"))  # issue 14
    r = brachiate.mesh_clearance(anim, mesh, hold_zone=args.hold_zone)
    info = {"file": args.scene, "path": how, "solver": solver.name, "swings": len(r.swings), "complete": anim.complete,
            **_mesh_clearance_info(anim, mesh, args.hold_zone)}
    if args.json:
        print(json.dumps(info))
    else:
        print(f"clearance  {args.scene}: {len(r.swings)} swings ({how}) with the {solver.name} solver against "
              f"{mesh.source}")
        print(r.summary().rstrip())
    return 0 if r.ok else EXIT_ERROR


def _clear_path(scene: brachiate.Scene, mesh: brachiate.Geometry, solver: brachiate.SwingSolver,
                args: argparse.Namespace) -> Tuple[Optional[List[int]], str]:
    """The clear plan's path (its swings, as the solver animates them, keep the body outside the
    mesh), and how it was found; (None, the NoPath message) if none is."""
    with Busy(f"planning clear of the mesh ({solver.name})"):
        r = brachiate.clear_plan(scene, mesh, solver, fps=args.fps, first_leading=args.first_hand,
                                 weights=args.weights or [], default_weight=args.weight, algorithm=args.algorithm,
                                 arms=not getattr(args, "no_arms", False))
    if r.path is None:
        return None, r.no_path.message
    blocked = len(r.blocked)
    return ([int(i) for i in r.path.handholds],
            f"planned clear of the mesh: {r.rounds} plan{'s' if r.rounds != 1 else ''}, {blocked} swing"
            f"{'s' if blocked != 1 else ''} blocked by the solver")


def _mesh_clearance_info(anim: brachiate.Animation, mesh: brachiate.Geometry, hold_zone: float = 0.18) -> Dict[str, Any]:
    """The clearance report's figures for info --quality --geometry and clearance --json."""
    r = brachiate.mesh_clearance(anim, mesh, hold_zone=hold_zone)
    t = r.total

    def gap(x: float) -> Optional[float]:
        return round(x, 5) if math.isfinite(x) else None

    return {
        "mesh": mesh.source, "clear": r.ok, "body_radius_m": round(r.body_radius, 5),
        "body_distance_m": gap(t.body_distance), "body_frame": t.body_frame, "body_frames_inside": t.body_penetrations,
        "rig_gap_m": gap(t.rig_gap), "rig_part": t.rig_part, "rig_frame": t.rig_frame,
        "rig_frames_inside": t.rig_penetrations, "arm_gap_m": gap(t.arm_gap), "arm_part": t.arm_part,
        "arm_frame": t.arm_frame, "arm_frames_inside": t.arm_penetrations,
        "swings_inside": [s.swing for s in r.swings if not s.ok],
    }


def _add_geometry_parsers(sub: Any, raw: Any) -> None:
    f = sub.add_parser("forest", help="grow a procedural forest mesh (and a scene of handholds on it)",
                       formatter_class=raw, epilog=FOREST_EPILOG,
                       description=_wrap("Grows trees by space colonisation into closed tubes and writes them as "
                       "OBJ (metres, Z up); the same --trees and --seed give the same mesh on every machine. "
                       "--scene also writes a scene whose handholds sit on top of the graspable branches."))
    f.add_argument("--trees", type=int, default=4, metavar="N", help="number of trees (default 4)")
    f.add_argument("--seed", type=int, default=1)
    f.add_argument("--tree-spacing", type=float, default=4.0, metavar="M", help="m between trunks (default 4)")
    f.add_argument("--sides", type=int, default=8, help="polygon sides of each branch tube (default 8)")
    f.add_argument("--spacing", type=float, default=0.5, metavar="M",
                   help="with --scene: m of branch per handhold drawn (default 0.5)")
    f.add_argument("--out", required=True, help="the mesh to write (.obj)")
    f.add_argument("--scene", metavar="SCENE.json", help="also write a scene of handholds on the forest")
    f.set_defaults(func=_cmd_forest)

    g = sub.add_parser("geometry", help="check a tree or set mesh (and place handholds on its branches)",
                       formatter_class=raw, epilog=GEOMETRY_EPILOG,
                       description=_wrap("Loads a mesh (.obj, .ply, .off, .stl, .gltf, .glb), repairs what it can "
                       "and prints what it did; --scene finds its branches (mean curvature flow skeleton) and writes "
                       "a scene of handholds on them that references the mesh."))
    g.add_argument("mesh")
    g.add_argument("--scale", type=float, default=1.0, help="scale the mesh by this (0.01 for centimetres)")
    g.add_argument("--allow-open", action="store_true", help="accept a mesh with holes")
    g.add_argument("--no-repair", action="store_true", help="refuse a mesh that needs repair")
    g.add_argument("--seed", type=int, default=1, help="with --scene: handhold sampling seed")
    g.add_argument("--spacing", type=float, default=0.5, metavar="M",
                   help="with --scene: m of branch per handhold drawn (default 0.5)")
    g.add_argument("--scene", metavar="SCENE.json", help="write a scene of handholds on the mesh's branches")
    g.set_defaults(func=_cmd_geometry)
    c = sub.add_parser("clearance", help="how near an animation's body comes to the scene's mesh",
                       formatter_class=raw, epilog=CLEARANCE_EPILOG, parents=[_animation_options()],
                       description=_wrap("Animates the scene's path (planned round the mesh unless the scene holds "
                       "one) and reports, per swing and in all, the least distance from the body to the mesh, its "
                       "frame and the frames inside: the body sphere the planner tests (the body centre, half the "
                       "torso), the rig's trunk, neck, head and legs and, apart, its arms (the hands and the "
                       "forearm beside them close round branches and are left out). Exit status 1 if the body "
                       "sphere or the rig meets the mesh. Unless the scene holds a path, the path is the clear "
                       "plan's: each swing whose body, as the solver animates it, meets the mesh (the arms too, but "
                       "for the hands and the forearm beside them) is blocked and the path planned again."))
    c.add_argument("scene", metavar="SCENE.json")
    c.add_argument("--mesh", metavar="MESH", help="the mesh to measure against (default: the scene's meshes)")
    c.add_argument("--hold-zone", type=float, default=0.18, metavar="M",
                   help="m of forearm beside each hand left out, at a 0.75 m reach (default 0.18)")
    c.add_argument("--model-only", action="store_true",
                   help="plan round the reach graph's model path only, not clear of the solver's own swings")
    c.add_argument("--no-arms", action="store_true",
                   help="the clear plan lets the arms meet the mesh (the body sphere and the rig must clear it)")
    c.add_argument("--json", action="store_true", help="one JSON object on stdout")
    c.set_defaults(func=_cmd_clearance)
# --- end of geometry --------------------------------------------------------------------------


# --- branches (issue 16): brachiate branches SCENE ----------------------------------------------
BRANCHES_EPILOG = """examples:
  brachiate branches planned.json --stiffness 1500 --out springy.json      # every hold, 1500 N/m
  brachiate branches planned.json --ids 3,4 --stiffness 400 --damping 0.05 --out s.json
  brachiate branches forest.json --length 1.2 --out springy.json           # cantilevers of each hold's radius
  brachiate branches springy.json --off --out still.json                   # keep them, animate rigid
  brachiate branches springy.json --rigid --out rigid.json                 # remove compliance
  brachiate branches springy.json                                          # list the compliant holds"""


def _cmd_branches(args: argparse.Namespace) -> int:
    scene = brachiate.Scene.load(args.scene)
    chosen = set(args.ids) if args.ids else None
    holds = scene.handholds
    if chosen is not None:
        missing = sorted(chosen - {h.id for h in holds})
        if missing:
            raise brachiate.InvalidArgument(f"branches: --ids {missing} are not handholds of {args.scene}")
    if sum(x is not None for x in (args.stiffness, args.length)) + args.rigid > 1:
        raise brachiate.InvalidArgument("branches: give one of --stiffness, --length and --rigid")
    changed = 0
    for h in holds:
        if chosen is not None and h.id not in chosen:
            continue
        if args.rigid:
            h.compliance = None
        elif args.stiffness is not None:
            h.compliance = brachiate.Compliance(args.stiffness, args.damping, args.mass)
        elif args.length is not None:
            h.compliance = brachiate.cantilever_compliance(h.radius, args.length,
                                                           brachiate.WoodParams(damping_ratio=args.damping))
        else:
            continue
        changed += 1
    scene.handholds = holds
    if args.off or args.on:
        scene.world.branches = bool(args.on)
    g = scene.gibbon.mass * 9.81
    springy = [(h.id, h.compliance) for h in scene.handholds if h.compliance is not None]
    state = "on" if scene.world.branches else "off (animated rigid)"
    print(f"{len(springy)} of {len(scene)} handholds compliant, branches {state}" +
          (f"; changed {changed}" if changed else ""))
    for hid, c in springy[: args.list]:
        print(f"  hold {hid}: {c.stiffness:.1f} N/m, damping {c.damping_ratio:g}, {c.mass:.3g} kg; "
              f"sags {100 * g / c.stiffness:.2f} cm under the gibbon, sways at {1 / c.damped_period:.2f} Hz")
    if len(springy) > args.list:
        print(f"  ... and {len(springy) - args.list} more")
    if args.out:
        _check_writable(args.out)
        _parent_dir(args.out)
        scene.save(args.out)
        print(f"wrote {args.out}")
    elif changed or args.off or args.on:
        print("(nothing written: give --out FILE)")
    return 0


def _add_branches_parser(sub: Any, raw: Any) -> None:
    b = sub.add_parser("branches", help="make handholds compliant (springy branches that sag and sway)",
                       formatter_class=raw, epilog=BRANCHES_EPILOG,
                       description=_wrap("Sets or derives each hold's compliance (a damped spring-mass about its "
                       "rest position, docs/compliance.md) and the scene's branches switch; lists the compliant "
                       "holds with their sag under the gibbon and sway frequency."))
    b.add_argument("scene", metavar="SCENE.json")
    b.add_argument("--out", metavar="FILE", help="write the scene here")
    b.add_argument("--ids", type=lambda t: [int(x) for x in t.split(",") if x], metavar="ID,ID",
                   help="only these holds (default: all)")
    b.add_argument("--stiffness", type=float, metavar="N/m", help="set this stiffness")
    b.add_argument("--length", type=float, metavar="M",
                   help="derive a cantilever from each hold's radius, clamped this far from the hold (green wood)")
    b.add_argument("--damping", type=float, default=0.1, help="damping ratio (default 0.1)")
    b.add_argument("--mass", type=float, default=0.5, help="kg moving with the hold, with --stiffness (default 0.5)")
    b.add_argument("--rigid", action="store_true", help="make the holds rigid again")
    onoff = b.add_mutually_exclusive_group()
    onoff.add_argument("--on", action="store_true", help="animate compliant holds (the default)")
    onoff.add_argument("--off", action="store_true", help="keep the compliance but animate every hold rigid")
    b.add_argument("--list", type=int, default=10, metavar="N", help="list at most N holds (default 10)")
    b.set_defaults(func=_cmd_branches)
# --- end of branches ---------------------------------------------------------------------------


def build_parser() -> argparse.ArgumentParser:
    raw = argparse.RawDescriptionHelpFormatter
    p = _Parser(prog="brachiate", description=_wrap("Plan and animate gibbon brachiation through a forest of handholds."),
                epilog=EPILOG, formatter_class=raw)
    p.add_argument("--version", action="version", version=f"brachiate {brachiate.__version__}")
    sub = p.add_subparsers(dest="command", required=True, metavar="COMMAND", parser_class=_Parser)
    anim_opts = _animation_options()

    s = sub.add_parser("sample", help="stratified sampling of a handhold forest", formatter_class=raw,
                       description=_wrap("Samples one jittered handhold per cell of a box (start at --box-min, goal at "
                       "--box-max), trying the next seeds until a path exists."),
                       epilog="examples:\n"
                       "  brachiate sample --out forest.json\n"
                       "  brachiate sample --box-min 0,0,3 --box-max 30,8,6 --cell 0.9 --empty 0.2 --seed 7 "
                       "--out big.json")
    s.add_argument("--box-min", type=_triple, default=(0.0, 0.0, 3.0), metavar="X,Y,Z")
    s.add_argument("--box-max", type=_triple, default=(16.0, 5.0, 6.0), metavar="X,Y,Z")
    s.add_argument("--cell", type=float, default=0.9, help="cell edge in metres (default 0.9)")
    s.add_argument("--empty", type=float, default=0.0, help="chance a cell stays empty (default 0)")
    s.add_argument("--seed", type=int, default=1)
    s.add_argument("--regenerate", type=int, default=10, metavar="N",
                   help="try up to N seeds until a path exists (default 10)")
    s.add_argument("--out", required=True)
    s.set_defaults(func=_cmd_sample)

    q = sub.add_parser("plan", help="shortest path from start to goal", formatter_class=raw,
                       description=_wrap("Builds the reach graph and plans the shortest path; --out writes the scene "
                       "with the path, which animate and export then use."),
                       epilog="examples:\n"
                       "  brachiate plan forest.json\n"
                       "  brachiate plan forest.json --algorithm dijkstra --max-gap 1.4 --out planned.json")
    q.add_argument("scene")
    q.add_argument("--algorithm", choices=["astar", "dijkstra"], default="astar")
    q.add_argument("--max-gap", type=float, default=None, help="metres (default 2 x arm length)")
    q.add_argument("--gait", choices=["continuous", "ricochetal", "auto"], default="continuous",  # issue 14
                   help="auto and ricochetal add flight edges for gaps beyond two reaches, up to "
                   "gibbon.leap_limit (default continuous)")
    q.add_argument("--out", help="write the scene with its planned path here")
    q.set_defaults(func=_cmd_plan)

    a = sub.add_parser("animate", help="animate the path and (optionally) export it", parents=[anim_opts],
                       formatter_class=raw,
                       description=_wrap("Animates the scene's path (planned first if the scene holds none) and "
                       "prints a summary; every --out is exported by its extension."),
                       epilog="examples:\n"
                       "  brachiate animate planned.json\n"
                       "  brachiate animate planned.json --fps 30 --out forest.glb --out forest.bvh --out forest.csv\n"
                       "  brachiate animate planned.json --solver physics --preset vigorous --out physics.glb\n"
                       "  brachiate animate planned.json --solver blend --weights 0,0.5,1 --weight 1 --out blend.glb")
    a.add_argument("scene")
    a.add_argument("--out", action="append", default=[], metavar="FILE",
                   help="export here (.glb, .gltf, .bvh, .csv, .json, .usda, .usdc, .usdz); repeat for more")
    a.set_defaults(func=_cmd_animate)

    e = sub.add_parser("export", help="animate and write glb, gltf, bvh, csv, json or USD", parents=[anim_opts],
                       formatter_class=raw,
                       description=_wrap("Animates the scene's path like animate and writes each --out; the format "
                       "comes from the extension or --format. glTF and BVH are Y up (BVH in centimetres); "
                       "CSV, JSON and USD are the core's frame (Z up, metres; USD needs usd-core)."),
                       epilog="examples:\n"
                       "  brachiate export planned.json --out swing.glb\n"
                       "  brachiate export planned.json --fps 24 --solver physics --out swing.bvh --out swing.csv\n"
                       "  brachiate export planned.json --rigid --path-only --out viewer.glb\n"
                       "  brachiate export planned.json --out take1.anim --format json\n"
                       "  brachiate export planned.json --anim-layer --out shot.usda   # + shot.anim.usda")
    e.add_argument("scene")
    e.add_argument("--out", action="append", required=True, metavar="FILE", help="file to write; repeat for more")
    e.add_argument("--format", choices=EXPORT_FORMATS, help="format of every --out (default: by extension)")
    e.add_argument("--rigid", action="store_true",
                   help="glTF: rigid part meshes under the joints instead of a skin (viewers without skinning)")
    e.add_argument("--path-only", action="store_true", help="glTF, USD: only the handholds the animation visits")
    e.add_argument("--no-handholds", action="store_true", help="glTF, USD: no handholds")
    e.add_argument("--mesh", action="store_true",  # issue 16
                   help="glTF: the scene's mesh as bark, bending near its compliant holds (along each hold's direction)")
    e.add_argument("--anim-layer", action="store_true",
                   help="USD: the SkelAnimation in its own layer (shot.anim.usdc beside shot.usdc), referenced by the shot")
    e.set_defaults(func=_cmd_animate)

    r = sub.add_parser("render", help="render a still (.png), a PNG sequence (a folder) or a video (.mp4)",
                       formatter_class=raw,
                       epilog="examples (no display: run under xvfb-run -a):\n"
                       "  brachiate render forest.json --out still.png --camera frame --time 0\n"
                       "  brachiate render forest.json --out swing.mp4 --size 1280x720 --fps 30 --camera follow")
    r.add_argument("scene")
    r.add_argument("--out", required=True, help="FILE.png, FILE.mp4 or a folder for frame_00000.png ...")
    r.add_argument("--size", type=_size, default=(1280, 720), metavar="WxH")
    r.add_argument("--fps", type=float, default=30.0)
    r.add_argument("--camera", choices=["frame", "follow", "side", "top", "perspective"], default="follow")
    r.add_argument("--time", type=float, default=0.0, help="time of a still, seconds")
    r.set_defaults(func=_cmd_render)

    i = sub.add_parser("info", help="summary of a scene or an animation (.json, .glb, .gltf, .bvh)",
                       formatter_class=raw, parents=[_animation_options()],
                       epilog="examples:\n"
                       "  brachiate info forest.json        # a scene\n"
                       "  brachiate info forest.json --quality --solver physics   # its motion-quality report\n"
                       "  brachiate info --quality --geometry forest.obj forest.json   # and its clearance of a mesh\n"
                       "  brachiate info anim.json --json   # an animation from brachiate export --out anim.json\n"
                       "  brachiate info swing.glb")
    i.add_argument("file", metavar="FILE")
    i.add_argument("--json", action="store_true", help="one JSON object on stdout")
    i.add_argument("--quality", action="store_true",
                   help="animate the scene's path (the animation options apply) and report its motion quality")
    i.add_argument("--geometry", metavar="MESH",
                   help="with --quality: the body's clearance of this mesh beside the report (\"scene\": the "
                   "scene's meshes); without a stored path the path is planned clear of it")
    i.set_defaults(func=_cmd_info)

    v = sub.add_parser("validate", help="check a scene file", formatter_class=raw,
                       epilog="example:\n  brachiate validate forest.json && echo ok")
    v.add_argument("scene")
    v.set_defaults(func=_cmd_validate)
    _add_batch_parser(sub, raw)
    _add_geometry_parsers(sub, raw)  # geometry (issue 15)
    _add_branches_parser(sub, raw)  # compliant branches (issue 16)
    return p


def _one_line(message: str) -> str:
    return " ".join(message.split())


def main(argv: Optional[List[str]] = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return int(args.func(args))
    except brachiate.Error as e:
        print(f"brachiate: {_one_line(str(e))}", file=sys.stderr)
        return EXIT_ERROR
    except OSError as e:  # a folder that cannot be made, a disk that is full
        where = f"{e.filename}: " if e.filename else ""
        print(f"brachiate: {where}{e.strerror or e}", file=sys.stderr)
        return EXIT_ERROR
    except KeyboardInterrupt:
        print("brachiate: interrupted", file=sys.stderr)
        return 130
