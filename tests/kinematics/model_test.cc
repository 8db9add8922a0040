// CompileModel, ForwardKinematics, PointJacobian and the batch functions:
// mimic joints against hand-computed poses, Jacobians against central finite
// differences, locked joints against the unlocked model, compile errors by
// their text, and the hot path's allocation count.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <functional>
#include <filesystem>
#include <new>
#include <numbers>
#include <random>

#include "engine/kinematics/model.h"
#include "engine/kinematics/urdf_loader.h"
#include "tests/common/assets.h"
#include "tests/common/status_matchers.h"

// Counts heap allocations in this test binary (see HotPathTest): operator new
// is replaced here, and malloc calls from the statically linked objects (this
// test and automoma_kinematics, where Eigen's own heap allocations would
// come from) are wrapped with -Wl,--wrap=malloc (tests/kinematics/CMakeLists.txt).
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
namespace {
std::atomic<long> g_allocations{0};
}  // namespace
extern "C" void* __real_malloc(std::size_t size);
extern "C" void* __wrap_malloc(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __real_malloc(size);
}
void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace automoma {
namespace {

using ::automoma::testing::StatusIs;
using ::testing::HasSubstr;

constexpr double kPi = std::numbers::pi;

Eigen::Isometry3d Translation(double x, double y, double z) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(x, y, z);
  return X;
}
Eigen::Isometry3d Rotation(double angle, const Eigen::Vector3d& axis) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
  return X;
}

JointDescription MakeJoint(const std::string& name, JointType type, const std::string& parent,
                           const std::string& child, const Eigen::Isometry3d& X_PJ,
                           const Eigen::Vector3d& axis, double lo = -3, double hi = 3) {
  JointDescription j;
  j.name = name;
  j.type = type;
  j.parent_link = parent;
  j.child_link = child;
  j.X_PJ = X_PJ;
  j.axis = axis;
  if (type != JointType::kFixed) j.limits = JointLimits{lo, hi, 1.5, 10.0};
  return j;
}

// root ─a (revolute z at (0,0,1))─ l1 ─b (prismatic x, mimic a: 2a + 0.1)─ l2
//      ─c (revolute y at (0.5,0,0), mimic b: −0.5 b + 0.3)─ l3
//      ─d (continuous about (1,1,0)/√2 at (0,0.2,0))─ l4 ─e (fixed)─ tip
// and a branch root ─f (prismatic z, rpy origin)─ side.
KinematicTree MimicTree() {
  KinematicTree t;
  t.name = "mimic_tree";
  t.root_link = "root";
  for (const char* l : {"root", "l1", "l2", "l3", "l4", "tip", "side"})
    t.links.push_back(LinkDescription{l, {}, {}, {}});
  t.joints.push_back(MakeJoint("a", JointType::kRevolute, "root", "l1", Translation(0, 0, 1),
                               Eigen::Vector3d::UnitZ()));
  t.joints.push_back(MakeJoint("b", JointType::kPrismatic, "l1", "l2", Translation(0.3, 0, 0),
                               Eigen::Vector3d::UnitX(), -10, 10));
  t.joints.back().mimic = Mimic{"a", 2.0, 0.1};
  t.joints.push_back(MakeJoint("c", JointType::kRevolute, "l2", "l3", Translation(0.5, 0, 0),
                               Eigen::Vector3d::UnitY(), -10, 10));
  t.joints.back().mimic = Mimic{"b", -0.5, 0.3};
  t.joints.push_back(MakeJoint("d", JointType::kContinuous, "l3", "l4", Translation(0, 0.2, 0),
                               Eigen::Vector3d(1, 1, 0).normalized()));
  t.joints.back().limits = JointLimits{-std::numeric_limits<double>::infinity(),
                                       std::numeric_limits<double>::infinity(), 0, 0};
  t.joints.push_back(MakeJoint("e", JointType::kFixed, "l4", "tip",
                               Translation(0.1, 0.1, 0.1) * Rotation(0.4, {1, 0, 0}),
                               Eigen::Vector3d::UnitX()));
  t.joints.push_back(MakeJoint("f", JointType::kPrismatic, "root", "side",
                               Translation(-0.2, 0.1, 0) * Rotation(0.3, {0, 1, 1}),
                               Eigen::Vector3d::UnitZ(), -1, 1));
  return t;
}

