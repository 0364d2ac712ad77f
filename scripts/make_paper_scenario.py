#!/usr/bin/env python3
"""Writes the paper's workspace (Shaffer & Herb, Fig. 2 and Section V, after
NASA Goddard's testbed) and the waypoints of its three tasks, in SI units.

  two 7-DOF arms with cylsphere (capsule) links, reach 1.90 m (75 in);
  three tables (a top and four legs each), a box on each, two pedestals and
  a floor: 35 primitives; a 250 in (6.35 m) workspace inside an 8 m root cube;
  tip speed 24 in/s (0.6096 m/s); loop timing that gives the paper's 1.2 in
  (0.03048 m) buffer (docs/safety-buffer.md).

The waypoints come from closed-form inverse kinematics of the arm's pitch
joints (j2, j4, j6 act in one vertical plane; j1 turns that plane), so each
task's poses are computed, not hand-tuned. The traces are then made by
`octoguard interpolate` (scripts/make_paper_tasks.sh).
"""
import json, math, os

OUT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scenarios", "paper")
IN = 0.0254

LINKS = [  # name, length along x (link1 along z), capsule radius
    ("link1", 0.30, 0.08), ("link2", 0.45, 0.07), ("link3", 0.45, 0.06), ("link4", 0.30, 0.055),
    ("link5", 0.20, 0.05), ("link6", 0.12, 0.045), ("link7", 0.08, 0.04)]
AXES = [[0, 0, 1], [0, 1, 0], [1, 0, 0], [0, 1, 0], [1, 0, 0], [0, 1, 0], [1, 0, 0]]
PITCH_LIMIT = 2.2

def arm(name, base_xyz):
    links = [{"name": "base"}]
    joints = []
    parent = "base"
    origin = [0, 0, 0]
    for i, (ln, length, radius) in enumerate(LINKS):
        b = [0, 0, length] if ln == "link1" else [length, 0, 0]
        links.append({"name": ln, "primitives": [{"type": "capsule", "a_m": [0, 0, 0], "b_m": b, "radius_m": radius}]})
        pitch = AXES[i] == [0, 1, 0]
        joints.append({"name": "j%d" % (i + 1), "type": "revolute", "parent": parent, "child": ln,
                       "origin": {"xyz_m": origin}, "axis": AXES[i],
                       "lower": -PITCH_LIMIT if pitch else -math.pi, "upper": PITCH_LIMIT if pitch else math.pi,
                       "velocity": 1.0})
        parent = ln
        origin = b
    return {"name": name, "base": {"xyz_m": base_xyz}, "max_speed_mps": round(24 * IN, 6), "links": links, "joints": joints}

def box(name, c, h, movable=False):
    o = {"name": name, "pose": {"xyz_m": c}, "shape": {"type": "box", "half_extents_m": h}}
    if movable:
        o["movable"] = True
    return o

def table(name, cx, cy, hx, hy):
    top_z, leg_h = -0.30, 0.30
    objs = [box(name + "/top", [cx, cy, top_z], [hx, hy, 0.025])]
    k = 0
    for sx in (-1, 1):
        for sy in (-1, 1):
            k += 1
            objs.append(box("%s/leg%d" % (name, k), [cx + sx * (hx - 0.05), cy + sy * (hy - 0.05), top_z - 0.025 - leg_h],
                            [0.03, 0.03, leg_h]))
    return objs

objects = [box("floor", [0, 0, -1.0], [3.0, 3.0, 0.05]),
           box("pedestal_left", [0, 0.75, -0.5], [0.15, 0.15, 0.45]),
           box("pedestal_right", [0, -0.75, -0.5], [0.15, 0.15, 0.45])]
objects += table("table_front", 1.25, 0.0, 0.40, 0.80)
objects += table("table_right", 0.30, -2.0, 0.50, 0.40)
objects += table("table_left", 0.30, 2.0, 0.50, 0.40)
objects += [box("box_front", [1.20, 0.30, -0.175], [0.1, 0.1, 0.1]),
            box("box_right", [0.30, -2.0, -0.175], [0.1, 0.1, 0.1]),
            box("box_left", [0.30, 2.0, -0.175], [0.1, 0.1, 0.1])]

