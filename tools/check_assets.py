#!/usr/bin/env python3
"""Sanity checks for the project's own default assets (configs/robots, configs/objects).

Python 3 standard library only (xml.etree, math).  Usage:

    python3 tools/check_assets.py [REPO_ROOT]

Checks every URDF under configs/robots and configs/objects:
  * one root link, a tree (every link but the root has exactly one parent joint),
    unique names, joint parents/children exist, no cycles;
  * revolute/prismatic joints have <limit lower upper effort velocity> with
    lower <= upper and effort, velocity > 0; continuous joints have effort and
    velocity limits; mimic joints name an existing joint; axes are unit vectors;
  * every link with geometry has an inertial with mass > 0 and a positive-definite
    inertia tensor whose principal moments satisfy the triangle inequality;
  * collision geometry of the robot is primitives only (box, cylinder, sphere) with
    positive dimensions;
and the YAML beside it:
  * robot: base_link is the root, end-effector / locked / weighted / acceleration /
    retract joints exist and values lie inside the limits; prints the Panda
    forward kinematics (flange, TCP) at q = 0 against the published values, and
    the TCP at the retract pose;
  * object: fixed_link is the root, handle_link and task joints exist, defaults in
    limits, >= 3 grasps; for every grasp the TCP lies inside the handle bar, the
    approach (TCP z) and closing (TCP y) axes are perpendicular to the bar, the
    approach points into the front face, and the open gripper (hand, fingers at
    0.04 m, link7; boxes from the robot URDF, cylinders by their bounding boxes)
    does not touch any object geometry at the default joint values.
When ../shared/assets is present (test input written by others), also compares
the arm's FK with the Franka Panda URDF there on random configurations and reports
how much of each Panda collision mesh our primitives envelop.

Exit status 0 when every check passes, 1 otherwise.
"""
import math
import os
import random
import sys
import xml.etree.ElementTree as ET

ERRORS = []


def error(msg):
    ERRORS.append(msg)
    print("  ERROR: " + msg)


# ============================================================== small YAML subset
def _parse_flow(s, i):
    """Parse a flow value (map, list or scalar) from s starting at i; returns (value, i)."""
    while i < len(s) and s[i] == " ":
        i += 1
    if s[i] == "{":
        out, i = {}, i + 1
        while True:
            while s[i] == " ":
                i += 1
            if s[i] == "}":
                return out, i + 1
            j = s.index(":", i)
            key = s[i:j].strip()
            val, i = _parse_flow(s, j + 1)
            out[key] = val
            while s[i] == " ":
                i += 1
            if s[i] == ",":
                i += 1
            elif s[i] != "}":
                raise ValueError("bad flow map near: " + s[i:i + 20])
    if s[i] == "[":
        out, i = [], i + 1
        while True:
            while s[i] == " ":
                i += 1
            if s[i] == "]":
                return out, i + 1
            val, i = _parse_flow(s, i)
            out.append(val)
            while s[i] == " ":
                i += 1
            if s[i] == ",":
                i += 1
            elif s[i] != "]":
                raise ValueError("bad flow list near: " + s[i:i + 20])
    j = i
    while j < len(s) and s[j] not in ",]}":
        j += 1
    return _scalar(s[i:j].strip()), j


def _scalar(t):
    if len(t) >= 2 and t[0] == t[-1] and t[0] in "'\"":
        return t[1:-1]
    if t in ("true", "True"):
        return True
    if t in ("false", "False"):
        return False
    try:
        return int(t)
    except ValueError:
        pass
    try:
        return float(t)
    except ValueError:
        return t


def _strip_comment(line):
    for k, c in enumerate(line):
        if c == "#" and (k == 0 or line[k - 1] in " \t"):
            return line[:k].rstrip()
    return line.rstrip()


