#!/usr/bin/env python3
"""Regenerates the seed corpus of the fuzz harnesses: tests/fuzz/corpus/<dir>/.

   fuzz/make_corpus.py            (from anywhere; needs protoc for wire/)

Seeds are small valid inputs copied from configs/ plus the adversarial
inputs of issue 14: a deeply nested URDF, a YAML alias bomb, deep YAML
nesting, NaN / inf / huge numbers, and plan requests with a tiny
interpolation_dt. Generated files start with "fuzz_" so that seeds other
people add by hand (tests/fuzz/corpus/urdf/, yaml/) are never overwritten.
Every file stays under 200 KB. Deterministic: re-running changes nothing.
"""
import pathlib
import shutil
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
CORPUS = ROOT / "tests/fuzz/corpus"
PROTO_DIR = ROOT / "proto"
PROTO = "automoma/v1/planner.proto"

MESH_EXT = ["obj", "stl", "ply", "off", "dae", "gltf", "glb"]  # fuzz_mesh.cc kExtensions
WIRE_TYPES = {  # fuzz_wire.cc: byte 0 → request
    "LoadRobotRequest": 0, "LoadObjectRequest": 1, "LoadSceneRequest": 2,
    "BuildVkcRequest": 3, "ForwardKinematicsRequest": 4, "SolveIkRequest": 5,
    "PlanRequest": 6, "ValidateRequest": 7, "GenerateDatasetRequest": 8,
}
VKC_DOFS = ["base_x", "base_y", "base_yaw"] + [f"panda_joint{i}" for i in range(1, 8)] + [
    "drawer_joint"]


def write(sub, name, data):
    d = CORPUS / sub
    d.mkdir(parents=True, exist_ok=True)
    if isinstance(data, str):
        data = data.encode()
    assert len(data) < 200_000, (sub, name, len(data))
    (d / name).write_bytes(data)


def copy_configs(sub, pattern):
    for p in sorted((ROOT / "configs").glob(pattern)):
        write(sub, "fuzz_cfg_" + p.name, p.read_bytes())


def urdf():
    copy_configs("urdf", "objects/*.urdf")
    copy_configs("urdf", "robots/summit_franka.urdf")
    # 100 000 levels: minutes in tinyxml (O(depth²)); 28 000 keep the file < 200 KB and
    # still take well over the 10 s per-input timeout of run_fuzzers.sh.
    depth = 28_000
    write("urdf", "fuzz_nested_28000.urdf",
          '<robot name="deep"><link name="a"/>' + "<b>" * depth + "</b>" * depth + "</robot>\n")
    write("urdf", "fuzz_nan_huge.urdf", """<robot name="nan">
  <link name="base"><inertial><mass value="1e308"/><inertia ixx="nan" ixy="0" ixz="0" iyy="inf" iyz="0" izz="-1e308"/></inertial>
    <collision><origin xyz="1e308 -1e308 nan" rpy="inf 0 0"/><geometry><box size="1e308 1e-308 0"/></geometry></collision></link>
  <link name="tip"><visual><geometry><mesh filename="package://ghost/m.stl" scale="nan, 1, 1"/></geometry></visual></link>
  <joint name="j" type="revolute"><parent link="base"/><child link="tip"/><origin xyz="0 0 1e309"/>
    <axis xyz="1e-320 0 0"/><limit lower="-inf" upper="nan" velocity="1e308" effort="1"/>
    <mimic joint="j" multiplier="nan" offset="inf"/></joint>
</robot>
""")
    write("urdf", "fuzz_mimic_cycle.urdf", """<robot name="m">
  <link name="a"/><link name="b"/><link name="c"/>
  <joint name="j1" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" velocity="1" effort="1"/><mimic joint="j2"/></joint>
  <joint name="j2" type="revolute"><parent link="b"/><child link="c"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" velocity="1" effort="1"/><mimic joint="j1"/></joint>
</robot>
""")


def alias_bomb(levels=9, fanout=9):
    # a: &a ["x","x",...]; b: &b [*a,*a,...]; ...: 9^9 nodes when expanded.
    lines = ['a0: &a0 ["lol"' + ',"lol"' * (fanout - 1) + "]"]
    for i in range(1, levels):
        lines.append(f"a{i}: &a{i} [" + ",".join([f"*a{i - 1}"] * fanout) + "]")
    return "\n".join(lines) + "\n"


