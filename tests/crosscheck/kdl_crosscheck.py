#!/usr/bin/python3
"""Independent cross-check of `nsq inspect --json` against Orocos KDL (Debian python3-pykdl).

Nothing here shares code with nsq: the URDF is parsed with xml.etree, turned into a KDL Tree and
Chains, and KDL computes the pose, the 6xn Jacobian, A(q) and g(q). The null-space quantities of
issue 3 (DESIGN.md section 4) are recomputed in plain Python from KDL's matrices, with a one-sided
Jacobi SVD written here (no numpy).

Modes
  kdl_crosscheck.py URDF --nsq PATH [--ee FRAME] [--configs N] [--seed S]
                    [--point LINK [--offset x,y,z]] [--skip-if-unsupported]
      runs `nsq inspect URDF --q ... --ee FRAME --json` at N seeded random configurations within
      the URDF's joint limits and compares; with --point it runs nsq once per projector
      (kinematic, dynamic) with --point/--offset/--projector and also compares "point" and "nsq".
  kdl_crosscheck.py --self-test
      needs no nsq binary: checks the Jacobi SVD, KDL's conventions on hand-solved cases, the
      URDF -> KDL conversion against a second, plain-Python method (on the Panda and arm7), and
      the Panda reference values of PANDA.md section 6.

KDL conventions this script relies on (each one is checked by --self-test):
  - RigidBodyInertia(m, c, Ic) takes Ic about the centre of mass and stores it about the segment
    frame origin (getRotationalInertia() = Ic + m(|c|^2 I - c c^T)); Frame * RigidBodyInertia
    re-expresses an inertia given in a child frame (COM moved to F.p, Ic -> R Ic R^T).
  - RotationalInertia(Ixx, Iyy, Izz, Ixy, Ixz, Iyz): note the argument order.
  - A Segment's inertia is expressed in the segment's tip frame (= the URDF child link frame
    when the joint is Joint(origin.p, origin.M * axis) and f_tip = the URDF joint origin).
  - ChainJntToJacSolver: reference point = the chain's end-frame origin, all six rows in the base
    frame, rows 0-2 linear velocity, rows 3-5 angular velocity (same layout as nsq).
  - changeRefPoint(J, r, J') moves the reference point by r, expressed in the base frame.
  - ChainDynParam(chain, g) with g = (0, 0, -9.81): JntToGravity returns the torque that holds
    the arm still (compensates gravity), the same sign as nsq's "gravity".
  - Masses on segments after fixed joints are handled by JntToMass/JntToGravity.

Tolerances (what "agrees" means):
  ee/point position, rotation, Jacobians: max |nsq - kdl| <= 1e-9 (absolute, per entry);
  mass_matrix, gravity: max |nsq - kdl| <= 1e-6 * max |kdl| (relative to the largest entry of the
    KDL matrix/vector);
  Q: |nsq - ref| <= 1e-7 * |ref| (+1e-15); sigma: 1e-8 abs; directions: 1e-6 abs per component,
    up to sign; w: 1e-8 abs; rank: exact (k = min(n - 6, 3)).

Exit status: 0 all agree, 1 a disagreement (each one is named), 2 usage error, 77 skipped
(--skip-if-unsupported and nsq rejects --point as not built yet).
"""

import argparse
import json
import math
import os
import random
import re
import subprocess
import sys
import xml.etree.ElementTree as ET

try:
    import PyKDL as kdl
except ImportError as error:  # pragma: no cover
    sys.stderr.write(
        "kdl_crosscheck: cannot import PyKDL (%s). Install the Debian package python3-pykdl and "
        "run this script with /usr/bin/python3 (not a pyenv/virtualenv python).\n" % error)
    sys.exit(1)

SCRIPT_DIR = os.path.dirname(os.path.abspath(__file__))
REPO_DIR = os.path.normpath(os.path.join(SCRIPT_DIR, "..", ".."))
GRAVITY = 9.81
SKIP = 77

TOL_POSE = 1e-9
TOL_DYN_REL = 1e-6
TOL_Q_REL = 1e-7
TOL_SIGMA = 1e-8
TOL_DIR = 1e-6
TOL_W = 1e-8


# ----------------------------------------------------------------------------------------------
# Small dense linear algebra on lists of rows.

def zeros(rows, cols):
    return [[0.0] * cols for _ in range(rows)]


def eye(n):
    m = zeros(n, n)
    for i in range(n):
        m[i][i] = 1.0
    return m


def transpose(a):
    return [list(col) for col in zip(*a)]


def matmul(a, b):
    bt = transpose(b)
    return [[sum(x * y for x, y in zip(row, col)) for col in bt] for row in a]


def matvec(a, v):
    return [sum(x * y for x, y in zip(row, v)) for row in a]


def matsub(a, b):
    return [[x - y for x, y in zip(ra, rb)] for ra, rb in zip(a, b)]


def maxabs(a):
    if a and isinstance(a[0], list):
        return max((abs(x) for row in a for x in row), default=0.0)
    return max((abs(x) for x in a), default=0.0)


def entry_error(x, y):
    """|x - y|, or infinity when nsq's value is not a finite number (JSON null for NaN)."""
    if isinstance(x, bool) or not isinstance(x, (int, float)) or not math.isfinite(x):
        return math.inf
    return abs(x - y)


def maxdiff(a, b):
    """Largest |a - b| over matching entries, and the (row, col) or index where it occurs."""
    worst, where = 0.0, None
    if b and isinstance(b[0], list):
        for i, (ra, rb) in enumerate(zip(a, b)):
            for j, (x, y) in enumerate(zip(ra, rb)):
                e = entry_error(x, y)
                if where is None or e > worst:
                    worst, where = e, (i, j)
    else:
        for i, (x, y) in enumerate(zip(a, b)):
            e = entry_error(x, y)
            if where is None or e > worst:
                worst, where = e, i
    return worst, where


def norm(v):
    return math.sqrt(sum(x * x for x in v))


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def det3(m):
    return (m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]))


def svd(a):
    """Thin SVD a = U diag(s) V^T by one-sided (Hestenes) Jacobi rotations.

    a is m x n. Returns U (m x r), s (r, descending), V (n x r) with r = min(m, n). Columns of U
    whose singular value is exactly 0 are left 0. One-sided Jacobi gives singular values to high
    relative accuracy, which is what the 1e-8 sigma tolerance needs near rank loss.
    """
    m, n = len(a), len(a[0])
    if m < n:
        u, s, v = svd(transpose(a))
        return v, s, u
    w = [row[:] for row in a]
    v = eye(n)
    for _ in range(80):
        rotated = False
        for p in range(n - 1):
            for q in range(p + 1, n):
                alpha = sum(w[i][p] * w[i][p] for i in range(m))
                beta = sum(w[i][q] * w[i][q] for i in range(m))
                gamma = sum(w[i][p] * w[i][q] for i in range(m))
                if gamma == 0.0 or abs(gamma) <= 1e-15 * math.sqrt(alpha * beta):
                    continue
                rotated = True
                zeta = (beta - alpha) / (2.0 * gamma)
                t = math.copysign(1.0, zeta) / (abs(zeta) + math.sqrt(1.0 + zeta * zeta))
                c = 1.0 / math.sqrt(1.0 + t * t)
                s = c * t
                for rows in (w, v):
                    for row in rows:
                        xp, xq = row[p], row[q]
                        row[p] = c * xp - s * xq
                        row[q] = s * xp + c * xq
        if not rotated:
            break
    sigma = [math.sqrt(sum(w[i][j] * w[i][j] for i in range(m))) for j in range(n)]
    order = sorted(range(n), key=lambda j: -sigma[j])
    u = [[(w[i][j] / sigma[j] if sigma[j] > 0.0 else 0.0) for j in order] for i in range(m)]
    vv = [[v[i][j] for j in order] for i in range(n)]
    return u, [sigma[j] for j in order], vv


