// PlanTasks on the project's summit_franka with its wall-cabinet door and
// drawer, in free space and in configs/scenes/kitchen_basic.yaml. Results
// must pass strict validation; on top of the validator, each success is
// checked independently here: FK of the ORIGINAL object's links through the
// VKC (ObjectLinkPose) against the placement at every waypoint (chain
// closure), the final object value, and an independent tree walk of the
// original object at φ_T (TreeFk) against the VKC's object links.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <optional>
#include <limits>

#include "engine/common/status_macros.h"
#include "engine/objects/object_config.h"
#include "engine/scene/scene.h"
#include "engine/collision/sphere_cost.h"
#include "engine/ik/ik.h"
#include "engine/sdf/esdf_query.h"
#include "engine/tasks/planner.h"
#include "engine/validate/validator.h"
#include "absl/strings/str_format.h"
#include "tests/common/assets.h"
#include "tests/common/lowest_point.h"
#include "tests/common/status_matchers.h"
#include "tests/common/vkc_tasks.h"
#include "tests/tasks/tasks_test_util.h"
#include "tests/vkc/vkc_test_util.h"

namespace automoma::tasks {
namespace {

using ::automoma::testing::BuildObjectVkc;
using ::automoma::testing::LowestPointZ;
using ::automoma::testing::ProjectFile;

const RobotDescription& Robot() { return *test_util::SummitFranka(); }

// configs/scenes/kitchen_level<level>.yaml, loaded once per level.
const SceneDescription& KitchenLevel(int level) {
  static std::map<int, SceneDescription>* scenes = new std::map<int, SceneDescription>;
  auto it = scenes->find(level);
  if (it != scenes->end()) return it->second;
  auto scene =
      LoadScene(ProjectFile("configs/scenes/kitchen_level" + std::to_string(level) + ".yaml"));
  EXPECT_TRUE(scene.ok()) << scene.status();
  return scenes->emplace(level, scene.ok() ? *std::move(scene) : SceneDescription{}).first->second;
}

const SceneDescription& Kitchen() {
  static const SceneDescription* s = [] {
    auto scene = LoadScene(ProjectFile("configs/scenes/kitchen_basic.yaml"));
    EXPECT_TRUE(scene.ok()) << scene.status();
    return new SceneDescription(*std::move(scene));
  }();
  return *s;
}

// A small room around the free-space door placement: floor, the wall
// cabinet on a back wall, a counter-height box to the robot's left and a
// pillar where the free-space plan's base ends up (measured: the base goes
// from (0.24, 0.28) to (−0.03, −0.62)), so the obstacles matter.
const SceneDescription& DoorRoom() {
  static const SceneDescription* s = [] {
    const std::string yaml = R"(name: door_room
bounds: {min: [-1.5, -1.5, -0.05], max: [2.0, 1.5, 2.3]}
elements:
  - {name: floor, type: box, size: [3.5, 3.0, 0.05], xyz: [0.25, 0, -0.025], tags: [floor]}
  - {name: back_wall, type: box, size: [0.1, 3.0, 2.3], xyz: [1.5, 0, 1.15], tags: [wall]}
  - {name: cabinet, type: object, config: ../objects/wall_cabinet.yaml, xyz: [1.1, 0, 0.9], rpy: [0, 0, 3.14159265358979], tags: [task]}
  - {name: side_box, type: box, size: [0.5, 0.4, 0.8], xyz: [1.1, 0.85, 0.4]}
  - {name: pillar, type: cylinder, radius: 0.12, length: 2.0, xyz: [-0.05, -0.85, 1.0]}
)";
    auto scene = ParseScene(yaml, ProjectFile("configs/scenes"), "door_room.yaml");
    EXPECT_TRUE(scene.ok()) << scene.status();
    return new SceneDescription(*std::move(scene));
  }();
  return *s;
}

struct Task {
  ObjectDescription object;
  std::string task_joint;
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  std::shared_ptr<const PlanningContext> context;
};

// Objects in free space stand 1.1 m in front of the origin facing it (as in
// the trajopt tests); in the kitchen, where the scene element puts them.
Eigen::Isometry3d FreePlacement(const std::string& name, double z) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X.translation() = Eigen::Vector3d(1.1, 0.0, name == "wall_cabinet" ? z : 0.0);
  return X;
}

