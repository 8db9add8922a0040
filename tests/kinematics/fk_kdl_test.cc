// Forward kinematics of every link, and link-origin Jacobians, against
// orocos KDL built from the same URDF by the test's own urdfdom → KDL
// conversion (kdl_reference.h), on random configurations with fixed seeds.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <kdl/jacobian.hpp>
#include <kdl/treefksolverpos_recursive.hpp>
#include <kdl/treejnttojacsolver.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>

#include "engine/kinematics/model.h"
#include "engine/kinematics/urdf_loader.h"
#include "tests/common/assets.h"
#include "tests/common/status_matchers.h"
#include "tests/kinematics/kdl_reference.h"

namespace automoma {
namespace {

using ::automoma::testing::BuildKdlReference;
using ::automoma::testing::KdlJointArray;
using ::automoma::testing::KdlReference;

constexpr double kTolerance = 1e-9;
constexpr int kConfigurations = 25;

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Uniform in [lower, upper]; continuous joints in [-2π, 2π].
Eigen::VectorXd RandomConfiguration(const Model& model, std::mt19937& rng) {
  Eigen::VectorXd q(model.num_dofs);
  for (int d = 0; d < model.num_dofs; ++d) {
    double lo = model.lower[d], hi = model.upper[d];
    if (!std::isfinite(lo)) lo = -2 * std::numbers::pi;
    if (!std::isfinite(hi)) hi = 2 * std::numbers::pi;
    q[d] = std::uniform_real_distribution<double>(lo, hi)(rng);
  }
  return q;
}

Eigen::Isometry3d FromKdl(const KDL::Frame& F) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) X.linear()(r, c) = F.M(r, c);
    X.translation()[r] = F.p[r];
  }
  return X;
}

double PoseError(const Eigen::Isometry3d& A, const Eigen::Isometry3d& B) {
  return std::max((A.linear() - B.linear()).cwiseAbs().maxCoeff(),
                  (A.translation() - B.translation()).cwiseAbs().maxCoeff());
}

struct Asset {
  std::string label;
  std::string path;    // absolute
  bool shared = true;  // below the shared asset folder (skip when absent)
};

void PrintTo(const Asset& a, std::ostream* os) { *os << a.label; }

std::string PrintAsset(const ::testing::TestParamInfo<Asset>& info) { return info.param.label; }

class FkAgainstKdlTest : public ::testing::TestWithParam<Asset> {
 protected:
  void SetUp() override {
    if (GetParam().shared) SKIP_WITHOUT_SHARED_ASSETS();
    if (!std::filesystem::exists(GetParam().path))
      GTEST_SKIP() << GetParam().path << " does not exist";
    UrdfLoadOptions options;
    options.missing_mesh =
        MissingMeshPolicy::kWarn;  // visual meshes were not copied with the assets
    ASSERT_OK_AND_ASSIGN(tree_, LoadUrdfFile(GetParam().path, options));
    ASSERT_OK_AND_ASSIGN(model_, CompileModel(tree_));
    std::string error;
    ASSERT_TRUE(BuildKdlReference(ReadFile(GetParam().path), kdl_, error)) << error;
  }

  std::map<std::string, double> JointValues(const Eigen::VectorXd& q) const {
    std::map<std::string, double> values;
    for (int d = 0; d < model_.num_dofs; ++d) values[model_.dof_names[d]] = q[d];
    return values;
  }

  KinematicTree tree_;
  Model model_;
  KdlReference kdl_;
};

TEST_P(FkAgainstKdlTest, SameLinksAndDofs) {
  std::vector<std::string> ours = model_.link_names, theirs = kdl_.links;
  std::sort(ours.begin(), ours.end());
  std::sort(theirs.begin(), theirs.end());
  EXPECT_EQ(ours, theirs);
  EXPECT_EQ(model_.link_names[0], kdl_.root);
  // Every non-fixed, non-mimic KDL joint is a DoF of ours and vice versa.
  std::vector<std::string> kdl_dofs;
  for (const auto& [joint, index] : kdl_.q_nr) {
    if (!kdl_.mimic.contains(joint)) kdl_dofs.push_back(joint);
  }
  std::vector<std::string> our_dofs = model_.dof_names;
  std::sort(our_dofs.begin(), our_dofs.end());
  EXPECT_EQ(our_dofs, kdl_dofs);
}

TEST_P(FkAgainstKdlTest, EveryLinkPoseMatchesKdl) {
  KDL::TreeFkSolverPos_recursive kdl_fk(kdl_.tree);
  Data data(model_);
  std::mt19937 rng(20240611);
  // A non-trivial base pose X_WB, applied to KDL's result by hand.
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  X_WB.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  X_WB.translation() = Eigen::Vector3d(0.3, -1.2, 0.5);
  double worst = 0.0;
  for (int sample = 0; sample < kConfigurations; ++sample) {
    const Eigen::VectorXd q = RandomConfiguration(model_, rng);
    const bool with_base = sample % 2 == 1;
    ForwardKinematics(model_, data, q, with_base ? X_WB : Eigen::Isometry3d::Identity());
    const KDL::JntArray q_kdl = KdlJointArray(kdl_, JointValues(q));
    for (int i = 0; i < model_.num_links; ++i) {
      KDL::Frame F;
      ASSERT_GE(kdl_fk.JntToCart(q_kdl, F, model_.link_names[i]), 0) << model_.link_names[i];
      const Eigen::Isometry3d expected = with_base ? X_WB * FromKdl(F) : FromKdl(F);
      const double error = PoseError(data.X_WL[i], expected);
      worst = std::max(worst, error);
      EXPECT_LT(error, kTolerance) << "link " << model_.link_names[i] << ", sample " << sample;
    }
  }
  std::ostringstream os;
  os << std::scientific << worst << " over " << model_.num_links << " links, " << model_.num_dofs
     << " dofs";
  RecordProperty("worst_pose_error", os.str());
}

