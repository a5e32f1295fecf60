"""Writes docs/api.md, the API reference, from the docstrings of the built package.

    PYTHONPATH=build/release/python .venv/bin/python docs/generate_api.py          # rewrite docs/api.md
    PYTHONPATH=build/release/python .venv/bin/python docs/generate_api.py --check  # exit 1 if stale

Every name of ``brachiate.__all__`` gets a section: its signature (pybind11's, or inspect's for
the pure-Python functions), its docstring, and for a class its constructor, properties and methods.
"""

from __future__ import annotations

import argparse
import difflib
import inspect
import os
import re
import sys
from typing import Any, List, Optional

import brachiate

OUT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "api.md")


def tidy(text: str) -> str:
    """Short type names: brachiate._core.Scene -> Scene, numpy.ndarray[numpy.float64] -> ndarray[float64]."""
    text = re.sub(r"\bbrachiate\._core\.", "", text)
    text = re.sub(r"\bnumpy\.ndarray\[numpy\.(\w+)\]", r"ndarray[\1]", text)
    text = re.sub(r"\bos\.PathLike\b", "PathLike", text)
    text = text.replace("typing.", "")
    return text


def pybind_doc(obj: Any) -> tuple[list[str], str]:
    """(signatures, text) of a pybind11 callable: its docstring starts with one signature per overload."""
    doc = inspect.getdoc(obj) or ""
    name = getattr(obj, "__name__", "")
    sigs: List[str] = []
    rest: List[str] = []
    for line in doc.splitlines():
        if re.match(rf"^(\d+\. )?{re.escape(name)}\(", line):
            sigs.append(re.sub(r"^\d+\. ", "", line))
        elif line.strip() != "Overloaded function.":
            rest.append(line)
    return [tidy(s) for s in sigs], "\n".join(rest).strip()


def strip_self(sig: str) -> str:
    return re.sub(r"\(self(: [\w.]+)?(, )?", "(", sig, count=1)


def python_signature(obj: Any) -> str:
    """inspect's signature with the annotations as written (they are strings under PEP 563)."""
    sig = inspect.signature(obj)

    def ann(a: Any) -> str:
        return a if isinstance(a, str) else inspect.formatannotation(a)

    parts = []
    for p in sig.parameters.values():
        text = p.name + (f": {ann(p.annotation)}" if p.annotation is not p.empty else "")
        if p.default is not p.empty:
            text += f" = {p.default!r}"
        parts.append(text)
    ret = f" -> {ann(sig.return_annotation)}" if sig.return_annotation is not sig.empty else ""
    return f"({', '.join(parts)}){ret}"


def function_section(name: str, obj: Any, level: str = "###") -> List[str]:
    lines = [f"{level} `{name}`", ""]
    if inspect.isfunction(obj):  # pure Python
        lines += ["```python", tidy(f"{name}{python_signature(obj)}"), "```", ""]
        text = inspect.getdoc(obj) or ""
    else:
        sigs, text = pybind_doc(obj)
        lines += ["```python", *[strip_self(s) for s in sigs], "```", ""]
    if text:
        lines += [text, ""]
    return lines


def property_line(name: str, prop: Any) -> str:
    kind = "read-write" if getattr(prop, "fset", None) is not None else "read-only"
    fget = getattr(prop, "fget", None)
    ret = ""
    if fget is not None:
        sig = (inspect.getdoc(fget) or "").splitlines()
        m = re.search(r"-> (.+)$", sig[0]) if sig else None
        ret = tidy(m.group(1)) if m else ""
    doc = prop.__doc__ if isinstance(prop.__doc__, str) and not (prop.__doc__ or "").startswith("(") else ""
    if fget is not None and not doc:
        lines = (inspect.getdoc(fget) or "").splitlines()[1:]
        doc = " ".join(line.strip() for line in lines if line.strip())
    ret_txt = f" `{ret}`" if ret else ""
    return f"- `{name}`{ret_txt}, {kind}" + (f": {' '.join(doc.split())}" if doc else "")