absl::StatusOr<Task> MakeTask(const std::string& object_name, const std::string& grasp_name,
                              const SceneDescription* scene, const std::string& element,
                              double z = 0.9) {
  Task t;
  AUTOMOMA_ASSIGN_OR_RETURN(
      t.object, LoadObjectConfig(ProjectFile("configs/objects/" + object_name + ".yaml")));
  t.task_joint = t.object.task_joints.at(0);
  const Grasp* grasp = nullptr;
  for (const Grasp& g : t.object.grasps) {
    if (g.name == grasp_name) grasp = &g;
  }
  if (grasp == nullptr) return absl::NotFoundError(grasp_name);
  if (scene != nullptr) {
    const SceneElement* e = scene->FindElement(element);
    if (e == nullptr) return absl::NotFoundError(element);
    t.X_WO = e->X_WE;
  } else {
    t.X_WO = FreePlacement(object_name, z);
  }
  AUTOMOMA_ASSIGN_OR_RETURN(Vkc vkc,
                            BuildObjectVkc(Robot(), t.object, *grasp, {.X_W_root = t.X_WO}));
  PlanningContextOptions co;
  AUTOMOMA_ASSIGN_OR_RETURN(
      t.context, BuildPlanningContext(std::make_shared<const Vkc>(std::move(vkc)), Robot(), scene,
                                      scene != nullptr ? element : "", co));
  return t;
}

const Task& Cached(const std::string& key) {
  static std::map<std::string, Task>* cache = new std::map<std::string, Task>;
  auto it = cache->find(key);
  if (it != cache->end()) return it->second;
  absl::StatusOr<Task> t;
  if (key == "door") t = MakeTask("wall_cabinet", "front_center", nullptr, "");
  if (key == "drawer") t = MakeTask("base_cabinet_drawer", "front_center", nullptr, "");
  if (key == "kitchen_wall_cabinet")
    t = MakeTask("wall_cabinet", "front_center", &Kitchen(), "wall_cabinet");
  if (key == "kitchen_drawer")
    t = MakeTask("base_cabinet_drawer", "front_center", &Kitchen(), "counter_run");
  if (key == "level2_wall_cabinet")
    t = MakeTask("wall_cabinet", "front_center", &KitchenLevel(2), "task_wall_cabinet");
  if (key == "level3_wall_cabinet")
    t = MakeTask("wall_cabinet", "front_center", &KitchenLevel(3), "task_wall_cabinet");
  if (key == "room_door") t = MakeTask("wall_cabinet", "front_center", &DoorRoom(), "cabinet");
  if (key == "high_door") t = MakeTask("wall_cabinet", "front_center", nullptr, "", 3.2);
  EXPECT_TRUE(t.ok()) << key << ": " << t.status();
  return cache->emplace(key, *std::move(t)).first->second;
}

PlanOptions TestOptions() { return test_util::FastPlanOptions(); }

PlanItem Item(const Task& t, double phi0, double phi1) {
  PlanItem item;
  auto q0 = ObjectValuesToVkc(*t.context->vkc, {{t.task_joint, phi0}});
  auto q1 = ObjectValuesToVkc(*t.context->vkc, {{t.task_joint, phi1}});
  EXPECT_TRUE(q0.ok() && q1.ok());
  item.start_object = *q0;
  item.goal_object = *q1;
  return item;
}

void Print(const char* label, const PlanResult& r) {
  std::cout << "[ info ] " << label << ": " << PlanStatusName(r.status) << " starts "
            << r.num_starts << " goals " << r.num_goals << " pairs " << r.pairs_tried << ", ik "
            << r.timings.ik_s << " s, trajopt " << r.timings.trajopt_s << " s, validate "
            << r.timings.validate_s << " s, total " << r.timings.total_s << " s; drift "
            << r.validation.max_position_drift << " m / " << r.validation.max_rotation_drift
            << " rad " << r.message << "\n";
}

double Angle(const Eigen::Isometry3d& A, const Eigen::Isometry3d& B) {
  return Eigen::AngleAxisd(A.linear().transpose() * B.linear()).angle();
}