def pinv(a, rtol=None):
    """Undamped Moore-Penrose pseudo-inverse with an explicit rank tolerance.

    Singular values below rtol * sigma_max are treated as 0; rtol defaults to
    max(m, n) * machine epsilon (LAPACK's/numpy's matrix_rank rule).
    """
    m, n = len(a), len(a[0])
    u, s, v = svd(a)
    if rtol is None:
        rtol = max(m, n) * sys.float_info.epsilon
    cut = rtol * (s[0] if s else 0.0)
    out = zeros(n, m)
    for k, sk in enumerate(s):
        if sk > cut:
            for i in range(n):
                vik = v[i][k] / sk
                for j in range(m):
                    out[i][j] += vik * u[j][k]
    return out


def cholesky(a):
    n = len(a)
    low = zeros(n, n)
    for i in range(n):
        for j in range(i + 1):
            s = a[i][j] - sum(low[i][k] * low[j][k] for k in range(j))
            if i == j:
                if s <= 0.0:
                    raise ValueError("matrix is not positive definite")
                low[i][i] = math.sqrt(s)
            else:
                low[i][j] = s / low[j][j]
    return low


def spd_inverse(a):
    """Inverse of a symmetric positive definite matrix through its Cholesky factor."""
    n = len(a)
    low = cholesky(a)
    inv = zeros(n, n)
    for col in range(n):
        y = [0.0] * n
        for i in range(n):  # L y = e_col
            rhs = 1.0 if i == col else 0.0
            y[i] = (rhs - sum(low[i][k] * y[k] for k in range(i))) / low[i][i]
        x = [0.0] * n
        for i in reversed(range(n)):  # L^T x = y
            x[i] = (y[i] - sum(low[k][i] * x[k] for k in range(i + 1, n))) / low[i][i]
        for i in range(n):
            inv[i][col] = x[i]
    return inv


# ----------------------------------------------------------------------------------------------
# URDF parsing (xml.etree only) and the KDL model.

def floats(text, count, what):
    values = [float(x) for x in text.split()]
    if len(values) != count:
        raise ValueError("%s: expected %d numbers, got '%s'" % (what, count, text))
    return values


def parse_origin(element, what):
    if element is None:
        return [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]
    return (floats(element.get("xyz", "0 0 0"), 3, what + " origin xyz"),
            floats(element.get("rpy", "0 0 0"), 3, what + " origin rpy"))


class UrdfModel:
    """The parts of a URDF the cross-check needs: links' inertials and the joint tree."""

    def __init__(self, path):
        self.path = path
        root = ET.parse(path).getroot()
        if root.tag != "robot":
            raise ValueError("%s: root element is <%s>, not <robot>" % (path, root.tag))
        self.name = root.get("name", "")
        self.links = {}  # name -> None or dict(mass, xyz, rpy, tensor)
        for link in root.findall("link"):
            inertial = link.find("inertial")
            data = None
            if inertial is not None:
                xyz, rpy = parse_origin(inertial.find("origin"),
                                        "link %s inertial" % link.get("name"))
                mass = float(inertial.find("mass").get("value"))
                t = inertial.find("inertia")
                g = lambda key: float(t.get(key, "0"))
                tensor = [[g("ixx"), g("ixy"), g("ixz")],
                          [g("ixy"), g("iyy"), g("iyz")],
                          [g("ixz"), g("iyz"), g("izz")]]
                data = {"mass": mass, "xyz": xyz, "rpy": rpy, "tensor": tensor}
            self.links[link.get("name")] = data
        self.joints = {}
        self.parent_joint = {}  # child link -> joint name
        self.child_joints = {name: [] for name in self.links}
        for joint in root.findall("joint"):
            name, kind = joint.get("name"), joint.get("type")
            if kind not in ("revolute", "continuous", "prismatic", "fixed"):
                raise ValueError("%s: joint %s has type '%s' (only revolute, continuous, "
                                 "prismatic and fixed are supported)" % (path, name, kind))
            mimic_el = joint.find("mimic")
            mimic = None
            if mimic_el is not None:
                mimic = (mimic_el.get("joint"), float(mimic_el.get("multiplier", "1")),
                         float(mimic_el.get("offset", "0")))
            xyz, rpy = parse_origin(joint.find("origin"), "joint " + name)
            axis_el = joint.find("axis")
            axis = floats(axis_el.get("xyz"), 3, "joint %s axis" % name) if axis_el is not None \
                else [1.0, 0.0, 0.0]
            if kind != "fixed":
                length = norm(axis)
                if length == 0.0:
                    raise ValueError("%s: joint %s has a zero axis" % (path, name))
                axis = [x / length for x in axis]
            limit = joint.find("limit")
            lower = upper = None
            if kind in ("revolute", "prismatic"):
                if limit is None:
                    raise ValueError("%s: joint %s has no <limit>" % (path, name))
                lower, upper = float(limit.get("lower", "0")), float(limit.get("upper", "0"))
            elif kind == "continuous":
                lower, upper = -math.pi, math.pi
            parent, child = joint.find("parent").get("link"), joint.find("child").get("link")
            self.joints[name] = {"name": name, "type": kind, "parent": parent, "child": child,
                                 "xyz": xyz, "rpy": rpy, "axis": axis, "lower": lower,
                                 "upper": upper, "mimic": mimic}
            if child in self.parent_joint:
                raise ValueError("%s: link %s has two parent joints" % (path, child))
            self.parent_joint[child] = name
            self.child_joints[parent].append(name)
        roots = [name for name in self.links if name not in self.parent_joint]
        if len(roots) != 1:
            raise ValueError("%s: expected one root link, found %s" % (path, roots))
        self.root = roots[0]

    def path_to(self, link):
        """Joint names from the root to `link`, root first."""
        if link not in self.links:
            raise ValueError("%s: no link named '%s'" % (self.path, link))
        joints = []
        while link != self.root:
            joint = self.parent_joint[link]
            joints.append(joint)
            link = self.joints[joint]["parent"]
        return list(reversed(joints))

    def leaf(self):
        """The end of the serial chain; a branched tree is refused (ChainDynParam needs a chain)."""
        link = self.root
        while self.child_joints[link]:
            if len(self.child_joints[link]) > 1:
                raise ValueError("%s: link %s has several child joints; the cross-check handles "
                                 "serial chains only" % (self.path, link))
            link = self.joints[self.child_joints[link][0]]["child"]
        return link

    def locked_value(self, name, depth=0):
        """A joint off the chain: 0 clamped into its limits, or a mimic's multiplier * master +
        offset (nsq's convention for a reduced model)."""
        j = self.joints[name]
        if j["mimic"] is not None:
            if depth > 64:
                raise ValueError("%s: mimic joints form a cycle at %s" % (self.path, name))
            master, multiplier, offset = j["mimic"]
            return multiplier * self.locked_value(master, depth + 1) + offset
        if j["type"] == "continuous" or j["lower"] is None:
            return 0.0
        return min(max(0.0, j["lower"]), j["upper"])

    def total_mass(self):
        return sum(d["mass"] for d in self.links.values() if d is not None)


def kdl_inertia(data):
    """URDF <inertial> -> KDL RigidBodyInertia about the link frame origin, in link axes. A mass
    of 0 is a massless link whatever inertia it states (nsq's convention)."""
    if data is None or data["mass"] == 0.0:
        return kdl.RigidBodyInertia()
    t = data["tensor"]
    # Ic in the inertial frame (about the COM); KDL's argument order is Ixx Iyy Izz Ixy Ixz Iyz.
    about_com = kdl.RigidBodyInertia(data["mass"], kdl.Vector.Zero(),
                                     kdl.RotationalInertia(t[0][0], t[1][1], t[2][2],
                                                           t[0][1], t[0][2], t[1][2]))
    frame = kdl.Frame(kdl.Rotation.RPY(*data["rpy"]), kdl.Vector(*data["xyz"]))
    return frame * about_com