def load_yaml_subset(path):
    """Top-level `key: value` (flow values) and `key:` followed by `  - flow` items."""
    out, cur = {}, None
    for raw in open(path):
        line = _strip_comment(raw)
        if not line.strip():
            continue
        if line.startswith(" ") or line.startswith("-"):
            item = line.strip()
            if cur is None or not item.startswith("- "):
                raise ValueError(f"{path}: unsupported line: {raw.rstrip()}")
            out[cur].append(_parse_flow(item[2:], 0)[0])
            continue
        key, _, rest = line.partition(":")
        key, rest = key.strip(), rest.strip()
        if rest:
            out[key] = _parse_flow(rest, 0)[0]
            cur = None
        else:
            out[key] = []
            cur = key
    return out


# ============================================================== 3-D math (4x4 lists)
def mat_mul(A, B):
    n, m, p = len(A), len(B), len(B[0])
    return [[sum(A[i][k] * B[k][j] for k in range(m)) for j in range(p)] for i in range(n)]


def rpy_R(r, p, y):
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    return [[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr]]


def make_T(R, p):
    return [R[0] + [p[0]], R[1] + [p[1]], R[2] + [p[2]], [0.0, 0.0, 0.0, 1.0]]


def T_inv(T):
    R = [[T[j][i] for j in range(3)] for i in range(3)]
    p = [-sum(R[i][k] * T[k][3] for k in range(3)) for i in range(3)]
    return make_T(R, p)


def axis_angle_R(a, q):
    x, y, z = a
    c, s, v = math.cos(q), math.sin(q), 1 - math.cos(q)
    return [[c + x * x * v, x * y * v - z * s, x * z * v + y * s],
            [y * x * v + z * s, c + y * y * v, y * z * v - x * s],
            [z * x * v - y * s, z * y * v + x * s, c + z * z * v]]


def T_R(T):
    return [row[:3] for row in T[:3]]


def T_p(T):
    return [T[0][3], T[1][3], T[2][3]]


def col(T, j):
    return [T[0][j], T[1][j], T[2][j]]


def dot(a, b):
    return sum(x * y for x, y in zip(a, b))


def rotate(T, v):
    return [sum(T[i][k] * v[k] for k in range(3)) for i in range(3)]


def apply(T, p):
    return [sum(T[i][k] * p[k] for k in range(3)) + T[i][3] for i in range(3)]


# ============================================================== URDF model
def _floats(s, n, default):
    if s is None:
        return list(default)
    v = [float(x) for x in s.replace(",", " ").split()]
    if len(v) != n:
        raise ValueError(f"expected {n} numbers, got {s!r}")
    return v


def _origin(el):
    o = el.find("origin") if el is not None else None
    if o is None:
        return make_T(rpy_R(0, 0, 0), [0, 0, 0])
    xyz = _floats(o.get("xyz"), 3, (0, 0, 0))
    rpy = _floats(o.get("rpy"), 3, (0, 0, 0))
    return make_T(rpy_R(*rpy), xyz)