// The independent checks of the header comment.
void CheckSuccess(const Task& t, const PlanResult& r, double phi_start, double phi_goal) {
  ASSERT_EQ(r.status, PlanStatus::kSuccess) << r.message;
  EXPECT_TRUE(r.validation.valid);
  const Vkc& vkc = *t.context->vkc;
  ASSERT_EQ(r.waypoints.rows(), vkc.num_dofs());
  const int T = static_cast<int>(r.waypoints.cols());
  Data data(vkc.model);
  const int body = vkc.ObjectLinkIndex(t.object.fixed_link);
  for (int k = 0; k < T; ++k) {
    ForwardKinematics(vkc.model, data, r.waypoints.col(k), vkc.X_W_robot_root);
    const Eigen::Isometry3d X = ObjectLinkPose(vkc, data, body);
    EXPECT_LT((X.translation() - t.X_WO.translation()).norm(), 1e-3) << "waypoint " << k;
    EXPECT_LT(Angle(X, t.X_WO), 0.01) << "waypoint " << k;
  }
  ASSERT_OK_AND_ASSIGN(const auto start_values,
                       VkcToObjectValues(vkc, r.waypoints.col(0).tail(vkc.num_object_dofs)));
  ASSERT_OK_AND_ASSIGN(const auto goal_values,
                       VkcToObjectValues(vkc, r.waypoints.col(T - 1).tail(vkc.num_object_dofs)));
  EXPECT_NEAR(start_values.at(t.task_joint), phi_start, 1e-9);
  EXPECT_NEAR(goal_values.at(t.task_joint), phi_goal, 1e-9);
  std::map<std::string, double> values = t.object.default_joint_values;
  values[t.task_joint] = phi_goal;
  const auto X_ref = testing::TreeFk(t.object.tree, t.X_WO, values);
  ForwardKinematics(vkc.model, data, r.waypoints.col(T - 1), vkc.X_W_robot_root);
  // Every link of the object as the original tree places it at φ_goal, up
  // to the chain error at the fixed link F (≤ 1 mm, checked above) carried
  // rigidly: a link at lever ℓ from F moves by at most e_p + ℓ·e_R.
  const Eigen::Isometry3d X_F = ObjectLinkPose(vkc, data, body);
  const double e_p = (X_F.translation() - t.X_WO.translation()).norm(), e_R = Angle(X_F, t.X_WO);
  for (const LinkDescription& link : t.object.tree.links) {
    const Eigen::Isometry3d X = ObjectLinkPose(vkc, data, vkc.ObjectLinkIndex(link.name));
    const double lever = (X_ref.at(link.name).translation() - t.X_WO.translation()).norm();
    EXPECT_LT((X.translation() - X_ref.at(link.name).translation()).norm(),
              e_p + lever * e_R + 1e-9)
        << link.name;
    EXPECT_LT(Angle(X, X_ref.at(link.name)), e_R + 1e-9) << link.name;
  }
  ASSERT_TRUE(r.timed.has_value());
}

TEST(PlanTasks, WallCabinetDoorToNinetyDegreesInFreeSpace) {
  const Task& t = Cached("door");
  ASSERT_NE(t.context, nullptr);
  const PlanItem item = Item(t, 0.0, M_PI / 2);
  ASSERT_OK_AND_ASSIGN(const auto results, PlanTasks(*t.context, {&item, 1}, TestOptions()));
  Print("door, free space", results[0]);

  CheckSuccess(t, results[0], 0.0, M_PI / 2);
}

TEST(PlanTasks, DrawerPullsThirtyCentimetresInFreeSpace) {
  const Task& t = Cached("drawer");
  ASSERT_NE(t.context, nullptr);
  const PlanItem item = Item(t, 0.0, 0.3);
  ASSERT_OK_AND_ASSIGN(const auto results, PlanTasks(*t.context, {&item, 1}, TestOptions()));
  Print("drawer, free space", results[0]);
  CheckSuccess(t, results[0], 0.0, 0.3);
}

// The kitchen's own task element, the wall cabinet over the counter: the
// handle sits at the top of summit_franka's reach band with the base at the
// counter front (engine/scenegen/kitchen_check.h), so collision-blind IK
// from the heuristic seeds puts the base inside the counter; the planner's
// free-floor seeds (the base slid back until its spheres clear the ESDF)
// and the second, exhaustive IK round find the few collision-free starts.
// The job's IK budget (configs/jobs: 512 seeds, 8 clusters).
TEST(PlanTasks, KitchenWallCabinetDoorOpens) {
  const Task& t = Cached("kitchen_wall_cabinet");
  ASSERT_NE(t.context, nullptr);
  ASSERT_NE(t.context->esdf, nullptr);
  const PlanItem item = Item(t, 0.0, 1.2);
  PlanOptions o = TestOptions();
  o.ik_seeds = 512;
  o.ik_clusters = 8;
  o.random_seed = 1;
  ASSERT_OK_AND_ASSIGN(const auto results, PlanTasks(*t.context, {&item, 1}, o));
  Print("wall cabinet, kitchen", results[0]);
  CheckSuccess(t, results[0], 0.0, 1.2);
  EXPECT_TRUE(results[0].validation.world_collision_checked);
}

