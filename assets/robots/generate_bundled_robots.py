#!/usr/bin/env python3
"""Writes the bundled robot descriptions (URDF) and robot files (*.robot.json) in this folder.

Authored for PBD Workbench from published kinematics with primitive geometry; docs/robots.md
explains every number. Run from anywhere: `python3 assets/robots/generate_bundled_robots.py`.
The outputs are committed; this script documents how they were made and regenerates them exactly.
"""

import json
import math
import os
import re

HERE = os.path.dirname(os.path.abspath(__file__))
PI = math.pi


def fmt(v):
    s = repr(round(v, 10))
    return s[:-2] if s.endswith(".0") else s


def vec(v):
    return " ".join(fmt(x) for x in v)


def geometry_xml(kind, size):
    if kind == "box":
        return f'<box size="{vec(size)}"/>'
    if kind == "cylinder":
        return f'<cylinder radius="{fmt(size[0])}" length="{fmt(size[1])}"/>'
    return f'<sphere radius="{fmt(size[0])}"/>'


class Urdf:
    def __init__(self, name, header):
        self.name = name
        self.lines = ['<?xml version="1.0"?>', header, f'<robot name="{name}">']
        self.materials = {}

    def material(self, name, rgba):
        self.lines.append(f'  <material name="{name}"><color rgba="{vec(rgba)}"/></material>')

    def link(self, name, shapes, collide=True):
        """shapes: list of (kind, size, xyz, rpy, material)."""
        self.lines.append(f'  <link name="{name}">')
        for kind, size, xyz, rpy, mat in shapes:
            geom = geometry_xml(kind, size)
            origin = f'<origin xyz="{vec(xyz)}" rpy="{vec(rpy)}"/>'
            self.lines.append(f'    <visual>{origin}<geometry>{geom}</geometry><material name="{mat}"/></visual>')
        if collide:
            for kind, size, xyz, rpy, mat in shapes:
                geom = geometry_xml(kind, size)
                origin = f'<origin xyz="{vec(xyz)}" rpy="{vec(rpy)}"/>'
                self.lines.append(f'    <collision>{origin}<geometry>{geom}</geometry></collision>')
        self.lines.append("  </link>")

    def joint(self, name, kind, parent, child, xyz=(0, 0, 0), rpy=(0, 0, 0), axis=None, limit=None, mimic=None):
        self.lines.append(f'  <joint name="{name}" type="{kind}">')
        self.lines.append(f'    <parent link="{parent}"/><child link="{child}"/>')
        self.lines.append(f'    <origin xyz="{vec(xyz)}" rpy="{vec(rpy)}"/>')
        if axis is not None:
            self.lines.append(f'    <axis xyz="{vec(axis)}"/>')
        if limit is not None:
            lo, hi, vel = limit
            self.lines.append(f'    <limit lower="{fmt(lo)}" upper="{fmt(hi)}" effort="10" velocity="{fmt(vel)}"/>')
        if mimic is not None:
            self.lines.append(f'    <mimic joint="{mimic[0]}" multiplier="{fmt(mimic[1])}" offset="{fmt(mimic[2])}"/>')
        self.lines.append("  </joint>")

    def write(self, filename):
        self.lines.append("</robot>")
        with open(os.path.join(HERE, filename), "w") as f:
            f.write("\n".join(self.lines) + "\n")


def write_json(filename, data):
    text = json.dumps(data, indent=2)
    # Short lists of numbers or names on one line.
    text = re.sub(r"\[\s*([^\[\]{}]*?)\s*\]", lambda m: "[" + re.sub(r"\s*\n\s*", " ", m.group(1)) + "]", text)
    with open(os.path.join(HERE, filename), "w") as f:
        f.write(text + "\n")