double MaxPoseError(const Eigen::Isometry3d& A, const Eigen::Isometry3d& B) {
  return (A.matrix() - B.matrix()).cwiseAbs().maxCoeff();
}

Eigen::VectorXd RandomConfiguration(const Model& model, std::mt19937& rng) {
  Eigen::VectorXd q(model.num_dofs);
  for (int d = 0; d < model.num_dofs; ++d) {
    const double lo = std::isfinite(model.lower[d]) ? model.lower[d] : -2 * kPi;
    const double hi = std::isfinite(model.upper[d]) ? model.upper[d] : 2 * kPi;
    q[d] = std::uniform_real_distribution<double>(lo, hi)(rng);
  }
  return q;
}

TEST(CompileModelTest, MimicTreeLayout) {
  ASSERT_OK_AND_ASSIGN(const Model model, CompileModel(MimicTree()));
  EXPECT_EQ(model.num_links, 7);
  EXPECT_THAT(model.dof_names,
              ::testing::ElementsAre("a", "d", "f"));  // depth-first; b, c are mimics
  EXPECT_EQ(model.link_names[0], "root");
  for (int i = 1; i < model.num_links; ++i) EXPECT_LT(model.parent[i], i);
  const int l3 = model.LinkIndex("l3");
  ASSERT_GE(l3, 0);
  EXPECT_EQ(model.dof_of_link[l3], model.DofIndex("a"));
  EXPECT_DOUBLE_EQ(model.dof_multiplier[l3], -1.0);  // −0.5 · 2
  EXPECT_DOUBLE_EQ(model.dof_offset[l3], -0.5 * 0.1 + 0.3);
  EXPECT_EQ(model.lower[model.DofIndex("d")], -std::numeric_limits<double>::infinity());
  EXPECT_EQ(model.upper[model.DofIndex("d")], std::numeric_limits<double>::infinity());
  EXPECT_EQ(model.DofIndex("nope"), -1);
  EXPECT_EQ(model.LinkIndex("nope"), -1);
}

TEST(ForwardKinematicsTest, MimicChainMatchesHandComputedPoses) {
  ASSERT_OK_AND_ASSIGN(const Model model, CompileModel(MimicTree()));
  Data data(model);
  std::mt19937 rng(1);
  const Eigen::Vector3d d_axis = Eigen::Vector3d(1, 1, 0).normalized();
  for (int sample = 0; sample < 20; ++sample) {
    const double a = std::uniform_real_distribution<double>(-3, 3)(rng);
    const double d = std::uniform_real_distribution<double>(-6, 6)(rng);
    const double f = std::uniform_real_distribution<double>(-1, 1)(rng);
    Eigen::VectorXd q(3);
    q << a, d, f;
    ForwardKinematics(model, data, q);
    const double b = 2 * a + 0.1;
    const double c = -0.5 * b + 0.3;
    const Eigen::Isometry3d X_W1 = Translation(0, 0, 1) * Rotation(a, Eigen::Vector3d::UnitZ());
    const Eigen::Isometry3d X_W2 = X_W1 * Translation(0.3 + b, 0, 0);
    const Eigen::Isometry3d X_W3 =
        X_W2 * Translation(0.5, 0, 0) * Rotation(c, Eigen::Vector3d::UnitY());
    const Eigen::Isometry3d X_W4 = X_W3 * Translation(0, 0.2, 0) * Rotation(d, d_axis);
    const Eigen::Isometry3d X_Wtip = X_W4 * Translation(0.1, 0.1, 0.1) * Rotation(0.4, {1, 0, 0});
    const Eigen::Isometry3d X_Wside =
        Translation(-0.2, 0.1, 0) * Rotation(0.3, {0, 1, 1}) * Translation(0, 0, f);
    EXPECT_LT(MaxPoseError(data.X_WL[model.LinkIndex("l1")], X_W1), 1e-12);
    EXPECT_LT(MaxPoseError(data.X_WL[model.LinkIndex("l2")], X_W2), 1e-12);
    EXPECT_LT(MaxPoseError(data.X_WL[model.LinkIndex("l3")], X_W3), 1e-12);
    EXPECT_LT(MaxPoseError(data.X_WL[model.LinkIndex("l4")], X_W4), 1e-12);
    EXPECT_LT(MaxPoseError(data.X_WL[model.LinkIndex("tip")], X_Wtip), 1e-12);
    EXPECT_LT(MaxPoseError(data.X_WL[model.LinkIndex("side")], X_Wside), 1e-12);
    EXPECT_DOUBLE_EQ(data.joint_value[model.LinkIndex("l3")], c);
  }
}

