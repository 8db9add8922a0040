#!/usr/bin/python3
"""Tampers with one episode of a dataset copy, for the checker's negative test.

usage: tamper_episode.py DATASET_DIR MODE
  MODE grasp:  moves obs/joint_pos[5, base_x] (and obs/eef_pose[5] with it, so only the
               grasp closure is wrong) by 3 mm in the first episode, then rewrites the
               manifest's SHA-256 and size so that the hashes still match.
  MODE bytes:  flips the same value without touching the manifest (the hash must catch it).
"""
import hashlib
import json
import os
import sys

import h5py

directory, mode = sys.argv[1], sys.argv[2]
manifest_path = os.path.join(directory, "manifest.json")
manifest = json.load(open(manifest_path))
entry = next(e for e in manifest["files"] if e["valid"] > 0)
path = os.path.join(directory, entry["file"])
with h5py.File(path, "r+") as f:
    d = f["data/demo_0"]
    names = [n.decode() if isinstance(n, bytes) else n for n in d.attrs["joint_names"]]
    c = names.index("base_x")
    jp = d["obs/joint_pos"]
    row = jp[5, :]
    row[c] += 0.003
    jp[5, :] = row
    eef = d["obs/eef_pose"]
    e = eef[5, :]
    e[0] += 0.003  # base_x moves the TCP along world x by the same amount
    eef[5, :] = e
if mode == "grasp":
    data = open(path, "rb").read()
    entry["sha256"] = hashlib.sha256(data).hexdigest()
    entry["bytes"] = len(data)
    json.dump(manifest, open(manifest_path, "w"), indent=1)
print(f"tampered {entry['file']} demo_0 sample 5 ({mode})")
