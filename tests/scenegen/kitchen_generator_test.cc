// Procedural kitchens: every level parses, passes CheckKitchen, is
// deterministic, grows in complexity; the checker itself catches each kind
// of problem; the swept volume and free floor area against independent
// references (ElementBounds at many joint values; the analytic floor area).

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "engine/scene/scene.h"
#include "engine/scenegen/kitchen_check.h"
#include "engine/scenegen/kitchen_generator.h"
#include "tests/common/assets.h"
#include "tests/common/status_matchers.h"

namespace automoma {
namespace {

using ::automoma::testing::ProjectFile;
using ::automoma::testing::StatusIs;
using ::testing::HasSubstr;

const std::vector<uint64_t> kSeeds = {0, 1, 2, 3, 17};

KitchenOptions Options(int level, uint64_t seed) {
  KitchenOptions o;
  o.level = level;
  o.seed = seed;
  o.object_config_dir = ProjectFile("configs/objects");
  o.scene_dir = ProjectFile("configs/scenes");
  return o;
}

bool HasTag(const SceneElement& e, const std::string& tag) {
  return std::find(e.tags.begin(), e.tags.end(), tag) != e.tags.end();
}

std::string Describe(const std::vector<KitchenProblem>& problems) {
  std::string s;
  for (const auto& p : problems)
    s += std::string(KitchenProblemKindName(p.kind)) + ": " + p.message + "\n";
  return s;
}

class EveryLevel : public ::testing::TestWithParam<int> {};

TEST_P(EveryLevel, ParsesAndPassesTheChecks) {
  const int level = GetParam();
  for (uint64_t seed : kSeeds) {
    SCOPED_TRACE(::testing::Message() << "level " << level << " seed " << seed);
    ASSERT_OK_AND_ASSIGN(const GeneratedKitchen k, GenerateKitchen(Options(level, seed)));
    // Re-parse the text on its own, as a scene file in configs/scenes would be.
    ASSERT_OK_AND_ASSIGN(const SceneDescription scene,
                         ParseScene(k.yaml, ProjectFile("configs/scenes"), "generated.yaml"));
    EXPECT_EQ(scene.name, KitchenSceneName(level, seed));
    EXPECT_EQ(scene.elements.size(), k.scene.elements.size());
    EXPECT_TRUE(scene.warnings.empty());
    const std::vector<KitchenProblem> problems = CheckKitchen(scene, k.targets);
    EXPECT_TRUE(problems.empty()) << Describe(problems);
    // The task object: a wall cabinet named by the rule, tagged task, first target.
    ASSERT_FALSE(k.targets.empty());
    EXPECT_EQ(k.targets[0].element, kTaskWallCabinet);
    EXPECT_EQ(k.targets[0].kind, KitchenTaskKind::kDoor);
    EXPECT_EQ(k.targets[0].joint, "door_joint");
    EXPECT_EQ(k.targets[0].object_config, "../objects/wall_cabinet.yaml");
    const SceneElement* task = scene.FindElement(kTaskWallCabinet);
    ASSERT_NE(task, nullptr);
    EXPECT_EQ(task->type, SceneElement::Type::kObject);
    EXPECT_TRUE(HasTag(*task, "task"));
    EXPECT_EQ(task->object->name, "wall_cabinet");
    int tagged_task = 0;
    for (const auto& e : scene.elements) tagged_task += HasTag(e, "task");
    EXPECT_EQ(tagged_task, 1);
    EXPECT_TRUE(task->X_WE.isApprox(k.targets[0].X_WO, 1e-12));
    // The wall cabinet hangs above whatever stands under it.
    ASSERT_OK_AND_ASSIGN(const Eigen::AlignedBox3d task_box,
                         ElementBounds(scene, kTaskWallCabinet));
    EXPECT_GT(task_box.min().z(), 0.9);
    // Every target's object exists with its joint; kinds by level.
    int drawers = 0, dishwashers = 0, fridges = 0;
    for (const auto& t : k.targets) {
      const SceneElement* e = scene.FindElement(t.element);
      ASSERT_NE(e, nullptr) << t.element;
      EXPECT_NE(e->object->tree.FindJoint(t.joint), nullptr);
      drawers += t.kind == KitchenTaskKind::kDrawer;
      dishwashers += t.kind == KitchenTaskKind::kDishwasher;
      fridges += t.kind == KitchenTaskKind::kFridge;
    }
    EXPECT_EQ(drawers > 0, level >= 2);
    EXPECT_EQ(dishwashers > 0, level >= 3);
    EXPECT_EQ(fridges > 0, level >= 3);
    int islands = 0, tables = 0, clutter = 0;
    for (const auto& e : scene.elements) {
      islands += HasTag(e, "island");
      tables += HasTag(e, "table");
      clutter += HasTag(e, "clutter");
    }
    EXPECT_EQ(islands, level == 4 || level == 5 ? 1 : 0);
    EXPECT_EQ(tables, level == 5 ? 1 : 0);
    EXPECT_EQ(clutter > 0, level >= 5);
    EXPECT_GT(k.free_floor_area, 0.0);
  }
}

TEST_P(EveryLevel, DeterministicForASeed) {
  const int level = GetParam();
  ASSERT_OK_AND_ASSIGN(const GeneratedKitchen a, GenerateKitchen(Options(level, 5)));
  ASSERT_OK_AND_ASSIGN(const GeneratedKitchen b, GenerateKitchen(Options(level, 5)));
  ASSERT_OK_AND_ASSIGN(const GeneratedKitchen c, GenerateKitchen(Options(level, 6)));
  EXPECT_EQ(a.yaml, b.yaml);
  EXPECT_EQ(a.layout_seed, b.layout_seed);
  EXPECT_NE(a.yaml, c.yaml);
}

INSTANTIATE_TEST_SUITE_P(Levels, EveryLevel,
                         ::testing::Range(kMinKitchenLevel, kMaxKitchenLevel + 1),
                         [](const auto& info) { return "Level" + std::to_string(info.param); });

TEST(KitchenGenerator, ComplexityRisesWithLevel) {
  for (uint64_t seed : kSeeds) {
    SCOPED_TRACE(::testing::Message() << "seed " << seed);
    size_t last_elements = 0;
    double last_area = std::numeric_limits<double>::infinity();
    for (int level = kMinKitchenLevel; level <= kMaxKitchenLevel; ++level) {
      ASSERT_OK_AND_ASSIGN(const GeneratedKitchen k, GenerateKitchen(Options(level, seed)));
      std::cout << "[ info ] seed " << seed << " level " << level << ": " << k.scene.elements.size()
                << " elements, free floor " << k.free_floor_area << " m², " << k.targets.size()
                << " targets, " << k.attempts << " attempt(s)\n";
      EXPECT_GT(k.scene.elements.size(), last_elements) << "level " << level;
      EXPECT_LT(k.free_floor_area, last_area) << "level " << level;
      last_elements = k.scene.elements.size();
      last_area = k.free_floor_area;
    }
  }
}

TEST(KitchenGenerator, GalleyWidthWithinRange) {
  for (uint64_t seed : kSeeds) {
    SCOPED_TRACE(::testing::Message() << "seed " << seed);
    ASSERT_OK_AND_ASSIGN(const GeneratedKitchen k, GenerateKitchen(Options(6, seed)));
    // Measured here from the parsed scene: floor-standing elements of each run.
    double north = std::numeric_limits<double>::infinity(), south = -north;
    int north_n = 0, south_n = 0;
    for (const auto& e : k.scene.elements) {
      ASSERT_OK_AND_ASSIGN(const Eigen::AlignedBox3d b, ElementBounds(k.scene, e.name));
      if (b.min().z() > 0.3) continue;
      if (HasTag(e, "run_north")) north = std::min(north, b.min().y()), ++north_n;
      if (HasTag(e, "run_south")) south = std::max(south, b.max().y()), ++south_n;
    }
    EXPECT_GE(north_n, 4);
    EXPECT_GE(south_n, 3);
    const double width = north - south;
    EXPECT_GE(width, 1.2 - 1e-6);
    EXPECT_LE(width, 1.4 + 1e-6);
    EXPECT_NEAR(k.galley_width, width, 1e-9);
  }
}

TEST(KitchenGenerator, CommittedScenesAreTheGeneratorsSeedZero) {
  for (int level = kMinKitchenLevel; level <= kMaxKitchenLevel; ++level) {
    SCOPED_TRACE(::testing::Message() << "level " << level);
    std::ifstream in(ProjectFile("configs/scenes/kitchen_level" + std::to_string(level) + ".yaml"));
    ASSERT_TRUE(in) << "configs/scenes/kitchen_level" << level << ".yaml missing";
    std::stringstream text;
    text << in.rdbuf();
    ASSERT_OK_AND_ASSIGN(const GeneratedKitchen k, GenerateKitchen(Options(level, 0)));
    EXPECT_EQ(text.str(), k.yaml) << "regenerate with: automoma scene generate --level " << level
                                  << " --seed 0 --out configs/scenes/kitchen_level" << level
                                  << ".yaml";
    ASSERT_OK_AND_ASSIGN(
        const SceneDescription loaded,
        LoadScene(ProjectFile("configs/scenes/kitchen_level" + std::to_string(level) + ".yaml")));
    EXPECT_NE(loaded.FindElement(kTaskWallCabinet), nullptr);
  }
}

TEST(KitchenGenerator, RejectsBadOptions) {
  EXPECT_THAT(GenerateKitchen(Options(0, 0)),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("level")));
  EXPECT_THAT(GenerateKitchen(Options(7, 0)),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("level")));
  KitchenOptions o = Options(1, 0);
  o.object_config_dir = ProjectFile("configs/no_such_dir");
  EXPECT_THAT(GenerateKitchen(o),
              StatusIs(absl::StatusCode::kNotFound, HasSubstr("wall_cabinet.yaml")));
  o = Options(1, 0);
  o.max_attempts = 0;
  EXPECT_THAT(GenerateKitchen(o),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("max_attempts")));
}