class Urdf:
    def __init__(self, path):
        self.path = path
        self.root_el = ET.parse(path).getroot()
        self.links = {}    # name -> element
        self.joints = {}   # name -> dict
        for l in self.root_el.findall("link"):
            n = l.get("name")
            if n in self.links:
                error(f"{path}: duplicate link {n}")
            self.links[n] = l
        for j in self.root_el.findall("joint"):
            n = j.get("name")
            if n in self.joints:
                error(f"{path}: duplicate joint {n}")
            ax = j.find("axis")
            lim = j.find("limit")
            mim = j.find("mimic")
            self.joints[n] = {
                "name": n, "type": j.get("type"), "el": j,
                "parent": j.find("parent").get("link"), "child": j.find("child").get("link"),
                "origin": _origin(j),
                "axis": _floats(ax.get("xyz") if ax is not None else None, 3, (1, 0, 0)),
                "limit": None if lim is None else {k: (float(lim.get(k)) if lim.get(k) is not None else None)
                                                   for k in ("lower", "upper", "effort", "velocity")},
                "mimic": None if mim is None else (mim.get("joint"), float(mim.get("multiplier", 1)),
                                                   float(mim.get("offset", 0))),
            }
        self.child_joints = {n: [] for n in self.links}
        self.parent_joint = {}
        for j in self.joints.values():
            for end in ("parent", "child"):
                if j[end] not in self.links:
                    error(f"{path}: joint {j['name']} names missing {end} link {j[end]}")
            if j["child"] in self.parent_joint:
                error(f"{path}: link {j['child']} has two parent joints")
            self.parent_joint[j["child"]] = j
            if j["parent"] in self.child_joints:
                self.child_joints[j["parent"]].append(j)
        roots = [n for n in self.links if n not in self.parent_joint]
        if len(roots) != 1:
            error(f"{path}: expected a single root link, found {roots}")
        self.root = roots[0] if roots else None
        # topological order (also detects cycles / disconnected links)
        self.order, stack = [], [self.root] if self.root else []
        while stack:
            n = stack.pop()
            self.order.append(n)
            stack.extend(j["child"] for j in self.child_joints.get(n, []))
        if len(self.order) != len(self.links):
            error(f"{path}: {len(self.links) - len(self.order)} links unreachable from the root (cycle?)")

    def movable(self):
        return [j for j in self.joints.values() if j["type"] != "fixed"]

    def joint_value(self, j, q):
        if j["mimic"]:
            src, mul, off = j["mimic"]
            return mul * q.get(src, 0.0) + off
        return q.get(j["name"], 0.0)

    def fk(self, q):
        """Link poses in the root frame for joint values q (dict, default 0)."""
        X = {self.root: make_T(rpy_R(0, 0, 0), [0, 0, 0])}
        for n in self.order[1:]:
            j = self.parent_joint[n]
            v = self.joint_value(j, q)
            if j["type"] in ("revolute", "continuous"):
                M = make_T(axis_angle_R(j["axis"], v), [0, 0, 0])
            elif j["type"] == "prismatic":
                M = make_T(rpy_R(0, 0, 0), [a * v for a in j["axis"]])
            else:
                M = make_T(rpy_R(0, 0, 0), [0, 0, 0])
            X[n] = mat_mul(mat_mul(X[j["parent"]], j["origin"]), M)
        return X

    def geometries(self, link, tag="collision"):
        """[(name, kind, dims, X_LG)] with kind box(size)/cylinder(r, l)/sphere(r)/mesh(filename, scale)."""
        out = []
        for k, c in enumerate(self.links[link].findall(tag)):
            g = c.find("geometry")
            X = _origin(c)
            nm = c.get("name") or f"{link}[{k}]"
            if g is None or len(g) == 0:
                out.append((nm, "none", None, X))
                continue
            e = g[0]
            if e.tag == "box":
                out.append((nm, "box", _floats(e.get("size"), 3, (0, 0, 0)), X))
            elif e.tag == "cylinder":
                out.append((nm, "cylinder", [float(e.get("radius")), float(e.get("length"))], X))
            elif e.tag == "sphere":
                out.append((nm, "sphere", [float(e.get("radius"))], X))
            else:
                out.append((nm, e.tag, [e.get("filename"), _floats(e.get("scale"), 3, (1, 1, 1))], X))
        return out


def sym_eig3(I):
    """Eigenvalues of a symmetric 3x3 matrix (closed form)."""
    a, b, c = I[0][0], I[1][1], I[2][2]
    d, e, f = I[0][1], I[1][2], I[0][2]
    p1 = d * d + e * e + f * f
    if p1 < 1e-30:
        return sorted([a, b, c])
    qm = (a + b + c) / 3
    p2 = (a - qm) ** 2 + (b - qm) ** 2 + (c - qm) ** 2 + 2 * p1
    p = math.sqrt(p2 / 6)
    B = [[(I[i][j] - (qm if i == j else 0)) / p for j in range(3)] for i in range(3)]
    detB = (B[0][0] * (B[1][1] * B[2][2] - B[1][2] * B[2][1]) - B[0][1] * (B[1][0] * B[2][2] - B[1][2] * B[2][0])
            + B[0][2] * (B[1][0] * B[2][1] - B[1][1] * B[2][0]))
    r = max(-1.0, min(1.0, detB / 2))
    phi = math.acos(r) / 3
    e1 = qm + 2 * p * math.cos(phi)
    e3 = qm + 2 * p * math.cos(phi + 2 * math.pi / 3)
    return sorted([e1, 3 * qm - e1 - e3, e3])