// kitchen_level2 and 3 (the paper's experiment, engine/scenegen): the task wall
// cabinet hangs 2 cm from its neighbour. With the coarse object spheres
// (12 per door) the CLOSED door's spheres penetrated the neighbour by
// ~2 cm, so every start was "in collision" (0/12 in the paper run); with
// finer ones the door still starts inside the 2 cm activation band, which
// pulled the chain open at the first waypoints (strict drift failed): the
// moving object's world terms now use a 2 mm band. Checked here: the
// door's spheres clear the neighbour at the start, and the plan passes
// strict validation.
class GeneratedKitchen : public ::testing::TestWithParam<int> {};

TEST_P(GeneratedKitchen, WallCabinetNextToANeighbour) {
  const Task& t = Cached("level" + std::to_string(GetParam()) + "_wall_cabinet");
  ASSERT_NE(t.context, nullptr);
  ASSERT_NE(t.context->esdf, nullptr);
  const PlanItem item = Item(t, 0.0, 1.2);
  PlanOptions o = TestOptions();
  o.ik_seeds = 128;
  o.ik_clusters = 4;
  o.random_seed = 1;
  ASSERT_OK_AND_ASSIGN(const auto results, PlanTasks(*t.context, {&item, 1}, o));
  Print(("wall cabinet, kitchen_level" + std::to_string(GetParam())).c_str(), results[0]);
  CheckSuccess(t, results[0], 0.0, 1.2);
  EXPECT_TRUE(results[0].validation.world_collision_checked);
  // The door's spheres at the start, against the ESDF: clear (≤ tolerance).
  const Vkc& vkc = *t.context->vkc;
  const collision::SphereModel& sp = *t.context->spheres;
  Data data(vkc.model);
  ForwardKinematics(vkc.model, data, results[0].waypoints.col(0), vkc.X_W_robot_root);
  std::vector<double> c(3 * static_cast<size_t>(sp.num_spheres));
  collision::ComputeSphereCenters(sp, data, c.data());
  const int door_index = vkc.ObjectLinkIndex("door");
  ASSERT_GE(door_index, 0);
  const int door = vkc.object_links[door_index].link;
  int door_spheres = 0;
  for (const int s : t.context->world_spheres) {
    if (sp.link[s] != door) continue;
    ++door_spheres;
    EXPECT_LE(sp.radius[s] - sdf::EsdfDistance(t.context->esdf->view(), c[3 * s], c[3 * s + 1],
                                               c[3 * s + 2], nullptr),
              0.0);
  }
  EXPECT_GT(door_spheres, 12);
}

INSTANTIATE_TEST_SUITE_P(PlanTasks, GeneratedKitchen, ::testing::Values(2, 3));

TEST(PlanTasks, DoorToNinetyDegreesInASceneWithObstacles) {
  const Task& t = Cached("room_door");
  ASSERT_NE(t.context, nullptr);
  ASSERT_NE(t.context->esdf, nullptr);
  const PlanItem item = Item(t, 0.0, M_PI / 2);
  ASSERT_OK_AND_ASSIGN(const auto results, PlanTasks(*t.context, {&item, 1}, TestOptions()));
  Print("door, room with obstacles", results[0]);
  CheckSuccess(t, results[0], 0.0, M_PI / 2);
  EXPECT_TRUE(results[0].validation.world_collision_checked);
  // The obstacles matter: the free-space plan (same seed) hits the room.
  const Task& free = Cached("door");
  ASSERT_OK_AND_ASSIGN(const auto free_results,
                       PlanTasks(*free.context, {&item, 1}, TestOptions()));
  ASSERT_EQ(free_results[0].status, PlanStatus::kSuccess);
  ASSERT_TRUE(free_results[0].timed.has_value());
  const validate::ValidationReport in_room = validate::ValidateTrajectory(
      *t.context->validation, free_results[0].timed->samples, free_results[0].timed->sample_dt,
      validate::ValidationOptions::Strict());
  std::cout << "[ info ] free-space plan in the room: " << in_room.message << "\n";
  EXPECT_FALSE(in_room.valid);
  EXPECT_EQ(in_room.kind, validate::ViolationKind::kWorldCollision);

  // Given start and goal states (the room plan's ends): planned as a
  // configuration-to-configuration problem.
  PlanItem given;
  given.start_state = results[0].waypoints.col(0);
  given.goal_state = results[0].waypoints.col(results[0].waypoints.cols() - 1);
  ASSERT_OK_AND_ASSIGN(const auto again, PlanTasks(*t.context, {&given, 1}, TestOptions()));
  Print("door, room, given states", again[0]);
  CheckSuccess(t, again[0], 0.0, M_PI / 2);
  EXPECT_EQ(again[0].waypoints.col(0), *given.start_state);
  EXPECT_EQ(again[0].waypoints.col(again[0].waypoints.cols() - 1), *given.goal_state);

  // A free-space waypoint near the pillar as the start: kStartInCollision
  // (probed from the end of the free-space plan, where it meets the pillar).
  int colliding = -1;
  const Eigen::MatrixXd& W = free_results[0].waypoints;
  for (int k = static_cast<int>(W.cols()) - 1; k >= 0 && colliding < 0; --k) {
    PlanItem probe;
    probe.start_state = W.col(k);
    probe.goal_state = W.col(k);
    ASSERT_OK_AND_ASSIGN(const auto p, PlanTasks(*t.context, {&probe, 1}, TestOptions()));
    if (p[0].status == PlanStatus::kStartInCollision) colliding = k;
  }
  EXPECT_GE(colliding, 0);
  if (colliding >= 0) {
    PlanItem probe;
    probe.start_state = W.col(0);
    probe.goal_state = W.col(colliding);
    ASSERT_OK_AND_ASSIGN(const auto p, PlanTasks(*t.context, {&probe, 1}, TestOptions()));
    // W.col(0) may itself collide in the room; otherwise the goal does.
    EXPECT_THAT(p[0].status,
                ::testing::AnyOf(PlanStatus::kGoalInCollision, PlanStatus::kStartInCollision));
  }
}