scene = {
    "format": "octoguard-scene/1",
    "workspace": {"origin_m": [-4, -4, -4], "edge_m": 8},
    "octree": {"split_threshold": 10},
    "timing": {"cycle_s": 0.03, "latency_s": 0.005, "stop_issue_s": 0.0, "braking_s": 0.015,
               "position_uncertainty_m": 0.0},
    "robots": [arm("left", [0, 0.75, 0]), arm("right", [0, -0.75, 0])],
    "objects": objects,
    # The wrist: link6 is 0.12 m long, so link5 and link7 sit within two buffers
    # of each other by construction; like the pedestal under link1, they never warn.
    "compatible": [["left/link1", "pedestal_left"], ["right/link1", "pedestal_right"],
                   ["left/link5", "left/link7"], ["right/link5", "right/link7"]],
}

# --- inverse kinematics in the arm's vertical plane -------------------------
L1, L2, L3 = 0.90, 0.50, 0.20  # link2+link3, link4+link5, link6+link7
SHOULDER = 0.30

def ik(base, target, tool_pitch):
    """Joint angles putting the tip at target (world) with the last segment at
    tool_pitch (rad below horizontal). Pitch is positive downwards (about +y)."""
    dx, dy = target[0] - base[0], target[1] - base[1]
    yaw = math.atan2(dy, dx)
    r = math.hypot(dx, dy) - L3 * math.cos(tool_pitch)
    h = SHOULDER - (target[2] - base[2]) - L3 * math.sin(tool_pitch)  # depth below the shoulder
    d2 = r * r + h * h
    cb = (d2 - L1 * L1 - L2 * L2) / (2 * L1 * L2)
    if abs(cb) > 1:
        raise ValueError("target out of reach")
    b = math.acos(cb)  # elbow bends downwards
    a = math.atan2(h, r) - math.atan2(L2 * math.sin(b), L1 + L2 * math.cos(b))
    c = tool_pitch - a - b
    return [yaw, a, 0.0, b, 0.0, c, 0.0]

LB, RB = (0, 0.75, 0), (0, -0.75, 0)
HOME = [0.0] * 7
left_above = ik(LB, (1.20, 0.30, 0.10), math.pi / 2)     # above box_front, gripper down
left_low = ik(LB, (1.20, 0.30, 0.02), math.pi / 2)       # closer, still clear of the box
left_into = ik(LB, (0.95, 0.60, -0.33), math.pi / 2)     # task 2: down into the front table, clear of the box
right_above = ik(RB, (0.30, -2.0, 0.10), math.pi / 2)    # above box_right
right_pre = ik(RB, (1.05, 0.12, 0.12), 0.0)              # task 3: behind box_front, gripper level
right_grasp = ik(RB, (1.05, 0.12, -0.20), 0.0)           # task 3: down to the box, the wrist into the table

def write_waypoints(path, rows):
    names = ["left/j%d" % i for i in range(1, 8)] + ["right/j%d" % i for i in range(1, 8)]
    with open(path, "w") as f:
        f.write("# waypoints: one row per pose; hold_s pauses at the pose (octoguard interpolate)\n")
        f.write(",".join(names + ["hold_s"]) + "\n")
        for left, right, hold in rows:
            f.write(",".join("%.6f" % v for v in left + right) + ",%g\n" % hold)

os.makedirs(OUT, exist_ok=True)
with open(os.path.join(OUT, "scene.json"), "w") as f:
    json.dump(scene, f, indent=1)
    f.write("\n")
write_waypoints(os.path.join(OUT, "task1.waypoints.csv"),
                [(HOME, HOME, 0), (left_above, right_above, 2), (left_low, right_above, 2), (left_above, right_above, 0)])
write_waypoints(os.path.join(OUT, "task2.waypoints.csv"), [(HOME, HOME, 0), (left_into, right_above, 0)])
write_waypoints(os.path.join(OUT, "task3.waypoints.csv"),
                [(HOME, HOME, 0), (HOME, right_pre, 3), (HOME, right_grasp, 0)])
print("wrote", OUT, "with", 14 + len(objects), "primitives")
