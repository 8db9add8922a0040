// Self-collision tables: adjacency through fixed joints, cuRobo ignore lists,
// MoveIt SRDF import (and its errors), always-colliding detection on a robot
// built for it, the pair table against a brute-force count.

#include "engine/collision/self_collision.h"

#include <gmock/gmock.h>
#include <cstdio>
#include <gtest/gtest.h>

#include "engine/collision/sphere_model.h"
#include "engine/kinematics/robot.h"
#include "engine/kinematics/urdf_loader.h"
#include "tests/collision/collision_test_util.h"
#include "tests/common/assets.h"
#include "tests/common/status_matchers.h"

namespace automoma::collision {
namespace {

using ::automoma::testing::StatusIs;
using ::testing::HasSubstr;

struct Loaded {
  KinematicTree tree;
  Model model;
};

absl::StatusOr<Loaded> Load(const std::string& urdf_text) {
  Loaded l;
  auto tree = LoadUrdfString(urdf_text, "");
  if (!tree.ok()) return tree.status();
  l.tree = *tree;
  auto model = CompileModel(l.tree);
  if (!model.ok()) return model.status();
  l.model = *model;
  return l;
}

int Link(const Model& m, const char* name) {
  const int l = m.LinkIndex(name);
  EXPECT_GE(l, 0) << name;
  return l;
}

TEST(AdjacentLinkMask, ReachesThroughFixedJointsOnTheFranka) {
  SKIP_WITHOUT_SHARED_ASSETS();
  UrdfLoadOptions o;
  o.load_visuals = false;
  ASSERT_OK_AND_ASSIGN(const KinematicTree tree, LoadUrdfFile(testing::FrankaUrdf(), o));
  ASSERT_OK_AND_ASSIGN(const Model model, CompileModel(tree));
  const LinkPairMask mask = AdjacentLinkMask(model);
  auto reason = [&](const char* a, const char* b) {
    return mask.reason(Link(model, a), Link(model, b));
  };
  EXPECT_EQ(reason("panda_link0", "panda_link1"), IgnoreReason::kAdjacent);  // parent-child
  EXPECT_EQ(reason("base_link", "panda_link1"),
            IgnoreReason::kAdjacent);  // base_link -fixed- link0 -rev- link1
  EXPECT_EQ(reason("panda_link6", "panda_hand"),
            IgnoreReason::kAdjacent);  // link7 -fixed- link8 -fixed- hand
  EXPECT_EQ(reason("panda_link7", "panda_hand"), IgnoreReason::kAdjacent);  // same rigid body
  EXPECT_EQ(reason("panda_hand", "panda_leftfinger"), IgnoreReason::kAdjacent);
  EXPECT_EQ(reason("panda_link0", "panda_link2"), IgnoreReason::kNone);
  EXPECT_EQ(reason("panda_link5", "panda_hand"), IgnoreReason::kNone);  // two movable joints apart
  EXPECT_EQ(reason("panda_leftfinger", "panda_rightfinger"), IgnoreReason::kNone);  // siblings
  EXPECT_TRUE(mask.ignored(3, 3));
}

TEST(AdjacentLinkMask, LockedJointsCountAsFixed) {
  ASSERT_OK_AND_ASSIGN(const RobotDescription robot, LoadRobotConfig(testing::SummitFrankaYaml()));
  const LinkPairMask mask = AdjacentLinkMask(robot.model);
  const Model& m = robot.model;
  // Wheels are locked: same rigid body as the chassis and panda_link0.
  EXPECT_EQ(mask.reason(Link(m, "front_left_wheel_link"), Link(m, "rear_right_wheel_link")),
            IgnoreReason::kAdjacent);
  EXPECT_EQ(mask.reason(Link(m, "front_left_wheel_link"), Link(m, "panda_link1")),
            IgnoreReason::kAdjacent);
  EXPECT_EQ(mask.reason(Link(m, "base_link"), Link(m, "panda_link2")), IgnoreReason::kNone);
  // Fingers locked at 0.04: one body with the hand, adjacent to link6.
  EXPECT_EQ(mask.reason(Link(m, "panda_leftfinger"), Link(m, "panda_rightfinger")),
            IgnoreReason::kAdjacent);
  EXPECT_EQ(mask.reason(Link(m, "panda_link6"), Link(m, "panda_rightfinger")),
            IgnoreReason::kAdjacent);
}

TEST(SelfCollisionModel, CuroboIgnoreListOnTheFranka) {
  SKIP_WITHOUT_SHARED_ASSETS();
  UrdfLoadOptions o;
  o.load_visuals = false;
  ASSERT_OK_AND_ASSIGN(const KinematicTree tree, LoadUrdfFile(testing::FrankaUrdf(), o));
  ASSERT_OK_AND_ASSIGN(const Model model, CompileModel(tree));
  ASSERT_OK_AND_ASSIGN(const SphereConfig config, ReadCuroboSphereConfig(testing::FrankaYaml()));
  ASSERT_OK_AND_ASSIGN(const SphereModel spheres,
                       BuildSphereModel(model, &tree, &config, testing::NoFit()));
  SelfCollisionOptions options;
  options.always_colliding.num_samples = 0;
  const SelfCollisionModel self = BuildSelfCollisionModel(model, spheres, &config, {}, options);
  EXPECT_EQ(self.mask.reason(Link(model, "panda_link0"), Link(model, "panda_link2")),
            IgnoreReason::kConfig);
  EXPECT_EQ(self.mask.reason(Link(model, "panda_link5"), Link(model, "panda_hand")),
            IgnoreReason::kConfig);
  EXPECT_EQ(self.mask.reason(Link(model, "panda_leftfinger"), Link(model, "panda_rightfinger")),
            IgnoreReason::kConfig);
  EXPECT_EQ(self.mask.reason(Link(model, "panda_link0"), Link(model, "panda_link1")),
            IgnoreReason::kAdjacent);
  EXPECT_EQ(self.mask.reason(Link(model, "panda_link0"), Link(model, "panda_link5")),
            IgnoreReason::kNone);
  // attached_object is not in the URDF: reported, not fatal.
  EXPECT_THAT(self.warnings, ::testing::Contains(HasSubstr("'attached_object' is not a link")));
  // Pair table against brute force, buffers = sum of link buffers.
  int expected_pairs = 0;
  for (int i = 0; i < spheres.num_spheres; ++i) {
    for (int j = i + 1; j < spheres.num_spheres; ++j)
      expected_pairs += !self.mask.ignored(spheres.link[i], spheres.link[j]);
  }
  EXPECT_EQ(self.num_pairs(), expected_pairs);
  EXPECT_GT(self.num_pairs(), 0);
  const int link0 = Link(model, "panda_link0"), link5 = Link(model, "panda_link5");
  bool found = false;
  for (int p = 0; p < self.num_pairs(); ++p) {
    const int a = spheres.link[self.pair_a[p]], b = spheres.link[self.pair_b[p]];
    EXPECT_FALSE(self.mask.ignored(a, b));
    EXPECT_LT(self.pair_a[p], self.pair_b[p]);
    if (a == link0 && b == link5) {
      EXPECT_DOUBLE_EQ(self.pair_buffer[p], 0.1 + 0.0);
      found = true;
    }
  }
  EXPECT_TRUE(found);
}

constexpr char kSrdf[] = R"(<?xml version="1.0"?>
<robot name="panda">
  <group name="arm"><chain base_link="panda_link0" tip_link="panda_hand"/></group>
  <disable_collisions link1="panda_link0" link2="panda_link3" reason="Never"/>
  <disable_collisions link1="panda_link5" link2="panda_link7" reason="Default"/>
  <disable_collisions link1="panda_link2" link2="camera_mount" reason="Never"/>
</robot>
)";

TEST(Srdf, ImportsDisabledCollisions) {
  ASSERT_OK_AND_ASSIGN(const std::vector<DisabledCollision> entries,
                       ParseSrdfDisabledCollisions(kSrdf, "panda.srdf"));
  ASSERT_EQ(entries.size(), 3u);
  EXPECT_EQ(entries[0].link1, "panda_link0");
  EXPECT_EQ(entries[0].link2, "panda_link3");
  EXPECT_EQ(entries[0].reason, "Never");
  ASSERT_OK_AND_ASSIGN(const RobotDescription robot, LoadRobotConfig(testing::SummitFrankaYaml()));
  LinkPairMask mask = AdjacentLinkMask(robot.model);
  std::vector<std::string> warnings;
  IgnoreSrdfPairs(robot.model, entries, mask, &warnings);
  const Model& m = robot.model;
  EXPECT_EQ(mask.reason(Link(m, "panda_link3"), Link(m, "panda_link0")), IgnoreReason::kSrdf);
  EXPECT_EQ(mask.reason(Link(m, "panda_link5"), Link(m, "panda_link7")), IgnoreReason::kSrdf);
  // An adjacent pair keeps its first reason.
  IgnoreSrdfPairs(robot.model,
                  std::vector<DisabledCollision>{{"panda_link1", "panda_link2", "Adjacent"}}, mask);
  EXPECT_EQ(mask.reason(Link(m, "panda_link1"), Link(m, "panda_link2")), IgnoreReason::kAdjacent);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_THAT(warnings[0], HasSubstr("'camera_mount' is not a link"));
}

TEST(Srdf, Errors) {
  EXPECT_THAT(ParseSrdfDisabledCollisions("<robot><disable_collisions link1=\"a\"/>", "x.srdf"),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("x.srdf")));
  EXPECT_THAT(
      ParseSrdfDisabledCollisions("<robot>\n\n<disable_collisions link1=\"a\"/></robot>", "x.srdf"),
      StatusIs(absl::StatusCode::kInvalidArgument,
               HasSubstr("x.srdf:3: <disable_collisions> needs link1 and link2")));
  EXPECT_THAT(
      ParseSrdfDisabledCollisions("<robt/>", "x.srdf"),
      StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("root element must be <robot>")));
  EXPECT_THAT(ReadSrdfDisabledCollisions("/nonexistent/panda.srdf"),
              StatusIs(absl::StatusCode::kNotFound, HasSubstr("/nonexistent/panda.srdf")));
}