TEST(PlanTasks, KitchenDrawer) {
  const Task& t = Cached("kitchen_drawer");
  ASSERT_NE(t.context, nullptr);
  const PlanItem item = Item(t, 0.0, 0.3);
  ASSERT_OK_AND_ASSIGN(const auto results, PlanTasks(*t.context, {&item, 1}, TestOptions()));
  Print("drawer, kitchen", results[0]);
  CheckSuccess(t, results[0], 0.0, 0.3);
  EXPECT_TRUE(results[0].validation.world_collision_checked);
}

TEST(PlanTasks, ImpossibleGoalsFail) {
  const Task& t = Cached("door");
  ASSERT_NE(t.context, nullptr);
  PlanOptions o = TestOptions();
  o.time_budget_s = 20.0;
  // Beyond the door's range [0, 1.9].
  const PlanItem beyond = Item(t, 0.0, 1.0);
  PlanItem bad = beyond;
  bad.goal_object = Eigen::VectorXd::Constant(1, 2.5 * t.context->vkc->dofs.back().sign);
  ASSERT_OK_AND_ASSIGN(const auto r1, PlanTasks(*t.context, {&bad, 1}, o));
  Print("door beyond its range", r1[0]);
  EXPECT_EQ(r1[0].status, PlanStatus::kInvalidInput);
  EXPECT_THAT(r1[0].message, ::testing::HasSubstr("outside its range"));
  // Out of reach: the cabinet hangs at 3.2 m.
  const Task& high = Cached("high_door");
  ASSERT_NE(high.context, nullptr);
  const PlanItem unreachable = Item(high, 0.0, 1.0);
  ASSERT_OK_AND_ASSIGN(const auto r2, PlanTasks(*high.context, {&unreachable, 1}, o));
  Print("door out of reach", r2[0]);
  EXPECT_THAT(r2[0].status, ::testing::AnyOf(PlanStatus::kIkFail, PlanStatus::kTimedOut));
  EXPECT_EQ(r2[0].waypoints.size(), 0);
}

TEST(PlanTasks, FixedBaseKeepsTheBaseStill) {
  const Task& t = Cached("door");
  ASSERT_NE(t.context, nullptr);
  PlanOptions o = TestOptions();
  o.fixed_base = true;
  const PlanItem item = Item(t, 0.0, 0.3);
  ASSERT_OK_AND_ASSIGN(const auto results, PlanTasks(*t.context, {&item, 1}, o));
  Print("door, fixed base", results[0]);
  CheckSuccess(t, results[0], 0.0, 0.3);
  const PlanResult& r = results[0];
  for (int k = 0; k < r.waypoints.cols(); ++k) {
    for (int i = 0; i < t.context->vkc->num_base_dofs; ++i)
      EXPECT_EQ(r.waypoints(i, k), r.waypoints(i, 0)) << k;
  }
  for (int k = 0; k < r.timed->samples.cols(); ++k) {
    for (int i = 0; i < t.context->vkc->num_base_dofs; ++i) {
      EXPECT_NEAR(r.timed->samples(i, k), r.waypoints(i, 0), 1e-12) << k;
    }
  }
}