TEST(ForwardKinematicsTest, ContinuousJointIsPeriodicAndRootFollowsBasePose) {
  ASSERT_OK_AND_ASSIGN(const Model model, CompileModel(MimicTree()));
  Data data(model), shifted(model);
  Eigen::VectorXd q(3);
  q << 0.4, 1.1, 0.2;
  const Eigen::Isometry3d X_WB = Translation(1, 2, 3) * Rotation(0.9, {0.2, 0.3, 1});
  ForwardKinematics(model, data, q, X_WB);
  q[1] += 2 * kPi;
  ForwardKinematics(model, shifted, q);
  EXPECT_LT(MaxPoseError(data.X_WL[0], X_WB), 1e-15);
  for (int i = 0; i < model.num_links; ++i) {
    EXPECT_LT(MaxPoseError(data.X_WL[i], X_WB * shifted.X_WL[i]), 1e-12) << model.link_names[i];
  }
}

// Axis-aligned axes (±x, ±y, ±z) take a shortcut in ForwardKinematics; check
// each against R_PJ · AngleAxis(q, axis) computed by Eigen, plus one skew axis.
TEST(ForwardKinematicsTest, EveryAxisDirectionMatchesAngleAxis) {
  const Eigen::Isometry3d X_PJ = Translation(0.1, -0.2, 0.3) * Rotation(0.8, {0.3, -0.5, 0.2});
  for (const Eigen::Vector3d& axis :
       {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(-1, 0, 0), Eigen::Vector3d(0, 1, 0),
        Eigen::Vector3d(0, -1, 0), Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(0, 0, -1),
        Eigen::Vector3d(0.2, -0.4, 0.9).normalized()}) {
    for (JointType type : {JointType::kRevolute, JointType::kPrismatic}) {
      KinematicTree t;
      t.root_link = "p";
      t.links = {LinkDescription{"p", {}, {}, {}}, LinkDescription{"c", {}, {}, {}}};
      t.joints = {MakeJoint("j", type, "p", "c", X_PJ, axis)};
      ASSERT_OK_AND_ASSIGN(const Model model, CompileModel(t));
      Data data(model);
      for (double q : {-2.5, -0.3, 0.0, 0.7, 2.9}) {
        ForwardKinematics(model, data, Eigen::VectorXd::Constant(1, q));
        Eigen::Isometry3d M = Eigen::Isometry3d::Identity();
        if (type == JointType::kRevolute)
          M.linear() = Eigen::AngleAxisd(q, axis).toRotationMatrix();
        else
          M.translation() = q * axis;
        EXPECT_LT(MaxPoseError(data.X_WL[1], X_PJ * M), 1e-14)
            << "axis " << axis.transpose() << " q " << q;
      }
    }
  }
}