// base -j1(z)-> l1 -j2(z)-> l2 -j3(z)-> l3, all joints at the origin.
// base: a ball at the origin and a box at (0.3, 0, 0); l2: a ball at the
// origin (always inside base's ball, two movable joints away); l3: a ball
// at (0.3, 0, 0.0) that hits base's box only near zero total rotation.
constexpr char kSpinner[] = R"(<robot name="spinner">
  <link name="base">
    <collision><geometry><sphere radius="0.1"/></geometry></collision>
    <collision><origin xyz="0.3 0 0"/><geometry><box size="0.1 0.1 0.1"/></geometry></collision>
  </link>
  <link name="l1"/>
  <link name="l2"><collision><geometry><sphere radius="0.1"/></geometry></collision></link>
  <link name="l3"><collision><origin xyz="0.3 0 0"/><geometry><sphere radius="0.03"/></geometry></collision></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="j3" type="revolute"><parent link="l2"/><child link="l3"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
</robot>)";

TEST(AlwaysColliding, MarksOnlyPairsTouchingInEverySample) {
  ASSERT_OK_AND_ASSIGN(const Loaded r, Load(kSpinner));
  ASSERT_OK_AND_ASSIGN(const SphereModel spheres,
                       BuildSphereModel(r.model, &r.tree, nullptr, testing::Covering()));
  const int base = Link(r.model, "base"), l2 = Link(r.model, "l2"), l3 = Link(r.model, "l3");
  LinkPairMask mask = AdjacentLinkMask(r.model);
  EXPECT_FALSE(mask.ignored(base, l2));
  EXPECT_FALSE(mask.ignored(base, l3));
  EXPECT_TRUE(mask.ignored(l2, l3));
  const int marked = IgnoreAlwaysColliding(r.model, spheres, {.num_samples = 300}, mask);
  EXPECT_EQ(marked, 1);
  EXPECT_EQ(mask.reason(base, l2), IgnoreReason::kAlwaysColliding);
  EXPECT_EQ(mask.reason(base, l3), IgnoreReason::kNone);
  // The table then has base–l3 pairs only.
  const SelfCollisionModel self = MakeSelfCollisionModel(spheres, mask);
  ASSERT_GT(self.num_pairs(), 0);
  for (int p = 0; p < self.num_pairs(); ++p) {
    const int a = spheres.link[self.pair_a[p]], b = spheres.link[self.pair_b[p]];
    EXPECT_TRUE((a == base && b == l3) || (a == l3 && b == base));
  }
  // Turning detection off leaves the pair in.
  const SelfCollisionModel no_detect =
      BuildSelfCollisionModel(r.model, spheres, nullptr, {}, testing::WithSamples(0));
  EXPECT_EQ(no_detect.mask.reason(base, l2), IgnoreReason::kNone);
  // User pairs.
  SelfCollisionOptions user_options = testing::WithSamples(0);
  user_options.ignore_pairs = {{"base", "l3"}};
  const SelfCollisionModel user =
      BuildSelfCollisionModel(r.model, spheres, nullptr, {}, user_options);
  EXPECT_EQ(user.mask.reason(base, l3), IgnoreReason::kUser);
}