class KdlModel:
    """KDL's model of the URDF. With `ee`, the reduced model nsq builds: the chain from the root
    to `ee`, every joint off it locked (UrdfModel.locked_value) and the links hanging off the
    chain merged into the chain segment they hang from (KDL's own Frame * RigidBodyInertia and
    +). Without, the URDF must be a serial chain."""

    def __init__(self, urdf, gravity=(0.0, 0.0, -GRAVITY), ee=None):
        self.urdf = urdf
        self.tree = kdl.Tree(urdf.root)
        pending = [urdf.root]
        while pending:
            link = pending.pop()
            for name in urdf.child_joints[link]:
                j = urdf.joints[name]
                origin = kdl.Frame(kdl.Rotation.RPY(*j["rpy"]), kdl.Vector(*j["xyz"]))
                if j["type"] == "fixed":
                    joint = kdl.Joint(name, kdl.Joint.Fixed)
                else:
                    kind = kdl.Joint.TransAxis if j["type"] == "prismatic" else kdl.Joint.RotAxis
                    joint = kdl.Joint(name, origin.p, origin.M * kdl.Vector(*j["axis"]), kind)
                segment = kdl.Segment(j["child"], joint, origin,
                                      kdl_inertia(urdf.links[j["child"]]))
                if not self.tree.addSegment(segment, link):
                    raise ValueError("KDL refused segment %s" % j["child"])
                pending.append(j["child"])
        self.leaf = urdf.leaf() if ee is None else ee
        self.full = self.tree.getChain(urdf.root, self.leaf)
        if ee is not None:
            self.full = self.merged_chain(self.full, urdf.path_to(ee))
        self.joint_names = self.chain_joints(self.full)
        self.gravity = kdl.Vector(*gravity)
        self.dyn = kdl.ChainDynParam(self.full, self.gravity)
        self._chains = {}

    def subtree_inertia(self, link):
        """Inertia of `link` and everything below it, in `link`'s frame, joints locked."""
        total = kdl_inertia(self.urdf.links[link])
        for name in self.urdf.child_joints[link]:
            j = self.urdf.joints[name]
            origin = kdl.Frame(kdl.Rotation.RPY(*j["rpy"]), kdl.Vector(*j["xyz"]))
            if j["type"] == "fixed":
                pose = origin
            else:
                kind = kdl.Joint.TransAxis if j["type"] == "prismatic" else kdl.Joint.RotAxis
                joint = kdl.Joint(name, origin.p, origin.M * kdl.Vector(*j["axis"]), kind)
                pose = kdl.Segment(j["child"], joint, origin).pose(self.urdf.locked_value(name))
            total = total + pose * self.subtree_inertia(j["child"])
        return total

    def merged_chain(self, chain, path):
        """`chain` with each segment's inertia replaced by its link's and the off-chain
        subtrees' below it."""
        on_chain = set(path)
        merged = kdl.Chain()
        for i in range(chain.getNrOfSegments()):
            segment = chain.getSegment(i)
            link = segment.getName()
            inertia = kdl_inertia(self.urdf.links[link])
            for name in self.urdf.child_joints[link]:
                if name in on_chain:
                    continue
                j = self.urdf.joints[name]
                if j["mimic"] is not None and j["mimic"][0] in on_chain:
                    raise ValueError("%s: %s mimics a chain joint" % (self.urdf.path, name))
                origin = kdl.Frame(kdl.Rotation.RPY(*j["rpy"]), kdl.Vector(*j["xyz"]))
                if j["type"] == "fixed":
                    pose = origin
                else:
                    kind = kdl.Joint.TransAxis if j["type"] == "prismatic" else kdl.Joint.RotAxis
                    joint = kdl.Joint(name, origin.p, origin.M * kdl.Vector(*j["axis"]), kind)
                    pose = kdl.Segment(j["child"], joint, origin).pose(
                        self.urdf.locked_value(name))
                inertia = inertia + pose * self.subtree_inertia(j["child"])
            merged.addSegment(kdl.Segment(link, segment.getJoint(), segment.getFrameToTip(),
                                          inertia))
        return merged

    @staticmethod
    def chain_joints(chain):
        names = []
        for i in range(chain.getNrOfSegments()):
            joint = chain.getSegment(i).getJoint()
            if joint.getType() != kdl.Joint.Fixed:
                names.append(joint.getName())
        return names

    def chain_to(self, link):
        if link not in self._chains:
            if link not in self.urdf.links:
                raise ValueError("%s: no link named '%s'" % (self.urdf.path, link))
            chain = self.tree.getChain(self.urdf.root, link)
            self._chains[link] = (chain, self.chain_joints(chain),
                                  kdl.ChainFkSolverPos_recursive(chain),
                                  kdl.ChainJntToJacSolver(chain))
        return self._chains[link]

    def jnt_array(self, names, q):
        arr = kdl.JntArray(len(names))
        for i, name in enumerate(names):
            arr[i] = q[name]
        return arr

    def frame(self, link, q):
        """Pose of `link` (position list, rotation rows) at q (dict joint -> value)."""
        chain, names, fk, _ = self.chain_to(link)
        f = kdl.Frame()
        if fk.JntToCart(self.jnt_array(names, q), f) < 0:
            raise RuntimeError("KDL forward kinematics failed")
        return f

    def jacobian(self, link, q, offset=None):
        """6 x n Jacobian (columns in self.joint_names order) of `link`'s frame, or with offset
        (in the link's frame) of the point there: reference point moved by changeRefPoint."""
        chain, names, _, solver = self.chain_to(link)
        jac = kdl.Jacobian(len(names))
        if names and solver.JntToJac(self.jnt_array(names, q), jac) < 0:
            raise RuntimeError("KDL Jacobian failed")
        if offset is not None:
            f = self.frame(link, q)
            moved = kdl.Jacobian(len(names))
            kdl.changeRefPoint(jac, f.M * kdl.Vector(*offset), moved)
            jac = moved
        out = zeros(6, len(self.joint_names))
        for c, name in enumerate(names):
            col = self.joint_names.index(name)
            for r in range(6):
                out[r][col] = jac[r, c]
        return out

    def mass_matrix(self, q):
        n = len(self.joint_names)
        mass = kdl.JntSpaceInertiaMatrix(n)
        if self.dyn.JntToMass(self.jnt_array(self.joint_names, q), mass) < 0:
            raise RuntimeError("KDL JntToMass failed")
        return [[mass[i, j] for j in range(n)] for i in range(n)]

    def gravity_torque(self, q):
        n = len(self.joint_names)
        g = kdl.JntArray(n)
        if self.dyn.JntToGravity(self.jnt_array(self.joint_names, q), g) < 0:
            raise RuntimeError("KDL JntToGravity failed")
        return [g[i] for i in range(n)]


def frame_position(f):
    return [f.p[0], f.p[1], f.p[2]]


def frame_rotation(f):
    return [[f.M[i, j] for j in range(3)] for i in range(3)]


def point_position(f, offset):
    p = f * kdl.Vector(*offset)
    return [p[0], p[1], p[2]]


# ----------------------------------------------------------------------------------------------
# Null-space quality (DESIGN.md section 4, issue 3), from KDL's J_P, J_S and A.