def check_urdf_structure(u, primitives_only):
    for j in u.joints.values():
        t, lim, n = j["type"], j["limit"], j["name"]
        if t not in ("fixed", "revolute", "continuous", "prismatic"):
            error(f"{u.path}: joint {n} has unsupported type {t}")
            continue
        if t == "fixed":
            continue
        norm = math.sqrt(dot(j["axis"], j["axis"]))
        if abs(norm - 1) > 1e-9:
            error(f"{u.path}: joint {n} axis not unit ({norm})")
        if lim is None:
            error(f"{u.path}: joint {n} ({t}) has no <limit>")
            continue
        if not (lim["effort"] and lim["effort"] > 0 and lim["velocity"] and lim["velocity"] > 0):
            error(f"{u.path}: joint {n} needs effort > 0 and velocity > 0")
        if t in ("revolute", "prismatic"):
            if lim["lower"] is None or lim["upper"] is None or not lim["lower"] <= lim["upper"]:
                error(f"{u.path}: joint {n} needs lower <= upper")
        if j["mimic"] and j["mimic"][0] not in u.joints:
            error(f"{u.path}: joint {n} mimics missing joint {j['mimic'][0]}")
    for n, l in u.links.items():
        geoms = u.geometries(n, "collision") + u.geometries(n, "visual")
        inert = l.find("inertial")
        if inert is None:
            if geoms:
                error(f"{u.path}: link {n} has geometry but no inertial")
            continue
        m = float(inert.find("mass").get("value"))
        ie = inert.find("inertia")
        I = [[float(ie.get(k)) for k in r] for r in (("ixx", "ixy", "ixz"), ("ixy", "iyy", "iyz"),
                                                      ("ixz", "iyz", "izz"))]
        ev = sym_eig3(I)
        if m <= 0:
            error(f"{u.path}: link {n} mass {m} <= 0")
        if ev[0] <= 0:
            error(f"{u.path}: link {n} inertia not positive definite (eigenvalues {ev})")
        if ev[0] + ev[1] < ev[2] * (1 - 1e-9):
            error(f"{u.path}: link {n} principal moments violate the triangle inequality {ev}")
        for nm, kind, dims, _ in u.geometries(n, "collision"):
            if kind in ("box", "cylinder", "sphere"):
                if min(dims) <= 0:
                    error(f"{u.path}: {n}/{nm} has non-positive dimensions {dims}")
            elif primitives_only:
                error(f"{u.path}: {n}/{nm} collision geometry is {kind}, primitives only")


# ============================================================== OBB overlap (SAT)
def obb_of(kind, dims, X):
    """(centre, axes[3], half extents) in the frame of X; cylinders/spheres by bounding box."""
    if kind == "box":
        h = [d / 2 for d in dims]
    elif kind == "cylinder":
        h = [dims[0], dims[0], dims[1] / 2]
    else:
        h = [dims[0]] * 3
    return T_p(X), [col(X, 0), col(X, 1), col(X, 2)], h


def obb_overlap(A, B, margin=0.0):
    ca, ax, ha = A
    cb, bx, hb = B
    t = [cb[i] - ca[i] for i in range(3)]
    axes = list(ax) + list(bx)
    for u in ax:
        for v in bx:
            c = [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]]
            nrm = math.sqrt(dot(c, c))
            if nrm > 1e-9:
                axes.append([x / nrm for x in c])
    for L in axes:
        ra = sum(ha[i] * abs(dot(ax[i], L)) for i in range(3))
        rb = sum(hb[i] * abs(dot(bx[i], L)) for i in range(3))
        if abs(dot(t, L)) > ra + rb + margin:
            return False
    return True


