#!/usr/bin/python3
"""Independent check of an AutoMoMa dataset against the URDFs (PyKDL + h5py; no project code).

usage: check_episodes_kdl.py JOB_YAML DATASET_DIR [--position-tol M] [--rotation-tol RAD] [--quiet]

Reads only the user's asset descriptions (the job, robot, scene and object YAML files and
the URDFs they name) and the dataset (manifest.json + HDF5). For every sample of every
episode it computes, with its own URDF parser and PyKDL's forward kinematics:
  - the robot's TCP: virtual planar base (x, y, yaw from obs/base_pose) · URDF chain from
    the root link to the robot YAML's end_effector_link (locked joints at their YAML
    values, mimic joints from their source);
  - the object's grasp frame: the object placed where the scene puts it (for pose tasks:
    at obs/object_pose), its joints at obs/object_joint_pos (the others at the scene's
    / object's values), the grasp link's pose times the grasp's X_HG (and the
    robot YAML's tcp_axes: a TCP that approaches along another axis than z);
and checks
  - grasp closure: TCP against the grasp frame, <= position-tol / rotation-tol (default
    1 mm / 0.01 rad), while a grasp holds (a grasp switch's transition is skipped);
  - obs/eef_pose = the TCP (1e-6 m / 1e-6 rad); obs/object_link_pose = the grasp link;
  - joint limits (URDF, and the robot YAML's virtual base) and velocity limits
    (URDF / robot YAML) by finite differences at the timestamps;
  - the task: first / last object joint values = env_args start / goal (1e-3), pose
    tasks' first / last obs/object_pose = start_object_pose / goal_object_pose, planar
    tasks keep their height and tilt;
  - manifest: every file's SHA-256 and size, num_demos = valid.
Prints one line per problem and a summary; exits 0 when none, 1 otherwise.
"""
import argparse
import hashlib
import json
import math
import os
import sys
import xml.etree.ElementTree as ET

import h5py
import numpy as np
import PyKDL as kdl
import yaml


# ----------------------------------------------------------------------------- URDF

def _floats(text, n, default):
    if text is None:
        return list(default)
    v = [float(x) for x in text.split()]
    if len(v) != n:
        raise ValueError(f"expected {n} numbers, got '{text}'")
    return v


def rpy_frame(xyz, rpy):
    return kdl.Frame(kdl.Rotation.RPY(*rpy), kdl.Vector(*xyz))


