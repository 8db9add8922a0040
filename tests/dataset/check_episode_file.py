#!/usr/bin/python3
"""Independent reader of an AutoMoMa episode file (h5py), for the tests.

usage: check_episode_file.py FILE EXPECTED.json
EXPECTED.json: {"num_demos": N, "robot": str, "demos": [{"joint_names": [...], "T": int,
                "joint_pos_00": float, "eef_pose_last": [7 floats], "scene": str, "grasp_ids": [...],
                optional: "grasp_names": [...], "grasp_switch_index": int, "transition_begin_index": int,
                "task_kind": str, "goal_object_pose": [7 floats], "goal_tolerance": [m, rad]}]}
Object joints: obs/object_joint_pos is T x len(object_joint_names) (T x 0 for an object-pose task on an
object without joints). Pose tasks (task_kind "pose" / "pose_offset"): obs/object_pose (T x 7), the
attributes goal_object_pose / start_object_pose (7 values each), goal_position_error and
goal_rotation_error recomputed here from object_pose[-1] (and within goal_tolerance when given);
object_pose[0] at start_object_pose within the same tolerance.
Grasp attributes are always checked for consistency: names as many as ids; a switch
(grasp_switch_index >= 0) has two different grasps and 0 <= transition_begin_index <
grasp_switch_index < T; no switch has one grasp and both indices -1.
Exits 0 when the layout and the values match, else prints what differs and exits 1.
"""
import json
import sys

import h5py
import numpy as np


def rotation_angle(qa, qb):
    """Angle (rad) between two unit quaternions (w, x, y, z)."""
    d = abs(float(np.dot(qa / np.linalg.norm(qa), qb / np.linalg.norm(qb))))
    return 2.0 * np.arccos(min(1.0, d))


def check_pose_demo(demo, i, T, exp, check):
    check("obs/object_pose" in demo and demo["obs/object_pose"].shape == (T, 7), f"demo_{i} obs/object_pose")
    if "obs/object_pose" not in demo:
        return
    pose = demo["obs/object_pose"][:]
    goal = np.array(demo.attrs["goal_object_pose"], dtype=float)
    start = np.array(demo.attrs["start_object_pose"], dtype=float)
    check(goal.shape == (7,) and start.shape == (7,), f"demo_{i} goal/start_object_pose shape")
    if "goal_object_pose" in exp:
        check(np.allclose(goal, exp["goal_object_pose"], atol=1e-12, rtol=0), f"demo_{i} goal_object_pose {goal}")
    ep = float(np.linalg.norm(pose[-1, :3] - goal[:3]))
    er = rotation_angle(pose[-1, 3:], goal[3:])
    check(abs(ep - float(demo.attrs["goal_position_error"])) < 1e-9, f"demo_{i} goal_position_error")
    check(abs(er - float(demo.attrs["goal_rotation_error"])) < 1e-6, f"demo_{i} goal_rotation_error")
    if "goal_tolerance" in exp:
        tp, tr = exp["goal_tolerance"]
        check(ep <= tp and er <= tr, f"demo_{i} final object pose off the goal by {ep} m, {er} rad")
        check(float(np.linalg.norm(pose[0, :3] - start[:3])) <= tp and rotation_angle(pose[0, 3:], start[3:]) <= tr,
              f"demo_{i} first object pose off the start")


def main():
    path, expected_path = sys.argv[1], sys.argv[2]
    expected = json.load(open(expected_path))
    errors = []

    def check(cond, what):
        if not cond:
            errors.append(what)

    with h5py.File(path, "r") as f:
        data = f["data"]
        check(int(data.attrs["num_demos"]) == expected["num_demos"], "num_demos")
        check(data.attrs["robot"] == expected["robot"], "robot attr")
        check(len(data.attrs["software_version"]) > 0, "software_version")
        json.loads(data.attrs["env_args"])
        for i, exp in enumerate(expected["demos"]):
            demo = data[f"demo_{i}"]
            T = exp["T"]
            names = [n.decode() if isinstance(n, bytes) else n for n in demo.attrs["joint_names"]]
            check(names == exp["joint_names"], f"demo_{i} joint_names {names}")
            n = len(names)
            for key, shape in [("obs/joint_pos", (T, n)), ("obs/base_pose", (T, 3)), ("obs/eef_pose", (T, 7)),
                               ("obs/object_link_pose", (T, 7)), ("actions", (T, n)), ("timestamps", (T,))]:
                check(demo[key].shape == shape, f"demo_{i}/{key} shape {demo[key].shape} != {shape}")
                check(demo[key].dtype == np.float64, f"demo_{i}/{key} dtype {demo[key].dtype}")
            check(abs(demo["obs/joint_pos"][0, 0] - exp["joint_pos_00"]) < 1e-15, f"demo_{i} joint_pos[0,0]")
            check(np.allclose(demo["obs/eef_pose"][-1], exp["eef_pose_last"], atol=1e-15, rtol=0), f"demo_{i} eef_pose[-1]")
            check(demo.attrs["scene"] == exp["scene"], f"demo_{i} scene")
            check(list(demo.attrs["grasp_ids"]) == exp["grasp_ids"], f"demo_{i} grasp_ids")
            check(int(demo.attrs["num_samples"]) == T, f"demo_{i} num_samples")
            ids = [int(g) for g in demo.attrs["grasp_ids"]]
            gnames = [n.decode() if isinstance(n, bytes) else n for n in demo.attrs["grasp_names"]]
            switch, begin = int(demo.attrs["grasp_switch_index"]), int(demo.attrs["transition_begin_index"])
            check(len(gnames) == len(ids), f"demo_{i} grasp_names {gnames} vs grasp_ids {ids}")
            if switch >= 0:
                check(len(ids) == 2 and ids[0] != ids[1], f"demo_{i} a switch needs two grasps, got {ids}")
                check(0 <= begin < switch < T, f"demo_{i} transition [{begin}, {switch}] outside {T} samples")
            else:
                check(len(ids) == 1 and begin == -1, f"demo_{i} no switch: grasps {ids}, transition begin {begin}")
            for key in ("grasp_names", "grasp_switch_index", "transition_begin_index"):
                if key in exp:
                    got = gnames if key == "grasp_names" else int(demo.attrs[key])
                    check(got == exp[key], f"demo_{i} {key} {got} != {exp[key]}")
            onames = [n.decode() if isinstance(n, bytes) else n for n in demo.attrs["object_joint_names"]]
            check(demo["obs/object_joint_pos"].shape == (T, len(onames)),
                  f"demo_{i}/obs/object_joint_pos shape {demo['obs/object_joint_pos'].shape} != {(T, len(onames))}")
            kind = demo.attrs["task_kind"] if "task_kind" in demo.attrs else "joints"
            kind = kind.decode() if isinstance(kind, bytes) else kind
            if "task_kind" in exp:
                check(kind == exp["task_kind"], f"demo_{i} task_kind {kind} != {exp['task_kind']}")
            if kind in ("pose", "pose_offset"):
                check_pose_demo(demo, i, T, exp, check)
            ts = demo["timestamps"][:]
            check(ts[0] == 0.0 and np.all(np.diff(ts) > 0), f"demo_{i} timestamps not increasing from 0")
            # actions are next joint targets: actions[t] == joint_pos[t+1]
            check(np.array_equal(demo["actions"][:-1], demo["obs/joint_pos"][1:]), f"demo_{i} actions != next joint_pos")
    if errors:
        print("\n".join(errors))
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