def null_space_quality(jp, js, mass, projector):
    """jp: 6 x n (primary), js: 3 x n (secondary), mass: n x n. Returns a dict like nsq's "nsq"."""
    n = len(jp[0])
    jpt = transpose(jp)
    if projector == "kinematic":
        # N^T = I - J_P^T (J_P^T)^+  (symmetric)
        nt = matsub(eye(n), matmul(jpt, pinv(jpt)))
    elif projector == "dynamic":
        # J_bar = A^-1 J_P^T (J_P A^-1 J_P^T)^-1,  N_bar^T = I - J_P^T J_bar^T
        ainv = spd_inverse(mass)
        jbar = matmul(matmul(ainv, jpt), spd_inverse(matmul(matmul(jp, ainv), jpt)))
        nt = matsub(eye(n), matmul(jpt, transpose(jbar)))
    else:
        raise ValueError("unknown projector " + projector)
    jnt = matmul(nt, transpose(js))  # J_N^T = N^T J_S^T, n x 3
    _, sigma, v = svd(jnt)
    m_p, m_s = len(jp), len(js)
    k = min(n - m_p, m_s)
    quality = 1.0
    for s in sigma[:k]:
        quality *= s
    directions = []
    for i in range(k):
        col = [v[r][i] for r in range(m_s)]
        length = norm(col)
        directions.append([x / length for x in col])
    _, sigma_s, _ = svd(transpose(js))
    w = 1.0
    for s in sigma_s[:m_s]:
        w *= s
    return {"projector": projector, "rank": k, "sigma": sigma[:k], "all_sigma": sigma,
            "directions": directions, "quality": quality, "manipulability": w, "nt": nt}


def direction_error(a, b):
    """max |a - b| over components, up to the sign of b."""
    plus = max(abs(x - y) for x, y in zip(a, b))
    minus = max(abs(x + y) for x, y in zip(a, b))
    return min(plus, minus)


# ----------------------------------------------------------------------------------------------
# Recording comparisons.

class Record:
    def __init__(self):
        self.stats = {}  # quantity -> [max error, where, tolerance text]
        self.failures = []
        self.order = []

    def check(self, quantity, error, tolerance, where, detail=""):
        """error and tolerance on the same scale; tolerance text printed in the summary."""
        if quantity not in self.stats:
            self.stats[quantity] = [0.0, None, tolerance]
            self.order.append(quantity)
        entry = self.stats[quantity]
        if error > entry[0] or entry[1] is None or error != error:
            entry[0], entry[1] = error, where
        ok = error <= tolerance[0]
        if not ok:
            self.failures.append("FAIL %s at %s: error %.3e > tolerance %.1e %s %s"
                                 % (quantity, where, error, tolerance[0], tolerance[1], detail))
        return ok

    def fail(self, quantity, where, detail):
        self.failures.append("FAIL %s at %s: %s" % (quantity, where, detail))

    def summary(self, title, out=sys.stdout):
        out.write(title + "\n")
        width = max([24] + [len(q) for q in self.order])
        out.write("  %-*s %-10s %-22s %s\n" % (width, "quantity", "max error", "tolerance",
                                                "worst at"))
        for quantity in self.order:
            err, where, tol = self.stats[quantity]
            where = (where or "").split(" q=")[0]  # the failures below carry the full q
            out.write("  %-*s %-10.3e %-22s %s\n" % (width, quantity, err, "%.0e %s" % tol, where))
        for line in self.failures[:40]:
            out.write(line + "\n")
        if len(self.failures) > 40:
            out.write("... and %d more failures\n" % (len(self.failures) - 40))
        out.write("%s: %d check(s) failed\n" % ("FAIL" if self.failures else "PASS",
                                                 len(self.failures)))
        return not self.failures


def fmt(values):
    if isinstance(values, list):
        return "[" + ", ".join(fmt(v) for v in values) + "]"
    return "%.12g" % values


def num(x):
    return "%.15g" % x if isinstance(x, (int, float)) and not isinstance(x, bool) else repr(x)


def compare_abs(record, quantity, got, want, where, tol=TOL_POSE):
    err, at = maxdiff(got, want)
    detail = ""
    if err > tol and at is not None:
        if isinstance(at, tuple):
            detail = "entry %s: nsq %s, kdl %.15g" % (at, num(got[at[0]][at[1]]),
                                                       want[at[0]][at[1]])
        else:
            detail = "entry %s: nsq %s, kdl %.15g" % (at, num(got[at]), want[at])
    record.check(quantity, err, (tol, "abs"), where, detail)


def compare_rel_maxabs(record, quantity, got, want, where, tol=TOL_DYN_REL):
    err, at = maxdiff(got, want)
    scale = maxabs(want) or 1e-12
    detail = ""
    if err > tol * scale and at is not None:
        if isinstance(at, tuple):
            detail = "entry %s: nsq %s, kdl %.15g (scale %.6g)" % (
                at, num(got[at[0]][at[1]]), want[at[0]][at[1]], scale)
        else:
            detail = "entry %s: nsq %s, kdl %.15g (scale %.6g)" % (at, num(got[at]), want[at],
                                                                    scale)
    record.check(quantity, err / scale, (tol, "rel. to max|kdl|"), where, detail)


def shape_ok(record, quantity, value, rows, cols, where):
    ok = isinstance(value, list) and len(value) == rows
    if ok and cols is not None:
        ok = all(isinstance(r, list) and len(r) == cols for r in value)
    if not ok:
        record.fail(quantity, where,
                    "expected %s x %s, got %s" % (rows, cols, json.dumps(value)[:200]))
    return ok


def compare_nsq_section(record, tag, got, ref, where):
    """Compare nsq's "nsq" object with null_space_quality()'s result."""
    if got.get("projector") != ref["projector"]:
        record.fail(tag + ".projector", where, "nsq says %r, asked for %r"
                    % (got.get("projector"), ref["projector"]))
    k = ref["rank"]
    if got.get("rank") != k:
        record.fail(tag + ".rank", where, "nsq %r, expected k = min(n-6, 3) = %d (numerical rank "
                    "of J_N^T: sigma %s)" % (got.get("rank"), k, fmt(ref["all_sigma"])))
    else:
        record.check(tag + ".rank", 0.0, (0.0, "exact"), where)
    sigma = got.get("sigma")
    if shape_ok(record, tag + ".sigma", sigma, k, None, where):
        compare_abs(record, tag + ".sigma", sigma, ref["sigma"], where, TOL_SIGMA)
    q_ref = ref["quality"]
    q_got = got.get("quality")
    if entry_error(q_got, 0.0) == math.inf:
        record.fail(tag + ".quality", where, "missing or not a number: %r" % (q_got,))
    else:
        err = abs(q_got - q_ref) / (abs(q_ref) + 1e-15 / TOL_Q_REL)
        record.check(tag + ".quality", err, (TOL_Q_REL, "rel"), where,
                     "nsq %.15g, ref %.15g" % (q_got, q_ref))
    w_got = got.get("manipulability")
    if entry_error(w_got, 0.0) == math.inf:
        record.fail(tag + ".manipulability", where, "missing or not a number: %r" % (w_got,))
    else:
        record.check(tag + ".manipulability", abs(w_got - ref["manipulability"]), (TOL_W, "abs"),
                     where, "nsq %.15g, ref %.15g" % (w_got, ref["manipulability"]))
    dirs = got.get("directions")
    if shape_ok(record, tag + ".directions", dirs, k, 3, where):
        s = ref["all_sigma"]
        for i in range(k):
            # A direction is defined (up to sign) only if its sigma is separated from the others.
            gap = min([abs(s[i] - s[j]) for j in range(len(s)) if j != i] or [s[i]])
            if gap <= 1e-6 * max(s[0], 1e-300):
                record.check(tag + ".directions", 0.0, (TOL_DIR, "abs, up to sign"), where)
                continue
            err = direction_error(dirs[i], ref["directions"][i])
            record.check(tag + ".directions", err, (TOL_DIR, "abs, up to sign"), where,
                         "direction %d: nsq %s, ref ±%s"
                         % (i, fmt(dirs[i]), fmt(ref["directions"][i])))
    singularity = got.get("singularity")
    if singularity not in ("none", "type1", "type2"):
        record.fail(tag + ".singularity", where, "not none|type1|type2: %r" % (singularity,))
    if not isinstance(got.get("basis_alignment"), list):
        record.fail(tag + ".basis_alignment", where, "missing or not a list")