def inside_prim(kind, dims, X, p, tol=1e-9):
    q = apply(T_inv(X), p)
    if kind == "box":
        return all(abs(q[i]) <= dims[i] / 2 + tol for i in range(3))
    if kind == "cylinder":
        return q[0] ** 2 + q[1] ** 2 <= (dims[0] + tol) ** 2 and abs(q[2]) <= dims[1] / 2 + tol
    if kind == "sphere":
        return dot(q, q) <= (dims[0] + tol) ** 2
    return False


# ============================================================== robot checks
ARM = [f"panda_joint{i}" for i in range(1, 8)]
GRIPPER_LINKS = ["panda_link7", "panda_hand", "panda_leftfinger", "panda_rightfinger"]


def check_robot(yaml_path):
    print(f"\n== robot {os.path.relpath(yaml_path)}")
    cfg = load_yaml_subset(yaml_path)
    u = Urdf(os.path.join(os.path.dirname(yaml_path), cfg["urdf"]))
    check_urdf_structure(u, primitives_only=True)
    print(f"  urdf {os.path.relpath(u.path)}: {len(u.links)} links, {len(u.joints)} joints, "
          f"{len(u.movable())} movable, root {u.root}")
    for j in u.joints.values():
        if j["type"] == "floating" or j["type"] == "planar":
            error(f"{u.path}: robot contains a {j['type']} joint {j['name']}")
    if cfg.get("base_link") != u.root:
        error(f"base_link {cfg.get('base_link')} is not the URDF root {u.root}")
    if cfg.get("end_effector_link") not in u.links:
        error(f"end_effector_link {cfg.get('end_effector_link')} missing")
    virtual = {"base_x", "base_y", "base_yaw"}
    movable = {j["name"]: j for j in u.movable()}

    def within(n, v):
        lim = movable[n]["limit"]
        if movable[n]["type"] == "continuous":
            return True
        return lim["lower"] - 1e-12 <= v <= lim["upper"] + 1e-12

    locked = cfg.get("locked_joints", {})
    for n, v in locked.items():
        if n not in movable:
            error(f"locked joint {n} is not a movable joint")
        elif not within(n, v):
            error(f"locked joint {n} = {v} outside its limits")
    dof = [n for n, j in movable.items() if n not in locked and not j["mimic"]]
    print(f"  planning DoF: 3 virtual base + {len(dof)}: {dof}")
    w = cfg.get("joint_weights", {})
    for n in w:
        if n not in movable and n not in virtual:
            error(f"joint_weights names unknown joint {n}")
    for n in list(virtual) + dof:
        if n not in w or not w[n] > 0:
            error(f"joint_weights lacks a positive weight for {n}")
    for n, a in cfg.get("acceleration_limits", {}).items():
        if n not in movable or not a > 0:
            error(f"acceleration_limits: bad entry {n}: {a}")
    retract = cfg.get("retract_config", {})
    for n, v in retract.items():
        if n not in movable:
            error(f"retract_config names unknown joint {n}")
        elif not within(n, v):
            error(f"retract_config {n} = {v} outside its limits")
    vb = cfg.get("virtual_base", {})
    for k in ("x", "y", "velocity", "acceleration"):
        if k not in vb:
            error(f"virtual_base lacks {k}")

    # ---- forward kinematics of the arm at q = 0 against the published Panda values
    X = u.fk({})
    X0 = X["panda_link0"]
    flange = apply(T_inv(X0), T_p(X["panda_link8"]))
    Xt = mat_mul(T_inv(X0), X["panda_tcp"])
    tcp, tz = T_p(Xt), col(Xt, 2)
    exp_flange = [0.088, 0.0, 0.333 + 0.316 + 0.384 - 0.107]
    exp_tcp = [0.088, 0.0, exp_flange[2] - 0.1034]
    print("  FK at q = 0 (in panda_link0):")
    print("    flange panda_link8  = (%.6f, %.6f, %.6f)   published (0.088, 0, 0.926)" % tuple(flange))
    print("    TCP    panda_tcp    = (%.6f, %.6f, %.6f)   expected  (0.088, 0, 0.8226)" % tuple(tcp))
    print("    TCP z axis          = (%.6f, %.6f, %.6f)   expected  (0, 0, -1)" % tuple(tz))
    for got, exp, what in ((flange, exp_flange, "flange"), (tcp, exp_tcp, "TCP"), (tz, [0, 0, -1], "TCP z")):
        if max(abs(a - b) for a, b in zip(got, exp)) > 1e-9:
            error(f"FK {what} at q = 0 is {got}, expected {exp}")
    hand_x = col(mat_mul(T_inv(X0), X["panda_hand"]), 0)
    print("    hand x axis         = (%.6f, %.6f, %.6f)   expected  (0.7071, 0.7071, 0) (flange = RotX(pi) at q = 0, hand -pi/4 about its z)"
          % tuple(hand_x))
    pb = T_p(X["panda_tcp"])
    print("    TCP in base_link    = (%.4f, %.4f, %.4f)" % tuple(pb))
    q = dict(retract)
    q.update(locked)
    Xr = u.fk(q)
    pr, zr = T_p(Xr["panda_tcp"]), col(Xr["panda_tcp"], 2)
    print("  TCP at retract_config (in base_link) = (%.4f, %.4f, %.4f), approach z = (%.3f, %.3f, %.3f)"
          % (tuple(pr) + tuple(zr)))
    gap = 2 * q.get("panda_finger_joint1", 0.0)
    l_y = apply(T_inv(Xr["panda_tcp"]), T_p(Xr["panda_leftfinger"]))[1]
    r_y = apply(T_inv(Xr["panda_tcp"]), T_p(Xr["panda_rightfinger"]))[1]
    print(f"  finger frames at locked opening: left y = {l_y:+.4f}, right y = {r_y:+.4f} in TCP "
          f"(gap {gap:.3f} m, mimic ok: {abs(l_y + r_y) < 1e-12})")
    if abs(l_y - r_y - gap) > 1e-9:
        error("finger opening does not match 2 * panda_finger_joint1 (mimic?)")
    for side, p in (("left", l_y), ("right", r_y)):
        if (p > 0) != (side == "left"):
            error(f"{side} finger on the wrong side of the TCP y axis")
    arm_ok = len(dof) == 7 and dof == ARM
    if not arm_ok:
        error(f"expected planning joints {ARM}, got {dof}")
    cross_check_panda(u, X0)
    return u, q


