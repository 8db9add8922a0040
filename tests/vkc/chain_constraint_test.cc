// Chain constraint tests: the analytic Jacobian against central finite
// differences of the residual (fixed and planar, several VKCs, random states
// off the constraint manifold), the residual's meaning against known pose
// offsets, the drift at the grasp against an independent object FK from the
// placement (TreeFk), CloseChain's projection, and the absence of heap
// allocation in the hot path.

#include "engine/vkc/chain_constraint.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <random>

#include "engine/vkc/so3.h"
#include "tests/common/status_matchers.h"
#include "tests/common/vkc_tasks.h"
#include "tests/vkc/vkc_test_util.h"
#include "tests/common/malloc_counter.h"  // this binary counts malloc calls

namespace automoma {
namespace {

using ::automoma::testing::FloatingRobotIk;
using ::automoma::testing::MakeFloatingRobot;
using ::automoma::testing::MakeTestCabinet;
using ::automoma::testing::Pose;
using ::automoma::testing::RandomJointValues;
using ::automoma::testing::RandomPose;
using ::automoma::testing::TreeFk;

VkcRobot Robot() {
  VkcRobot robot;
  robot.tree = MakeFloatingRobot().tree;
  robot.end_effector_link = "tcp";
  robot.locked_joints = {{"finger_a_joint", 0.01}};
  return robot;
}

Vkc Build(const std::string& grasp, std::vector<std::string> task_joints,
          ChainConstraint constraint, const Eigen::Isometry3d& X_WO,
          InversionOptions::Convention convention) {
  const VkcTask task = ::automoma::testing::SyntheticVkcTask(
      grasp, std::move(task_joints), {{"latch_joint", 0.2}, {"drawer_slide", 0.1}}, X_WO,
      Pose({0.01, 0.0, 0.1}, {3.0, 0.1, -0.2}), constraint);
  VkcOptions options;
  options.inversion.convention = convention;
  auto vkc = BuildVkc(Robot(), MakeTestCabinet(), task, options);
  EXPECT_TRUE(vkc.ok()) << vkc.status();
  return *std::move(vkc);
}

// max |J − J_fd| / max(1, max |J_fd|), J_fd by central differences, step h.
double JacobianError(const Vkc& vkc, const Eigen::VectorXd& x, double h = 1e-6) {
  ChainWorkspace ws(vkc);
  const int m = vkc.num_residuals(), n = vkc.num_dofs();
  Eigen::VectorXd r(m), rp(m), rm(m);
  Eigen::MatrixXd J(m, n), J_fd(m, n);
  ChainResidual(vkc, ws, x, r, J);
  for (int i = 0; i < n; ++i) {
    Eigen::VectorXd xp = x, xm = x;
    xp[i] += h;
    xm[i] -= h;
    ChainResidual(vkc, ws, xp, rp);
    ChainResidual(vkc, ws, xm, rm);
    J_fd.col(i) = (rp - rm) / (2 * h);
  }
  // The residual-only overload agrees with the one that also fills J.
  ChainResidual(vkc, ws, x, rp);
  EXPECT_EQ(r, rp);
  return (J - J_fd).cwiseAbs().maxCoeff() / std::max(1.0, J_fd.cwiseAbs().maxCoeff());
}

struct JacobianCase {
  std::string grasp;
  std::vector<std::string> task_joints;
  ChainConstraint constraint;
  InversionOptions::Convention convention;
};

class ChainJacobian : public ::testing::TestWithParam<JacobianCase> {};

TEST_P(ChainJacobian, MatchesCentralDifferences) {
  const JacobianCase& c = GetParam();
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    const Vkc vkc = Build(c.grasp, c.task_joints, c.constraint, RandomPose(rng, 2.0), c.convention);
    Eigen::VectorXd x(vkc.num_dofs());
    for (int i = 0; i < x.size(); ++i) x[i] = u(rng);
    // Keep the rotation error away from Log's cut at π: a state near closure,
    // perturbed by up to ~1 rad.
    const auto X_W = TreeFk(MakeTestCabinet(), vkc.X_WF_target, vkc.object_joint_values);
    x.head<6>() = FloatingRobotIk(MakeFloatingRobot(),
                                  X_W.at(c.grasp) * Pose({0.01, 0.0, 0.1}, {3.0, 0.1, -0.2}));
    for (int i = 0; i < x.size(); ++i) x[i] += 0.4 * u(rng);
    EXPECT_LT(JacobianError(vkc, x), 1e-6) << "trial " << trial;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Cases, ChainJacobian,
    ::testing::Values(
        JacobianCase{"handle",
                     {"door_hinge"},
                     ChainConstraint::kFixed,
                     InversionOptions::Convention::kNegateAxis},
        JacobianCase{"handle",
                     {"door_hinge", "drawer_slide"},
                     ChainConstraint::kFixed,
                     InversionOptions::Convention::kNegateValue},
        JacobianCase{"knob",
                     {"knob_joint", "door_hinge", "latch_joint"},
                     ChainConstraint::kFixed,
                     InversionOptions::Convention::kNegateValue},
        JacobianCase{"drawer_handle",
                     {"drawer_slide"},
                     ChainConstraint::kFixed,
                     InversionOptions::Convention::kNegateAxis},
        JacobianCase{"handle",
                     {"door_hinge"},
                     ChainConstraint::kPlanar,
                     InversionOptions::Convention::kNegateAxis},
        JacobianCase{"knob",
                     {"knob_joint", "door_hinge"},
                     ChainConstraint::kPlanar,
                     InversionOptions::Convention::kNegateValue},
        JacobianCase{
            "door", {}, ChainConstraint::kPlanar, InversionOptions::Convention::kNegateAxis},
        JacobianCase{
            "door", {}, ChainConstraint::kFixed, InversionOptions::Convention::kNegateAxis}));

TEST(ChainJacobianNearIdentityRotation, MatchesCentralDifferences) {
  // At closure the rotation error is 0: the series branch of J_r⁻¹.
  const Vkc vkc = Build("handle", {"door_hinge"}, ChainConstraint::kFixed,
                        Pose({1, 2, 0.5}, {0, 0, 1}), InversionOptions::Convention::kNegateAxis);
  const auto X_W = TreeFk(MakeTestCabinet(), vkc.X_WF_target, vkc.object_joint_values);
  Eigen::VectorXd x(7);
  x << FloatingRobotIk(MakeFloatingRobot(),
                       X_W.at("handle") * Pose({0.01, 0.0, 0.1}, {3.0, 0.1, -0.2})),
      0.0;
  EXPECT_LT(JacobianError(vkc, x), 1e-6);
  x[6] += 1e-4;  // tiny rotation error, just below the series threshold
  EXPECT_LT(JacobianError(vkc, x), 1e-6);
}

// Places F exactly at the target (closure), then re-targets the VKC by a known
// offset: the residual must be that offset.
class ChainResidualMeaning : public ::testing::Test {
 protected:
  void SetUp() override {
    X_WO_ = Pose({1.0, -0.5, 0.3}, {0.0, 0.0, 0.7});  // upright
    vkc_ = Build("handle", {"door_hinge"}, ChainConstraint::kFixed, X_WO_,
                 InversionOptions::Convention::kNegateAxis);
    const auto X_W = TreeFk(MakeTestCabinet(), X_WO_, vkc_.object_joint_values);
    x_.resize(7);
    x_ << FloatingRobotIk(MakeFloatingRobot(),
                          X_W.at("handle") * Pose({0.01, 0.0, 0.1}, {3.0, 0.1, -0.2})),
        0.0;
  }
  Eigen::VectorXd Residual(ChainConstraint constraint, const Eigen::Isometry3d& X_WF_target) {
    Vkc vkc = vkc_;
    vkc.constraint = constraint;
    vkc.X_WF_target = X_WF_target;
    if (constraint == ChainConstraint::kPlanar) {  // built upright: a = e_x, b = e_y still hold
      const Eigen::Vector3d c = X_WF_target.linear().transpose() * Eigen::Vector3d::UnitZ();
      EXPECT_LT((c - Eigen::Vector3d::UnitZ()).norm(), 1e-12);
    }
    ChainWorkspace ws(vkc);
    Eigen::VectorXd r(vkc.num_residuals());
    ChainResidual(vkc, ws, x_, r);
    return r;
  }
  Eigen::Isometry3d X_WO_;
  Vkc vkc_;
  Eigen::VectorXd x_;
};

TEST_F(ChainResidualMeaning, FixedIsPositionErrorAndLogOfRotationError) {
  const Eigen::Vector3d dp(0.01, -0.02, 0.03), phi(0.2, -0.1, 0.3);
  // Target moved so that F (at X_WO) is at p* + dp and R = R* Exp(phi).
  Eigen::Isometry3d target = X_WO_;
  target.translation() -= dp;
  target.linear() =
      X_WO_.linear() * Eigen::AngleAxisd(-phi.norm(), phi.normalized()).toRotationMatrix();
  const Eigen::VectorXd r = Residual(ChainConstraint::kFixed, target);
  EXPECT_LT((r.head<3>() - dp).norm(), 1e-12);
  EXPECT_LT((r.tail<3>() - phi).norm(), 1e-12);
  EXPECT_LT(Residual(ChainConstraint::kFixed, X_WO_).norm(), 1e-12);
}

TEST_F(ChainResidualMeaning, PlanarIgnoresPlanarMotionAndSeesHeightAndTilt) {
  // F* moved in the plane (x, y, yaw about world z): no planar residual.
  Eigen::Isometry3d planar = Eigen::Isometry3d::Identity();
  planar.linear() = Eigen::AngleAxisd(0.9, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  planar.translation() = Eigen::Vector3d(0.4, -0.3, 0.0);
  EXPECT_LT(Residual(ChainConstraint::kPlanar, planar * X_WO_).norm(), 1e-12);
  EXPECT_GT(Residual(ChainConstraint::kFixed, planar * X_WO_).norm(), 0.3);
  // Height: row 0 is exactly Δz.
  Eigen::Isometry3d higher = X_WO_;
  higher.translation().z() -= 0.05;
  EXPECT_TRUE(
      Residual(ChainConstraint::kPlanar, higher).isApprox(Eigen::Vector3d(0.05, 0, 0), 1e-12));
  // Tilt F by θ about its own x (roll) / y (pitch), R = R* Exp(θ e_i), by
  // turning the whole chain about F's origin (through X_W_robot_root): the
  // rows are (0, sin θ, 0) / (0, 0, sin θ).
  for (int axis : {0, 1}) {
    const double theta = 0.1;
    Vkc vkc = vkc_;
    vkc.constraint = ChainConstraint::kPlanar;
    vkc.X_WF_target = X_WO_;
    const Eigen::Matrix3d tilt = X_WO_.linear() *
                                 Eigen::AngleAxisd(theta, Eigen::Vector3d::Unit(axis)) *
                                 X_WO_.linear().transpose();
    vkc.X_W_robot_root.linear() = tilt;
    vkc.X_W_robot_root.translation() = X_WO_.translation() - tilt * X_WO_.translation();
    ChainWorkspace ws(vkc);
    Eigen::Vector3d r;
    ChainResidual(vkc, ws, x_, r);
    Eigen::Vector3d expected(0.0, axis == 0 ? std::sin(theta) : 0.0,
                             axis == 1 ? std::sin(theta) : 0.0);
    EXPECT_LT((r - expected).norm(), 1e-12) << "axis " << axis << ": " << r.transpose();
  }
}

TEST(ChainResidualFree, HasNoRows) {
  const Vkc vkc = Build("drawer_handle", {}, ChainConstraint::kFree, Eigen::Isometry3d::Identity(),
                        InversionOptions::Convention::kNegateAxis);
  EXPECT_EQ(vkc.num_residuals(), 0);
  ChainWorkspace ws(vkc);
  Eigen::VectorXd r(0);
  Eigen::MatrixXd J(0, vkc.num_dofs());
  ChainResidual(vkc, ws, Eigen::VectorXd::Zero(vkc.num_dofs()), r, J);
  EXPECT_EQ(r.size(), 0);
}

// The grasp drift is what an outside check sees: the TCP (robot side, VKC
// FK) against the grasp frame of the object computed by its own FK from the
// scene placement X_WO at the state's object joint values.
TEST(ChainDrift, GraspDriftEqualsTcpAgainstObjectFkFromThePlacement) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Eigen::Isometry3d X_HE = Pose({0.01, 0.0, 0.1}, {3.0, 0.1, -0.2});
  for (const std::string grasp : {"handle", "knob", "drawer_handle"}) {
    for (int trial = 0; trial < 10; ++trial) {
      const Eigen::Isometry3d X_WO = RandomPose(rng, 2.0);
      const std::vector<std::string> joints = grasp == "drawer_handle"
                                                  ? std::vector<std::string>{"drawer_slide"}
                                                  : std::vector<std::string>{"door_hinge"};
      const Vkc vkc = Build(grasp, joints, ChainConstraint::kFixed, X_WO,
                            InversionOptions::Convention::kNegateAxis);
      const int n = vkc.num_dofs();
      Eigen::VectorXd x(n);
      x.tail(1).setConstant(0.3 * u(rng));
      auto values = VkcToObjectValues(vkc, x.tail(1));
      ASSERT_TRUE(values.ok()) << values.status();
      const auto X_W = TreeFk(MakeTestCabinet(), X_WO, *values);
      x.head<6>() = FloatingRobotIk(MakeFloatingRobot(), X_W.at(grasp) * X_HE);
      // Closed: no drift anywhere.
      ChainDrift closed = ComputeChainDrift(vkc, x);
      EXPECT_LT(closed.grasp_position, 1e-9);
      EXPECT_LT(closed.position, 1e-9);
      // Off the manifold by a few mm / mrad in the robot joints.
      for (int i = 0; i < 6; ++i) x[i] += 0.01 * u(rng);
      Data data(vkc.model);
      ForwardKinematics(vkc.model, data, x, vkc.X_W_robot_root);
      const ChainDrift d = ChainDriftAfterFk(vkc, data);
      const Eigen::Isometry3d X_WG =
          X_W.at(grasp) * X_HE;  // the grasp frame where the object stands
      const Eigen::Isometry3d& X_WE = data.X_WL[vkc.end_effector_link];
      EXPECT_NEAR(d.grasp_position, (X_WE.translation() - X_WG.translation()).norm(), 1e-12)
          << grasp;
      EXPECT_NEAR(d.grasp_rotation, so3::Log(X_WE.linear().transpose() * X_WG.linear()).norm(),
                  1e-9)
          << grasp;
      EXPECT_NEAR(d.rotation, d.grasp_rotation, 1e-9);
      EXPECT_GT(d.grasp_position, 1e-4);
    }
  }
}

TEST(ChainDrift, PlanarMotionIsNoDriftAndTiltIsSeenAtTheGrasp) {
  const Eigen::Isometry3d X_WO = Pose({1.0, -0.5, 0.3}, {0.0, 0.0, 0.7});
  Vkc vkc = Build("handle", {"door_hinge"}, ChainConstraint::kPlanar, X_WO,
                  InversionOptions::Convention::kNegateAxis);
  const auto X_W = TreeFk(MakeTestCabinet(), X_WO, vkc.object_joint_values);
  Eigen::VectorXd x(7);
  x << FloatingRobotIk(MakeFloatingRobot(),
                       X_W.at("handle") * Pose({0.01, 0.0, 0.1}, {3.0, 0.1, -0.2})),
      0.0;
  // The object slid and turned in the plane: nothing to report.
  Eigen::Isometry3d planar = Eigen::Isometry3d::Identity();
  planar.linear() = Eigen::AngleAxisd(0.9, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  planar.translation() = Eigen::Vector3d(0.4, -0.3, 0.0);
  vkc.X_WF_target = planar * X_WO;
  ChainDrift d = ComputeChainDrift(vkc, x);
  EXPECT_LT(d.grasp_position + d.position + d.rotation, 1e-9);
  // Raised by 2 mm: the object would have to drop 2 mm, the grasp with it.
  vkc.X_WF_target = X_WO;
  vkc.X_WF_target.translation().z() -= 0.002;
  d = ComputeChainDrift(vkc, x);
  EXPECT_NEAR(d.position, 0.002, 1e-12);
  EXPECT_NEAR(d.grasp_position, 0.002, 1e-12);
  EXPECT_LT(d.grasp_rotation, 1e-12);
}

TEST(CloseChain, ProjectsOntoTheManifoldHoldingTheObjectJoints) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (ChainConstraint constraint : {ChainConstraint::kFixed, ChainConstraint::kPlanar}) {
    for (int trial = 0; trial < 10; ++trial) {
      const Eigen::Isometry3d X_WO = Pose({u(rng), u(rng), 0.3}, {0.0, 0.0, u(rng)});
      const Vkc vkc = Build("handle", {"door_hinge"}, constraint, X_WO,
                            InversionOptions::Convention::kNegateAxis);
      Eigen::VectorXd x(7);
      x[6] = 0.2 * u(rng);
      auto values = VkcToObjectValues(vkc, x.tail(1));
      ASSERT_TRUE(values.ok());
      const auto X_W = TreeFk(MakeTestCabinet(), X_WO, *values);
      x.head<6>() = FloatingRobotIk(MakeFloatingRobot(),
                                    X_W.at("handle") * Pose({0.01, 0.0, 0.1}, {3.0, 0.1, -0.2}));
      for (int i = 0; i < 6; ++i) x[i] += 0.003 * u(rng);  // an IK answer at ~1 mm / 0.01 rad
      const double q_O = x[6];
      ChainWorkspace ws(vkc);
      const std::vector<int> held = {6};
      const CloseChainResult r = CloseChain(vkc, ws, x, held);
      EXPECT_TRUE(r.converged) << "residual " << r.residual;
      EXPECT_LE(r.iterations, 6);
      EXPECT_EQ(x[6], q_O);
      Eigen::VectorXd h(vkc.num_residuals());
      ChainResidual(vkc, ws, x, h);
      EXPECT_LE(h.lpNorm<Eigen::Infinity>(), 1e-9);
      EXPECT_LT(ComputeChainDrift(vkc, x).grasp_position, 1e-8);
    }
  }
}

TEST(CloseChain, AnUnreachableTargetLeavesXAlone) {
  const Eigen::Isometry3d X_WO = Pose({1.0, -0.5, 0.3}, {0.0, 0.0, 0.7});
  const Vkc vkc = Build("handle", {"door_hinge"}, ChainConstraint::kFixed, X_WO,
                        InversionOptions::Convention::kNegateAxis);
  const auto X_W = TreeFk(MakeTestCabinet(), X_WO, vkc.object_joint_values);
  Eigen::VectorXd off(7);
  off << FloatingRobotIk(MakeFloatingRobot(),
                         X_W.at("handle") * Pose({0.01, 0.0, 0.1}, {3.0, 0.1, -0.2})),
      0.0;
  off[0] += 0.002;
  off[3] += 0.002;
  ChainWorkspace ws(vkc);
  // Every robot DoF held: nothing can move, x stays as it was.
  Eigen::VectorXd stuck = off;
  const CloseChainResult r = CloseChain(vkc, ws, stuck, std::vector<int>{0, 1, 2, 3, 4, 5, 6});
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(stuck, off);
}

TEST(So3, LogInvertsExpAndRightJacobianInverseInvertsTheSeries) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    Eigen::Vector3d phi(u(rng), u(rng), u(rng));
    phi *= (trial % 4 == 0 ? 1e-6 : 3.0) * u(rng) / std::max(1.0, phi.norm());
    if (phi.norm() >= M_PI - 1e-3) continue;
    const Eigen::Matrix3d R =
        phi.norm() > 0 ? Eigen::AngleAxisd(phi.norm(), phi.normalized()).toRotationMatrix()
                       : Eigen::Matrix3d::Identity();
    EXPECT_LT((so3::Log(R) - phi).norm(), 1e-12);
    // Log(R Exp(δ)) − Log(R) ≈ J_r⁻¹ δ, central differences.
    const Eigen::Matrix3d Jinv = so3::RightJacobianInverse(phi);
    for (int i = 0; i < 3; ++i) {
      const double h = 1e-6;
      const Eigen::Matrix3d Rp =
          R * Eigen::AngleAxisd(h, Eigen::Vector3d::Unit(i)).toRotationMatrix();
      const Eigen::Matrix3d Rm =
          R * Eigen::AngleAxisd(-h, Eigen::Vector3d::Unit(i)).toRotationMatrix();
      EXPECT_LT(((so3::Log(Rp) - so3::Log(Rm)) / (2 * h) - Jinv.col(i)).norm(), 1e-7);
    }
  }
}

