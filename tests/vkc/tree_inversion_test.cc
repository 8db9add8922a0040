// Tree-level tests of InvertTree against an independent tree walk (TreeFk):
// the inverted tree, placed at the grasped link's original world pose,
// reproduces every link and geometry pose of the original object.

#include "engine/vkc/tree_inversion.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <random>

#include "tests/common/status_matchers.h"
#include "tests/vkc/vkc_test_util.h"

namespace automoma {
namespace {

using ::automoma::testing::MakeTestCabinet;
using ::automoma::testing::PoseError;
using ::automoma::testing::RandomJointValues;
using ::automoma::testing::RandomPose;
using ::automoma::testing::StatusIs;
using ::automoma::testing::TreeFk;
using ::testing::HasSubstr;
using Convention = InversionOptions::Convention;

constexpr double kTol = 1e-9;

// Values in the inverted tree's convention (mimic joints follow by TreeFk).
std::map<std::string, double> ToInverted(const InvertedTree& inv,
                                         const std::map<std::string, double>& values) {
  std::map<std::string, double> out;
  for (const auto& [name, v] : values) out[name] = inv.Sign(name) * v;
  return out;
}

const JointDescription& FindJoint(const KinematicTree& t, const std::string& name) {
  for (const JointDescription& j : t.joints) {
    if (j.name == name) return j;
  }
  ADD_FAILURE() << "no joint " << name;
  return t.joints.front();
}

const LinkDescription& FindLink(const KinematicTree& t, const std::string& name) {
  for (const LinkDescription& l : t.links) {
    if (l.name == name) return l;
  }
  ADD_FAILURE() << "no link " << name;
  return t.links.front();
}

// Checks every link, visual, collision and inertial world pose.
void ExpectSamePoses(const KinematicTree& original, const std::map<std::string, double>& values,
                     const Eigen::Isometry3d& X_WO, const InvertedTree& inv) {
  const auto orig = TreeFk(original, X_WO, values);
  const std::string& root = inv.tree.root_link;
  const auto mapped = TreeFk(inv.tree, orig.at(root), ToInverted(inv, values));
  ASSERT_EQ(mapped.size(), original.links.size());
  for (const LinkDescription& link : original.links) {
    const Eigen::Isometry3d X_WL = mapped.at(link.name) * inv.X_NewOld.at(link.name);
    EXPECT_LT(PoseError(X_WL, orig.at(link.name)), kTol) << "link " << link.name;
    const LinkDescription& new_link = FindLink(inv.tree, link.name);
    ASSERT_EQ(new_link.visuals.size(), link.visuals.size());
    ASSERT_EQ(new_link.collisions.size(), link.collisions.size());
    for (size_t i = 0; i < link.visuals.size(); ++i) {
      EXPECT_LT(PoseError(mapped.at(link.name) * new_link.visuals[i].X_LG,
                          orig.at(link.name) * link.visuals[i].X_LG),
                kTol)
          << "visual " << i << " of " << link.name;
    }
    for (size_t i = 0; i < link.collisions.size(); ++i) {
      EXPECT_LT(PoseError(mapped.at(link.name) * new_link.collisions[i].X_LG,
                          orig.at(link.name) * link.collisions[i].X_LG),
                kTol)
          << "collision " << i << " of " << link.name;
    }
    ASSERT_EQ(new_link.inertial.has_value(), link.inertial.has_value());
    if (link.inertial.has_value()) {
      EXPECT_LT(PoseError(mapped.at(link.name) * new_link.inertial->X_LI,
                          orig.at(link.name) * link.inertial->X_LI),
                kTol)
          << "inertial of " << link.name;
    }
  }
}

class InvertTreeTest : public ::testing::TestWithParam<std::tuple<std::string, Convention>> {};

TEST_P(InvertTreeTest, ReproducesEveryLinkAndGeometryPose) {
  const auto& [grasp, convention] = GetParam();
  const KinematicTree cabinet = MakeTestCabinet();
  ASSERT_OK_AND_ASSIGN(const InvertedTree inv, InvertTree(cabinet, grasp, {convention}));
  EXPECT_EQ(inv.tree.root_link, grasp);
  EXPECT_EQ(inv.old_root_link, "body");
  std::mt19937 rng(7);
  for (int trial = 0; trial < 25; ++trial) {
    const auto values = RandomJointValues(cabinet, rng);
    ExpectSamePoses(cabinet, values, RandomPose(rng, 2.0), inv);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Grasps, InvertTreeTest,
    ::testing::Combine(::testing::Values("handle", "door", "slider", "anchor", "knob", "latch",
                                         "drawer_handle", "body"),
                       ::testing::Values(Convention::kNegateAxis, Convention::kNegateValue)),
    [](const auto& info) {
      return std::get<0>(info.param) +
             (std::get<1>(info.param) == Convention::kNegateAxis ? "_NegateAxis" : "_NegateValue");
    });

TEST(InvertTree, PathJointsSwapEndsAndRecordSigns) {
  const KinematicTree cabinet = MakeTestCabinet();
  for (Convention convention : {Convention::kNegateAxis, Convention::kNegateValue}) {
    ASSERT_OK_AND_ASSIGN(const InvertedTree inv, InvertTree(cabinet, "handle", {convention}));
    EXPECT_THAT(inv.path_joints,
                ::testing::ElementsAre("anchor_fixed", "door_shift", "door_hinge", "handle_fixed"));
    const bool negate_value = convention == Convention::kNegateValue;
    for (const std::string& name : inv.path_joints) {
      const JointDescription& old_j = FindJoint(cabinet, name);
      const JointDescription& new_j = FindJoint(inv.tree, name);
      EXPECT_EQ(new_j.parent_link, old_j.child_link) << name;
      EXPECT_EQ(new_j.child_link, old_j.parent_link) << name;
      if (old_j.type == JointType::kFixed) {
        EXPECT_EQ(inv.Sign(name), 1.0);
        continue;
      }
      EXPECT_EQ(inv.Sign(name), negate_value ? -1.0 : 1.0) << name;
      EXPECT_TRUE(new_j.axis.isApprox(negate_value ? old_j.axis : Eigen::Vector3d(-old_j.axis)))
          << name;
      EXPECT_EQ(new_j.limits->lower, negate_value ? -old_j.limits->upper : old_j.limits->lower)
          << name;
      EXPECT_EQ(new_j.limits->upper, negate_value ? -old_j.limits->lower : old_j.limits->upper)
          << name;
    }
    // The first joint walked from the new root gets the identity origin; the
    // others the inverse of the next path joint's old origin.
    EXPECT_TRUE(FindJoint(inv.tree, "handle_fixed").X_PJ.isApprox(Eigen::Isometry3d::Identity()));
    EXPECT_TRUE(FindJoint(inv.tree, "door_hinge")
                    .X_PJ.isApprox(FindJoint(cabinet, "handle_fixed").X_PJ.inverse()));
    EXPECT_TRUE(FindJoint(inv.tree, "anchor_fixed")
                    .X_PJ.isApprox(FindJoint(cabinet, "door_shift").X_PJ.inverse()));
    // The mimic on the path keeps its meaning: q'_m = (s_m s_s c) q'_s + s_m d.
    const Mimic& mimic = *FindJoint(inv.tree, "door_shift").mimic;
    EXPECT_EQ(mimic.joint, "door_hinge");
    EXPECT_DOUBLE_EQ(mimic.multiplier, -0.009554);
    EXPECT_DOUBLE_EQ(mimic.offset, negate_value ? -0.001 : 0.001);
    // Off-path joints keep their sign and kind.
    EXPECT_EQ(inv.Sign("drawer_slide"), 1.0);
    EXPECT_EQ(FindJoint(inv.tree, "drawer_slide").parent_link, "body");
    // The old root's original frame sits at the inverse of its old child joint's origin.
    EXPECT_TRUE(inv.X_OldRootNewOld().isApprox(FindJoint(cabinet, "anchor_fixed").X_PJ.inverse()));
    EXPECT_TRUE(inv.X_NewOld.at("handle").isApprox(Eigen::Isometry3d::Identity()));
    EXPECT_TRUE(inv.X_NewOld.at("drawer").isApprox(Eigen::Isometry3d::Identity()));
  }
}

TEST(InvertTree, OutputIsRootedDepthFirst) {
  ASSERT_OK_AND_ASSIGN(const InvertedTree inv, InvertTree(MakeTestCabinet(), "handle"));
  EXPECT_EQ(inv.tree.links.front().name, "handle");
  std::map<std::string, int> position;
  for (size_t i = 0; i < inv.tree.links.size(); ++i)
    position[inv.tree.links[i].name] = static_cast<int>(i);
  std::map<std::string, int> parents;
  for (const JointDescription& j : inv.tree.joints) {
    EXPECT_LT(position.at(j.parent_link), position.at(j.child_link)) << j.name;
    ++parents[j.child_link];
  }
  EXPECT_EQ(parents.size(), inv.tree.links.size() - 1);
  EXPECT_FALSE(parents.contains("handle"));
  for (const auto& [link, n] : parents) EXPECT_EQ(n, 1) << link;
}

TEST(InvertTree, AtOldRootIsIdentity) {
  const KinematicTree cabinet = MakeTestCabinet();
  ASSERT_OK_AND_ASSIGN(const InvertedTree inv, InvertTree(cabinet, "body"));
  EXPECT_TRUE(inv.path_joints.empty());
  for (const JointDescription& j : cabinet.joints) {
    const JointDescription& n = FindJoint(inv.tree, j.name);
    EXPECT_EQ(n.parent_link, j.parent_link);
    EXPECT_TRUE(n.X_PJ.isApprox(j.X_PJ));
    EXPECT_TRUE(n.axis.isApprox(j.axis));
  }
}

TEST(InvertTree, InvertingBackRestoresTheOriginal) {
  const KinematicTree cabinet = MakeTestCabinet();
  for (Convention convention : {Convention::kNegateAxis, Convention::kNegateValue}) {
    ASSERT_OK_AND_ASSIGN(const InvertedTree once, InvertTree(cabinet, "knob", {convention}));
    ASSERT_OK_AND_ASSIGN(const InvertedTree twice, InvertTree(once.tree, "body", {convention}));
    std::mt19937 rng(11);
    for (int trial = 0; trial < 10; ++trial) {
      const auto values = RandomJointValues(cabinet, rng);
      const auto orig = TreeFk(cabinet, Eigen::Isometry3d::Identity(), values);
      std::map<std::string, double> v2;
      for (const auto& [name, v] : values) v2[name] = twice.Sign(name) * once.Sign(name) * v;
      // Rooted at body again; its new frame differs from the original by X_NewOld(once) ∘ X_NewOld(twice).
      const Eigen::Isometry3d X_W_body_new =
          orig.at("body") * (twice.X_NewOld.at("body") * once.X_NewOld.at("body")).inverse();
      const auto back = TreeFk(twice.tree, X_W_body_new, v2);
      for (const LinkDescription& link : cabinet.links) {
        const Eigen::Isometry3d X_NewOld =
            twice.X_NewOld.at(link.name) * once.X_NewOld.at(link.name);
        EXPECT_LT(PoseError(back.at(link.name) * X_NewOld, orig.at(link.name)), kTol) << link.name;
      }
    }
    for (const JointDescription& j : cabinet.joints) {
      const JointDescription& n = FindJoint(twice.tree, j.name);
      EXPECT_EQ(n.parent_link, j.parent_link) << j.name;
      EXPECT_EQ(n.child_link, j.child_link) << j.name;
      if (j.limits.has_value()) {
        EXPECT_EQ(n.limits->lower, j.limits->lower) << j.name;
        EXPECT_EQ(n.limits->upper, j.limits->upper) << j.name;
      }
    }
  }
}

TEST(InvertTree, Errors) {
  const KinematicTree cabinet = MakeTestCabinet();
  EXPECT_THAT(InvertTree(cabinet, "ghost"),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("link 'ghost' is not a link of object 'test_cabinet'")));

  KinematicTree duplicate = cabinet;
  duplicate.links.push_back(duplicate.links[1]);
  EXPECT_THAT(InvertTree(duplicate, "handle"), StatusIs(absl::StatusCode::kInvalidArgument,
                                                        HasSubstr("duplicate link name 'anchor'")));

  KinematicTree dangling = cabinet;
  dangling.joints[3].child_link = "nowhere";
  EXPECT_THAT(InvertTree(dangling, "door"),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("joint 'handle_fixed' names unknown link 'nowhere'")));

  KinematicTree two_parents = cabinet;
  two_parents.joints[4].child_link = "door";  // latch_joint now also parents door
  EXPECT_THAT(InvertTree(two_parents, "handle"),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("link 'door' is the child of two joints")));

  KinematicTree cycle = cabinet;  // anchor ↔ slider loop, detached from body
  cycle.joints[0].parent_link = "slider";
  EXPECT_THAT(InvertTree(cycle, "handle"),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("not reachable from the root (kinematic cycle)")));

  KinematicTree bad_root = cabinet;
  bad_root.root_link = "attic";
  EXPECT_THAT(
      InvertTree(bad_root, "handle"),
      StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("root link 'attic' is not a link")));
}

}  // namespace
}  // namespace automoma