def phalanx(length, radius, mat, tip=False):
    """A finger segment along +z of its link frame: a cylinder of `length` (the collision model
    fits a capsule / frustum with hemispherical caps to it, Kang §7.6), a sphere at the tip."""
    shapes = [("cylinder", (radius, length), (0, 0, length / 2), (0, 0, 0), mat)]
    if tip:
        shapes.append(("sphere", (radius,), (0, 0, length), (0, 0, 0), mat))
    return shapes


# ---------------------------------------------------------------------------------------------
# PUMA 560 (standard DH, Corke 1996; Corke & Armstrong-Helouvry 1994; limits Wang & Chen 1991)
# ---------------------------------------------------------------------------------------------
def puma560():
    dh = [  # d, a, alpha (theta = q)
        (0.0, 0.0, PI / 2),
        (0.0, 0.4318, 0.0),
        (0.15005, 0.0203, -PI / 2),
        (0.4318, 0.0, PI / 2),
        (0.0, 0.0, -PI / 2),
        (0.0, 0.0, 0.0),
    ]
    limits_deg = [(-160, 160), (-45, 225), (-225, 45), (-110, 170), (-100, 100), (-266, 266)]
    velocity = [1.0, 1.0, 1.0, 2.0, 2.0, 2.0]  # rad/s, docs/robots.md "PUMA 560"
    u = Urdf("puma560", (
        "<!-- PUMA 560, authored for PBD Workbench from the standard Denavit-Hartenberg parameters of\n"
        "     P. I. Corke, \"A robotics toolbox for MATLAB\", IEEE Robotics & Automation Magazine 3(1), 1996\n"
        "     (mdl_puma560; Corke & Armstrong-Helouvry, ICRA 1994), joint limits of Wang & Chen 1991 as in that\n"
        "     toolbox. d1 = 0: the base frame is at shoulder height (the pedestal reaches 0.67183 m down).\n"
        "     Standard DH -> URDF: link_i's frame = DH frame_{i-1} * Rz(q_i) (joint i rotates about z of\n"
        "     frame_{i-1}); the fixed part of row i, Tz(d_i) Tx(a_i) Rx(alpha_i), is the origin of joint i+1\n"
        "     (xyz = a_i 0 d_i, rpy = alpha_i 0 0). The flange is 0.05625 m beyond the wrist centre along z6.\n"
        "     Geometry: primitive shapes. Generated by generate_bundled_robots.py. -->"))
    u.material("puma_grey", (0.75, 0.75, 0.72, 1))
    u.material("puma_dark", (0.3, 0.3, 0.32, 1))
    u.link("link_0", [("cylinder", (0.1, 0.67183), (0, 0, -0.67183 / 2), (0, 0, 0), "puma_dark")])
    geometry = {
        1: [("cylinder", (0.09, 0.24), (0, 0, 0), (0, 0, 0), "puma_grey")],
        2: [("box", (0.4318 + 0.16, 0.12, 0.12), (0.4318 / 2, 0, 0.0), (0, 0, 0), "puma_grey"),
            ("cylinder", (0.085, 0.2), (0, 0, 0.0), (0, 0, 0), "puma_grey")],
        3: [("box", (0.08, 0.4318, 0.08), (0.0203, 0.4318 / 2 - 0.02, 0.15005), (0, 0, 0), "puma_grey"),
            ("cylinder", (0.07, 0.16), (0, 0, 0.1), (0, 0, 0), "puma_grey")],
        4: [("cylinder", (0.045, 0.09), (0, 0, 0), (0, 0, 0), "puma_dark")],
        5: [("sphere", (0.042,), (0, 0, 0), (0, 0, 0), "puma_grey")],
        6: [("cylinder", (0.03, 0.05), (0, 0, 0.025), (0, 0, 0), "puma_dark")],
    }
    for i in range(1, 7):
        u.link(f"link_{i}", geometry[i])
        d, a, alpha = dh[i - 2] if i > 1 else (0.0, 0.0, 0.0)
        lo, hi = limits_deg[i - 1]
        u.joint(f"joint{i}", "revolute", f"link_{i-1}", f"link_{i}", xyz=(a, 0, d), rpy=(alpha, 0, 0),
                axis=(0, 0, 1), limit=(math.radians(lo), math.radians(hi), velocity[i - 1]))
    d6, a6, alpha6 = dh[5]
    u.link("flange", [("cylinder", (0.032, 0.006), (0, 0, -0.003), (0, 0, 0), "puma_dark")])
    u.joint("flange_mount", "fixed", "link_6", "flange", xyz=(a6, 0, d6 + 0.05625), rpy=(alpha6, 0, 0))
    u.write("puma560.urdf")
    write_json("puma560.robot.json", {
        "format": "pbd-robot", "version": 1, "name": "puma560",
        "notes": "Standard DH from Corke 1996 (mdl_puma560), limits Wang & Chen 1991; flange 0.05625 m beyond the wrist centre. docs/robots.md",
        "description": "puma560.urdf",
        "arm": {"flange_link": "flange", "position": [0, 0, 0], "rpy": [0, 0, 0]},
    })


