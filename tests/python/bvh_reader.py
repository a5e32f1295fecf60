"""A small BVH reader written for the tests, independent of the exporter: it parses the
hierarchy and the motion and runs forward kinematics with the channel order each joint declares."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np


@dataclass
class BvhJoint:
    name: str
    parent: int
    offset: np.ndarray
    channels: list = field(default_factory=list)


def _rot(axis: str, deg: float) -> np.ndarray:
    a = math.radians(deg)
    c, s = math.cos(a), math.sin(a)
    if axis == "X":
        return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])
    if axis == "Y":
        return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def read_bvh(text: str):
    tokens = text.split()
    i = 0
    joints: list[BvhJoint] = []
    stack: list[int] = []
    assert tokens[i] == "HIERARCHY"
    i += 1
    while tokens[i] != "MOTION":
        t = tokens[i]
        if t in ("ROOT", "JOINT"):
            joints.append(BvhJoint(tokens[i + 1], stack[-1] if stack else -1, np.zeros(3)))
            i += 2
        elif t == "End":
            joints.append(BvhJoint("End Site", stack[-1], np.zeros(3)))
            i += 2
        elif t == "{":
            stack.append(len(joints) - 1)
            i += 1
        elif t == "}":
            stack.pop()
            i += 1
        elif t == "OFFSET":
            joints[stack[-1]].offset = np.array([float(x) for x in tokens[i + 1:i + 4]])
            i += 4
        elif t == "CHANNELS":
            n = int(tokens[i + 1])
            joints[stack[-1]].channels = tokens[i + 2:i + 2 + n]
            i += 2 + n
        else:
            raise ValueError(f"unexpected token {t!r}")
    assert tokens[i + 1] == "Frames:"
    frames = int(tokens[i + 2])
    assert tokens[i + 3] == "Frame" and tokens[i + 4] == "Time:"
    frame_time = float(tokens[i + 5])
    values = np.array([float(x) for x in tokens[i + 6:]])
    nch = sum(len(j.channels) for j in joints)
    assert values.size == frames * nch, (values.size, frames, nch)
    return joints, frame_time, values.reshape(frames, nch)


def forward_kinematics(joints, motion_row) -> dict:
    """World positions of every named joint for one frame, in the file's units."""
    pos, rot = {}, {}
    k = 0
    world = []
    for idx, j in enumerate(joints):
        local_t = j.offset.copy()
        local_r = np.eye(3)
        for ch in j.channels:
            v = motion_row[k]
            k += 1
            if ch.endswith("position"):
                local_t["XYZ".index(ch[0])] += v
            else:
                local_r = local_r @ _rot(ch[0], v)
        if j.parent < 0:
            R, T = local_r, local_t
        else:
            PR, PT = world[j.parent]
            R, T = PR @ local_r, PT + PR @ local_t
        world.append((R, T))
        if j.name != "End Site":
            pos[j.name] = T
    return pos