TEST(AlwaysColliding, SummitFrankaDefaultMaskIsDeterministic) {
  ASSERT_OK_AND_ASSIGN(const RobotDescription robot, LoadRobotConfig(testing::SummitFrankaYaml()));
  ASSERT_OK_AND_ASSIGN(const SphereModel spheres,
                       BuildSphereModel(robot.model, &robot.tree, nullptr, testing::Covering()));
  const SelfCollisionModel a = BuildSelfCollisionModel(robot.model, spheres, nullptr, {});
  const SelfCollisionModel b = BuildSelfCollisionModel(robot.model, spheres, nullptr, {});
  EXPECT_EQ(a.pair_a, b.pair_a);
  EXPECT_EQ(a.pair_b, b.pair_b);
  int always = 0;
  for (int i = 0; i < robot.model.num_links; ++i) {
    for (int j = i + 1; j < robot.model.num_links; ++j) {
      if (a.mask.reason(i, j) == IgnoreReason::kAlwaysColliding) {
        ++always;
        std::printf("[   INFO   ] always colliding: %s - %s\n", robot.model.link_names[i].c_str(),
                    robot.model.link_names[j].c_str());
      }
    }
  }
  std::printf(
      "[   INFO   ] summit_franka: %d spheres, %d self pairs, %d ignored link pairs (%d always "
      "colliding)\n",
      spheres.num_spheres, a.num_pairs(), a.mask.num_ignored(), always);
  EXPECT_GT(a.num_pairs(), 100);
}

}  // namespace
}  // namespace automoma::collision
