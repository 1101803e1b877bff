#!/usr/bin/env python3
"""Writes affgrasp's own robot descriptions: sdh.urdf (the Schunk SDH alone, palm as root) and
kr5_sixx_r850_sdh.urdf (the KUKA KR5 sixx R850 with the SDH on its flange).

Every number comes from /work/shared/reference/robots-and-quality.md (joint origins, axes, limits,
link body sizes, masses) except the arm's collision envelopes, which are our own boxes/cylinders
sized from the joint anchors (see docs/robots.md). Run from anywhere:

    python3 assets/robots/generate_urdf.py

and commit both outputs; the Rust tests load them and check them against the reference table.
"""
import math
import os

HERE = os.path.dirname(os.path.abspath(__file__))
PI = math.pi


def fmt(*values):
    return " ".join(f"{v:.17g}" if abs(v) > 1e-12 else "0" for v in values)


def box_inertia(mass, sx, sy, sz):
    return (mass * (sy * sy + sz * sz) / 12.0,
            mass * (sx * sx + sz * sz) / 12.0,
            mass * (sx * sx + sy * sy) / 12.0)


def inertial(mass, com, size):
    ixx, iyy, izz = box_inertia(mass, *size)
    return (f'    <inertial>\n      <origin xyz="{fmt(*com)}" rpy="0 0 0"/>\n'
            f'      <mass value="{mass:.6g}"/>\n'
            f'      <inertia ixx="{ixx:.6g}" ixy="0" ixz="0" iyy="{iyy:.6g}" iyz="0" izz="{izz:.6g}"/>\n'
            f'    </inertial>\n')


def geometry_xml(kind, dims):
    if kind == "box":
        return f'<box size="{fmt(*dims)}"/>'
    if kind == "cylinder":
        return f'<cylinder radius="{dims[0]:.6g}" length="{dims[1]:.6g}"/>'
    raise ValueError(kind)


def shapes(kind, dims, xyz, rpy=(0.0, 0.0, 0.0), material="grey"):
    g = geometry_xml(kind, dims)
    o = f'<origin xyz="{fmt(*xyz)}" rpy="{fmt(*rpy)}"/>'
    return (f'    <visual>\n      {o}\n      <geometry>{g}</geometry>\n'
            f'      <material name="{material}"/>\n    </visual>\n'
            f'    <collision>\n      {o}\n      <geometry>{g}</geometry>\n    </collision>\n')


def link(name, body=""):
    if not body:
        return f'  <link name="{name}"/>\n'
    return f'  <link name="{name}">\n{body}  </link>\n'


def joint(name, kind, parent, child, xyz, rpy=(0.0, 0.0, 0.0), axis=None, limits=None,
          velocity=None, effort=None, mimic=None, comment=None):
    s = f"  <!-- {comment} -->\n" if comment else ""
    s += f'  <joint name="{name}" type="{kind}">\n'
    s += f'    <origin xyz="{fmt(*xyz)}" rpy="{fmt(*rpy)}"/>\n'
    s += f'    <parent link="{parent}"/>\n    <child link="{child}"/>\n'
    if axis is not None:
        s += f'    <axis xyz="{fmt(*axis)}"/>\n'
    if limits is not None:
        if not (velocity and velocity > 0 and effort and effort > 0):
            raise ValueError(f"{name}: every actuated joint needs its velocity and effort limits")
        s += (f'    <limit lower="{limits[0]:.15g}" upper="{limits[1]:.15g}" effort="{effort:.9g}" '
              f'velocity="{velocity:.9g}"/>\n')
    if mimic is not None:
        s += f'    <mimic joint="{mimic}" multiplier="1" offset="0"/>\n'
    s += "  </joint>\n"
    return s