def alias_bomb_inline(levels=9, fanout=9):
    """The bomb as one flow sequence (anchors defined inside it), for a value."""
    items = ['&a0 ["lol"' + ',"lol"' * (fanout - 1) + "]"]
    for i in range(1, levels):
        items.append(f"&a{i} [" + ",".join([f"*a{i - 1}"] * fanout) + "]")
    return "[" + ", ".join(items) + "]"


def yaml_adversarial(key):
    """Adversarial YAML seeds, `key` the first key the reader sees (name/urdf...)."""
    bomb = alias_bomb()
    return {
        "fuzz_alias_bomb.yaml": bomb,
        f"fuzz_alias_bomb_in_{key}.yaml": bomb + f"{key}: *a8\n",
        f"fuzz_alias_bomb_value_{key}.yaml": f"{key}: {alias_bomb_inline()}\n",
        "fuzz_nested_seq_20000.yaml": "[" * 20_000 + "]" * 20_000 + "\n",
        "fuzz_nested_map_10000.yaml": "{a: " * 10_000 + "b" + "}" * 10_000 + "\n",
        "fuzz_nan_huge.yaml": f"{key}: .nan\nx: [1e308, -1e309, .inf, -.inf, 0x7fffffffffffffffff]\n",
        "fuzz_merge_keys.yaml": "base: &b {x: 1}\n" + f"{key}: {{<<: *b, <<: *b}}\n",
    }


def yaml():
    for name, text in yaml_adversarial("name").items():
        write("yaml", name, text)
    # The bomb as the value of a list key each reader walks.
    bomb = alias_bomb_inline()
    write("robot_yaml", "fuzz_alias_bomb_self_collision_ignore.yaml",
          f"urdf: summit_franka.urdf\nend_effector_link: panda_tcp\nself_collision_ignore: {bomb}\n")
    write("object_yaml", "fuzz_alias_bomb_grasps.yaml", f"urdf: box.urdf\ngrasps: {bomb}\n")
    write("scene_yaml", "fuzz_alias_bomb_elements.yaml", f"name: s\nelements: {bomb}\n")
    write("job_yaml", "fuzz_alias_bomb_scenes.yaml", f"robot: r.yaml\nscenes: {bomb}\nobjects: {bomb}\n")


def robot_yaml():
    copy_configs("robot_yaml", "robots/*.yaml")
    write("robot_yaml", "fuzz_nan_limits.yaml", """name: r
urdf: summit_franka.urdf
end_effector_link: panda_tcp
virtual_base: {x: [.nan, 1e308], y: [-.inf, .inf], yaw: continuous, velocity: [0, -1, .nan]}
locked_joints: {panda_finger_joint1: .nan}
joint_weights: {base_x: 1e-320, panda_joint1: -.inf}
default_acceleration_limit: 1e308
retract_config: {panda_joint1: 1e308}
""")


def object_yaml():
    copy_configs("object_yaml", "objects/*.yaml")
    write("object_yaml", "fuzz_nan_grasp.yaml", """name: o
urdf: base_cabinet_drawer.urdf
fixed_link: cabinet_body
handle_link: drawer_handle
task_joints: [drawer_joint, drawer_joint]
default_joint_values: {drawer_joint: .nan}
grasps:
  - {name: g, xyz: [1e308, .inf, 0], rpy: [.nan, 0, 0]}
  - {name: g, link: ghost, xyz: [0, 0], rpy: []}
""")


def scene_yaml():
    copy_configs("scene_yaml", "scenes/*.yaml")
    write("scene_yaml", "fuzz_nan_elements.yaml", """name: s
bounds: {min: [.nan, 0, 0], max: [1e308, .inf, -1e308]}
elements:
  - {name: a, type: box, size: [1e308, 1e-320, .nan], xyz: [0, 0, 0]}
  - {name: b, type: sphere, radius: -.inf}
  - {name: c, type: mesh, file: ../../fuzz/fixtures/cube.obj, scale: [1e308, 1, 1]}
  - {name: d, type: object, config: ../objects/box.yaml, xyz: [.nan, 0, 0], joints: {ghost: 1}}
  - {name: a, type: octomap, file: /etc/passwd}
""")


def job_yaml():
    copy_configs("job_yaml", "jobs/*.yaml")
    write("job_yaml", "fuzz_nan_huge.yaml", """name: j
robot: ../robots/summit_franka.yaml
scenes: [../scenes/kitchen_basic.yaml]
objects:
  - element: e
    grasps: [-1, 99999999999999999999, front]
    tasks:
      - {name: t, start: {door_joint: .nan}, goal: {door_joint: 1e308}}
      - {name: t, goal_offset: {xyz: [.inf, 0, 0], yaw: .nan}}
trajectories_per_unit: 4294967297
ik: {seeds: -1, clusters: 1e308}
validation: {max_position_drift: .nan, max_rotation_drift: -.inf}
seed: 18446744073709551616
output: {dir: ../../out/x, format: hdf5}
""")