// ---- Jacobians vs central finite differences ---------------------------------

// Linear rows: (p_WQ(q + h e_i) − p_WQ(q − h e_i)) / 2h, in W; angular rows:
// log(R₊ R₋ᵀ) / 2h (in W) or, when `local`, log(R₋ᵀ R₊) / 2h (in L).
Matrix6Xd FiniteDifferenceJacobian(const Model& model, const Eigen::VectorXd& q, int link,
                                   const Eigen::Vector3d& p_LQ, bool local) {
  constexpr double h = 1e-6;
  Data plus(model), minus(model);
  Matrix6Xd J(6, model.num_dofs);
  for (int d = 0; d < model.num_dofs; ++d) {
    Eigen::VectorXd qp = q, qm = q;
    qp[d] += h;
    qm[d] -= h;
    ForwardKinematics(model, plus, qp);
    ForwardKinematics(model, minus, qm);
    const Eigen::Isometry3d& Xp = plus.X_WL[link];
    const Eigen::Isometry3d& Xm = minus.X_WL[link];
    const Eigen::AngleAxisd dR(local ? Eigen::Matrix3d(Xm.linear().transpose() * Xp.linear())
                                     : Eigen::Matrix3d(Xp.linear() * Xm.linear().transpose()));
    J.col(d).head<3>() = (Xp * p_LQ - Xm * p_LQ) / (2 * h);
    J.col(d).tail<3>() = dR.angle() * dR.axis() / (2 * h);
  }
  return J;
}

double RelativeError(const Matrix6Xd& J, const Matrix6Xd& reference) {
  return (J - reference).norm() / reference.norm();
}

void CheckJacobians(const Model& model, const std::vector<std::string>& links, uint32_t seed) {
  Data data(model);
  Matrix6Xd J(6, model.num_dofs);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> point(-0.3, 0.3);
  for (int sample = 0; sample < 5; ++sample) {
    const Eigen::VectorXd q = RandomConfiguration(model, rng);
    ForwardKinematics(model, data, q);
    for (const std::string& name : links) {
      const int link = model.LinkIndex(name);
      ASSERT_GE(link, 0) << name;
      for (const Eigen::Vector3d& p_LQ :
           {Eigen::Vector3d::Zero().eval(), Eigen::Vector3d(point(rng), point(rng), point(rng))}) {
        PointJacobian(model, data, link, p_LQ, J);
        const Matrix6Xd J_fd = FiniteDifferenceJacobian(model, q, link, p_LQ, false);
        ASSERT_GT(J_fd.norm(), 1e-3) << name;  // the link moves: the comparison is not vacuous
        EXPECT_LT(RelativeError(J, J_fd), 1e-6)
            << "link " << name << " p_LQ " << p_LQ.transpose() << "\nJ\n"
            << J << "\nFD\n"
            << J_fd;
      }
      // Local frame, link origin: angular part from R₋ᵀR₊, linear = R_WLᵀ v.
      LinkJacobian(model, data, link, JacobianFrame::kLocal, J);
      Matrix6Xd J_fd = FiniteDifferenceJacobian(model, q, link, Eigen::Vector3d::Zero(), true);
      Matrix6Xd J_world_fd =
          FiniteDifferenceJacobian(model, q, link, Eigen::Vector3d::Zero(), false);
      J_fd.topRows<3>() = data.X_WL[link].linear().transpose() * J_world_fd.topRows<3>();
      EXPECT_LT(RelativeError(J, J_fd), 1e-6) << "local Jacobian of " << name;
    }
  }
}

TEST(PointJacobianTest, MimicPrismaticAndContinuousMatchFiniteDifferences) {
  ASSERT_OK_AND_ASSIGN(const Model model, CompileModel(MimicTree()));
  CheckJacobians(model, {"l1", "l2", "l3", "l4", "tip", "side"}, 11);
}