TEST(KitchenGenerator, ObjectPathsFollowTheSceneDirectory) {
  KitchenOptions o = Options(2, 0);
  o.scene_dir = ProjectFile("configs");
  ASSERT_OK_AND_ASSIGN(const GeneratedKitchen k, GenerateKitchen(o));
  EXPECT_THAT(k.yaml, HasSubstr("config: objects/wall_cabinet.yaml"));
  EXPECT_EQ(k.targets[0].object_config, "objects/wall_cabinet.yaml");
}

// ---------------------------------------------------------------- the checker

// A generated level-2 kitchen with extra element lines appended.
SceneDescription WithExtra(const GeneratedKitchen& k, const std::string& lines) {
  auto scene = ParseScene(k.yaml + lines, ProjectFile("configs/scenes"), "edited.yaml");
  EXPECT_TRUE(scene.ok()) << scene.status();
  return *std::move(scene);
}

std::string BoxLine(const std::string& name, const Eigen::Vector3d& size,
                    const Eigen::Vector3d& xyz) {
  std::ostringstream s;
  s << "  - {name: " << name << ", type: box, size: [" << size.x() << ", " << size.y() << ", "
    << size.z() << "], xyz: [" << xyz.x() << ", " << xyz.y() << ", " << xyz.z() << "]}\n";
  return s.str();
}