def cross_check_panda(u, X0):
    """Compare with the Franka Panda URDF in ../shared/assets (if present)."""
    repo = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    ref_path = os.path.join(repo, "..", "shared", "assets", "franka_panda_curobo", "franka_panda.urdf")
    if not os.path.exists(ref_path):
        print("  (../shared/assets absent: skipping the cross-check against a third-party Panda URDF)")
        return
    ref = Urdf(ref_path)
    rng = random.Random(7)
    worst = 0.0
    links = [f"panda_link{i}" for i in range(1, 9)] + ["panda_hand", "panda_leftfinger", "panda_rightfinger"]
    for _ in range(200):
        q = {}
        for n in ARM + ["panda_finger_joint1"]:
            lim = u.joints[n]["limit"]
            q[n] = rng.uniform(lim["lower"], lim["upper"])
        q["panda_finger_joint2"] = q["panda_finger_joint1"]  # the reference has no mimic tag
        A, B = u.fk(q), ref.fk(q)
        A0, B0 = T_inv(A["panda_link0"]), T_inv(B["panda_link0"])
        for n in links:
            TA, TB = mat_mul(A0, A[n]), mat_mul(B0, B[n])
            worst = max(worst, max(abs(TA[i][k] - TB[i][k]) for i in range(3) for k in range(4)))
    lim_diff = [n for n in ARM + ["panda_finger_joint1", "panda_finger_joint2"]
                if any(abs((u.joints[n]["limit"][k] or 0) - (ref.joints[n]["limit"][k] or 0)) > 1e-9
                       for k in ("lower", "upper", "velocity"))]
    print(f"  cross-check vs ../shared/assets franka_panda.urdf (200 random q, links 1-8, hand, fingers):")
    print(f"    max |pose difference| = {worst:.2e}; joints with different limits: {lim_diff or 'none'}")
    if worst > 1e-9:
        error(f"FK differs from the reference Panda by {worst}")
    # envelope: fraction of each reference collision mesh's vertices inside our primitives
    print("    collision envelope (vertices of the reference link mesh inside our primitives, in-link frame):")
    base = os.path.dirname(ref_path)
    line = []
    for n in ["panda_link0"] + links[:7] + ["panda_hand", "panda_leftfinger", "panda_rightfinger"]:
        ours = u.geometries(n, "collision")
        tot = ins = 0
        for _, kind, dims, Xg in ref.geometries(n, "collision"):
            if kind != "mesh":
                continue
            for ln in open(os.path.join(base, dims[0])):
                if ln.startswith("v "):
                    p = apply(Xg, [float(v) for v in ln.split()[1:4]])
                    tot += 1
                    ins += any(inside_prim(k, d, X, p, tol=0.003) for _, k, d, X in ours)
        frac = ins / tot if tot else float("nan")
        line.append(f"{n.replace('panda_', '')} {100 * frac:.1f}%")
        if frac < 0.97:
            error(f"our primitives envelop only {100 * frac:.1f}% of the {n} mesh")
    for k in range(0, len(line), 6):
        print("      " + ", ".join(line[k:k + 6]))


