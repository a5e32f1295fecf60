"""Renders five frames around the grasp of the default scene's physics swing 4 (120 fps, every second
frame) as one strip, and prints the torso turn and joint step there. docs/images/grasp_before_after.png
is this strip from main before the motion work (14ee740) above the same from the current code:

    PYTHONPATH=build/release/python xvfb-run -a .venv/bin/python docs/scripts/render_grasp.py out.png
"""
import sys

import numpy as np

import brachiate as b
from brachiate import view

out = sys.argv[1]
s = b.Scene.from_json(open('examples/scenes/default.json').read())
a = b.animate(s, solver=b.PhysicsSolver(), fps=120)
sw = a.swings[4]
tg = sw.start_time + sw.duration
P = a.positions
ts = [tg - 4/120, tg - 2/120, tg, tg + 2/120, tg + 4/120]
imgs = [view.render(s, a, time=t, width=320, height=300, camera="follow") for t in ts]
strip = np.concatenate(imgs, axis=1)
view.save_png(strip, out)
J = list(b.JOINT_NAMES)
ax = P[:, J.index("Neck")] - P[:, J.index("Hips")]
ax /= np.linalg.norm(ax, axis=1)[:, None]
turn = np.degrees(np.arccos(np.clip((ax[1:] * ax[:-1]).sum(1), -1, 1)))
lo, hi = int(sw.start_time*120), int(tg*120) + 6
step = np.linalg.norm(np.diff(P, axis=0), axis=2).max(1)
print("swing 4 (grasp at %.3f s): torso axis turn max %.1f deg/frame, largest joint step %.3f m/frame around it" % (tg, turn[lo:hi].max(), step[lo:hi].max()))