def class_section(name: str, cls: type) -> List[str]:
    bases = [b.__name__ for b in cls.__bases__ if b.__name__ not in ("object", "pybind11_object")]
    title = f"### `{name}`" + (f" ({', '.join(bases)})" if bases else "")
    lines = [title, ""]
    own = cls.__dict__.get("__doc__")
    doc = inspect.cleandoc(own) if isinstance(own, str) else ""
    if doc:
        lines += [doc, ""]
    if issubclass(cls, BaseException):
        return lines
    init = cls.__dict__.get("__init__")
    if init is not None:
        sigs, text = pybind_doc(init)
        sigs = [strip_self(s.replace("__init__(", f"{name}(", 1)).replace(" -> None", "") for s in sigs]
        if sigs:  # a class with no constructor (made by the library only) has none
            lines += ["```python", *sigs, "```", ""]
            if text:
                lines += [text, ""]
    props = [(k, v) for k, v in sorted(cls.__dict__.items()) if isinstance(v, property) and not k.startswith("_")]
    if props:
        lines += ["Properties:", ""] + [property_line(k, v) for k, v in props] + [""]
    methods = [(k, v) for k, v in sorted(cls.__dict__.items())
               if not k.startswith("_") and callable(v) and not isinstance(v, (property, type, staticmethod))]
    statics = [(k, v) for k, v in sorted(cls.__dict__.items()) if isinstance(v, staticmethod)]
    for k, v in statics:
        methods.append((k, v.__func__))
    if methods:
        lines += ["Methods:", ""]
        for k, v in sorted(methods, key=lambda kv: kv[0]):
            sigs, text = pybind_doc(v)
            for s in sigs:
                lines.append(f"- `{strip_self(s)}`" + (f": {' '.join(text.split())}" if text else ""))
        lines.append("")
    specials = [k for k in ("__len__", "__eq__", "__repr__") if k in cls.__dict__]
    if specials:
        lines += ["Also: " + ", ".join(f"`{k}`" for k in specials) + ".", ""]
    return lines


def constant_section(name: str, value: Any) -> List[str]:
    return [f"### `{name}`", "", f"`{value!r}`", ""]


def render() -> str:
    names = list(brachiate.__all__)
    groups = {
        "Functions": [n for n in names if callable(getattr(brachiate, n)) and not isinstance(getattr(brachiate, n), type)],
        "Classes": [n for n in names if isinstance(getattr(brachiate, n), type)
                    and not issubclass(getattr(brachiate, n), BaseException)],
        "Errors": [n for n in names if isinstance(getattr(brachiate, n), type)
                   and issubclass(getattr(brachiate, n), BaseException)],
        "Constants": [n for n in names if not callable(getattr(brachiate, n))],
    }
    out = ["# brachiate API reference", "",
           "Generated from the docstrings by `docs/generate_api.py`; do not edit by hand. The user guide is",
           "[guide.md](guide.md). Every name below is in `brachiate.__all__`; positions are metres, Z up.", ""]
    module_doc = inspect.getdoc(brachiate)
    if module_doc:
        out += [module_doc, ""]
    out += ["Contents:", ""]
    for group, members in groups.items():
        out.append(f"- {group}: " + ", ".join(f"[`{n}`](#{n.lower().strip('_')})" for n in sorted(members)))
    out.append("")
    for group, members in groups.items():
        out += [f"## {group}", ""]
        for n in sorted(members, key=str.lower):
            obj = getattr(brachiate, n)
            if group == "Constants":
                out += constant_section(n, obj)
            elif isinstance(obj, type):
                out += class_section(n, obj)
            else:
                out += function_section(n, obj)
    view_doc = inspect.getdoc(brachiate.view)
    out += ["## `brachiate.view`", "", view_doc or "", ""]
    for n in ("render", "save_png", "load_png", "compare", "render_mp4", "render_pngs"):
        out += function_section(f"view.{n}", getattr(brachiate.view, n))
    from brachiate import batch, batch_spec

    out += ["## `brachiate.batch`", "", inspect.getdoc(batch) or "", ""]
    for n in ("run", "read_manifest", "load", "local_client", "run_one", "require_batch"):
        out += function_section(f"batch.{n}", getattr(batch, n))
    for n in ("BatchResult", "Failure"):
        out += [f"### `batch.{n}`", "", inspect.getdoc(getattr(batch, n)) or "", ""]
    out += ["### `batch.SpecError`", "", inspect.getdoc(batch_spec.SpecError) or "", ""]
    text = "\n".join(out).rstrip() + "\n"
    return re.sub(r"\n{3,}", "\n\n", text)


def main(argv: Optional[List[str]] = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--check", action="store_true", help="compare with docs/api.md, write nothing")
    ap.add_argument("--out", default=OUT)
    args = ap.parse_args(argv)
    text = render()
    if args.check:
        old = open(args.out).read() if os.path.exists(args.out) else ""
        if old != text:
            sys.stdout.writelines(difflib.unified_diff(old.splitlines(True), text.splitlines(True), args.out, "generated"))
            print(f"{args.out} is out of date: run docs/generate_api.py", file=sys.stderr)
            return 1
        return 0
    with open(args.out, "w") as fh:
        fh.write(text)
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
