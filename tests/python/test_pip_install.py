"""pip install . into a throwaway virtual environment builds the extension against the system
libraries (scikit-build-core, build isolation from PyPI) and gives a working package and command."""

import os
import re
import subprocess
import sys
import time

import pytest


def sh(*cmd, **kw):
    r = subprocess.run([str(c) for c in cmd], capture_output=True, text=True, **kw)
    assert r.returncode == 0, f"{' '.join(map(str, cmd))}\n{r.stdout[-4000:]}\n{r.stderr[-4000:]}"
    return r


@pytest.fixture(scope="module")
def venv(tmp_path_factory, source_dir):
    root = tmp_path_factory.mktemp("pip")
    env_dir = root / "venv"
    base = getattr(sys, "_base_executable", sys.executable)  # the interpreter behind the project's venv
    sh(base, "-m", "venv", env_dir)
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VIRTUAL_ENV")}
    env["CMAKE_BUILD_PARALLEL_LEVEL"] = "2"
    t0 = time.perf_counter()
    sh(env_dir / "bin" / "python", "-m", "pip", "install", "--quiet", "--disable-pip-version-check", source_dir,
       env=env, cwd=root)
    print(f"pip install . took {time.perf_counter() - t0:.0f} s")
    return env_dir, env, root


def test_pip_install_gives_the_package_with_its_version_and_stubs(venv, source_dir):
    env_dir, env, root = venv
    version = re.search(r"project\(brachiate\s+VERSION\s+([0-9.]+)", (source_dir / "CMakeLists.txt").read_text())[1]
    code = ("import brachiate, os\n"
            "scene = brachiate.Scene.load(os.environ['SCENE'])\n"
            "path = brachiate.plan(scene)\n"
            "anim = brachiate.animate(scene, path, fps=30)\n"
            "d = os.path.dirname(brachiate.__file__)\n"
            "print(brachiate.__version__, path.swing_count, anim.complete, d)\n"
            "print(sorted(os.listdir(d)))\n")
    r = sh(env_dir / "bin" / "python", "-c", code, env={**env, "SCENE": str(source_dir / "examples/scenes/default.json")},
           cwd=root)
    first, listing = r.stdout.splitlines()[:2]
    got_version, swings, complete, where = first.split()
    assert got_version == version
    assert swings == "16" and complete == "True"
    assert where.startswith(str(env_dir))  # the installed copy, not the source tree
    for f in ("_core.pyi", "py.typed", "cli.py"):
        assert f in listing
    r = sh(env_dir / "bin" / "pip", "show", "brachiate", env=env, cwd=root)
    assert f"Version: {version}" in r.stdout


def test_pip_installed_command_line_and_example_run(venv, source_dir, tmp_path):
    env_dir, env, _ = venv
    scene = source_dir / "examples" / "scenes" / "default.json"
    r = sh(env_dir / "bin" / "brachiate", "export", scene, "--out", tmp_path / "a.glb", env=env, cwd=tmp_path)
    assert "wrote" in r.stdout and (tmp_path / "a.glb").read_bytes()[:4] == b"glTF"
    r = sh(env_dir / "bin" / "python", "-m", "brachiate", "info", tmp_path / "a.glb", env=env, cwd=tmp_path)
    assert "animations" in r.stdout
    r = sh(env_dir / "bin" / "python", source_dir / "examples" / "plan_forest.py", "--out", tmp_path / "ex",
           env=env, cwd=tmp_path)
    assert "Dijkstra agrees" in r.stdout