bool HasProblem(const std::vector<KitchenProblem>& problems, KitchenProblem::Kind kind,
                const std::string& element, const std::string& other) {
  for (const auto& p : problems) {
    if (p.kind == kind && p.element == element && p.other == other) return true;
    if (p.kind == kind && p.element == other && p.other == element) return true;
  }
  return false;
}

class Checker : public ::testing::Test {
 protected:
  void SetUp() override {
    auto k = GenerateKitchen(Options(2, 3));
    ASSERT_TRUE(k.ok()) << k.status();
    kitchen_ = *std::move(k);
    ASSERT_TRUE(CheckKitchen(kitchen_.scene, kitchen_.targets).empty());
    auto box = ElementBounds(kitchen_.scene, kTaskWallCabinet);
    ASSERT_TRUE(box.ok());
    cabinet_ = *box;
  }
  GeneratedKitchen kitchen_;
  Eigen::AlignedBox3d cabinet_;
};

TEST_F(Checker, FindsAnOverlapButNotContact) {
  // Level 2's run is on the north wall: cabinets face −y.
  const Eigen::Vector3d c = cabinet_.center();
  const auto overlap = CheckKitchen(
      WithExtra(kitchen_,
                BoxLine("intruder", {0.2, 0.2, 0.2}, {c.x(), cabinet_.max().y() - 0.05, c.z()})),
      kitchen_.targets);
  EXPECT_TRUE(HasProblem(overlap, KitchenProblem::Kind::kOverlap, "intruder", kTaskWallCabinet))
      << Describe(overlap);
  // The same box resting on the cabinet's top: contact only.
  const auto contact =
      CheckKitchen(WithExtra(kitchen_, BoxLine("on_top", {0.2, 0.2, 0.2},
                                               {c.x(), c.y() + 0.05, cabinet_.max().z() + 0.1})),
                   kitchen_.targets);
  EXPECT_FALSE(HasProblem(contact, KitchenProblem::Kind::kOverlap, "on_top", kTaskWallCabinet))
      << Describe(contact);
}