TEST(PlanTasks, DeterministicForASeedWhateverTheThreadCount) {
  const Task& t = Cached("drawer");
  ASSERT_NE(t.context, nullptr);
  PlanOptions o = TestOptions();
  o.validate = false;
  const std::vector<PlanItem> items = {Item(t, 0.0, 0.2), Item(t, 0.05, 0.3)};
  o.num_threads = 1;
  ASSERT_OK_AND_ASSIGN(const auto a, PlanTasks(*t.context, items, o));
  o.num_threads = 2;
  ASSERT_OK_AND_ASSIGN(const auto b, PlanTasks(*t.context, items, o));
  for (size_t k = 0; k < items.size(); ++k) {
    Print("determinism", a[k]);
    ASSERT_EQ(a[k].status, PlanStatus::kSuccess) << k;
    ASSERT_EQ(a[k].status, b[k].status) << k;
    ASSERT_EQ(a[k].waypoints.cols(), b[k].waypoints.cols());
    EXPECT_TRUE((a[k].waypoints.array() == b[k].waypoints.array()).all()) << "item " << k;
  }
  // A different seed is allowed to differ; the same seed must not.
  EXPECT_FALSE((a[0].waypoints.array() == a[1].waypoints.array()).all());
}

TEST(PlanTasks, CancelAndBudgetStopTheItem) {
  const Task& t = Cached("door");
  ASSERT_NE(t.context, nullptr);
  const std::vector<PlanItem> items = {Item(t, 0.0, 1.0), Item(t, 0.0, 1.2)};
  std::atomic<bool> cancel{true};
  ASSERT_OK_AND_ASSIGN(
      const auto c, PlanTasks(*t.context, items, TestOptions(), StopCondition{}.WithFlag(&cancel)));
  for (const PlanResult& r : c) EXPECT_EQ(r.status, PlanStatus::kCancelled) << r.message;
  PlanOptions o = TestOptions();
  o.time_budget_s = 1e-6;
  ASSERT_OK_AND_ASSIGN(const auto b, PlanTasks(*t.context, items, o));
  for (const PlanResult& r : b) EXPECT_EQ(r.status, PlanStatus::kTimedOut) << r.message;
  o.time_budget_s = 60.0;
  const StopCondition past = StopCondition{}.WithDeadline(std::chrono::steady_clock::now());
  ASSERT_OK_AND_ASSIGN(const auto d, PlanTasks(*t.context, items, o, past));
  for (const PlanResult& r : d) EXPECT_EQ(r.status, PlanStatus::kTimedOut) << r.message;
}

TEST(PlanTasks, RejectsBadOptionsAndItems) {
  const Task& t = Cached("door");
  ASSERT_NE(t.context, nullptr);
  PlanOptions o = TestOptions();
  o.num_waypoints = 2;
  const PlanItem item = Item(t, 0.0, 1.0);
  EXPECT_THAT(
      PlanTasks(*t.context, {&item, 1}, o),
      testing::StatusIs(absl::StatusCode::kInvalidArgument, ::testing::HasSubstr("num_waypoints")));
  PlanItem no_goal;
  no_goal.start_object = item.start_object;
  ASSERT_OK_AND_ASSIGN(const auto r, PlanTasks(*t.context, {&no_goal, 1}, TestOptions()));
  EXPECT_EQ(r[0].status, PlanStatus::kInvalidInput);
  PlanItem open_chain = item;
  // Mid-range joints: inside the limits, but nowhere near the handle.
  const Model& model = t.context->vkc->model;
  Eigen::VectorXd x = Eigen::VectorXd::Zero(model.num_dofs);
  for (int i = 0; i < model.num_dofs; ++i) {
    if (std::isfinite(model.lower[i]) && std::isfinite(model.upper[i]))
      x[i] = 0.5 * (model.lower[i] + model.upper[i]);
  }
  open_chain.start_state = x;
  ASSERT_OK_AND_ASSIGN(const auto r2, PlanTasks(*t.context, {&open_chain, 1}, TestOptions()));
  EXPECT_EQ(r2[0].status, PlanStatus::kInvalidInput);
  EXPECT_THAT(r2[0].message, ::testing::HasSubstr("chain"));
  EXPECT_EQ(PlanStatusName(PlanStatus::kConstraintViolated), "constraint_violated");
}

// ---- The floor (PlanningContextOptions::floor_tags).

// Lowest point over the columns of X of the links in `links`.
double LowestOver(const Vkc& vkc, const Eigen::MatrixXd& X, const std::vector<int>& links,
                  std::string* which) {
  Data data(vkc.model);
  double low = std::numeric_limits<double>::infinity();
  for (int k = 0; k < X.cols(); ++k) {
    ForwardKinematics(vkc.model, data, X.col(k), vkc.X_W_robot_root);
    for (const int l : links) {
      const double z = LowestPointZ(vkc, data, l);
      if (z < low) {
        low = z;
        if (which != nullptr) *which = vkc.model.link_names[l];
      }
    }
  }
  return low;
}