# ----------------------------------------------------------------------------------------------
# The cross-check against an nsq binary.

def run_nsq(nsq, urdf, q_list, ee, point=None, offset=None, projector=None):
    cmd = [nsq, "inspect", urdf, "--q=" + ",".join(repr(float(x)) for x in q_list),
           "--ee", ee, "--json"]
    if point is not None:
        cmd += ["--point", point, "--offset=" + ",".join(repr(float(x)) for x in offset),
                "--projector", projector]
    proc = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                          universal_newlines=True, timeout=60)
    return cmd, proc


UNSUPPORTED = re.compile(r"not (built|implemented|supported)( yet)?|were not expected|"
                         r"unknown option|unrecognized", re.IGNORECASE)


def crosscheck(args):
    urdf = UrdfModel(args.urdf)
    # With --ee the tree may branch: nsq and KDL both reduce it to the chain to ee.
    model = KdlModel(urdf, ee=args.ee)
    ee = args.ee or model.leaf
    urdf.path_to(ee)  # raises on a bad name
    names = model.joint_names
    n = len(names)
    rng = random.Random(args.seed)
    record = Record()
    offset = args.offset if args.point else None
    if args.point:
        urdf.path_to(args.point)

    # Probe once (mid-range q) for nsq's joint order; q is passed in that order.
    mid = [0.5 * (urdf.joints[j]["lower"] + urdf.joints[j]["upper"]) for j in names]
    cmd, proc = run_nsq(args.nsq, args.urdf, mid, ee)
    if proc.returncode != 0:
        sys.stderr.write("kdl_crosscheck: %s\nexited %d: %s\n"
                         % (" ".join(cmd), proc.returncode, proc.stderr.strip()))
        return 1
    probe = json.loads(proc.stdout)
    nsq_names = probe.get("joints")
    if sorted(nsq_names or []) != sorted(names):
        record.fail("joints", "probe", "nsq %s, URDF chain %s" % (nsq_names, names))
        return 0 if record.summary("kdl_crosscheck") else 1
    if nsq_names != names:
        record.fail("joints", "probe", "order differs: nsq %s, URDF chain %s" % (nsq_names, names))
    record.check("total_mass", entry_error(probe.get("total_mass"), urdf.total_mass()),
                 (1e-9, "abs"), "probe",
                 "nsq %s, urdf %.15g" % (num(probe.get("total_mass")), urdf.total_mass()))

    projectors = ("kinematic", "dynamic") if args.point else (None,)
    for c in range(args.configs):
        q = {}
        for name in names:
            j = urdf.joints[name]
            q[name] = rng.uniform(j["lower"], j["upper"])
        q_list = [q[name] for name in nsq_names]
        where = "config %d q=%s" % (c, fmt(q_list))

        f_ee = model.frame(ee, q)
        jp = model.jacobian(ee, q)
        mass = model.mass_matrix(q)
        grav = model.gravity_torque(q)
        if args.point:
            f_pt = model.frame(args.point, q)
            js = model.jacobian(args.point, q, offset)[:3]
        # nsq reports columns in nsq_names order; KDL matrices here are in `names` order.
        perm = [names.index(nm) for nm in nsq_names]
        cols = lambda m: [[row[p] for p in perm] for row in m]
        for projector in projectors:
            cmd, proc = run_nsq(args.nsq, args.urdf, q_list, ee, args.point, offset, projector)
            if proc.returncode != 0:
                if (args.point and args.skip_if_unsupported and c == 0
                        and UNSUPPORTED.search(proc.stderr)):
                    print("kdl_crosscheck: SKIPPED: nsq does not support --point yet (%s)"
                          % proc.stderr.strip())
                    return SKIP
                record.fail("nsq exit status", where, "%s exited %d: %s"
                            % (" ".join(cmd), proc.returncode, proc.stderr.strip()))
                continue
            try:
                doc = json.loads(proc.stdout)
            except ValueError as error:
                record.fail("nsq JSON", where, "%s: not JSON (%s): %s"
                            % (" ".join(cmd), error, proc.stdout[:200]))
                continue
            tag_where = where + ("" if projector is None else " projector=" + projector)
            got_q = doc.get("q")
            if shape_ok(record, "q (echo)", got_q, n, None, tag_where):
                compare_abs(record, "q (echo)", got_q, q_list, tag_where, 1e-12)
            e = doc.get("ee", {})
            if e.get("frame") != ee:
                record.fail("ee.frame", tag_where, "nsq %r, asked %r" % (e.get("frame"), ee))
            if shape_ok(record, "ee.position", e.get("position"), 3, None, tag_where):
                compare_abs(record, "ee.position", e["position"], frame_position(f_ee), tag_where)
            if shape_ok(record, "ee.rotation", e.get("rotation"), 3, 3, tag_where):
                compare_abs(record, "ee.rotation", e["rotation"], frame_rotation(f_ee), tag_where)
            if shape_ok(record, "ee.jacobian", e.get("jacobian"), 6, n, tag_where):
                compare_abs(record, "ee.jacobian", e["jacobian"], cols(jp), tag_where)
            if shape_ok(record, "mass_matrix", doc.get("mass_matrix"), n, n, tag_where):
                want = [[mass[a][b] for b in perm] for a in perm]
                compare_rel_maxabs(record, "mass_matrix", doc["mass_matrix"], want, tag_where)
            if shape_ok(record, "gravity", doc.get("gravity"), n, None, tag_where):
                compare_rel_maxabs(record, "gravity", doc["gravity"], [grav[p] for p in perm],
                                   tag_where)
            if projector is None:
                continue
            if "point" not in doc or "nsq" not in doc:
                record.fail("point/nsq keys", tag_where, "--point given but the JSON has keys %s"
                            % sorted(doc))
                continue
            pt = doc["point"]
            if pt.get("link") != args.point:
                record.fail("point.link", tag_where,
                            "nsq %r, asked %r" % (pt.get("link"), args.point))
            if shape_ok(record, "point.offset", pt.get("offset"), 3, None, tag_where):
                compare_abs(record, "point.offset", pt["offset"], offset, tag_where, 1e-12)
            if shape_ok(record, "point.position", pt.get("position"), 3, None, tag_where):
                compare_abs(record, "point.position", pt["position"], point_position(f_pt, offset),
                            tag_where)
            if shape_ok(record, "point.jacobian", pt.get("jacobian"), 3, n, tag_where):
                compare_abs(record, "point.jacobian", pt["jacobian"], cols(js), tag_where)
            ref = null_space_quality(cols(jp), cols(js),
                                     [[mass[a][b] for b in perm] for a in perm], projector)
            compare_nsq_section(record, "nsq[%s]" % projector, doc["nsq"], ref, tag_where)

    title = "kdl_crosscheck: %s, ee %s%s, %d configurations (seed %d), nsq %s" % (
        args.urdf, ee, "" if not args.point else ", point %s offset %s" % (args.point, fmt(offset)),
        args.configs, args.seed, args.nsq)
    return 0 if record.summary(title) else 1


# ----------------------------------------------------------------------------------------------
# Self-test: no nsq binary.