TEST_F(Checker, FindsABlockedDoorSweep) {
  // In front of the door at handle height, out of the closed cabinet's AABB
  // and above the base's approach region.
  const Eigen::Vector3d c = cabinet_.center();
  const auto problems = CheckKitchen(
      WithExtra(kitchen_,
                BoxLine("lamp", {0.1, 0.1, 0.1}, {c.x(), cabinet_.min().y() - 0.3, c.z()})),
      kitchen_.targets);
  EXPECT_TRUE(HasProblem(problems, KitchenProblem::Kind::kSweep, kTaskWallCabinet, "lamp"))
      << Describe(problems);
  EXPECT_FALSE(HasProblem(problems, KitchenProblem::Kind::kOverlap, kTaskWallCabinet, "lamp"));
}

TEST_F(Checker, FindsABlockedApproachRegion) {
  const Eigen::AlignedBox3d& region = kitchen_.targets[0].approach_region;
  const Eigen::Vector3d c = region.center();
  const auto problems =
      CheckKitchen(WithExtra(kitchen_, BoxLine("crate", {0.3, 0.3, 0.3}, {c.x(), c.y(), 0.15})),
                   kitchen_.targets);
  EXPECT_TRUE(HasProblem(problems, KitchenProblem::Kind::kApproach, kTaskWallCabinet, "crate"))
      << Describe(problems);

  std::vector<KitchenTarget> small = kitchen_.targets;
  small[0].approach_region.max().y() = small[0].approach_region.min().y() + 0.5;
  const auto too_small = CheckKitchen(kitchen_.scene, small);
  ASSERT_FALSE(too_small.empty());
  EXPECT_EQ(too_small[0].kind, KitchenProblem::Kind::kApproach);
  EXPECT_THAT(too_small[0].message, HasSubstr("the base needs"));
}

TEST_F(Checker, FindsAnUnreachableHandle) {
  std::string yaml = kitchen_.yaml;
  // Raise the task cabinet by 0.5 m.
  const SceneElement* task = kitchen_.scene.FindElement(kTaskWallCabinet);
  const size_t line = yaml.find("{name: task_wall_cabinet");
  ASSERT_NE(line, std::string::npos);
  const size_t xyz = yaml.find("xyz: [", line);
  const size_t end = yaml.find(']', xyz);
  const Eigen::Vector3d p = task->X_WE.translation();
  std::ostringstream repl;
  repl << "xyz: [" << p.x() << ", " << p.y() << ", " << p.z() + 0.5;
  yaml.replace(xyz, end - xyz, repl.str());
  ASSERT_OK_AND_ASSIGN(const SceneDescription raised,
                       ParseScene(yaml, ProjectFile("configs/scenes"), "raised.yaml"));
  const auto problems = CheckKitchen(raised, kitchen_.targets);
  ASSERT_FALSE(problems.empty());
  EXPECT_TRUE(std::any_of(problems.begin(), problems.end(), [](const KitchenProblem& p) {
    return p.kind == KitchenProblem::Kind::kReach && p.element == kTaskWallCabinet;
  })) << Describe(problems);
}

// A low fence across the whole level-4 room between the west run's drawer
// and the north run: it touches no approach region but cuts the floor.
TEST(CheckerConnectivity, FindsACutFloor) {
  ASSERT_OK_AND_ASSIGN(const GeneratedKitchen k, GenerateKitchen(Options(4, 0)));
  double north_min = 1e9, west_max = -1e9;
  std::string west_drawer;  // the west run's drawer (its name depends on the run's shuffle)
  for (const auto& t : k.targets) {
    const SceneElement* e = k.scene.FindElement(t.element);
    if (HasTag(*e, "run_north")) north_min = std::min(north_min, t.approach_region.min().y());
    if (HasTag(*e, "run_west")) {
      west_max = std::max(west_max, t.approach_region.max().y());
      west_drawer = t.element;
    }
  }
  ASSERT_FALSE(west_drawer.empty());
  ASSERT_LT(west_max + 0.1, north_min);
  ASSERT_TRUE(CheckKitchen(k.scene, k.targets).empty());
  const Eigen::AlignedBox3d floor = *ElementBounds(k.scene, "floor");
  const auto problems =
      CheckKitchen(WithExtra(k, BoxLine("fence", {floor.sizes().x() - 0.2, 0.04, 0.2},
                                        {0, (west_max + north_min) / 2, 0.1})),
                   k.targets);
  EXPECT_TRUE(std::any_of(problems.begin(), problems.end(), [&](const KitchenProblem& p) {
    return p.kind == KitchenProblem::Kind::kConnectivity && p.element == west_drawer &&
           p.other == kTaskWallCabinet;
  })) << Describe(problems);
  for (const auto& p : problems) EXPECT_NE(p.kind, KitchenProblem::Kind::kApproach) << p.message;
}

