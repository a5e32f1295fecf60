"""The physics solver beside MuJoCo, in one run: time per simulation step, and a 100-swing course.

brachiate's PhysicsSolver simulates the paper's model: the body and the two hands as point masses
(spheres), the locked hand pinned to its hold, the arm to it a rigid rod, the free hand drawn to
the next hold by soft springs, at a fixed 1 ms step (RATTLE). MuJoCo gets the equivalent chain:
the locked hand a sphere fixed at the hold, the body a sphere one arm length from it on a ball
joint, the free hand a sphere one arm length from the body on a second ball joint; the same
masses, gravity and 1 ms step, no contacts. MuJoCo steps it two ways: a Python loop of
``mj_step`` and ``mujoco.rollout`` (its C loop, the fastest way to step from Python).

Rows: steps per second of each, and the 100-swing course (animation_bench.course) solved with
PhysicsSolver and with BlendSolver (weight 0.5 every swing) beside MuJoCo rolling its chain out
for the same number of steps. Medians of REPEATS runs, of the wall clock (the target's figure)
and of the calling thread's CPU time (both sides step in the calling thread: on a loaded machine
the CPU ratio moves less than the wall ratio). Prints a table and one JSON line.

    PYTHONPATH=build/bench/python .venv/bin/python bench/physics_vs_mujoco.py
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time
from pathlib import Path
from statistics import median

import numpy as np

import brachiate

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
from animation_bench import REPEATS, course  # noqa: E402

SWINGS = 100
FPS = 30.0
TARGET_RATIO = 10.0  # brachiate steps per second / MuJoCo rollout steps per second

CHAIN = """
<mujoco model="brachiation chain">
  <option timestep="{dt}" gravity="0 0 {g}" integrator="Euler"/>
  <default><geom contype="0" conaffinity="0"/></default>
  <worldbody>
    <geom name="locked_hand" type="sphere" size="0.04" pos="0 0 5"/>
    <body name="body" pos="0 0 5">
      <joint name="locked_shoulder" type="ball"/>
      <geom type="sphere" size="0.12" pos="{x} 0 {z}" mass="{body_mass}"/>
      <body name="free_arm" pos="{x} 0 {z}">
        <joint name="free_shoulder" type="ball"/>
        <geom type="sphere" size="0.04" pos="{x} 0 {fz}" mass="{hand_mass}"/>
      </body>
    </body>
  </worldbody>
</mujoco>
"""


CPU = {}  # label -> median CPU seconds of the calling thread, filled by timed()


def timed(fn, label, repeats=REPEATS):
    """Median wall seconds of fn over `repeats` runs; the median CPU seconds go to CPU[label]."""
    wall, cpu = [], []
    for _ in range(repeats):
        c0, t0 = time.thread_time(), time.perf_counter()
        fn()
        wall.append(time.perf_counter() - t0)
        cpu.append(time.thread_time() - c0)
    CPU[label] = median(cpu)
    return median(wall)


def mujoco_chain(settings: brachiate.PhysicsSettings, gibbon: brachiate.GibbonParams):
    import mujoco

    arm = gibbon.arm_length
    hand = settings.hand_mass_fraction * gibbon.mass
    xml = CHAIN.format(dt=settings.time_step, g=-9.81, x=arm * 0.7071, z=-arm * 0.7071, fz=arm * 0.7071,
                       body_mass=gibbon.mass - 2 * hand, hand_mass=hand)
    model = mujoco.MjModel.from_xml_string(xml)
    data = mujoco.MjData(model)
    return mujoco, model, data


def commit() -> str:
    """The checkout's commit (with "+" if it has uncommitted changes), or "?" outside git."""
    try:
        head = subprocess.run(["git", "-C", str(HERE), "rev-parse", "--short", "HEAD"], capture_output=True, text=True,
                              check=True).stdout.strip()
        dirty = subprocess.run(["git", "-C", str(HERE), "status", "--porcelain", "--untracked-files=no"],
                               capture_output=True, text=True, check=True).stdout.strip()
        return head + ("+" if dirty else "")
    except (OSError, subprocess.CalledProcessError):
        return "?"