// The wall cabinet hung low (bottom at 0.55 m) in free space: opening its
// door to 90° takes the arm low. Then the same task over a synthetic floor
// raised 3 cm above the free-space plan's lowest robot point (links that
// move in z: not the floor-resting ones, not panda_link1 whose height is
// fixed by the base): the free-space plan passes through that floor (the
// validator says so), the planner's floor terms find a plan that stays
// above it (checked on every validated sample with the lowest-point
// reference), and the plan validates against the exact floor.
TEST(PlanTasks, RaisedFloorIsAvoided) {
  // The first cabinet height (bottom at z) whose free-space plan leaves room
  // for such a floor: 3 cm above its lowest robot point, 6 cm below
  // panda_link1's bottom (its spheres overshoot ≤ 4 cm), 2 cm below the
  // door's lowest point (its fine spheres bulge 1.3 cm).
  std::optional<Task> found;
  std::optional<PlanResult> free_result;
  double kCabinetZ = 0.0, z_f = 0.0;
  std::vector<int> moving_robot, object_moving;
  for (const double z : {0.45, 0.35, 0.25, 0.15}) {
    ASSERT_OK_AND_ASSIGN(Task free, MakeTask("wall_cabinet", "front_center", nullptr, "", z));
    const Vkc& vkc = *free.context->vkc;
    const PlanItem item = Item(free, 0.0, M_PI / 2);
    ASSERT_OK_AND_ASSIGN(auto free_results, PlanTasks(*free.context, {&item, 1}, TestOptions()));
    Print("low door, free space", free_results[0]);
    if (free_results[0].status != PlanStatus::kSuccess) continue;
    const std::vector<std::string> resting = validate::FloorRestingLinks(vkc);
    moving_robot.clear();
    object_moving.clear();
    for (int l = 0; l < vkc.model.num_links; ++l) {
      const std::string& name = vkc.model.link_names[l];
      if (std::find(resting.begin(), resting.end(), name) != resting.end()) continue;
      if (vkc.ObjectLinkIndex(name) >= 0 || l == vkc.fixed_link) continue;
      if (name != "panda_link1") moving_robot.push_back(l);
    }
    for (const VkcObjectLink& o : vkc.object_links) {
      if (o.link != vkc.fixed_link && o.name != free.object.fixed_link)
        object_moving.push_back(o.link);
    }
    const Eigen::MatrixXd& samples = free_results[0].timed->samples;
    std::string which;
    const double low = LowestOver(vkc, samples, moving_robot, &which);
    const double link1 =
        LowestOver(vkc, samples.leftCols(1), {vkc.model.LinkIndex("panda_link1")}, nullptr);
    const double door = LowestOver(vkc, samples, object_moving, nullptr);
    std::cout << "[ info ] cabinet at z = " << z << ": free-space plan's lowest robot point " << low
              << " m (" << which << "), panda_link1 bottom " << link1 << " m, door bottom " << door
              << " m\n";
    if (low + 0.03 < std::min(link1 - 0.06, door - 0.02)) {
      kCabinetZ = z;
      z_f = low + 0.03;
      found = std::move(free);
      free_result = std::move(free_results[0]);
      break;
    }
  }
  ASSERT_TRUE(found.has_value()) << "no cabinet height leaves room for the raised floor";
  const Task& free = *found;
  const Vkc& vkc = *free.context->vkc;
  const PlanItem item = Item(free, 0.0, M_PI / 2);
  const Eigen::MatrixXd& free_samples = free_result->timed->samples;
  std::string which;
  std::cout << "[ info ] floor top z_f = " << z_f << " m under the cabinet at " << kCabinetZ
            << " m\n";

  const std::string yaml = absl::StrFormat(R"(name: raised_floor
bounds: {min: [-2.0, -2.0, -0.1], max: [2.5, 2.0, 2.3]}
elements:
  - {name: floor, type: box, size: [4.5, 4.0, 0.2], xyz: [0.25, 0, %.6f], tags: [floor]}
  - {name: cabinet, type: object, config: ../objects/wall_cabinet.yaml, xyz: [1.1, 0, %.6f], rpy: [0, 0, 3.14159265358979], tags: [task]}
)",
                                           z_f - 0.1, kCabinetZ);
  ASSERT_OK_AND_ASSIGN(const SceneDescription scene,
                       ParseScene(yaml, ProjectFile("configs/scenes"), "raised_floor.yaml"));
  ASSERT_OK_AND_ASSIGN(const Task floor,
                       MakeTask("wall_cabinet", "front_center", &scene, "cabinet", kCabinetZ));
  ASSERT_TRUE(floor.context->floor_z.has_value());
  EXPECT_NEAR(*floor.context->floor_z, z_f, 1e-6);  // the YAML's 6 decimals
  EXPECT_FALSE(floor.context->floor_spheres.empty());
  ASSERT_NE(floor.context->validation->floor_checker, nullptr);
  // The free-space plan goes through the floor (exactly: FCL).
  const validate::ValidationReport through = validate::ValidateTrajectory(
      *floor.context->validation, free_samples, free_result->timed->sample_dt);
  std::cout << "[ info ] free-space plan over the floor: " << through.message << "\n";
  EXPECT_EQ(through.kind, validate::ViolationKind::kWorldCollision);
  EXPECT_THAT(through.links, ::testing::Contains("floor"));

  // The job's IK budget (configs/jobs: 512 seeds, 8 clusters): the floor
  // leaves fewer arm poses.
  PlanOptions po = TestOptions();
  po.ik_seeds = 512;
  po.ik_clusters = 8;
  po.max_pairs = 8;
  ASSERT_OK_AND_ASSIGN(const auto results, PlanTasks(*floor.context, {&item, 1}, po));
  Print("low door, raised floor", results[0]);
  CheckSuccess(floor, results[0], 0.0, M_PI / 2);
  ASSERT_TRUE(results[0].timed.has_value());
  const double robot_low = LowestOver(vkc, results[0].timed->samples, moving_robot, &which);
  const double object_low = LowestOver(vkc, results[0].timed->samples, object_moving, nullptr);
  std::cout << "[ info ] raised-floor plan: lowest robot point " << robot_low << " m (" << which
            << "), door " << object_low << " m, floor " << z_f << " m\n";
  EXPECT_GT(robot_low, z_f);
  EXPECT_GT(object_low, z_f);
  EXPECT_TRUE(results[0].validation.valid) << results[0].validation.message;
}