# ---------------------------------------------------------------------------------------------
# Hands: every finger is a chain abduction (axis x of the finger frame) + flexion joints (axis
# ±y), its segments along +z of their link frames, flexion positive = closing (towards the palm's
# normal side). The hand frame: palm surface at z = 0, palm normal +z.
# ---------------------------------------------------------------------------------------------
def finger_chain(u, prefix, parent, xyz, rpy, lengths, radius, flex_axis, limits, velocity, mat, stub=0.0):
    """limits: [(lo, hi)] for abduction then each flexion joint. lengths: the flexing segments.
    `stub` > 0 gives the abduction link a length (Salisbury's short base link)."""
    links = []
    base = f"{prefix}_base"
    if stub > 0:
        u.link(base, phalanx(stub, radius, mat))
    else:
        u.link(base, [("sphere", (radius * 1.05,), (0, 0, 0), (0, 0, 0), mat)])
    u.joint(f"{prefix}_j0", "revolute", parent, base, xyz=xyz, rpy=rpy, axis=(1, 0, 0),
            limit=(limits[0][0], limits[0][1], velocity))
    links.append(base)
    names = {3: ["proximal", "medial", "distal"], 2: ["proximal", "distal"]}[len(lengths)]
    prev, offset = base, stub
    for k, length in enumerate(lengths):
        name = f"{prefix}_{names[k]}"
        u.link(name, phalanx(length, radius, mat, tip=(k == len(lengths) - 1)))
        u.joint(f"{prefix}_j{k + 1}", "revolute", prev, name, xyz=(0, 0, offset), axis=flex_axis,
                limit=(limits[k + 1][0], limits[k + 1][1], velocity))
        links.append(name)
        prev, offset = name, length
    return links, lengths[-1]