TEST_F(Checker, FindsAMissingTarget) {
  std::vector<KitchenTarget> targets = kitchen_.targets;
  targets[0].element = "nothing_here";
  const auto problems = CheckKitchen(kitchen_.scene, targets);
  ASSERT_FALSE(problems.empty());
  EXPECT_EQ(problems[0].kind, KitchenProblem::Kind::kTarget);
}

// ---------------------------------------------------------------- references

// SweptBounds (own FK over the moving links) against ElementBounds of the
// whole element at 2000 joint values: the union of the latter is the swept
// box united with the (fixed) carcass.
TEST(SweptBounds, MatchesElementBoundsOverTheJointRange) {
  for (const std::string object : {"wall_cabinet", "base_cabinet_drawer", "dishwasher", "fridge"}) {
    SCOPED_TRACE(object);
    const std::string yaml = "name: s\nelements:\n  - {name: o, type: object, config: ../objects/" +
                             object + ".yaml, xyz: [0.3, -0.2, 0.1], rpy: [0, 0, 0.7]}\n";
    ASSERT_OK_AND_ASSIGN(SceneDescription scene,
                         ParseScene(yaml, ProjectFile("configs/scenes"), "s"));
    const std::string joint = scene.elements[0].object->task_joints[0];
    const JointDescription* j = scene.elements[0].object->tree.FindJoint(joint);
    ASSERT_OK_AND_ASSIGN(const Eigen::AlignedBox3d closed, ElementBounds(scene, "o"));
    ASSERT_OK_AND_ASSIGN(Eigen::AlignedBox3d swept, SweptBounds(scene, "o", joint, 48));
    Eigen::AlignedBox3d reference;
    for (int i = 0; i <= 2000; ++i) {
      scene.elements[0].joint_values[joint] =
          j->limits->lower + (j->limits->upper - j->limits->lower) * i / 2000.0;
      ASSERT_OK_AND_ASSIGN(const Eigen::AlignedBox3d b, ElementBounds(scene, "o"));
      reference.extend(b);
    }
    swept.extend(closed);
    EXPECT_LT((swept.min() - reference.min()).cwiseAbs().maxCoeff(), 5e-4);
    EXPECT_LT((swept.max() - reference.max()).cwiseAbs().maxCoeff(), 5e-4);
    // The sweep really leaves the closed AABB.
    EXPECT_GT(reference.volume(), closed.volume() * 1.2);
  }
}

TEST(SweptBounds, Errors) {
  ASSERT_OK_AND_ASSIGN(
      const SceneDescription scene,
      ParseScene("name: s\nelements:\n  - {name: b, type: box, size: [1, 1, 1], xyz: [0, 0, 0]}\n"
                 "  - {name: o, type: object, config: ../objects/fridge.yaml, xyz: [3, 0, 0]}\n",
                 ProjectFile("configs/scenes"), "s"));
  EXPECT_THAT(SweptBounds(scene, "x", "door_joint"),
              StatusIs(absl::StatusCode::kNotFound, HasSubstr("no element")));
  EXPECT_THAT(SweptBounds(scene, "b", "door_joint"),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("not an object")));
  EXPECT_THAT(SweptBounds(scene, "o", "hinge"),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("hinge")));
}

// Level 1 has a floor, one wall and one counter box: its free floor area is
// floor − wall strip − counter footprint, up to the grid's edge error.
TEST(FreeFloorArea, MatchesTheAnalyticAreaOfLevelOne) {
  for (uint64_t seed : kSeeds) {
    ASSERT_OK_AND_ASSIGN(const GeneratedKitchen k, GenerateKitchen(Options(1, seed)));
    double expected = 0, perimeter = 0;
    for (const auto& e : k.scene.elements) {
      if (e.type != SceneElement::Type::kBox) continue;
      ASSERT_OK_AND_ASSIGN(const Eigen::AlignedBox3d b, ElementBounds(k.scene, e.name));
      const double area = b.sizes().x() * b.sizes().y();
      expected += HasTag(e, "floor") ? area : -area;
      perimeter += 2 * (b.sizes().x() + b.sizes().y());
    }
    // Each cell centre decides a 5 cm cell: ≤ 2.5 cm of error along every edge.
    EXPECT_NEAR(k.free_floor_area, expected, 0.025 * perimeter) << "seed " << seed;
    EXPECT_NEAR(FreeFloorArea(k.scene, 0.4, 0.01), expected, 0.005 * perimeter) << "seed " << seed;
  }
}

}  // namespace
}  // namespace automoma