CUBE_OBJ = """v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
v 0 0 1
v 1 0 1
v 1 1 1
v 0 1 1
f 1 3 2
f 1 4 3
f 5 6 7
f 5 7 8
f 1 2 6
f 1 6 5
f 2 3 7
f 2 7 6
f 3 4 8
f 3 8 7
f 4 1 5
f 4 5 8
"""


def mesh():
    def put(name, ext, body):
        write("mesh", name, bytes([MESH_EXT.index(ext)]) + (body.encode() if isinstance(body, str) else body))
    put("fuzz_cube.obj", "obj", CUBE_OBJ)
    put("fuzz_nan.obj", "obj", "v nan 0 0\nv 1e308 0 0\nv 0 inf 0\nf 1 2 3\nf 1 2 99\nf -1 -2 -3\n")
    put("fuzz_tetra.stl", "stl", """solid t
facet normal 0 0 -1
 outer loop
  vertex 0 0 0
  vertex 0 1 0
  vertex 1 0 0
 endloop
endfacet
facet normal 0 -1 0
 outer loop
  vertex 0 0 0
  vertex 1 0 0
  vertex 0 0 1
 endloop
endfacet
endsolid t
""")
    import struct
    tri = struct.pack("<12fH", 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0)
    put("fuzz_binary.stl", "stl", b"\0" * 80 + struct.pack("<I", 1) + tri)
    put("fuzz_binary_count_lies.stl", "stl", b"\0" * 80 + struct.pack("<I", 0x7fffffff) + tri)
    put("fuzz_tri.ply", "ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
        "property float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\n"
        "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n")
    put("fuzz_tri.off", "off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n")
    put("fuzz_tri.dae", "dae", """<?xml version="1.0"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
<asset><unit meter="0.001"/><up_axis>Z_UP</up_axis></asset>
<library_geometries><geometry id="g"><mesh>
<source id="p"><float_array id="pa" count="9">0 0 0 1 0 0 0 1 0</float_array>
<technique_common><accessor source="#pa" count="3" stride="3"><param name="X" type="float"/>
<param name="Y" type="float"/><param name="Z" type="float"/></accessor></technique_common></source>
<vertices id="v"><input semantic="POSITION" source="#p"/></vertices>
<triangles count="1"><input semantic="VERTEX" source="#v" offset="0"/><p>0 1 2</p></triangles>
</mesh></geometry></library_geometries>
<library_visual_scenes><visual_scene id="s"><node><instance_geometry url="#g"/></node></visual_scene></library_visual_scenes>
<scene><instance_visual_scene url="#s"/></scene></COLLADA>
""")
    import base64
    buf = struct.pack("<9f", 0, 0, 0, 1, 0, 0, 0, 1, 0)
    put("fuzz_tri.gltf", "gltf", """{"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],
"nodes":[{"mesh":0}],"meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],
"buffers":[{"byteLength":36,"uri":"data:application/octet-stream;base64,%s"}],
"bufferViews":[{"buffer":0,"byteLength":36}],
"accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]}]}
""" % base64.b64encode(buf).decode())


def joints(names, values):
    return " ".join(f'names: "{n}"' for n in names) + " " + " ".join(f"values: {v}" for v in values)