TEST(PointJacobianTest, SharedAssetsMatchFiniteDifferences) {
  SKIP_WITHOUT_SHARED_ASSETS();
  UrdfLoadOptions options;
  options.missing_mesh = MissingMeshPolicy::kIgnore;
  struct Case {
    std::string path;
    std::vector<std::string> links;
  };
  const std::vector<Case> cases = {
      // prismatic base_x/base_y + revolute base_z in front of the arm
      {"franka_panda_curobo/franka_panda_mobile_xy_tz.urdf",
       {"panda_link3", "panda_hand", "panda_leftfinger"}},
      // mimic prismatic finger (panda_finger_joint2 follows joint1)
      {"panda_moveit_resources/moveit_resources_panda_description/urdf/panda.urdf",
       {"panda_link7", "panda_rightfinger"}},
      // mimic prismatic "shift" joint driven by a revolute hinge
      {"sektion_cabinet_isaacgymenvs/sektion_cabinet_model/urdf/sektion_cabinet.urdf",
       {"door_right_nob_link", "door_left_nob_link", "drawer_handle_top"}},
  };
  uint32_t seed = 100;
  for (const Case& c : cases) {
    SCOPED_TRACE(c.path);
    ASSERT_OK_AND_ASSIGN(const KinematicTree tree,
                         LoadUrdfFile(::automoma::testing::SharedAsset(c.path), options));
    ASSERT_OK_AND_ASSIGN(const Model model, CompileModel(tree));
    CheckJacobians(model, c.links, seed++);
  }
}

// ---- Locked joints -------------------------------------------------------------

TEST(CompileModelTest, LockedJointsEqualTheUnlockedModelAtTheLockedValue) {
  const KinematicTree tree = MimicTree();
  ASSERT_OK_AND_ASSIGN(const Model full, CompileModel(tree));
  CompileOptions options;
  options.locked_joints = {{"a", 0.7},
                           {"f", -0.25}};  // a drives mimics b and c: they become fixed too
  ASSERT_OK_AND_ASSIGN(const Model locked, CompileModel(tree, options));
  EXPECT_THAT(locked.dof_names, ::testing::ElementsAre("d"));
  for (const char* l : {"l1", "l2", "l3", "side"}) {
    EXPECT_EQ(locked.joint_type[locked.LinkIndex(l)], JointType::kFixed) << l;
    EXPECT_EQ(locked.dof_of_link[locked.LinkIndex(l)], -1) << l;
  }
  Data data_full(full), data_locked(locked);
  std::mt19937 rng(3);
  for (int sample = 0; sample < 10; ++sample) {
    const double d = std::uniform_real_distribution<double>(-6, 6)(rng);
    Eigen::VectorXd q_full(3), q_locked(1);
    q_full << 0.7, d, -0.25;
    q_locked << d;
    ForwardKinematics(full, data_full, q_full);
    ForwardKinematics(locked, data_locked, q_locked);
    for (int i = 0; i < full.num_links; ++i) {
      const int j = locked.LinkIndex(full.link_names[i]);
      EXPECT_LT(MaxPoseError(data_full.X_WL[i], data_locked.X_WL[j]), 1e-12) << full.link_names[i];
    }
  }
}

TEST(CompileModelTest, LockingAMimicJointTogetherWithItsMaster) {
  CompileOptions options;
  options.locked_joints = {{"a", 0.5}, {"b", 2 * 0.5 + 0.1}};
  EXPECT_OK(CompileModel(MimicTree(), options));
  options.locked_joints = {{"a", 0.5}, {"b", 0.3}};
  EXPECT_THAT(CompileModel(MimicTree(), options),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("locked joint 'b': value 0.3 disagrees")));
  options.locked_joints = {{"b", 0.3}};
  EXPECT_THAT(
      CompileModel(MimicTree(), options),
      StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("mimics 'a', which is not locked")));
}