class Urdf:
    """The joints of a URDF: parent/child links, origin, axis, type, limits, mimic."""

    def __init__(self, path=None, joints=None, root=None):
        self.joints = {} if joints is None else dict(joints)  # child link -> joint dict
        self.root = root
        if path is None:
            return
        tree = ET.parse(path).getroot()
        links = {l.get("name") for l in tree.findall("link")}
        children = set()
        for j in tree.findall("joint"):
            o = j.find("origin")
            a = j.find("axis")
            lim = j.find("limit")
            m = j.find("mimic")
            joint = {
                "name": j.get("name"), "type": j.get("type"),
                "parent": j.find("parent").get("link"), "child": j.find("child").get("link"),
                "origin": rpy_frame(_floats(o.get("xyz") if o is not None else None, 3, [0, 0, 0]),
                                    _floats(o.get("rpy") if o is not None else None, 3, [0, 0, 0])),
                "axis": _floats(a.get("xyz") if a is not None else None, 3, [1, 0, 0]),
                "lower": float(lim.get("lower", "-inf")) if lim is not None else -math.inf,
                "upper": float(lim.get("upper", "inf")) if lim is not None else math.inf,
                "velocity": float(lim.get("velocity", "inf")) if lim is not None else math.inf,
                "mimic": None if m is None else (m.get("joint"), float(m.get("multiplier", "1")),
                                                 float(m.get("offset", "0"))),
            }
            if joint["type"] == "continuous":
                joint["lower"], joint["upper"] = -math.inf, math.inf
            self.joints[joint["child"]] = joint
            children.add(joint["child"])
        roots = sorted(links - children)
        if len(roots) != 1:
            raise ValueError(f"{path}: {len(roots)} root links")
        self.root = roots[0]

    def by_name(self):
        return {j["name"]: j for j in self.joints.values()}

    def path(self, link):
        """Joints from the root to `link`, in order."""
        out = []
        while link != self.root:
            if link not in self.joints:
                raise KeyError(f"link '{link}' is not in the tree")
            j = self.joints[link]
            out.append(j)
            link = j["parent"]
        return out[::-1]

    def fk(self, link, values):
        """X_root_link (PyKDL) with joint values by name (mimic joints follow their source)."""
        chain = kdl.Chain()
        q = []
        for j in self.path(link):
            if j["type"] in ("revolute", "continuous", "prismatic"):
                axis = j["origin"].M * kdl.Vector(*j["axis"])
                jt = kdl.Joint.RotAxis if j["type"] != "prismatic" else kdl.Joint.TransAxis
                chain.addSegment(kdl.Segment(j["child"], kdl.Joint(j["name"], j["origin"].p, axis, jt), j["origin"]))
                if j["mimic"] is not None:
                    src, mult, off = j["mimic"]
                    q.append(mult * values.get(src, 0.0) + off)
                else:
                    q.append(values.get(j["name"], 0.0))
            else:
                chain.addSegment(kdl.Segment(j["child"], kdl.Joint(j["name"], kdl.Joint.Fixed), j["origin"]))
        arr = kdl.JntArray(len(q))
        for i, v in enumerate(q):
            arr[i] = v
        out = kdl.Frame()
        if kdl.ChainFkSolverPos_recursive(chain).JntToCart(arr, out) < 0:
            raise RuntimeError("KDL FK failed")
        return out


def frame_from_pose7(p):
    x, y, z, qw, qx, qy, qz = [float(v) for v in p]
    return kdl.Frame(kdl.Rotation.Quaternion(qx, qy, qz, qw), kdl.Vector(x, y, z))


def frame_error(a, b):
    """(position distance m, rotation angle rad) between two frames."""
    d = (a.p - b.p).Norm()
    r = a.M.Inverse() * b.M
    angle, _ = r.GetRotAngle()
    return d, abs(angle)


def planar_base(x, y, yaw):
    return kdl.Frame(kdl.Rotation.RotZ(yaw), kdl.Vector(x, y, 0.0))


# ----------------------------------------------------------------------------- assets

def load_yaml(path):
    with open(path) as f:
        return yaml.safe_load(f)


def rel(base_file, path):
    return path if os.path.isabs(path) else os.path.normpath(os.path.join(os.path.dirname(base_file), path))