# ---------------------------------------------------------------- Schunk SDH (reference table)
PALM_SIZE = (0.113, 0.122, 0.077)          # z in [-0.003, 0.0743]
PALM_Z = (-0.003, 0.0743)
PALM_MASS, PALM_COM_Z = 1.0288, 0.0386
KNUCKLE_SIZE = (0.045, 0.049, 0.032)       # swivel housing; collision: its swept cylinder
KNUCKLE_MASS = 0.047
PROXIMAL_SIZE = (0.029, 0.028, 0.114)      # z in [-0.0139, 0.1004]
PROXIMAL_Z = (-0.0139, 0.1004)
PROXIMAL_MASS = 0.167
DISTAL_SIZE = (0.029, 0.031, 0.0825)       # z in [-0.014, 0.0685]
DISTAL_Z = (-0.014, 0.0685)
DISTAL_MASS = 0.0929
BASE_Z = 0.0745                            # finger bases above the palm origin
PROXIMAL_OFFSET = 0.0165                   # knuckle -> proximal axis
DISTAL_OFFSET = 0.0865                     # proximal axis -> distal axis
# Contact point on the pad: the inner face (+x of the distal link, the side that closes toward the
# palm centre), PAD_FROM_TIP below the tip end. 5 mm, near the tip (the SDH's distal tactile pad
# reaches close to its rounded tip): with the object resting on a table, a contact point further
# up the finger (it was the centre of the tip square, 14.5 mm from the end) puts the fingertip into
# the table top for every pinch of a flat tool (docs/robots.md, issue #16).
PAD_FROM_TIP = 0.005
PAD_X = DISTAL_SIZE[0] / 2.0
PAD_Z = DISTAL_Z[1] - PAD_FROM_TIP
# Pad frame: z = outward pad normal (distal +x), x = toward the tip (distal +z), y = z cross x.
PAD_RPY = (PI, -PI / 2.0, 0.0)
SWIVEL_LIMITS = (0.0, PI / 2.0)
FLEX_LIMITS = (-PI / 2.0, PI / 2.0)
# Drive limits from SCHUNK's SDH technical data: the largest joint torque is 2.1 N·m at the proximal
# and 1.4 N·m at the distal joints, every joint turns at up to 210 °/s. The data sheet gives no
# separate figure for the swivel (axis 0); it gets the proximal drive's (docs/robots.md).
PROXIMAL_EFFORT_NM = 2.1
DISTAL_EFFORT_NM = 1.4
SWIVEL_EFFORT_NM = PROXIMAL_EFFORT_NM
SDH_VELOCITY = 210.0 * PI / 180.0