def utah_mit_hand():
    # Jacobsen et al., "Design of the Utah/MIT dextrous hand", ICRA 1986: four fingers with four
    # DOF each (abduction + three flexions), the thumb opposing three parallel fingers. Sizes here
    # are about 1.4x a human hand's (docs/robots.md).
    u = Urdf("utah_mit_hand", (
        "<!-- Utah/MIT-layout hand, authored for PBD Workbench: four fingers x 4 DOF (abduction + 3 flexion),\n"
        "     the thumb (primary) opposing three parallel fingers (secondary), after S. C. Jacobsen et al.,\n"
        "     \"Design of the Utah/M.I.T. dextrous hand\", IEEE ICRA 1986, pp. 1520-1532. Dimensions about 1.4x\n"
        "     a human hand. Palm surface z = 0, palm normal +z, fingers along +x; flexion is positive closing.\n"
        "     Generated by generate_bundled_robots.py. -->"))
    u.material("palm_grey", (0.55, 0.57, 0.6, 1))
    u.material("finger_blue", (0.35, 0.45, 0.7, 1))
    u.material("thumb_red", (0.7, 0.35, 0.3, 1))
    u.link("palm", [("box", (0.12, 0.10, 0.03), (0.06, 0, -0.015), (0, 0, 0), "palm_grey")])
    radius = 0.011
    velocity = 3.0
    finger_limits = [(-0.35, 0.35), (-0.2, 1.6), (0.0, 1.7), (0.0, 1.6)]
    fingers = []
    for name, y in (("index", 0.032), ("middle", 0.0), ("ring", -0.032)):
        # Finger frame: Ry(pi/2) — z along the finger (+x of the palm), x = -z of the palm; flexion
        # about -y turns the finger towards the palm's normal.
        links, last = finger_chain(u, name, "palm", (0.12, y, -0.012), (0, PI / 2, 0), [0.060, 0.040, 0.032],
                                   radius, (0, -1, 0), finger_limits, velocity, "finger_blue")
        fingers.append({"name": name, "role": "secondary", "links": links, "tip_link": links[-1],
                        "tip_point": [0, 0, last], "tip_radius": radius})
    # Thumb: at the base of the palm, pointing out of the palm (+z); flexion about +y turns it
    # towards the fingers (+x).
    links, last = finger_chain(u, "thumb", "palm", (0.03, 0.0, 0.0), (0, 0, 0), [0.050, 0.040, 0.032], radius,
                               (0, 1, 0), [(-0.5, 0.5), (-0.2, 1.5), (0.0, 1.6), (0.0, 1.6)], velocity, "thumb_red")
    fingers.insert(0, {"name": "thumb", "role": "primary", "links": links, "tip_link": links[-1],
                       "tip_point": [0, 0, last], "tip_radius": radius})
    u.write("utah_mit_hand.urdf")
    write_json("utah_mit_hand.robot.json", {
        "format": "pbd-robot", "version": 1, "name": "utah_mit_hand",
        "notes": "Utah/MIT layout (Jacobsen et al. 1986): thumb primary, index/middle/ring secondary; pivot per Kang 7.7.1. docs/robots.md",
        "description": "utah_mit_hand.urdf",
        "hand": {"fingers": fingers, "palm_links": ["palm"],
                 "pivot": {"link": "palm", "position": [0.07, 0, 0], "rpy": [0, 0, 0]}},
    })


def salisbury_hand():
    # Salisbury & Craig, "Articulated hands: force control and kinematic issues", IJRR 1(1), 1982;
    # Mason & Salisbury, "Robot Hands and the Mechanics of Manipulation", MIT Press 1985: three
    # fingers x 3 DOF, one (the thumb) opposing two side-by-side fingers.
    u = Urdf("salisbury_hand", (
        "<!-- Salisbury (Stanford/JPL) layout hand, authored for PBD Workbench: three fingers x 3 DOF (a short\n"
        "     abduction link, then two flexion joints), the thumb (primary) opposing two side-by-side fingers\n"
        "     (secondary), after J. K. Salisbury and J. J. Craig, \"Articulated hands: force control and kinematic\n"
        "     issues\", IJRR 1(1), 1982, and M. T. Mason and J. K. Salisbury, \"Robot Hands and the Mechanics of\n"
        "     Manipulation\", MIT Press, 1985. Palm surface z = 0, fingers point out of the palm (+z); flexion is\n"
        "     positive closing (the fingers towards -x, the thumb towards +x). Generated by\n"
        "     generate_bundled_robots.py. -->"))
    u.material("palm_grey", (0.55, 0.57, 0.6, 1))
    u.material("finger_green", (0.35, 0.6, 0.45, 1))
    u.material("thumb_red", (0.7, 0.35, 0.3, 1))
    u.link("palm", [("box", (0.10, 0.09, 0.03), (0, 0, -0.015), (0, 0, 0), "palm_grey")])
    radius = 0.01
    velocity = 2.0
    limits = [(-0.6, 0.6), (-0.6, 1.4), (0.0, 1.9)]
    fingers = []
    links, last = finger_chain(u, "thumb", "palm", (-0.03, 0, 0), (0, 0, 0), [0.055, 0.045], radius, (0, 1, 0),
                               limits, velocity, "thumb_red", stub=0.02)
    fingers.append({"name": "thumb", "role": "primary", "links": links, "tip_link": links[-1],
                    "tip_point": [0, 0, last], "tip_radius": radius})
    for name, y in (("finger_left", 0.025), ("finger_right", -0.025)):
        links, last = finger_chain(u, name, "palm", (0.03, y, 0), (0, 0, 0), [0.055, 0.045], radius, (0, -1, 0),
                                   limits, velocity, "finger_green", stub=0.02)
        fingers.append({"name": name, "role": "secondary", "links": links, "tip_link": links[-1],
                        "tip_point": [0, 0, last], "tip_radius": radius})
    u.write("salisbury_hand.urdf")
    write_json("salisbury_hand.robot.json", {
        "format": "pbd-robot", "version": 1, "name": "salisbury_hand",
        "notes": "Salisbury layout (Salisbury & Craig 1982; Mason & Salisbury 1985): thumb primary, two fingers secondary; pivot per Kang 7.7.1. docs/robots.md",
        "description": "salisbury_hand.urdf",
        "hand": {"fingers": fingers, "palm_links": ["palm"],
                 "pivot": {"link": "palm", "position": [0, 0, 0], "rpy": [0, 0, 0]}},
    })