def rot_axis(axis, angle):
    x, y, z = axis
    c, s, t = math.cos(angle), math.sin(angle), 1.0 - math.cos(angle)
    return [[c + x * x * t, x * y * t - z * s, x * z * t + y * s],
            [y * x * t + z * s, c + y * y * t, y * z * t - x * s],
            [z * x * t - y * s, z * y * t + x * s, c + z * z * t]]


def rpy_matrix(r, p, y):
    return matmul(rot_axis([0, 0, 1], y), matmul(rot_axis([0, 1, 0], p), rot_axis([1, 0, 0], r)))


class PlainModel:
    """A second method with no KDL: forward kinematics by homogeneous transforms, geometric
    Jacobians (z x (p - p_j)), A = sum m Jv^T Jv + Jw^T R Ic R^T Jw, g = -sum m Jv^T g."""

    def __init__(self, urdf):
        self.urdf = urdf
        self.names = [j for j in urdf.path_to(urdf.leaf()) if urdf.joints[j]["type"] != "fixed"]

    def poses(self, q):
        """link -> (R, p) and joint -> (world axis, world point) for every link of the chain."""
        out = {self.urdf.root: (eye(3), [0.0, 0.0, 0.0])}
        axes = {}
        for name in self.urdf.path_to(self.urdf.leaf()):
            j = self.urdf.joints[name]
            r_par, p_par = out[j["parent"]]
            r_org = matmul(r_par, rpy_matrix(*j["rpy"]))
            p_org = [a + b for a, b in zip(p_par, matvec(r_par, j["xyz"]))]
            if j["type"] in ("revolute", "continuous"):
                axes[name] = (matvec(r_org, j["axis"]), p_org, "R")
                out[j["child"]] = (matmul(r_org, rot_axis(j["axis"], q[name])), p_org)
            elif j["type"] == "prismatic":
                axes[name] = (matvec(r_org, j["axis"]), p_org, "P")
                out[j["child"]] = (r_org, [a + q[name] * b
                                           for a, b in zip(p_org, matvec(r_org, j["axis"]))])
            else:
                out[j["child"]] = (r_org, p_org)
        return out, axes

    def point_jacobian(self, link, point, axes):
        """6 x n Jacobian of a point (world coordinates) moving with `link`."""
        jac = zeros(6, len(self.names))
        supporting = set(self.urdf.path_to(link))
        for c, name in enumerate(self.names):
            if name not in supporting:
                continue
            z, p, kind = axes[name]
            lin = cross(z, [a - b for a, b in zip(point, p)]) if kind == "R" else z
            ang = z if kind == "R" else [0.0, 0.0, 0.0]
            for r in range(3):
                jac[r][c], jac[r + 3][c] = lin[r], ang[r]
        return jac

    def dynamics(self, q):
        poses, axes = self.poses(q)
        n = len(self.names)
        mass = zeros(n, n)
        grav = [0.0] * n
        for link, (r, p) in poses.items():
            data = self.urdf.links[link]
            if data is None or link == self.urdf.root:
                continue
            com = [a + b for a, b in zip(p, matvec(r, data["xyz"]))]
            r_in = matmul(r, rpy_matrix(*data["rpy"]))
            ic_world = matmul(matmul(r_in, data["tensor"]), transpose(r_in))
            jac = self.point_jacobian(link, com, axes)
            jv, jw = jac[:3], jac[3:]
            term = matmul(transpose(jv), jv)
            rot = matmul(matmul(transpose(jw), ic_world), jw)
            for a in range(n):
                for b in range(n):
                    mass[a][b] += data["mass"] * term[a][b] + rot[a][b]
            hold = [0.0, 0.0, data["mass"] * GRAVITY]  # -m g with g = (0, 0, -9.81)
            for a in range(n):
                grav[a] += sum(jv[r_][a] * hold[r_] for r_ in range(3))
        return mass, grav