def sdh_body(prefix, parent_link, mount_xyz, mount_rpy, mount_comment):
    """The hand's links and joints; `prefix` namespaces every name; the palm hangs off `parent_link`
    (None: the palm is the root)."""
    s = ""
    palm = f"{prefix}palm"
    if parent_link is not None:
        s += joint(f"{prefix}mount_joint", "fixed", parent_link, palm, mount_xyz, mount_rpy,
                   comment=mount_comment)
    pz = (PALM_Z[0] + PALM_Z[1]) / 2.0
    s += link(palm, inertial(PALM_MASS, (0, 0, PALM_COM_Z), PALM_SIZE)
              + shapes("box", PALM_SIZE, (0, 0, pz), material="sdh_grey"))
    fingers = [
        ("finger_1", (0.01905, 0.033, BASE_Z), (0, 0, PI), (0, 0, 1), None, "knuckle: the one swivel DOF"),
        ("finger_2", (0.01905, -0.033, BASE_Z), (0, 0, PI), (0, 0, -1), f"{prefix}knuckle_joint",
         "finger 2 swivel mimics the knuckle (x1)"),
        ("thumb", (-0.03811, 0.0, BASE_Z), (0, 0, 0), None, None, "the thumb does not swivel"),
    ]
    for name, xyz, rpy, axis, mimic, comment in fingers:
        base, prox, dist, pad = (f"{prefix}{name}_{part}" for part in ("knuckle", "proximal", "distal", "pad"))
        base_joint = f"{prefix}knuckle_joint" if name == "finger_1" else f"{prefix}{name}_swivel_joint"
        if axis is None:
            s += joint(f"{prefix}{name}_base_joint", "fixed", palm, base, xyz, rpy, comment=comment)
        else:
            s += joint(base_joint, "revolute", palm, base, xyz, rpy, axis, SWIVEL_LIMITS,
                       velocity=SDH_VELOCITY, effort=SWIVEL_EFFORT_NM, mimic=mimic, comment=comment)
        s += link(base, inertial(KNUCKLE_MASS, (0, 0, KNUCKLE_SIZE[2] / 2.0), KNUCKLE_SIZE)
                  + shapes("cylinder", (max(KNUCKLE_SIZE[0], KNUCKLE_SIZE[1]) / 2.0, KNUCKLE_SIZE[2]),
                           (0, 0, KNUCKLE_SIZE[2] / 2.0), material="sdh_grey"))
        s += joint(f"{prefix}{name}_proximal_joint", "revolute", base, prox, (0, 0, PROXIMAL_OFFSET),
                   axis=(0, 1, 0), limits=FLEX_LIMITS, velocity=SDH_VELOCITY, effort=PROXIMAL_EFFORT_NM)
        cz = (PROXIMAL_Z[0] + PROXIMAL_Z[1]) / 2.0
        s += link(prox, inertial(PROXIMAL_MASS, (0, 0, cz), PROXIMAL_SIZE)
                  + shapes("box", PROXIMAL_SIZE, (0, 0, cz), material="sdh_blue"))
        s += joint(f"{prefix}{name}_distal_joint", "revolute", prox, dist, (0, 0, DISTAL_OFFSET),
                   axis=(0, 1, 0), limits=FLEX_LIMITS, velocity=SDH_VELOCITY, effort=DISTAL_EFFORT_NM)
        cz = (DISTAL_Z[0] + DISTAL_Z[1]) / 2.0
        s += link(dist, inertial(DISTAL_MASS, (0, 0, cz), DISTAL_SIZE)
                  + shapes("box", DISTAL_SIZE, (0, 0, cz), material="sdh_blue"))
        s += joint(f"{prefix}{name}_pad_joint", "fixed", dist, pad, (PAD_X, 0, PAD_Z), PAD_RPY,
                   comment="fingertip contact frame: origin on the pad, z = outward pad normal")
        s += link(pad)
    return s


MATERIALS = ('  <material name="grey"><color rgba="0.9 0.55 0.1 1"/></material>\n'
             '  <material name="sdh_grey"><color rgba="0.6 0.6 0.6 1"/></material>\n'
             '  <material name="sdh_blue"><color rgba="0.25 0.4 0.8 1"/></material>\n')

HEADER = ("<?xml version=\"1.0\"?>\n<!-- Generated by assets/robots/generate_urdf.py; edit the script, "
          "not this file.\n     Numbers: /work/shared/reference/robots-and-quality.md, drive limits: docs/robots.md. -->\n")


def sdh_urdf():
    return HEADER + '<robot name="schunk_sdh">\n' + MATERIALS + sdh_body("sdh_", None, None, None, None) + "</robot>\n"


# ---------------------------------------------------------------- KUKA KR5 sixx R850 (reference table)
DEG = PI / 180.0
ANCHORS = [(0, 0, 0), (0.075, 0, 0.335), (0.075, 0, 0.700), (0.293, 0, 0.790), (0.480, 0, 0.790),
           (0.560, 0, 0.790)]
AXES = [(0, 0, -1), (0, 1, 0), (0, 1, 0), (-1, 0, 0), (0, 1, 0), (-1, 0, 0)]
LIMITS_DEG = [(-170, 170), (-100, 135), (-209, 76), (-190, 190), (-120, 120), (-350, 350)]
# KUKA's specified axis speeds of the KR 5 sixx R850, A1 ... A6 (375, 300, 375, 410, 410, 660 °/s).
VELOCITIES = [v * PI / 180.0 for v in (375.0, 300.0, 375.0, 410.0, 410.0, 660.0)]
RATED_PAYLOAD_KG = 5.0
GRAVITY = 9.80665
FLANGE_TO_PALM = 0.08


