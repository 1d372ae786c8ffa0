#!/usr/bin/env python3
"""Generate nsq's descriptions of two more redundant arms (deterministic, stdlib only).

Writes, relative to the folder holding this script:

  iiwa14/iiwa14.urdf, iiwa14/meshes/*.obj   KUKA LBR iiwa 14 R820
  gen3/gen3.urdf, gen3/meshes/*.obj         Kinova Gen3 7-DoF (no vision module, no gripper)

Each URDF is written here from public numbers (facts, cited below and in each file); nothing is
copied from another description. Collision geometry is the project's own: one capsule per link
from the link's origin to the next joint's origin (the link's body between its two actuators),
with a radius per link, as closed convex capsule meshes made and checked by
assets/generate_assets.py's capsule() and verify().

Sources
  iiwa 14 R820:
  - joint origins, position/velocity/effort limits, masses, centres of mass and (diagonal)
    inertias: Drake's iiwa_description urdf/iiwa14_no_collision.urdf (BSD-3), whose limits are
    KUKA's datasheet values for the LBR iiwa 14 R820: +-170, +-120, +-170, +-120, +-170, +-120,
    +-175 deg; 85, 85, 100, 75, 130, 135, 135 deg/s; 320, 320, 176, 176, 110, 40, 40 N m; the
    shoulder at 0.36 m, elbow 0.42 m above it, wrist 0.40 m further, flange 0.126 m after the
    wrist (0.081 + 0.045);
  - link radii: from the collision cylinders of Drake's urdf/iiwa14_primitive_collision.urdf
    (radius 0.101 m for links 1-2, 0.092 for links 3-4, 0.07 for link 5), rounded.
  Gen3 7-DoF:
  - joint origins, limits (joints 1, 3, 5, 7 continuous; 2: +-2.41, 4: +-2.66, 6: +-2.23 rad;
    80 deg/s and 39 N m for joints 1-4, 70 deg/s and 9 N m for joints 5-7), masses, centres of
    mass and inertias: Kinova's ros_kortex kortex_description/arms/gen3/7dof/urdf/
    gen3_macro.xacro (BSD-3), the numbers of Kinova's Gen3 user guide; rotations written exactly
    (3.1416 as pi, the 1e-16 noise of the exported rpy left out);
  - link radii: about half the actuator housings of the user guide's drawings (large
    actuators ~0.1 m across, small ones ~0.08 m), our estimate.

Usage: generate_arms.py [--check]
"""

import argparse
import importlib.util
import math
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
GENERATOR = "assets/generate_arms.py"
spec = importlib.util.spec_from_file_location("generate_assets",
                                              os.path.join(HERE, "generate_assets.py"))
gen = importlib.util.module_from_spec(spec)
spec.loader.exec_module(gen)
PI = math.pi

# One arm: links in chain order, joints between them. A joint row: (name, type, origin xyz,
# origin rpy, lower, upper, velocity, effort). A link row: (name, inertial or None, capsule
# radius or None). An inertial: (mass, com xyz, (ixx, ixy, ixz, iyy, iyz, izz)).
IIWA14 = {
    "name": "iiwa14",
    "title": "KUKA LBR iiwa 14 R820",
    "links": [
        ("iiwa_link_0", None, 0.11),  # fixed base: its mass does not matter here
        ("iiwa_link_1", (5.76, (0, -0.03, 0.12), (0.033, 0, 0, 0.0333, 0, 0.0123)), 0.10),
        ("iiwa_link_2", (6.35, (0.0003, 0.059, 0.042), (0.0305, 0, 0, 0.0304, 0, 0.011)), 0.10),
        ("iiwa_link_3", (3.5, (0, 0.03, 0.13), (0.025, 0, 0, 0.0238, 0, 0.0076)), 0.09),
        ("iiwa_link_4", (3.5, (0, 0.067, 0.034), (0.017, 0, 0, 0.0164, 0, 0.006)), 0.09),
        ("iiwa_link_5", (3.5, (0.0001, 0.021, 0.076), (0.01, 0, 0, 0.0087, 0, 0.00449)), 0.075),
        ("iiwa_link_6", (1.8, (0, 0.0006, 0.0004), (0.0049, 0, 0, 0.0047, 0, 0.0036)), 0.07),
        ("iiwa_link_7", (1.2, (0, 0, 0.02), (0.001, 0, 0, 0.001, 0, 0.001)), 0.05),
        ("iiwa_link_ee", None, None),  # the flange
    ],
    "joints": [
        ("iiwa_joint_1", "revolute", (0, 0, 0.1575), (0, 0, 0), 170, 85, 320),
        ("iiwa_joint_2", "revolute", (0, 0, 0.2025), (PI / 2, 0, PI), 120, 85, 320),
        ("iiwa_joint_3", "revolute", (0, 0.2045, 0), (PI / 2, 0, PI), 170, 100, 176),
        ("iiwa_joint_4", "revolute", (0, 0, 0.2155), (PI / 2, 0, 0), 120, 75, 176),
        ("iiwa_joint_5", "revolute", (0, 0.1845, 0), (-PI / 2, PI, 0), 170, 130, 110),
        ("iiwa_joint_6", "revolute", (0, 0, 0.2155), (PI / 2, 0, 0), 120, 135, 40),
        ("iiwa_joint_7", "revolute", (0, 0.081, 0), (-PI / 2, PI, 0), 175, 135, 40),
        ("iiwa_joint_ee", "fixed", (0, 0, 0.045), (0, 0, 0), None, None, None),
    ],
    # N m s/rad. Drake's description has 0.5 (a simulation choice, no KUKA number); 0 as the
    # Panda's: the controller does not compensate viscous joint friction, and with 0.5 the
    # end effector drifts 1.7 mm / 160 mrad while the elbow avoids (iiwa14_elbow_sphere).
    "damping": 0.0,
}