# ============================================================== object checks
def gripper_obbs(robot, q):
    """Gripper collision boxes in the TCP frame."""
    X = robot.fk(q)
    Xt_inv = T_inv(X["panda_tcp"])
    out = []
    for ln in GRIPPER_LINKS:
        for nm, kind, dims, Xg in robot.geometries(ln):
            out.append((f"{ln}/{nm}", obb_of(kind, dims, mat_mul(mat_mul(Xt_inv, X[ln]), Xg))))
    return out


def check_object(yaml_path, robot, robot_q):
    print(f"\n== object {os.path.relpath(yaml_path)}")
    cfg = load_yaml_subset(yaml_path)
    u = Urdf(os.path.join(os.path.dirname(yaml_path), cfg["urdf"]))
    check_urdf_structure(u, primitives_only=False)
    mov = {j["name"]: j for j in u.movable()}
    print(f"  urdf {os.path.relpath(u.path)}: {len(u.links)} links, joints "
          + ", ".join(f"{n} ({j['type']} [{j['limit']['lower']}, {j['limit']['upper']}])" for n, j in mov.items()))
    if cfg.get("fixed_link") != u.root:
        error(f"fixed_link {cfg.get('fixed_link')} is not the URDF root {u.root}")
    h = cfg.get("handle_link")
    if h not in u.links:
        error(f"handle_link {h} missing")
        return
    for n in cfg.get("task_joints", []):
        if n not in mov:
            error(f"task joint {n} is not a movable joint")
    q = cfg.get("default_joint_values", {})
    for n, v in q.items():
        lim = mov[n]["limit"] if n in mov else None
        if lim is None or not lim["lower"] <= v <= lim["upper"]:
            error(f"default_joint_values {n} = {v} unknown or outside limits")
    grasps = cfg.get("grasps", [])
    if len(grasps) < 3:
        error(f"only {len(grasps)} grasps (need >= 3)")
    X = u.fk(q)
    Xh = X[h]
    Xh_inv = T_inv(Xh)
    # handle bar: the handle link's box whose name ends in _bar; its long axis is the bar axis
    bars = [(k, d, Xg) for nm, k, d, Xg in u.geometries(h) if nm.endswith("_bar")]
    if len(bars) != 1 or bars[0][0] != "box":
        error(f"{h}: expected exactly one box collision named *_bar")
        return
    _, bar_dims, X_bar = bars[0]
    long_axis = max(range(3), key=lambda i: bar_dims[i])
    bar_axis = col(X_bar, long_axis)
    p_handle_world = T_p(Xh)
    print(f"  handle {h}: origin at ({p_handle_world[0]:.3f}, {p_handle_world[1]:.3f}, {p_handle_world[2]:.3f}) "
          f"in {u.root}; bar axis (handle frame) = ({bar_axis[0]:.0f}, {bar_axis[1]:.0f}, {bar_axis[2]:.0f}), "
          f"bar {bar_dims}")
    # every object collision box, expressed in the handle frame
    obstacles = []
    for ln in u.links:
        for nm, kind, dims, Xg in u.geometries(ln):
            obstacles.append((f"{ln}/{nm}", obb_of(kind, dims, mat_mul(mat_mul(Xh_inv, X[ln]), Xg))))
    grip = gripper_obbs(robot, robot_q)
    for g in grasps:
        for k in ("name", "xyz", "rpy"):
            if k not in g:
                error(f"grasp {g} lacks {k}")
        Xg = make_T(rpy_R(*g["rpy"]), g["xyz"])
        tz, ty, p = col(Xg, 2), col(Xg, 1), T_p(Xg)
        problems = []
        if not inside_prim("box", bar_dims, X_bar, p):
            problems.append("TCP not inside the handle bar")
        if abs(dot(tz, bar_axis)) > 1e-9:
            problems.append("approach (TCP z) not perpendicular to the bar")
        if abs(dot(ty, bar_axis)) > 1e-9:
            problems.append("closing axis (TCP y) not perpendicular to the bar")
        if not tz[0] < -0.5:
            problems.append("approach does not point into the front face (TCP z . handle x >= -0.5)")
        hits = []
        for gn, gobb in grip:
            c, axes, he = gobb
            w = (apply(Xg, c), [rotate(Xg, ax) for ax in axes], he)
            for on, oobb in obstacles:
                if obb_overlap(w, oobb, margin=0.001):
                    hits.append(f"{gn} x {on}")
        if hits:
            problems.append("open gripper touches the object: " + "; ".join(hits))
        a = [-x for x in tz]
        status = "ok" if not problems else "FAIL"
        print(f"  grasp {g['name']:<22} TCP ({p[0]:+.3f}, {p[1]:+.3f}, {p[2]:+.3f}) approach from "
              f"({a[0]:+.2f}, {a[1]:+.2f}, {a[2]:+.2f}), closing along ({ty[0]:+.2f}, {ty[1]:+.2f}, {ty[2]:+.2f}): {status}")
        for pr in problems:
            error(f"{cfg['name']} grasp {g['name']}: {pr}")
    # sweep each task joint over its range: the handle must stay attached and in front
    for n in cfg.get("task_joints", []):
        lim = mov[n]["limit"]
        qq = dict(q)
        qq[n] = lim["upper"]
        pe = T_p(u.fk(qq)[h])
        print(f"  at {n} = {lim['upper']} (upper limit): handle origin at ({pe[0]:.3f}, {pe[1]:.3f}, {pe[2]:.3f})"
              f" in {u.root}")


def main():
    repo = os.path.abspath(sys.argv[1]) if len(sys.argv) > 1 else \
        os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    os.chdir(repo)
    robot_yaml = os.path.join(repo, "configs", "robots", "summit_franka.yaml")
    robot, rq = check_robot(robot_yaml)
    obj_dir = os.path.join(repo, "configs", "objects")
    for f in sorted(os.listdir(obj_dir)):
        if f.endswith(".yaml"):
            check_object(os.path.join(obj_dir, f), robot, rq)
    # URDFs without a YAML are still structure-checked
    for d in ("robots", "objects"):
        for f in sorted(os.listdir(os.path.join(repo, "configs", d))):
            stem = os.path.splitext(f)[0]
            if f.endswith(".urdf") and not os.path.exists(os.path.join(repo, "configs", d, stem + ".yaml")):
                print(f"\n== {d}/{f} (no YAML)")
                check_urdf_structure(Urdf(os.path.join(repo, "configs", d, f)), primitives_only=(d == "robots"))
    print()
    if ERRORS:
        print(f"FAILED: {len(ERRORS)} problem(s)")
        return 1
    print("all asset checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
