"""The shipped type stubs are those of the built extensions, and the examples type-check with them."""

import os
import pathlib
import subprocess
import sys

import brachiate

BUILD_PYTHON = pathlib.Path(brachiate.__file__).resolve().parents[1]


def test_stubs_match_the_built_extensions(source_dir):
    r = subprocess.run([sys.executable, str(source_dir / "python" / "generate_stubs.py"), "--check"],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stdout[-4000:] + r.stderr[-2000:]


def test_the_stubs_and_py_typed_sit_next_to_the_extensions():
    pkg = BUILD_PYTHON / "brachiate"
    for name in ("_core.pyi", "_view.pyi", "py.typed"):
        assert (pkg / name).is_file(), name


def test_examples_and_the_package_type_check_with_mypy(source_dir, tmp_path):
    examples = sorted(str(p) for p in (source_dir / "examples").glob("*.py"))
    assert len(examples) >= 4
    r = subprocess.run([sys.executable, "-m", "mypy", "--config-file", str(source_dir / "pyproject.toml"),
                        "--cache-dir", str(tmp_path / "mypy_cache"), *examples, str(BUILD_PYTHON / "brachiate")],
                       capture_output=True, text=True, cwd=tmp_path,
                       env={**os.environ, "MYPYPATH": str(BUILD_PYTHON)})
    assert r.returncode == 0, r.stdout + r.stderr
    assert "Success: no issues found" in r.stdout


def test_mypy_catches_a_wrong_call(source_dir, tmp_path):
    """The stubs are precise enough to refuse a path given as a number and a misspelt keyword."""
    bad = tmp_path / "bad.py"
    bad.write_text("import brachiate\n"
                   "scene = brachiate.Scene.load(42)\n"
                   "brachiate.sample_scene(cell=0.9)\n")
    r = subprocess.run([sys.executable, "-m", "mypy", "--config-file", str(source_dir / "pyproject.toml"),
                        "--cache-dir", str(tmp_path / "mypy_cache"), str(bad)],
                       capture_output=True, text=True, cwd=tmp_path, env={**os.environ, "MYPYPATH": str(BUILD_PYTHON)})
    assert r.returncode == 1, r.stdout
    assert 'bad.py:2: error: Argument 1 to "load" of "Scene"' in r.stdout
    assert 'bad.py:3: error: Unexpected keyword argument "cell"' in r.stdout