TEST(So3, RightJacobianInverseSeriesMatchesClosedFormAtTheSwitch) {
  // For φ = θ e_x, [φ]×² = diag(0, −θ², −θ²), so c(θ) = −(J_r⁻¹ − I − ½[φ]×)(1, 1) / θ².
  auto c = [](double theta) {
    const Eigen::Vector3d phi(theta, 0, 0);
    const Eigen::Matrix3d M =
        so3::RightJacobianInverse(phi) - Eigen::Matrix3d::Identity() - 0.5 * so3::Hat(phi);
    return -M(1, 1) / (theta * theta);
  };
  EXPECT_NEAR(c(0.999e-3), 1.0 / 12.0 + 0.999e-6 * 0.999 / 720.0, 1e-9);  // series side
  EXPECT_NEAR(c(1.001e-3), c(0.999e-3), 1e-7);  // closed form side, continuous
  EXPECT_NEAR(c(1.0), 1.0 - (1.0 + std::cos(1.0)) / (2.0 * std::sin(1.0)), 1e-15);
}

#if AUTOMOMA_COUNT_MALLOC
TEST(ChainResidualHotPath, DoesNotAllocate) {
  for (ChainConstraint constraint : {ChainConstraint::kFixed, ChainConstraint::kPlanar}) {
    const Vkc vkc = Build("knob", {"knob_joint", "door_hinge"}, constraint,
                          Pose({1, 0, 0}, {0, 0, 0.5}), InversionOptions::Convention::kNegateAxis);
    ChainWorkspace ws(vkc);
    Eigen::VectorXd x = Eigen::VectorXd::Constant(vkc.num_dofs(), 0.1);
    Eigen::VectorXd r(vkc.num_residuals());
    Eigen::MatrixXd J(vkc.num_residuals(), vkc.num_dofs());
    const long before = g_malloc_calls.load();
    for (int i = 0; i < 100; ++i) {
      x[0] += 1e-3;
      ChainResidual(vkc, ws, x, r, J);
      ChainResidual(vkc, ws, x, r);
    }
    EXPECT_EQ(g_malloc_calls.load() - before, 0);
    // The counter works: an allocation is seen.
    const long probe = g_malloc_calls.load();
    Eigen::VectorXd tmp(1000);
    tmp.setZero();
    EXPECT_GT(g_malloc_calls.load(), probe);
  }
}
#endif

}  // namespace
}  // namespace automoma