def main() -> int:
    load_before = os.getloadavg()[0]
    scene = course(SWINGS)
    path = list(range(SWINGS + 1))
    settings = brachiate.PhysicsSettings()
    dt = settings.time_step

    # brachiate: the course, physics and blended (the first run warms up and gives the step count).
    physics = brachiate.PhysicsSolver(settings)
    anim = brachiate.animate(scene, path, solver=physics, fps=FPS)
    simulated = sum(s.duration for s in anim.swings)
    steps = int(round(simulated / dt))
    t_physics = timed(lambda: brachiate.animate(scene, path, solver=physics, fps=FPS), "physics")
    blend = brachiate.BlendSolver()
    weights = [0.5] * SWINGS
    blended = brachiate.animate(scene, path, solver=blend, fps=FPS, weights=weights)
    t_blend = timed(lambda: brachiate.animate(scene, path, solver=blend, fps=FPS, weights=weights), "blend")
    # The bare step: a passive rigid pendulum of one arm length, as many steps.
    t_pendulum = timed(lambda: brachiate.run_pendulum(scene.gibbon.arm_length, 9.81, 1.0, simulated, dt), "pendulum")

    mujoco, model, data = mujoco_chain(settings, scene.gibbon)
    from mujoco import rollout

    def python_loop(n: int) -> None:
        mujoco.mj_resetData(model, data)
        data.qvel[:] = 0.5
        for _ in range(n):
            mujoco.mj_step(model, data)

    loop_steps = min(steps, 20000)  # the Python loop is slow; its rate does not depend on length
    t_loop = timed(lambda: python_loop(loop_steps), "loop")
    mujoco.mj_resetData(model, data)
    data.qvel[:] = 0.5
    spec = mujoco.mjtState.mjSTATE_FULLPHYSICS
    state0 = np.empty(mujoco.mj_stateSize(model, spec))
    mujoco.mj_getState(model, data, state0, spec)
    state0 = state0[None, :]
    t_rollout = timed(lambda: rollout.rollout(model, data, state0, nstep=steps), "rollout")
    final = rollout.rollout(model, data, state0, nstep=steps)[0]
    finite = bool(np.isfinite(final).all())

    rate = {
        "brachiate PhysicsSolver, course": steps / t_physics,
        "brachiate BlendSolver (0.5), course": steps / t_blend,
        "brachiate run_pendulum (bare RATTLE step)": steps / t_pendulum,
        "MuJoCo rollout": steps / t_rollout,
        "MuJoCo mj_step, Python loop": loop_steps / t_loop,
    }
    ratio_physics = rate["brachiate PhysicsSolver, course"] / rate["MuJoCo rollout"]
    ratio_blend = rate["brachiate BlendSolver (0.5), course"] / rate["MuJoCo rollout"]
    cpu_ratio_physics = CPU["rollout"] / CPU["physics"]
    cpu_ratio_blend = CPU["rollout"] / CPU["blend"]

    load_after = os.getloadavg()[0]
    print(f"Physics beside MuJoCo {mujoco.__version__}: a {SWINGS}-swing course, {simulated:.1f} s simulated "
          f"= {steps:,} steps of {dt * 1e3:g} ms; medians of {REPEATS} runs; commit {commit()}, "
          f"load average {load_before:.2f} -> {load_after:.2f} ({os.cpu_count()} cores)")
    print(f"  {'what':<46}{'s':>10}{'M steps/s':>12}{'us/step':>10}{'CPU us/step':>13}")
    rows = [
        ("brachiate PhysicsSolver, course (30 fps out)", t_physics, rate["brachiate PhysicsSolver, course"],
         "physics"),
        ("brachiate BlendSolver 0.5, course (30 fps out)", t_blend, rate["brachiate BlendSolver (0.5), course"],
         "blend"),
        ("brachiate run_pendulum, same steps", t_pendulum, rate["brachiate run_pendulum (bare RATTLE step)"],
         "pendulum"),
        ("MuJoCo 3-body chain, rollout", t_rollout, rate["MuJoCo rollout"], "rollout"),
        (f"MuJoCo 3-body chain, mj_step loop ({loop_steps:,})", t_loop, rate["MuJoCo mj_step, Python loop"], "loop"),
    ]
    for label, t, r, key in rows:
        n = loop_steps if key == "loop" else steps
        print(f"  {label:<46}{t:>10.4f}{r / 1e6:>12.3f}{1e6 / r:>10.3f}{CPU[key] / n * 1e6:>13.3f}")
    print(f"  ratio per step, PhysicsSolver / MuJoCo rollout: {ratio_physics:.2f}x "
          f"(blended {ratio_blend:.2f}x; target {TARGET_RATIO:g}x); "
          f"by CPU time {cpu_ratio_physics:.2f}x (blended {cpu_ratio_blend:.2f}x)")
    print(f"  course complete: physics {anim.complete}, blended {blended.complete}; MuJoCo state finite: {finite}")
    print(json.dumps({
        "mujoco": mujoco.__version__,
        "commit": commit(),
        "load_average": [load_before, load_after],
        "swings": SWINGS,
        "simulated_s": simulated,
        "steps": steps,
        "time_s": {label: t for label, t, _, _ in rows},
        "cpu_s": {label: CPU[key] for label, _, _, key in rows},
        "cpu_ratio_physics_over_rollout": cpu_ratio_physics,
        "cpu_ratio_blend_over_rollout": cpu_ratio_blend,
        "steps_per_s": rate,
        "ratio_physics_over_rollout": ratio_physics,
        "ratio_blend_over_rollout": ratio_blend,
        "target_ratio": TARGET_RATIO,
        "complete": [anim.complete, blended.complete],
    }))
    return 0 if finite else 1


if __name__ == "__main__":
    raise SystemExit(main())