GEN3 = {
    "name": "gen3",
    "title": "Kinova Gen3 7-DoF (no vision module, no gripper)",
    "links": [
        ("base_link", None, 0.055),  # fixed base
        ("shoulder_link", (1.3773, (-2.3e-05, -0.010364, -0.07336),
                           (0.00457, 1e-06, 2e-06, 0.004831, 0.000448, 0.001409)), 0.055),
        ("half_arm_1_link", (1.1636, (-4.4e-05, -0.09958, -0.013278),
                             (0.011088, 5e-06, 0, 0.001072, -0.000691, 0.011255)), 0.05),
        ("half_arm_2_link", (1.1636, (-4.4e-05, -0.006641, -0.117892),
                             (0.010932, 0, -7e-06, 0.011127, 0.000606, 0.001043)), 0.05),
        ("forearm_link", (0.9302, (-1.8e-05, -0.075478, -0.015006),
                          (0.008147, -1e-06, 0, 0.000631, -0.0005, 0.008316)), 0.045),
        ("spherical_wrist_1_link", (0.6781, (1e-06, -0.009432, -0.063883),
                                    (0.001596, 0, 0, 0.001607, 0.000256, 0.000399)), 0.04),
        ("spherical_wrist_2_link", (0.6781, (1e-06, -0.045483, -0.00965),
                                    (0.001641, 0, 0, 0.00041, -0.000278, 0.001641)), 0.04),
        ("bracelet_link", (0.364, (-9.3e-05, 0.000132, -0.022905),
                           (0.000214, 0, 1e-06, 0.000223, -2e-06, 0.00024)), 0.04),
        ("end_effector_link", None, None),
    ],
    "joints": [
        ("joint_1", "continuous", (0, 0, 0.15643), (PI, 0, 0), None, 80, 39),
        ("joint_2", "revolute", (0, 0.005375, -0.12838), (PI / 2, 0, 0), 2.41, 80, 39),
        ("joint_3", "continuous", (0, -0.21038, -0.006375), (-PI / 2, 0, 0), None, 80, 39),
        ("joint_4", "revolute", (0, 0.006375, -0.21038), (PI / 2, 0, 0), 2.66, 80, 39),
        ("joint_5", "continuous", (0, -0.20843, -0.006375), (-PI / 2, 0, 0), None, 70, 9),
        ("joint_6", "revolute", (0, 0.00017505, -0.10593), (PI / 2, 0, 0), 2.23, 70, 9),
        ("joint_7", "continuous", (0, -0.10593, -0.00017505), (-PI / 2, 0, 0), None, 70, 9),
        ("end_effector", "fixed", (0, 0, -0.061525), (PI, 0, 0), None, None, None),
    ],
    "damping": 0.0,
}
# iiwa limits above are in degrees; Gen3 position limits in rad, velocities in deg/s.
DEGREE_LIMITS = {"iiwa14": True, "gen3": False}


def rpy_of_z_axis(d):
    """URDF rpy of a rotation taking z to the unit vector d (R = Rz(y) Ry(p) Rx(r))."""
    x, y, z = d
    # R = Ry(p) Rx(r) maps z to (cos r sin p, -sin r, cos r cos p).
    r = math.asin(max(-1.0, min(1.0, -y)))
    p = math.atan2(x, z)
    return (r, p, 0.0)


def capsules(arm):
    """(mesh name, link, centre, rpy, radius, length) per link with a radius."""
    out = []
    joints = arm["joints"]
    for i, (link, _, radius) in enumerate(arm["links"]):
        if radius is None:
            continue
        end = joints[i][2]  # the next joint's origin in this link's frame
        length = math.sqrt(sum(c * c for c in end))
        centre = tuple(0.5 * c for c in end)
        rpy = rpy_of_z_axis(tuple(c / length for c in end))
        out.append((link, link, centre, rpy, radius, length))
    return out