class Robot:
    def __init__(self, yaml_path):
        cfg = load_yaml(yaml_path)
        if "urdf" in cfg:
            self.urdf = Urdf(rel(yaml_path, cfg["urdf"]))
        else:  # base_urdf + arm_urdf joined by a fixed mount joint
            base, arm = Urdf(rel(yaml_path, cfg["base_urdf"])), Urdf(rel(yaml_path, cfg["arm_urdf"]))
            m = cfg["mount"]
            joints = dict(base.joints)
            joints.update(arm.joints)
            joints[arm.root] = {"name": m.get("joint", "arm_mount_joint"), "type": "fixed",
                                "parent": m["parent_link"], "child": arm.root,
                                "origin": rpy_frame(m.get("xyz", [0, 0, 0]), m.get("rpy", [0, 0, 0])),
                                "axis": [1, 0, 0], "lower": -math.inf, "upper": math.inf,
                                "velocity": math.inf, "mimic": None}
            self.urdf = Urdf(joints=joints, root=base.root)
        self.tcp = cfg["end_effector_link"]
        # tcp_axes: the TCP's approach / closing axes; grasps are written for z / y.
        axes = cfg.get("tcp_axes") or {}
        unit = {"x": kdl.Vector(1, 0, 0), "y": kdl.Vector(0, 1, 0), "z": kdl.Vector(0, 0, 1)}
        def axis(name, default):
            v = str(axes.get(name, default))
            return -unit[v[1:]] if v.startswith("-") else unit[v]
        a, c = axis("approach", "z"), axis("closing", "y")
        b = c * a  # cross product
        # Rows of R_GT are T's (closing x approach, closing, approach).
        self.X_GT = kdl.Frame(kdl.Rotation(b.x(), b.y(), b.z(), c.x(), c.y(), c.z(), a.x(), a.y(), a.z()))
        self.locked = {k: float(v) for k, v in (cfg.get("locked_joints") or {}).items()}
        self.velocity = {j["name"]: j["velocity"] for j in self.urdf.joints.values()}
        self.limits = {j["name"]: (j["lower"], j["upper"]) for j in self.urdf.joints.values()}
        vb = cfg.get("virtual_base")
        self.has_base = vb is not None
        if vb is not None:
            def rng(key):
                v = vb.get(key)
                return (-math.inf, math.inf) if v is None or v == "continuous" else (float(v[0]), float(v[1]))
            self.limits.update({"base_x": rng("x"), "base_y": rng("y"), "base_yaw": rng("yaw")})
            for name, v in zip(("base_x", "base_y", "base_yaw"), vb.get("velocity") or []):
                self.velocity[name] = float(v)
        self.velocity.update({k: float(v) for k, v in (cfg.get("velocity_limits") or {}).items()})

    def tcp_pose(self, names, q):
        values = dict(self.locked)
        values.update(dict(zip(names, q)))
        X = kdl.Frame()
        if self.has_base:
            X = planar_base(values["base_x"], values["base_y"], values["base_yaw"])
        return X * self.urdf.fk(self.tcp, values)


class Object:
    def __init__(self, yaml_path):
        if yaml_path.endswith(".urdf"):
            self.urdf = Urdf(yaml_path)
            self.cfg = {"fixed_link": self.urdf.root, "handle_link": self.urdf.root, "grasps": []}
        else:
            self.cfg = load_yaml(yaml_path)
            self.urdf = Urdf(rel(yaml_path, self.cfg["urdf"]))
        self.defaults = {k: float(v) for k, v in (self.cfg.get("default_joint_values") or {}).items()}
        self.grasps = {g["name"]: rpy_frame(g.get("xyz", [0, 0, 0]), g.get("rpy", [0, 0, 0]))
                       for g in self.cfg.get("grasps", [])}
        self.grasp_links = {g["name"]: g.get("link", self.cfg.get("handle_link")) for g in self.cfg.get("grasps", [])}
        fixed = self.cfg.get("fixed_link", "")
        self.constraint = self.cfg.get("constraint", "fixed" if fixed else "free")
        self.fixed_link = fixed or self.urdf.root

    def link_pose(self, X_W_root, link, values):
        return X_W_root * self.urdf.fk(link, values)


# ----------------------------------------------------------------------------- checks