// Link-origin Jacobians against KDL's tree Jacobian (reference point at the
// segment tip = link origin, expressed in the root frame). Mimic columns are
// folded into their master's column by the multiplier, as ours are.
TEST_P(FkAgainstKdlTest, LinkJacobiansMatchKdl) {
  KDL::TreeJntToJacSolver kdl_jac(kdl_.tree);
  Data data(model_);
  Matrix6Xd J(6, model_.num_dofs);
  std::mt19937 rng(7);
  // Chain multipliers of mimic joints down to their root master.
  auto master_and_multiplier = [&](std::string joint) {
    double m = 1.0;
    while (kdl_.mimic.contains(joint)) {
      m *= kdl_.mimic.at(joint).multiplier;
      joint = kdl_.mimic.at(joint).master;
    }
    return std::make_pair(joint, m);
  };
  for (int sample = 0; sample < 5; ++sample) {
    const Eigen::VectorXd q = RandomConfiguration(model_, rng);
    ForwardKinematics(model_, data, q);
    const KDL::JntArray q_kdl = KdlJointArray(kdl_, JointValues(q));
    for (int i = 0; i < model_.num_links; ++i) {
      KDL::Jacobian jac(kdl_.tree.getNrOfJoints());
      ASSERT_GE(kdl_jac.JntToJac(q_kdl, jac, model_.link_names[i]), 0);
      Matrix6Xd expected = Matrix6Xd::Zero(6, model_.num_dofs);
      for (const auto& [joint, index] : kdl_.q_nr) {
        const auto [master, multiplier] = master_and_multiplier(joint);
        const int d = model_.DofIndex(master);
        ASSERT_GE(d, 0) << master;
        for (int r = 0; r < 6; ++r) expected(r, d) += multiplier * jac(r, index);
      }
      PointJacobian(model_, data, i, Eigen::Vector3d::Zero(), J);
      EXPECT_LT((J - expected).cwiseAbs().maxCoeff(), kTolerance)
          << "link " << model_.link_names[i];
    }
  }
}

std::vector<Asset> Assets() {
  const auto shared = [](const std::string& label, const std::string& relative) {
    return Asset{label, ::automoma::testing::SharedAsset(relative), true};
  };
  std::vector<Asset> assets = {
      shared("franka_panda", "franka_panda_curobo/franka_panda.urdf"),
      shared("franka_panda_mobile_xy_tz", "franka_panda_curobo/franka_panda_mobile_xy_tz.urdf"),
      shared("panda_moveit",
             "panda_moveit_resources/moveit_resources_panda_description/urdf/panda.urdf"),
      shared("summit_xls", "summit_xls_robotnik/summit_xl_description/robots/summit_xls_std.urdf"),
      shared("sektion_cabinet",
             "sektion_cabinet_isaacgymenvs/sektion_cabinet_model/urdf/sektion_cabinet.urdf"),
      shared("sektion_cabinet_2",
             "sektion_cabinet_isaacgymenvs/sektion_cabinet_model/urdf/sektion_cabinet_2.urdf"),
      shared("kitchen_counter", "habitat_replicacad_test/kitchen_counter/kitchen_counter.urdf"),
  };
  // The project's own assets (configs/), always present.
  const auto project = [](const std::string& label, const std::string& relative) {
    return Asset{label, ::automoma::testing::ProjectFile(relative), false};
  };
  for (const Asset& a : {project("summit_franka", "configs/robots/summit_franka.urdf"),
                         project("lifter7", "configs/robots/lifter7.urdf"),
                         project("wall_cabinet", "configs/objects/wall_cabinet.urdf"),
                         project("base_cabinet_drawer", "configs/objects/base_cabinet_drawer.urdf"),
                         project("dishwasher", "configs/objects/dishwasher.urdf"),
                         project("fridge", "configs/objects/fridge.urdf")}) {
    assets.push_back(a);
  }
  return assets;
}

INSTANTIATE_TEST_SUITE_P(Assets, FkAgainstKdlTest, ::testing::ValuesIn(Assets()), PrintAsset);

// Guard against the parametrized suite silently testing nothing: when the
// shared assets exist, each of them must load (its own cases above compare).
TEST(FkAgainstKdlAssetsTest, AllSharedAssetsPresentWhenFolderIs) {
  SKIP_WITHOUT_SHARED_ASSETS();
  for (const Asset& a : Assets()) {
    if (a.shared) {
      EXPECT_TRUE(std::filesystem::exists(a.path)) << a.path;
    }
  }
}

TEST(FkAgainstKdlAssetsTest, ProjectAssetsPresent) {
  for (const Asset& a : Assets()) {
    if (!a.shared) {
      EXPECT_TRUE(std::filesystem::exists(a.path)) << a.path;
    }
  }
}

}  // namespace
}  // namespace automoma