TEST(CompileModelTest, ExplicitDofOrder) {
  CompileOptions options;
  options.dof_order = {"f", "a", "d"};
  ASSERT_OK_AND_ASSIGN(const Model model, CompileModel(MimicTree(), options));
  EXPECT_EQ(model.dof_names, options.dof_order);
  EXPECT_EQ(model.dof_of_link[model.LinkIndex("side")], 0);
  EXPECT_EQ(model.dof_of_link[model.LinkIndex("l2")], 1);
}

struct CompileErrorCase {
  std::string label;
  std::function<void(KinematicTree&, CompileOptions&)> edit;
  std::string message;
};

TEST(CompileModelTest, ErrorsNameTheProblem) {
  const std::vector<CompileErrorCase> cases = {
      {"unknown locked joint", [](KinematicTree&, CompileOptions& o) { o.locked_joints["zz"] = 0; },
       "locked joint 'zz' is not a joint of the tree"},
      {"locked fixed joint", [](KinematicTree&, CompileOptions& o) { o.locked_joints["e"] = 0; },
       "locked joint 'e' is a fixed joint"},
      {"locked outside limits", [](KinematicTree&, CompileOptions& o) { o.locked_joints["f"] = 2; },
       "locked joint 'f': value 2 outside its limits [-1, 1]"},
      {"dof_order unknown",
       [](KinematicTree&, CompileOptions& o) {
         o.dof_order = {"a", "b", "d", "f"};
       },
       "dof_order entry 'b' is not an actuated, unlocked, non-mimic joint"},
      {"dof_order incomplete",
       [](KinematicTree&, CompileOptions& o) {
         o.dof_order = {"a", "f"};
       },
       "dof_order misses d"},
      {"dof_order duplicate",
       [](KinematicTree&, CompileOptions& o) {
         o.dof_order = {"a", "a", "d", "f"};
       },
       "dof_order lists 'a' twice"},
      {"mimic unknown",
       [](KinematicTree& t, CompileOptions&) { t.FindJoint("b")->mimic->joint = "ghost"; },
       "joint 'b' mimics unknown joint 'ghost'"},
      {"mimic cycle",
       [](KinematicTree& t, CompileOptions&) {
         t.FindJoint("a")->mimic = Mimic{"c", 1, 0};
       },
       "mimic joints form a cycle"},
      {"missing limits",
       [](KinematicTree& t, CompileOptions&) { t.FindJoint("f")->limits.reset(); },
       "joint 'f': prismatic joint without limits"},
      {"NaN origin",
       [](KinematicTree& t, CompileOptions&) {
         t.FindJoint("e")->X_PJ.translation().x() = std::nan("");
       },
       "joint 'e': non-finite origin"},
      {"zero axis", [](KinematicTree& t, CompileOptions&) { t.FindJoint("a")->axis.setZero(); },
       "joint 'a': zero or non-finite axis"},
      {"unknown parent",
       [](KinematicTree& t, CompileOptions&) { t.FindJoint("e")->parent_link = "ghost"; },
       "joint 'e': unknown parent link 'ghost'"},
      {"two parents",
       [](KinematicTree& t, CompileOptions&) { t.FindJoint("f")->child_link = "l1"; },
       "link 'l1' is the child of joints 'a' and 'f'"},
      {"disconnected",
       [](KinematicTree& t, CompileOptions&) {
         t.links.push_back(LinkDescription{"island", {}, {}, {}});
       },
       "link 'island' is not connected to root 'root'"},
      {"bad root", [](KinematicTree& t, CompileOptions&) { t.root_link = "l2"; },
       "root link 'l2' is the child of joint 'b'"},
      {"inverted limits",
       [](KinematicTree& t, CompileOptions&) { t.FindJoint("a")->limits->lower = 5; },
       "joint 'a': invalid limits [5, 3]"},
  };
  for (const CompileErrorCase& c : cases) {
    KinematicTree tree = MimicTree();
    CompileOptions options;
    c.edit(tree, options);
    EXPECT_THAT(CompileModel(tree, options),
                StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr(c.message)))
        << c.label;
  }
}