def urdf_text(arm):
    f, v = gen.fnum, gen.fvec
    deg = DEGREE_LIMITS[arm["name"]]
    o = ['<?xml version="1.0"?>', "<!--",
         "  %s for nsq.  GENERATED by %s; do not edit by hand." % (arm["title"], GENERATOR),
         "  Sources: see the docstring of %s and assets/README.md." % GENERATOR,
         "  Collision: one capsule mesh per link, from the link origin to the next joint.",
         "-->", '<robot name="%s">' % arm["name"]]
    caps = {c[1]: c for c in capsules(arm)}
    for i, (link, inertial, _) in enumerate(arm["links"]):
        if inertial is None and link not in caps:
            o.append('  <link name="%s"/>' % link)
        else:
            o.append('  <link name="%s">' % link)
            if inertial is not None:
                m, c, t = inertial
                o += ["    <inertial>", '      <origin xyz="%s" rpy="0 0 0"/>' % v(c),
                      '      <mass value="%s"/>' % f(m),
                      '      <inertia ixx="%s" ixy="%s" ixz="%s" iyy="%s" iyz="%s" izz="%s"/>'
                      % tuple(f(x) for x in t), "    </inertial>"]
            if link in caps:
                name, _, centre, rpy, r, length = caps[link]
                o += ["    <!-- capsule radius %s length %s -->" % (f(r), f(length)),
                      '    <collision name="%s">' % name,
                      '      <origin xyz="%s" rpy="%s"/>' % (v(centre), v(rpy)),
                      '      <geometry><mesh filename="meshes/%s.obj"/></geometry>' % name,
                      "    </collision>"]
            o.append("  </link>")
        if i == len(arm["joints"]):
            break
        name, kind, xyz, rpy, limit, velocity, effort = arm["joints"][i]
        o += ['  <joint name="%s" type="%s">' % (name, kind),
              '    <parent link="%s"/>' % link,
              '    <child link="%s"/>' % arm["links"][i + 1][0],
              '    <origin xyz="%s" rpy="%s"/>' % (v(xyz), v(rpy))]
        if kind != "fixed":
            o.append('    <axis xyz="0 0 1"/>')
            vel = math.radians(velocity)
            if kind == "continuous":
                o.append('    <limit velocity="%s" effort="%s"/>' % (f(vel), f(effort)))
            else:
                q = math.radians(limit) if deg else limit
                o.append('    <limit lower="%s" upper="%s" velocity="%s" effort="%s"/>'
                         % (f(-q), f(q), f(vel), f(effort)))
            o.append('    <dynamics damping="%s" friction="0"/>' % f(arm["damping"]))
        o.append("  </joint>")
    o.append("</robot>")
    return "\n".join(o) + "\n"


def build_files():
    files = {}
    for arm in (IIWA14, GEN3):
        for name, link, _, _, r, length in capsules(arm):
            mesh = gen.capsule(name, r, length, comment=[
                "capsule for %s %s: radius %s m, length %s m between hemisphere centres, "
                "axis z, centred" % (arm["name"], link, gen.fnum(r), gen.fnum(length))])
            text = gen.obj_text(mesh).replace(gen.GENERATOR, GENERATOR)
            verts, tris = gen.parse_obj(text)
            gen.verify(name, verts, tris, mesh.convex, mesh.genus)
            files["%s/meshes/%s.obj" % (arm["name"], name)] = text
        files["%s/%s.urdf" % (arm["name"], arm["name"])] = urdf_text(arm)
    return {k: v.encode("ascii") for k, v in sorted(files.items())}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--check", action="store_true",
                    help="compare with the files on disk, exit 1 on any difference")
    args = ap.parse_args(argv)
    files = build_files()
    if args.check:
        bad = [rel for rel, data in files.items()
               if not os.path.isfile(os.path.join(HERE, rel))
               or open(os.path.join(HERE, rel), "rb").read() != data]
        for arm in ("iiwa14", "gen3"):
            folder = os.path.join(HERE, arm, "meshes")
            for fn in sorted(os.listdir(folder)) if os.path.isdir(folder) else []:
                if "%s/meshes/%s" % (arm, fn) not in files:
                    bad.append("%s/meshes/%s (not generated)" % (arm, fn))
        for rel in bad:
            print("generate_arms --check: differs or missing: %s" % rel, file=sys.stderr)
        if not bad:
            print("generate_arms --check: %d files identical" % len(files))
        return 1 if bad else 0
    for rel, data in files.items():
        path = os.path.join(HERE, *rel.split("/"))
        os.makedirs(os.path.dirname(path), exist_ok=True)
        with open(path, "wb") as fh:
            fh.write(data)
    print("wrote %d files" % len(files))
    return 0


if __name__ == "__main__":
    sys.exit(main())
