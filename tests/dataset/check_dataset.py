#!/usr/bin/python3
"""Independent check of two AutoMoMa dataset directories (h5py + hashlib), for the tests.

usage: check_dataset.py REFERENCE_DIR CANDIDATE_DIR
Both must hold a manifest.json whose every file exists, has the listed SHA-256 and
size, opens with h5py, and has num_demos == the manifest's valid count. The two
datasets must list the same units and hold the same trajectories (seeds, joint_pos,
object_joint_pos, actions, grasp ids/names and switch indices, task kind, goal object pose); no seed may
appear twice. obs/object_joint_pos may have zero columns (object-pose tasks on objects without joints). No temporary files may remain.
Exits 0 when all holds, else prints what differs and exits 1.
"""
import hashlib
import json
import os
import sys

import h5py
import numpy as np


def attr_str(group, key, default):
    if key not in group.attrs:
        return default
    v = group.attrs[key]
    return v.decode() if isinstance(v, bytes) else str(v)


def load(directory, errors):
    manifest = json.load(open(os.path.join(directory, "manifest.json")))
    units = {}
    for entry in manifest["files"]:
        path = os.path.join(directory, entry["file"])
        data = open(path, "rb").read()
        if hashlib.sha256(data).hexdigest() != entry["sha256"]:
            errors.append(f"{path}: sha256 differs from the manifest")
        if len(data) != entry["bytes"]:
            errors.append(f"{path}: size differs from the manifest")
        demos = []
        with h5py.File(path, "r") as f:
            n = int(f["data"].attrs["num_demos"])
            if n != entry["valid"]:
                errors.append(f"{path}: num_demos {n} != manifest valid {entry['valid']}")
            for i in range(n):
                d = f[f"data/demo_{i}"]
                demos.append({
                    "seed": int(d.attrs["seed"]),
                    "joint_pos": d["obs/joint_pos"][:],
                    "object_joint_pos": d["obs/object_joint_pos"][:],
                    "actions": d["actions"][:],
                    "grasps": ([int(g) for g in d.attrs["grasp_ids"]],
                               [g.decode() if isinstance(g, bytes) else g for g in d.attrs["grasp_names"]],
                               int(d.attrs["transition_begin_index"]), int(d.attrs["grasp_switch_index"])),
                    "task": (attr_str(d, "task_kind", "joints"),
                             [float(v) for v in d.attrs["goal_object_pose"]] if "goal_object_pose" in d.attrs
                             else None),
                })
                names = d.attrs["object_joint_names"]
                if demos[-1]["object_joint_pos"].shape != (demos[-1]["joint_pos"].shape[0], len(names)):
                    errors.append(f"{path} demo {i}: object_joint_pos shape {demos[-1]['object_joint_pos'].shape}"
                                  f" for {len(names)} object joints")
        if entry["unit"] in units:
            errors.append(f"{directory}: unit {entry['unit']} listed twice")
        units[entry["unit"]] = demos
    for name in os.listdir(directory):
        if ".tmp-" in name:
            errors.append(f"{directory}: temporary file {name} left behind")
    seeds = [d["seed"] for demos in units.values() for d in demos]
    if len(seeds) != len(set(seeds)):
        errors.append(f"{directory}: duplicate trajectory seeds")
    return manifest, units


def main():
    errors = []
    ref_manifest, ref = load(sys.argv[1], errors)
    cand_manifest, cand = load(sys.argv[2], errors)
    if ref_manifest["job_hash"] != cand_manifest["job_hash"]:
        errors.append("job_hash differs")
    if sorted(ref) != sorted(cand):
        errors.append(f"units differ: {sorted(set(ref) ^ set(cand))}")
    for unit in sorted(set(ref) & set(cand)):
        a, b = ref[unit], cand[unit]
        if len(a) != len(b):
            errors.append(f"{unit}: {len(a)} vs {len(b)} demos")
            continue
        for i, (x, y) in enumerate(zip(a, b)):
            if x["seed"] != y["seed"]:
                errors.append(f"{unit} demo {i}: seed {x['seed']} vs {y['seed']}")
            if x["task"] != y["task"]:
                errors.append(f"{unit} demo {i}: task kind / goal {x['task']} vs {y['task']}")
            if x["grasps"] != y["grasps"]:
                errors.append(f"{unit} demo {i}: grasps {x['grasps']} vs {y['grasps']}")
            for key in ("joint_pos", "object_joint_pos", "actions"):
                if x[key].shape != y[key].shape or not np.array_equal(x[key], y[key]):
                    errors.append(f"{unit} demo {i}: {key} differs")
    total = sum(len(d) for d in cand.values())
    if errors:
        print("\n".join(errors))
        return 1
    print(f"ok: {len(cand)} units, {total} trajectories identical")
    return 0


if __name__ == "__main__":
    sys.exit(main())