// ---- Batches ------------------------------------------------------------------

TEST(BatchTest, BatchesEqualSingleCallsForAnyThreadCount) {
  ASSERT_OK_AND_ASSIGN(const Model model, CompileModel(MimicTree()));
  std::mt19937 rng(5);
  const int N = 37;
  Eigen::MatrixXd Q(model.num_dofs, N);
  for (int k = 0; k < N; ++k) Q.col(k) = RandomConfiguration(model, rng);
  const int tip = model.LinkIndex("tip");
  const Eigen::Vector3d p_LQ(0.05, -0.02, 0.1);
  Data data(model);
  Matrix6Xd J(6, model.num_dofs);
  for (int threads : {1, 2, 3, 8, 100}) {
    std::vector<Eigen::Isometry3d> X;
    ForwardKinematicsBatch(model, Q, tip, X, threads);
    std::vector<Eigen::Isometry3d> X2;
    Eigen::MatrixXd J_all;
    ForwardKinematicsJacobianBatch(model, Q, tip, p_LQ, X2, J_all, threads);
    ASSERT_EQ(X.size(), N);
    ASSERT_EQ(J_all.cols(), N * model.num_dofs);
    for (int k = 0; k < N; ++k) {
      ForwardKinematics(model, data, Q.col(k));
      PointJacobian(model, data, tip, p_LQ, J);
      EXPECT_EQ(X[k].matrix(), data.X_WL[tip].matrix()) << "threads " << threads << " column " << k;
      EXPECT_EQ(X2[k].matrix(), data.X_WL[tip].matrix());
      EXPECT_EQ(Matrix6Xd(J_all.middleCols(k * model.num_dofs, model.num_dofs)), J);
    }
  }
}

TEST(HotPathTest, ForwardKinematicsAndJacobianDoNotAllocate) {
  ASSERT_OK_AND_ASSIGN(const Model model, CompileModel(MimicTree()));
  Data data(model);
  Matrix6Xd J(6, model.num_dofs);
  Eigen::VectorXd q(model.num_dofs);
  q << 0.1, 0.2, 0.3;
  const long before = g_allocations.load();
  for (int i = 0; i < 100; ++i) {
    q[0] += 0.01;
    ForwardKinematics(model, data, q);
    PointJacobian(model, data, model.LinkIndex("tip"), Eigen::Vector3d(0.1, 0, 0), J);
    LinkJacobian(model, data, model.LinkIndex("l3"), JacobianFrame::kLocal, J);
  }
  EXPECT_EQ(g_allocations.load() - before, 0);
  // The counter works: a std::vector and an Eigen heap matrix allocate.
  const long after = g_allocations.load();
  std::vector<double> v(10);
  EXPECT_GT(g_allocations.load(), after);
  const long after_vector = g_allocations.load();
  Eigen::MatrixXd m = Eigen::MatrixXd::Random(5, 5);
  EXPECT_GT(g_allocations.load(), after_vector);
  EXPECT_NE(m(0, 0), 2.0);
}

TEST(NeutralConfigurationTest, ZeroClampedIntoLimits) {
  KinematicTree tree = MimicTree();
  tree.FindJoint("f")->limits = JointLimits{0.2, 0.5, 0, 0};
  ASSERT_OK_AND_ASSIGN(const Model model, CompileModel(tree));
  const Eigen::VectorXd q = NeutralConfiguration(model);
  EXPECT_EQ(q[model.DofIndex("a")], 0.0);
  EXPECT_EQ(q[model.DofIndex("d")], 0.0);
  EXPECT_EQ(q[model.DofIndex("f")], 0.2);
}

}  // namespace
}  // namespace automoma