def parallel_jaw_gripper():
    u = Urdf("parallel_jaw_gripper", (
        "<!-- Parallel-jaw gripper, authored for PBD Workbench: two prismatic jaws along y, the right jaw a mimic\n"
        "     of the left; 0 = open (100 mm between the jaw faces, the Chapter 8 receptacle is 80 mm), 0.05 = closed. Palm surface z = 0, jaws along +z.\n"
        "     Generated by generate_bundled_robots.py. -->"))
    u.material("palm_grey", (0.55, 0.57, 0.6, 1))
    u.material("jaw_dark", (0.25, 0.25, 0.28, 1))
    u.link("palm", [("box", (0.04, 0.15, 0.04), (0, 0, -0.02), (0, 0, 0), "palm_grey")])
    jaw = [("box", (0.02, 0.01, 0.06), (0, 0, 0.03), (0, 0, 0), "jaw_dark")]
    u.link("left_jaw", jaw)
    u.link("right_jaw", jaw)
    u.joint("left_slide", "prismatic", "palm", "left_jaw", xyz=(0, 0.055, 0), axis=(0, -1, 0), limit=(0.0, 0.05, 0.1))
    u.joint("right_slide", "prismatic", "palm", "right_jaw", xyz=(0, -0.055, 0), axis=(0, 1, 0),
            limit=(0.0, 0.05, 0.1), mimic=("left_slide", 1.0, 0.0))
    u.write("parallel_jaw_gripper.urdf")
    write_json("parallel_jaw_gripper.robot.json", {
        "format": "pbd-robot", "version": 1, "name": "parallel_jaw_gripper",
        "notes": "Left jaw primary, right jaw (mimic) secondary; pivot x from the left jaw to the right one (Kang 7.7.1). docs/robots.md",
        "description": "parallel_jaw_gripper.urdf",
        "hand": {
            "fingers": [
                {"name": "left_jaw", "role": "primary", "links": ["left_jaw"], "tip_point": [0, 0, 0.05], "tip_radius": 0.005},
                {"name": "right_jaw", "role": "secondary", "links": ["right_jaw"], "tip_point": [0, 0, 0.05], "tip_radius": 0.005},
            ],
            "palm_links": ["palm"],
            "pivot": {"link": "palm", "position": [0, 0, 0], "rpy": [0, 0, -PI / 2]},
        },
    })


if __name__ == "__main__":
    puma560()
    utah_mit_hand()
    salisbury_hand()
    parallel_jaw_gripper()