class Checker:
    def __init__(self, job_path, out_dir, ptol, rtol):
        self.job_path, self.out_dir, self.ptol, self.rtol = job_path, out_dir, ptol, rtol
        self.job = load_yaml(job_path)
        self.robot = Robot(rel(job_path, self.job["robot"]))
        self.scenes = {}
        for s in self.job["scenes"]:
            path = rel(job_path, s if isinstance(s, str) else s["file"])
            sc = load_yaml(path)
            self.scenes[sc["name"]] = (path, sc)
        self.objects = {}
        self.errors = []
        self.samples = 0
        self.worst = (0.0, 0.0)

    def error(self, msg):
        self.errors.append(msg)

    def element(self, scene_name, element_name):
        path, sc = self.scenes[scene_name]
        for e in sc["elements"]:
            if e["name"] == element_name:
                key = (scene_name, element_name)
                if key not in self.objects:
                    self.objects[key] = Object(rel(path, e["config"]))
                return e, self.objects[key]
        raise KeyError(f"scene {scene_name} has no element {element_name}")

    def check_manifest(self):
        manifest = json.load(open(os.path.join(self.out_dir, "manifest.json")))
        for entry in manifest["files"]:
            path = os.path.join(self.out_dir, entry["file"])
            data = open(path, "rb").read()
            if hashlib.sha256(data).hexdigest() != entry["sha256"]:
                self.error(f"{entry['file']}: SHA-256 differs from the manifest")
            if len(data) != entry["bytes"]:
                self.error(f"{entry['file']}: {len(data)} bytes, the manifest says {entry['bytes']}")
        return manifest

    def check_file(self, entry):
        path = os.path.join(self.out_dir, entry["file"])
        with h5py.File(path, "r") as f:
            data = f["data"]
            env = json.loads(data.attrs["env_args"])
            n = int(data.attrs["num_demos"])
            if n != entry["valid"]:
                self.error(f"{entry['file']}: num_demos {n} != manifest valid {entry['valid']}")
            elem, obj = self.element(env["scene"], env["element"])
            for i in range(n):
                self.check_demo(f"{entry['file']} demo_{i}", data[f"demo_{i}"], env, elem, obj)

    def check_demo(self, where, d, env, elem, obj):
        s = lambda v: v.decode() if isinstance(v, bytes) else str(v)
        names = [s(v) for v in d.attrs["joint_names"]]
        onames = [s(v) for v in d.attrs["object_joint_names"]]
        gnames = [s(v) for v in d.attrs["grasp_names"]]
        jp = d["obs/joint_pos"][:]
        ojp = d["obs/object_joint_pos"][:]
        eef = d["obs/eef_pose"][:]
        olp = d["obs/object_link_pose"][:]
        ts = d["timestamps"][:]
        T = jp.shape[0]
        pose_task = "object_pose" in d["obs"]
        opose = d["obs/object_pose"][:] if pose_task else None
        begin, switch = int(d.attrs["transition_begin_index"]), int(d.attrs["grasp_switch_index"])
        if not gnames:
            self.error(f"{where}: no grasp_names")
            return
        X_WO = rpy_frame(elem.get("xyz", [0, 0, 0]), elem.get("rpy", [0, 0, 0]))
        fixed_values = dict(obj.defaults)
        fixed_values.update({k: float(v) for k, v in (elem.get("joints") or {}).items()})
        # The placement is the root's; a pose task's obs/object_pose is the world-fixed link F.
        X_root_F = obj.urdf.fk(obj.fixed_link, fixed_values)
        for t in range(T):
            self.samples += 1
            X_tcp = self.robot.tcp_pose(names, jp[t])
            de, re = frame_error(X_tcp, frame_from_pose7(eef[t]))
            if de > 1e-6 or re > 1e-6:
                self.error(f"{where} t={t}: obs/eef_pose is {de:.3g} m / {re:.3g} rad from the TCP by FK")
            if switch >= 0 and begin < t < switch:
                continue  # released: the hand moves alone
            g = gnames[1] if switch >= 0 and t >= switch and len(gnames) > 1 else gnames[0]
            values = dict(fixed_values)
            values.update(dict(zip(onames, ojp[t])))
            X_W_root = X_WO
            if pose_task:
                X_W_root = frame_from_pose7(opose[t]) * X_root_F.Inverse()
            link = obj.grasp_links[g]
            X_W_handle = obj.link_pose(X_W_root, link, values)
            dp, dr = frame_error(X_tcp, X_W_handle * obj.grasps[g] * self.robot.X_GT)
            self.worst = (max(self.worst[0], dp), max(self.worst[1], dr))
            if dp > self.ptol or dr > self.rtol:
                self.error(f"{where} t={t}: TCP is {dp * 1e3:.3f} mm / {dr:.4f} rad from grasp '{g}' "
                           f"(limits {self.ptol * 1e3:g} mm / {self.rtol:g} rad)")
            dl, rl = frame_error(X_W_handle, frame_from_pose7(olp[t]))
            if dl > self.ptol or rl > self.rtol:
                self.error(f"{where} t={t}: obs/object_link_pose is {dl * 1e3:.3f} mm / {rl:.4f} rad from {link} by FK")
        # Limits and velocities.
        for c, name in enumerate(names):
            lo, hi = self.robot.limits.get(name, (-math.inf, math.inf))
            if jp[:, c].min() < lo - 1e-6 or jp[:, c].max() > hi + 1e-6:
                self.error(f"{where}: {name} leaves [{lo}, {hi}] ({jp[:, c].min():.6g} .. {jp[:, c].max():.6g})")
            vmax = self.robot.velocity.get(name, math.inf)
            if T > 1 and math.isfinite(vmax):
                dq = np.diff(jp[:, c])
                if name == "base_yaw" or self.robot.limits.get(name, (0, 0))[0] == -math.inf:
                    dq = np.remainder(dq + math.pi, 2 * math.pi) - math.pi
                v = np.abs(dq) / np.diff(ts)
                if v.max() > vmax * (1 + 1e-6):
                    self.error(f"{where}: {name} velocity {v.max():.4g} > {vmax:.4g} at t={int(v.argmax())}")
        # Task start and goal.
        start, goal = env.get("start", {}), env.get("goal", {})
        for c, name in enumerate(onames):
            if name in start and abs(ojp[0, c] - start[name]) > 1e-3:
                self.error(f"{where}: {name} starts at {ojp[0, c]:.6g}, the task says {start[name]}")
            if name in goal and abs(ojp[-1, c] - goal[name]) > 1e-3:
                self.error(f"{where}: {name} ends at {ojp[-1, c]:.6g}, the task says {goal[name]}")
        if pose_task:
            for key, t in (("start_object_pose", 0), ("goal_object_pose", T - 1)):
                dp, dr = frame_error(frame_from_pose7(d.attrs[key]), frame_from_pose7(opose[t]))
                if dp > self.ptol or dr > self.rtol:
                    self.error(f"{where}: obs/object_pose[{t}] is {dp * 1e3:.3f} mm / {dr:.4f} rad from {key}")
            if obj.constraint == "planar":
                z0 = frame_from_pose7(opose[0])
                for t in range(T):
                    X = frame_from_pose7(opose[t])
                    tilt = math.acos(max(-1.0, min(1.0, kdl.dot(X.M.UnitZ(), z0.M.UnitZ()))))
                    if abs(X.p.z() - z0.p.z()) > self.ptol or tilt > self.rtol:
                        self.error(f"{where} t={t}: the pushed object left its plane "
                                   f"(dz {abs(X.p.z() - z0.p.z()) * 1e3:.3f} mm, tilt {tilt:.4f} rad)")

    def run(self):
        manifest = self.check_manifest()
        for entry in manifest["files"]:
            if entry.get("complete", False):
                self.check_file(entry)
        return manifest


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("job")
    ap.add_argument("dataset")
    ap.add_argument("--position-tol", type=float, default=1e-3)
    ap.add_argument("--rotation-tol", type=float, default=0.01)
    ap.add_argument("--quiet", action="store_true")
    args = ap.parse_args()
    c = Checker(args.job, args.dataset, args.position_tol, args.rotation_tol)
    manifest = c.run()
    valid = sum(e["valid"] for e in manifest["files"])
    attempted = sum(e["attempted"] for e in manifest["files"])
    shown = c.errors if not args.quiet else c.errors[:20]
    for e in shown:
        print("FAIL", e)
    print(f"checked {len(manifest['files'])} files, {valid}/{attempted} episodes, {c.samples} samples; "
          f"worst grasp drift {c.worst[0] * 1e3:.4f} mm / {c.worst[1]:.5f} rad; {len(c.errors)} problems")
    return 0 if not c.errors else 1


if __name__ == "__main__":
    sys.exit(main())