def wire():
    protoc = shutil.which("protoc")
    if protoc is None:
        sys.exit("make_corpus.py: protoc is needed for the wire seeds")
    state = joints(VKC_DOFS, [0.1] * len(VKC_DOFS))
    nan_state = joints(VKC_DOFS, ["nan"] + ["1e308"] * (len(VKC_DOFS) - 1))
    robot_dofs = VKC_DOFS[:-1]
    traj = ("joint_names: " + " joint_names: ".join(f'"{n}"' for n in VKC_DOFS) + " "
            + " ".join(["positions: 0.1"] * (len(VKC_DOFS) * 2)) + " num_waypoints: 2 dt: 0.1")
    seeds = {
        "load_robot": ("LoadRobotRequest", 'config { path: "robots/summit_franka.yaml" package_roots { key: "p" value: "/x" } }'),
        "load_robot_inline": ("LoadRobotRequest", 'config { inline_text: "<robot name=\\"r\\"><link name=\\"a\\"/></robot>" }'),
        "load_object": ("LoadObjectRequest", 'config { path: "../../etc/passwd" }'),
        "load_scene": ("LoadSceneRequest", 'scene { path: "scenes/kitchen_basic.yaml" } esdf_resolution: 1e-300'),
        "build_vkc": ("BuildVkcRequest", 'robot_id: "r" object_id: "o" grasp_pose { name: "g" link: "drawer_handle" X_HG { position { x: 1 } orientation { w: 1 } } } X_WO { position { x: nan } orientation { w: 1e308 } } object_state { names: "drawer_joint" values: 0.1 }'),
        "build_vkc_bad_quat": ("BuildVkcRequest", 'grasp_index: 4294967295 X_WO { orientation { w: 0 } } object_state { names: "a" names: "a" values: inf }'),
        "fk": ("ForwardKinematicsRequest", f'model_id: "m" configurations {{ {state} }} configurations {{ {joints(robot_dofs, [0] * len(robot_dofs))} }}'),
        "fk_nan": ("ForwardKinematicsRequest", f"configurations {{ {nan_state} }}"),
        "ik_pose": ("SolveIkRequest", 'goals { link_pose { frame: "panda_tcp" parent_frame: "world" pose { position { x: 0.5 } orientation { w: 1 } } } axis_mask: 1 axis_mask: 1 axis_mask: 1 axis_mask: 1 axis_mask: 1 axis_mask: 0 } options { num_seeds: 8 position_tolerance: 1e-300 time_budget_s: 1e308 }'),
        "ik_object": ("SolveIkRequest", f'goals {{ object_state {{ names: "drawer_joint" values: 0.2 }} seeds {{ {state} }} }} options {{ num_seeds: 4294967295 max_clusters: 4294967295 rotation_tolerance: nan }}'),
        "plan_tiny_interpolation_dt": ("PlanRequest", f"items {{ start_state {{ {state} }} goal_state {{ {state} }} }} options {{ num_waypoints: 32 dt: 0.15 interpolation_dt: 1e-300 }}"),
        "plan_interpolation_dt_denormal": ("PlanRequest", f'items {{ start_object {{ names: "drawer_joint" values: 0 }} goal_object {{ names: "drawer_joint" values: 0.3 }} }} options {{ interpolation_dt: 5e-324 dt: 1e308 num_waypoints: 4294967295 }}'),
        "plan_nan": ("PlanRequest", f'items {{ start_state {{ {nan_state} }} goal_object_pose {{ frame: "cabinet_body" pose {{ orientation {{ w: nan }} }} }} initial_trajectory {{ {traj} }} }} options {{ dt: nan time_budget_s: -inf validation {{ max_position_drift: -1 }} }}'),
        "plan_warm_start": ("PlanRequest", f"items {{ start_state {{ {state} }} goal_state {{ {state} }} initial_trajectory {{ {traj} }} }} options {{ num_waypoints: 2 }}"),
        "validate": ("ValidateRequest", f"trajectories {{ {traj} }} options {{ strict: true check_limits: true }}"),
        "validate_lies": ("ValidateRequest", f'trajectories {{ joint_names: "base_x" positions: 1 num_waypoints: 4294967295 dt: 5e-324 }} trajectories {{ {traj} }} options {{ max_rotation_drift: nan }}'),
        "dataset": ("GenerateDatasetRequest", 'job { path: "jobs/default.yaml" } output_dir: "/tmp/x" seed: 18446744073709551615'),
    }
    for name, (message, text) in seeds.items():
        out = subprocess.run([protoc, f"--proto_path={PROTO_DIR}", f"--encode=automoma.v1.{message}", PROTO],
                             input=text.encode(), capture_output=True, check=False)
        if out.returncode != 0:
            sys.exit(f"make_corpus.py: protoc --encode {message} ({name}): {out.stderr.decode()}")
        write("wire", f"fuzz_{name}.bin", bytes([WIRE_TYPES[message]]) + out.stdout)


def main():
    for sub in ["urdf", "yaml", "robot_yaml", "object_yaml", "scene_yaml", "job_yaml", "mesh", "wire"]:
        d = CORPUS / sub
        if d.exists():
            for p in d.glob("fuzz_*"):
                p.unlink()
    urdf(); yaml(); robot_yaml(); object_yaml(); scene_yaml(); job_yaml(); mesh(); wire()
    (ROOT / "fuzz/fixtures").mkdir(exist_ok=True)
    (ROOT / "fuzz/fixtures/cube.obj").write_text(CUBE_OBJ)


if __name__ == "__main__":
    main()