def self_test(args):
    record = Record()
    rng = random.Random(7)

    # 1. The Jacobi SVD and the pseudo-inverse.
    for trial, (m, n) in enumerate([(7, 3), (7, 6), (6, 7), (3, 3), (5, 2)]):
        a = [[rng.uniform(-1, 1) for _ in range(n)] for _ in range(m)]
        if trial == 4:
            a = [[row[0], 2.0 * row[0]] for row in a]  # rank 1
        u, s, v = svd(a)
        us = [[u[i][k] * s[k] for k in range(len(s))] for i in range(m)]
        where = "random %dx%d" % (m, n)
        compare_abs(record, "svd reconstruction", matmul(us, transpose(v)), a, where, 1e-13)
        compare_abs(record, "svd V orthonormal", matmul(transpose(v), v), eye(len(s)), where, 1e-13)
        nz = [k for k in range(len(s)) if s[k] > 1e-12]
        un = [[u[i][k] for k in nz] for i in range(m)]
        compare_abs(record, "svd U orthonormal", matmul(transpose(un), un), eye(len(nz)), where,
                    1e-13)
        record.check("svd descending", 0.0 if all(s[i] >= s[i + 1] for i in range(len(s) - 1))
                     else 1.0, (0.0, "exact"), where)
        p = pinv(a)
        compare_abs(record, "pinv A A+ A = A", matmul(matmul(a, p), a), a, where, 1e-12)
        compare_abs(record, "pinv A+ A A+ = A+", matmul(matmul(p, a), p), p, where, 1e-12)
        ap = matmul(a, p)
        compare_abs(record, "pinv A A+ symmetric", ap, transpose(ap), where, 1e-12)
    a = [[rng.uniform(-1, 1) for _ in range(5)] for _ in range(5)]
    spd = matmul(transpose(a), a)
    spd = [[spd[i][j] + (1.0 if i == j else 0.0) for j in range(5)] for i in range(5)]
    compare_abs(record, "spd_inverse", matmul(spd, spd_inverse(spd)), eye(5), "random 5x5", 1e-12)

    # 2. KDL conventions on hand-solved cases.
    m, c = 2.0, [0.1, -0.2, 0.3]
    ic = [[0.05, 0.004, -0.002], [0.004, 0.04, 0.003], [-0.002, 0.003, 0.03]]
    rb = kdl.RigidBodyInertia(m, kdl.Vector(*c), kdl.RotationalInertia(
        ic[0][0], ic[1][1], ic[2][2], ic[0][1], ic[0][2], ic[1][2]))
    got = rb.getRotationalInertia()
    got = [[got[3 * i + j] for j in range(3)] for i in range(3)]
    cc = sum(x * x for x in c)
    want = [[ic[i][j] + m * ((cc if i == j else 0.0) - c[i] * c[j]) for j in range(3)]
            for i in range(3)]
    compare_abs(record, "KDL RBI(m,c,Ic): Ic about COM", got, want, "hand case", 1e-15)
    rot = rpy_matrix(0.3, -0.5, 1.1)
    fr = kdl.Frame(kdl.Rotation.RPY(0.3, -0.5, 1.1), kdl.Vector(*c))
    moved = fr * kdl.RigidBodyInertia(m, kdl.Vector.Zero(), kdl.RotationalInertia(
        ic[0][0], ic[1][1], ic[2][2], ic[0][1], ic[0][2], ic[1][2]))
    got = moved.getRotationalInertia()
    got = [[got[3 * i + j] for j in range(3)] for i in range(3)]
    ric = matmul(matmul(rot, ic), transpose(rot))
    want = [[ric[i][j] + m * ((cc if i == j else 0.0) - c[i] * c[j]) for j in range(3)]
            for i in range(3)]
    compare_abs(record, "KDL Frame*RBI", got, want, "hand case", 1e-15)
    cog = moved.getCOG()
    compare_abs(record, "KDL Frame*RBI COG", [cog[0], cog[1], cog[2]], c, "hand case", 1e-15)
    compare_abs(record, "KDL Rotation.RPY = URDF rpy", frame_rotation(fr), rot, "hand case",
                1e-15)

    # One link: revolute about base y at the origin, point mass m at (L, 0, 0) in the tip frame.
    big_l, m1 = 0.7, 3.0
    one = kdl.Chain()
    one.addSegment(kdl.Segment("l", kdl.Joint("j", kdl.Vector.Zero(), kdl.Vector(0, 1, 0),
                                              kdl.Joint.RotAxis),
                               kdl.Frame(kdl.Vector(big_l, 0, 0)),
                               kdl.RigidBodyInertia(m1, kdl.Vector(0, 0, 0))))
    dyn = kdl.ChainDynParam(one, kdl.Vector(0, 0, -GRAVITY))
    qa = kdl.JntArray(1)
    g1 = kdl.JntArray(1)
    dyn.JntToGravity(qa, g1)
    # Gravity (0,0,-mg) at (L,0,0) pulls with moment +mgL about y; holding torque is -mgL.
    record.check("KDL JntToGravity = holding torque", abs(g1[0] - (-m1 * GRAVITY * big_l)),
                 (1e-12, "abs"), "one link",
                 "kdl %.15g, hand %.15g" % (g1[0], -m1 * GRAVITY * big_l))
    a1 = kdl.JntSpaceInertiaMatrix(1)
    dyn.JntToMass(qa, a1)
    record.check("KDL JntToMass hand case", abs(a1[0, 0] - m1 * big_l ** 2), (1e-12, "abs"),
                 "one link", "kdl %.15g, hand %.15g" % (a1[0, 0], m1 * big_l ** 2))
    # Mass on a segment after a fixed joint == the same mass merged into the moving segment.
    two = kdl.Chain()
    two.addSegment(kdl.Segment("l", kdl.Joint("j", kdl.Vector.Zero(), kdl.Vector(0, 1, 0),
                                              kdl.Joint.RotAxis), kdl.Frame(kdl.Vector(0.2, 0, 0)),
                               kdl.RigidBodyInertia(1.0, kdl.Vector(-0.1, 0, 0.05))))
    two.addSegment(kdl.Segment("t", kdl.Joint("f", kdl.Joint.Fixed),
                               kdl.Frame(kdl.Rotation.RPY(0.2, 0.3, 0.4), kdl.Vector(0.3, 0, 0)),
                               kdl.RigidBodyInertia(2.0, kdl.Vector(0.1, 0.0, 0.02),
                                                    kdl.RotationalInertia(0.01, 0.02, 0.03))))
    merged = kdl.Chain()
    tip_in_l = kdl.Frame(kdl.Rotation.RPY(0.2, 0.3, 0.4), kdl.Vector(0.3, 0, 0))
    inertia = (kdl.RigidBodyInertia(1.0, kdl.Vector(-0.1, 0, 0.05))
               + tip_in_l * kdl.RigidBodyInertia(2.0, kdl.Vector(0.1, 0.0, 0.02),
                                                  kdl.RotationalInertia(0.01, 0.02, 0.03)))
    merged.addSegment(kdl.Segment("l", kdl.Joint("j", kdl.Vector.Zero(), kdl.Vector(0, 1, 0),
                                                 kdl.Joint.RotAxis),
                                  kdl.Frame(kdl.Vector(0.2, 0, 0)), inertia))
    qa[0] = 0.4
    results = []
    for chain in (two, merged):
        solver = kdl.ChainDynParam(chain, kdl.Vector(0, 0, -GRAVITY))
        mass_1, grav_1 = kdl.JntSpaceInertiaMatrix(1), kdl.JntArray(1)
        solver.JntToMass(qa, mass_1)
        solver.JntToGravity(qa, grav_1)
        results.append((mass_1[0, 0], grav_1[0]))
    record.check("KDL fixed-joint mass (A)", abs(results[0][0] - results[1][0]), (1e-12, "abs"),
                 "fixed tip segment vs merged", "%s" % (results,))
    record.check("KDL fixed-joint mass (g)", abs(results[0][1] - results[1][1]), (1e-12, "abs"),
                 "fixed tip segment vs merged", "%s" % (results,))

    # 3. URDF -> KDL against the plain-Python second method, finite differences, changeRefPoint.
    urdfs = [os.path.join(REPO_DIR, "assets", "panda", "panda.urdf"),
             os.path.join(REPO_DIR, "tests", "data", "arm7.urdf")]
    for path in urdfs:
        urdf = UrdfModel(path)
        model = KdlModel(urdf)
        plain = PlainModel(urdf)
        tag = os.path.basename(path)
        if plain.names != model.joint_names:
            record.fail("joint order", tag, "%s vs %s" % (plain.names, model.joint_names))
        for name, data in urdf.links.items():  # physically valid inertials
            if data is None:
                continue
            try:
                cholesky(data["tensor"])
                _, ev, _ = svd(data["tensor"])  # SPD: singular values = eigenvalues
                tri = min(ev[0] + ev[1] - ev[2], ev[1] + ev[2] - ev[0], ev[0] + ev[2] - ev[1])
                if tri < -1e-12 or data["mass"] <= 0:
                    record.fail("inertia valid", "%s %s" % (tag, name),
                                "triangle inequality fails: eigenvalues %s" % fmt(ev))
            except ValueError:
                record.fail("inertia valid", "%s %s" % (tag, name), "tensor not positive definite")
        links = [urdf.joints[j]["child"] for j in urdf.path_to(model.leaf)]
        for c in range(5):
            q = {j: rng.uniform(urdf.joints[j]["lower"], urdf.joints[j]["upper"])
                 for j in model.joint_names}
            where = "%s config %d" % (tag, c)
            poses, axes = plain.poses(q)
            for link in links:
                f = model.frame(link, q)
                r, p = poses[link]
                at = where + " " + link
                compare_abs(record, "FK kdl vs plain", frame_position(f), p, at, 1e-12)
                compare_abs(record, "FK kdl vs plain", frame_rotation(f), r, at, 1e-12)
                offset = [rng.uniform(-0.1, 0.1) for _ in range(3)]
                point = point_position(f, offset)
                # Jacobian convention: reference point = frame origin, base-frame coordinates.
                compare_abs(record, "Jacobian kdl vs z x (p - p_j)", model.jacobian(link, q),
                            plain.point_jacobian(link, p, axes), where + " " + link, 1e-12)
                compare_abs(record, "changeRefPoint vs z x (p - p_j)",
                            model.jacobian(link, q, offset)[:3],
                            plain.point_jacobian(link, point, axes)[:3], where + " " + link, 1e-12)
            # Finite differences of KDL's own forward kinematics at the leaf with an offset.
            offset = [0.03, -0.02, 0.05]
            jac = model.jacobian(model.leaf, q, offset)
            h = 1e-6
            fd = zeros(3, len(model.joint_names))
            for col, name in enumerate(model.joint_names):
                qp, qm = dict(q), dict(q)
                qp[name] += h
                qm[name] -= h
                pp = point_position(model.frame(model.leaf, qp), offset)
                pm = point_position(model.frame(model.leaf, qm), offset)
                for r_ in range(3):
                    fd[r_][col] = (pp[r_] - pm[r_]) / (2 * h)
            compare_abs(record, "Jacobian vs finite diff.", jac[:3], fd, where, 1e-8)
            mass_p, grav_p = plain.dynamics(q)
            compare_rel_maxabs(record, "A kdl vs plain", model.mass_matrix(q), mass_p, where, 1e-12)
            compare_rel_maxabs(record, "g kdl vs plain", model.gravity_torque(q), grav_p, where,
                               1e-12)
            # Projector identities.
            jp = model.jacobian(model.leaf, q)
            js = model.jacobian(links[3], q, [0.03, 0.05, 0.02])[:3]
            mass = model.mass_matrix(q)
            kin = null_space_quality(jp, js, mass, "kinematic")
            dynq = null_space_quality(jp, js, mass, "dynamic")
            n = len(jp[0])
            for label, res in (("kinematic", kin), ("dynamic", dynq)):
                nt = res["nt"]
                compare_abs(record, "N^T idempotent", matmul(nt, nt), nt, where + " " + label,
                            1e-11)
            compare_abs(record, "kinematic N symmetric", kin["nt"], transpose(kin["nt"]), where,
                        1e-12)
            compare_abs(record, "(J_P^T)+ N^T = 0", matmul(pinv(transpose(jp)), kin["nt"]),
                        zeros(6, n), where, 1e-11)
            compare_abs(record, "J_P A^-1 Nbar^T = 0",
                        matmul(matmul(jp, spd_inverse(mass)), dynq["nt"]), zeros(6, n), where,
                        1e-10)
            # k = 1: the direction is J_S n (n spanning null(J_P)) for both projectors.
            _, _, vp = svd(jp + [[0.0] * n])  # square: V holds the null vector of J_P too
            null = [row[6] for row in vp] if n == 7 else None
            if null is not None:
                d = matvec(js, null)
                d = [x / norm(d) for x in d]
                for label, res in (("kinematic", kin), ("dynamic", dynq)):
                    record.check("direction = J_S null(J_P)",
                                 direction_error(res["directions"][0], d),
                                 (1e-9, "abs, up to sign"), where + " " + label)
            # w from the SVD equals sqrt(det(J_S J_S^T)); compared squared, because near rank
            # loss the square root amplifies det's rounding (~1e-19) to ~1e-10.
            gram = matmul(js, transpose(js))
            record.check("w^2 = det(J_S J_S^T)", abs(kin["manipulability"] ** 2 - det3(gram)),
                         (1e-15, "abs"), where)
            # Q <= sigma_max(J_S) * ... (kinematic projector: sigma_i(N J_S^T) <= sigma_i(J_S^T)).
            _, ss, _ = svd(transpose(js))
            record.check("kin sigma_1 <= sigma_1(J_S)", max(0.0, kin["sigma"][0] - ss[0]),
                         (1e-12, "abs"), where)

    # 4. The Panda reference values of PANDA.md section 6 (6 decimals: tolerance 1e-6).
    panda = KdlModel(UrdfModel(os.path.join(REPO_DIR, "assets", "panda", "panda.urdf")))
    names = panda.joint_names
    ready = dict(zip(names, [0.0, -math.pi / 4, 0.0, -3 * math.pi / 4, 0.0, math.pi / 2,
                             math.pi / 4]))
    other = dict(zip(names, [0.3, -0.5, 0.4, -2.0, 0.2, 1.8, -0.3]))
    tol = 1e-6
    f = panda.frame("panda_link8", ready)
    compare_abs(record, "PANDA.md flange position", frame_position(f), [0.306891, 0, 0.590282],
                "ready", tol)
    compare_abs(record, "PANDA.md flange rotation", frame_rotation(f),
                [[0.707107, -0.707107, 0], [-0.707107, -0.707107, 0], [0, 0, -1]], "ready", tol)
    compare_abs(record, "PANDA.md link4 origin", frame_position(panda.frame("panda_link4", ready)),
                [-0.165109, 0, 0.614782], "ready", tol)
    compare_abs(record, "PANDA.md g(q)", panda.gravity_torque(ready),
                [0, -1.771376, -0.644000, 18.573590, 0.633846, 1.693685, 0], "ready", tol)
    a_ready = panda.mass_matrix(ready)
    compare_abs(record, "PANDA.md diag A(q)", [a_ready[i][i] for i in range(7)],
                [0.461178, 1.444959, 0.878925, 0.788736, 0.027855, 0.032557, 0.004910], "ready",
                tol)
    compare_abs(record, "PANDA.md total mass links 1-7",
                [sum(d["mass"] for d in panda.urdf.links.values() if d)], [16.06], "urdf", 0.005)
    f = panda.frame("panda_link8", other)
    compare_abs(record, "PANDA.md flange position", frame_position(f),
                [0.288809, 0.322198, 0.661539], "q2", tol)
    compare_abs(record, "PANDA.md g(q)", panda.gravity_torque(other),
                [0, -7.431582, -5.241643, 18.155150, 0.718610, 1.799891, 0.012811], "q2", tol)
    # (label, q, offset in link 4, {projector: Q}, direction up to sign, w)
    cases = [("ready", ready, [0, 0, 0], {"kinematic": 0.157584, "dynamic": 0.187340},
              [0, 1, 0], None),
             ("ready offset (0,0.05,0)", ready, [0, 0.05, 0], {"kinematic": 0.138008}, None,
              0.002321),
             ("q2", other, [0, 0, 0], {"kinematic": 0.107607, "dynamic": 0.158167},
              [-0.591505, 0.784854, -0.184735], None)]
    for label, q, offset, qualities, direction, w in cases:
        jp = panda.jacobian("panda_link8", q)
        js = panda.jacobian("panda_link4", q, offset)[:3]
        mass = panda.mass_matrix(q)
        for projector, value in qualities.items():
            res = null_space_quality(jp, js, mass, projector)
            record.check("PANDA.md Q", abs(res["quality"] - value), (tol, "abs"),
                         "%s %s" % (label, projector),
                         "got %.9f, PANDA.md %.6f" % (res["quality"], value))
            if direction is not None:
                record.check("PANDA.md direction", direction_error(res["directions"][0], direction),
                             (tol, "abs, up to sign"), "%s %s" % (label, projector),
                             "got %s" % fmt(res["directions"][0]))
            if w is not None:
                record.check("PANDA.md w", abs(res["manipulability"] - w), (tol, "abs"),
                             label, "got %.9f" % res["manipulability"])
            if offset == [0, 0, 0]:  # spherical shoulder: the link-4 origin has w = 0
                record.check("PANDA.md w = 0 at link-4 origin", res["manipulability"],
                             (1e-10, "abs"), label)

    return 0 if record.summary("kdl_crosscheck --self-test (KDL %s)" % kdl.__version__) else 1