TEST(PlanTasks, FloorHeightSupportsLevelBoxesOnly) {
  auto parse = [](const std::string& elements) {
    return ParseScene(
        "name: floors\nbounds: {min: [-3, -3, -0.5], max: [3, 3, 2]}\nelements:\n" + elements,
        ProjectFile("configs/scenes"), "floors.yaml");
  };
  ASSERT_OK_AND_ASSIGN(const SceneDescription two,
                       parse("  - {name: a, type: box, size: [2, 2, 0.05], xyz: [0, 0, -0.025], "
                             "rpy: [0, 0, 0.7], tags: [floor]}\n"
                             "  - {name: b, type: box, size: [2, 2, 0.1], xyz: [2, 0, -1.0], rpy: "
                             "[0, 1.5707963267948966, 0], tags: [floor]}\n"));
  ASSERT_OK_AND_ASSIGN(const std::optional<double> z, FloorHeight(two, {"floor"}));
  ASSERT_TRUE(z.has_value());
  EXPECT_NEAR(*z, 0.0, 1e-9);  // b: pitched 90°, its x axis is vertical: top at −1 + 2/2 = 0
  EXPECT_FALSE(FloorHeight(two, {"ground"})->has_value());
  ASSERT_OK_AND_ASSIGN(
      const SceneDescription step,
      parse("  - {name: a, type: box, size: [2, 2, 0.05], xyz: [0, 0, -0.025], tags: [floor]}\n"
            "  - {name: b, type: box, size: [2, 2, 0.05], xyz: [2, 0, 0.075], tags: [floor]}\n"));
  EXPECT_THAT(FloorHeight(step, {"floor"}),
              testing::StatusIs(absl::StatusCode::kInvalidArgument,
                                ::testing::HasSubstr("different heights")));
  ASSERT_OK_AND_ASSIGN(const SceneDescription tilted,
                       parse("  - {name: ramp, type: box, size: [2, 2, 0.05], xyz: [0, 0, 0], rpy: "
                             "[0.1, 0, 0], tags: [floor]}\n"));
  EXPECT_THAT(FloorHeight(tilted, {"floor"}), testing::StatusIs(absl::StatusCode::kInvalidArgument,
                                                                ::testing::HasSubstr("tilted")));
  ASSERT_OK_AND_ASSIGN(const SceneDescription round,
                       parse("  - {name: disc, type: cylinder, radius: 2, length: 0.05, xyz: [0, "
                             "0, -0.025], tags: [floor]}\n"));
  EXPECT_THAT(FloorHeight(round, {"floor"}), testing::StatusIs(absl::StatusCode::kInvalidArgument,
                                                               ::testing::HasSubstr("not a box")));
}

}  // namespace
}  // namespace automoma::tasks
