"""cmake --install gives the headers, the libraries, brachiateConfig.cmake and the Python package;
the standalone C++ example builds against that prefix and runs."""

import os
import pathlib
import shutil
import subprocess
import sys

import pytest

import brachiate

BUILD_DIR = pathlib.Path(os.environ.get("BRACHIATE_BINARY_DIR", pathlib.Path(brachiate.__file__).resolve().parents[2]))


def sh(*cmd, **kw):
    r = subprocess.run([str(c) for c in cmd], capture_output=True, text=True, **kw)
    assert r.returncode == 0, f"{' '.join(map(str, cmd))}\n{r.stdout[-3000:]}\n{r.stderr[-3000:]}"
    return r


@pytest.fixture(scope="module")
def prefix(tmp_path_factory):
    p = tmp_path_factory.mktemp("prefix")
    sh("cmake", "--install", BUILD_DIR, "--prefix", p)
    return p


def test_install_gives_headers_libraries_cmake_package_and_python(prefix):
    for f in ("include/brachiate/brachiate.hpp", "include/brachiate/view.hpp", "lib/libbrachiate_core.a",
              "lib/libbrachiate_view.a", "lib/cmake/brachiate/brachiateConfig.cmake",
              "lib/cmake/brachiate/brachiateConfigVersion.cmake", "lib/cmake/brachiate/brachiateCoreTargets.cmake",
              "lib/cmake/brachiate/brachiateViewTargets.cmake", "bin/brachiate"):
        assert (prefix / f).is_file(), f
    site = prefix / f"lib/python{sys.version_info.major}.{sys.version_info.minor}/site-packages"
    pkg = site / "brachiate"
    for f in ("__init__.py", "cli.py", "_core.pyi", "py.typed"):
        assert (pkg / f).is_file(), f
    assert list(pkg.glob("_core*.so")) and list(pkg.glob("_view*.so"))
    # A public header never pulls in CGAL (DESIGN.md): none is named in the installed headers.
    for h in (prefix / "include" / "brachiate").glob("*.hpp"):
        assert "CGAL" not in h.read_text(), h.name

    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    r = sh(sys.executable, "-c", "import brachiate, sys; print(brachiate.__file__, brachiate.__version__)",
           env={**env, "PYTHONPATH": str(site)}, cwd=prefix)
    assert r.stdout.startswith(str(pkg)) and r.stdout.split()[1] == brachiate.__version__
    r = sh(prefix / "bin" / "brachiate", "--version", env=env, cwd=prefix)
    assert r.stdout.strip() == f"brachiate {brachiate.__version__}"


def test_cpp_example_builds_against_the_installed_package_and_runs(prefix, source_dir, tmp_path):
    build = tmp_path / "build"
    gen = ["-G", "Ninja"] if shutil.which("ninja") else []
    with_view = bool(shutil.which("xvfb-run"))
    sh("cmake", "-S", source_dir / "examples" / "cpp", "-B", build, *gen, "-DCMAKE_BUILD_TYPE=Release",
       f"-DCMAKE_PREFIX_PATH={prefix}", f"-DWITH_VIEW={'ON' if with_view else 'OFF'}")
    sh("cmake", "--build", build, "-j", "2")
    out = tmp_path / "out"
    runner = ["xvfb-run", "-a"] if with_view else []
    r = sh(*runner, build / "plan_and_animate", source_dir / "examples" / "scenes" / "default.json", out)
    scene = brachiate.Scene.load(source_dir / "examples" / "scenes" / "default.json")
    path = brachiate.plan(scene)
    assert f"path       {path.swing_count} swings, {path.length:.3f} m" in r.stdout
    assert "keyframe" in r.stdout and "physics" in r.stdout and "a swing missed" not in r.stdout
    # The installed library is the same core: its export is byte for byte the one from Python.
    for solver in (brachiate.KeyframeSolver(), brachiate.PhysicsSolver("normal")):
        anim = brachiate.animate(scene, path, solver, fps=30)
        mine = tmp_path / f"{solver.name}.glb"
        brachiate.export_gltf(anim, mine, scene)
        assert (out / f"{solver.name}.glb").read_bytes() == mine.read_bytes()
        assert (out / f"{solver.name}.bvh").stat().st_size > 0
        if with_view:
            assert (out / f"{solver.name}.png").read_bytes()[:4] == b"\x89PNG"


def test_cpp_example_reports_a_bad_scene(prefix, source_dir, tmp_path):
    build = tmp_path / "build"
    sh("cmake", "-S", source_dir / "examples" / "cpp", "-B", build, f"-DCMAKE_PREFIX_PATH={prefix}")
    sh("cmake", "--build", build)
    bad = tmp_path / "bad.json"
    bad.write_text("{")
    r = subprocess.run([str(build / "plan_and_animate"), str(bad), str(tmp_path / "o")], capture_output=True, text=True)
    assert r.returncode == 1 and "bad.json" in r.stderr