def parse_offset(text):
    values = [float(x) for x in text.split(",")]
    if len(values) != 3 or not all(math.isfinite(v) for v in values):
        raise argparse.ArgumentTypeError("expected x,y,z")
    return values


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("urdf", nargs="?", help="robot description")
    parser.add_argument("--nsq", help="path to the nsq binary")
    parser.add_argument("--ee", help="primary-task frame (default: the chain's last link)")
    parser.add_argument("--configs", type=int, default=50, help="random configurations (50)")
    parser.add_argument("--seed", type=int, default=1, help="random seed (1)")
    parser.add_argument("--point", help="link carrying the secondary-task point")
    parser.add_argument("--offset", type=parse_offset, default=[0.0, 0.0, 0.0],
                        help="the point in the link's frame, x,y,z (m)")
    parser.add_argument("--skip-if-unsupported", action="store_true",
                        help="exit 77 (skipped) if nsq rejects --point as not built yet")
    parser.add_argument("--self-test", action="store_true", help="check this script; needs no nsq")
    args = parser.parse_args(argv)
    try:
        if args.self_test:
            return self_test(args)
        if not args.urdf or not args.nsq:
            parser.error("URDF and --nsq are required (or --self-test)")
        if not os.access(args.nsq, os.X_OK):
            parser.error("--nsq %s is not an executable file" % args.nsq)
        return crosscheck(args)
    except (ValueError, ET.ParseError, OSError) as error:
        sys.stderr.write("kdl_crosscheck: %s\n" % error)
        return 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
