#pragma once
// Procedural kitchens of rising complexity (levels 1–6) for the benchmark
// "summit_franka opens a wall-cabinet door", deterministic for (level, seed).
//
//   level 1  open room (back wall only): one counter, the task wall cabinet over it
//   level 2  + a side wall; a counter run of base cabinets with drawers and
//            plain counters; more wall cabinets
//   level 3  + the second side wall; a dishwasher in the run and a fridge at
//            its end
//   level 4  four walls; an island; a short second run on a side wall (L shape)
//   level 5  + a table with two chairs; clutter (boxes, cylinders) on worktops
//            and on the floor against the walls
//   level 6  a narrow galley: two facing runs whose fronts (handles included)
//            are 1.2–1.4 m apart, closed at one end, with clutter
//
// Naming rule: the task object is the element `task_wall_cabinet` (tags
// [task, wall_cabinet]); targets[0] is that element. Other targets are the
// drawers, the dishwasher and the fridge (level ≥ 2/3).
//
// Frames: W has z up, the floor top at z = 0, the room interior is
// [−Lx/2, Lx/2] × [−Ly/2, Ly/2]. Walls (0.1 m thick, 2.5 m high) stand outside
// it. Runs stand with their objects' back at the wall face, x_O pointing into
// the room (yaw a multiple of π/2).
//
// Validity: every layout goes through CheckKitchen on the parsed scene
// (AABB overlaps, door/drawer sweeps, approach regions, handle reach, and
// every grasp of the task cabinet at the door's start and goal reachable by
// summit_franka's IK from its approach region: over seeds 0–19 it sends
// levels 2–6 to 2.5–3.5 draws on average, at most 15); a
// layout with problems is redrawn from a derived seed, up to max_attempts.
// Randomness is a SplitMix64 counter stream (not std:: distributions, whose
// output differs between standard libraries), so the YAML is byte-identical
// for the same (level, seed) on every platform.

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "engine/scene/scene.h"
#include "engine/scenegen/kitchen_check.h"

namespace automoma {

inline constexpr char kTaskWallCabinet[] = "task_wall_cabinet";
inline constexpr int kMinKitchenLevel = 1;
inline constexpr int kMaxKitchenLevel = 6;

struct KitchenOptions {
  int level = 1;  // 1..6
  uint64_t seed = 0;
  /// Directory holding wall_cabinet.yaml, base_cabinet_drawer.yaml,
  /// dishwasher.yaml, fridge.yaml (and their URDFs).
  std::string object_config_dir;
  /// Directory the YAML is meant to live in: object paths in the YAML are
  /// written relative to it, and the scene is parsed against it.
  std::string scene_dir;
  /// The robot whose reach every task grasp must respect (the IK part of
  /// CheckKitchen's reach rule, KitchenCheckOptions::reach_robot); "" =
  /// `<object_config_dir>/../robots/summit_franka.yaml` (the project layout).
  /// Ignored when check.reach_robot is already set.
  std::string robot_config;
  int max_attempts = 64;  // layouts drawn before giving up (≥ 1)
  KitchenCheckOptions check;
};

struct GeneratedKitchen {
  std::string yaml;                    // the scene file text
  SceneDescription scene;              // ParseScene(yaml, scene_dir)
  std::vector<KitchenTarget> targets;  // targets[0]: kTaskWallCabinet
  int attempts = 0;                    // layouts drawn (1 = the first passed)
  uint64_t layout_seed = 0;            // stream seed of the layout kept
  double free_floor_area = 0.0;        // m², FreeFloorArea(scene, check.base_clearance)
  double galley_width = 0.0;           // level 6: clear width between the runs' fronts, m; else 0
};

/// Generates the kitchen. InvalidArgument: level outside 1..6, bad options;
/// NotFound: object configs or the robot config missing; Internal: no valid layout within
/// max_attempts (the message lists the last layout's problems).
/// Cost: a few ms per attempt (the object URDFs' parsing and the reach IK,
/// ~10 ms, dominate) plus loading the robot once.
absl::StatusOr<GeneratedKitchen> GenerateKitchen(const KitchenOptions& options);

/// The scene name for (level, seed): "kitchen_level<N>" for seed 0,
/// "kitchen_level<N>_seed<S>" otherwise.
std::string KitchenSceneName(int level, uint64_t seed);

}  // namespace automoma