def kr5_efforts():
    """KUKA publishes no joint torques for the KR 5 sixx. Each axis gets the largest static torque its
    rated payload (5 kg) can load it with at the tool point 0.08 m beyond the flange: the payload's
    weight times an upper bound of its lever about the axis, the summed lengths of the rigid
    segments from the axis's anchor through the later anchors to the tool point (docs/robots.md)."""
    points = ANCHORS + [(ANCHORS[-1][0] + FLANGE_TO_PALM, 0.0, ANCHORS[-1][2])]
    seg = [math.dist(points[i], points[i + 1]) for i in range(len(points) - 1)]
    return [RATED_PAYLOAD_KG * GRAVITY * sum(seg[i:]) for i in range(6)]
ALONG_X = (0.0, PI / 2.0, 0.0)  # rotates a URDF cylinder's z axis onto x
# Collision envelopes (ours), in each link's frame (origin at its joint anchor, axes = world at q=0).
ARM_SHAPES = {
    "kr5_base_link": [("cylinder", (0.11, 0.10), (0, 0, 0.05), (0, 0, 0))],
    "kr5_link_1": [("cylinder", (0.09, 0.20), (0, 0, 0.20), (0, 0, 0)),
                   ("box", (0.14, 0.20, 0.12), (0.075, 0, 0.335), (0, 0, 0))],
    "kr5_link_2": [("box", (0.08, 0.10, 0.465), (0, 0, 0.1825), (0, 0, 0))],
    "kr5_link_3": [("box", (0.29, 0.12, 0.20), (0.075, 0, 0.04), (0, 0, 0))],
    "kr5_link_4": [("cylinder", (0.045, 0.15), (0.075, 0, 0), ALONG_X)],
    "kr5_link_5": [("box", (0.09, 0.10, 0.09), (0.02, 0, 0), (0, 0, 0))],
    "kr5_link_6": [("cylinder", (0.04, 0.015), (-0.0075, 0, 0), ALONG_X)],
}


def kr5_sdh_urdf():
    s = HEADER + '<robot name="kuka_kr5_sixx_r850_sdh">\n' + MATERIALS
    names = ["kr5_base_link"] + [f"kr5_link_{i}" for i in range(1, 7)]
    efforts = kr5_efforts()
    s += link(names[0], "".join(shapes(*sh) for sh in ARM_SHAPES[names[0]]))
    previous = (0.0, 0.0, 0.0)
    for i in range(6):
        a = ANCHORS[i]
        rel = tuple(a[k] - previous[k] for k in range(3))
        lo, hi = LIMITS_DEG[i]
        s += joint(f"kr5_joint_a{i + 1}", "revolute", names[i], names[i + 1], rel, axis=AXES[i],
                   limits=(lo * DEG, hi * DEG), velocity=VELOCITIES[i], effort=efforts[i])
        s += link(names[i + 1], "".join(shapes(*sh) for sh in ARM_SHAPES[names[i + 1]]))
        previous = a
    s += joint("kr5_flange_joint", "fixed", "kr5_link_6", "kr5_flange", (0, 0, 0), ALONG_X,
               comment="flange frame: z out of the flange (world +x at q = 0), x = world -z at q = 0")
    s += link("kr5_flange")
    s += joint("sdh_adapter_joint", "fixed", "kr5_flange", "sdh_adapter", (0, 0, 0))
    s += link("sdh_adapter", shapes("cylinder", (0.04, FLANGE_TO_PALM), (0, 0, FLANGE_TO_PALM / 2.0),
                                    material="sdh_grey"))
    s += sdh_body("sdh_", "sdh_adapter", (0, 0, FLANGE_TO_PALM), (0, 0, 0),
                  "the SDH sits 0.08 m beyond the flange, palm z along the flange axis")
    return s + "</robot>\n"


if __name__ == "__main__":
    for name, text in (("sdh.urdf", sdh_urdf()), ("kr5_sixx_r850_sdh.urdf", kr5_sdh_urdf())):
        with open(os.path.join(HERE, name), "w") as f:
            f.write(text)
        print("wrote", os.path.join(HERE, name))
