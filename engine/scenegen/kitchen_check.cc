#include "engine/scenegen/kitchen_check.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "engine/common/status_macros.h"
#include "engine/ik/ik.h"
#include "engine/kinematics/model.h"
#include "engine/vkc/vkc.h"
#include "engine/vkc/vkc_task.h"

namespace automoma {
namespace {

std::string BoxText(const Eigen::AlignedBox3d& b) {
  return absl::StrFormat("[%.3f %.3f %.3f]..[%.3f %.3f %.3f]", b.min().x(), b.min().y(),
                         b.min().z(), b.max().x(), b.max().y(), b.max().z());
}

// The AABB of one shape, through ElementBounds on a one-element scene so the
// primitive/mesh bounds stay those of engine/scene.
absl::StatusOr<Eigen::AlignedBox3d> ShapeBounds(const Geometry& geometry,
                                                const Eigen::Isometry3d& X_WG) {
  SceneDescription probe;
  probe.name = "shape";
  SceneElement& e = probe.elements.emplace_back();
  e.name = "shape";
  switch (geometry.kind) {
    case Geometry::Kind::kBox:
      e.type = SceneElement::Type::kBox;
      break;
    case Geometry::Kind::kCylinder:
      e.type = SceneElement::Type::kCylinder;
      break;
    case Geometry::Kind::kSphere:
      e.type = SceneElement::Type::kSphere;
      break;
    case Geometry::Kind::kMesh:
      e.type = SceneElement::Type::kMesh;
      break;
  }
  e.geometry = geometry;
  e.X_WE = X_WG;
  return ElementBounds(probe, "shape");
}

absl::StatusOr<const SceneElement*> ObjectElement(const SceneDescription& scene,
                                                  const std::string& element) {
  const SceneElement* e = scene.FindElement(element);
  if (e == nullptr)
    return absl::NotFoundError(
        absl::StrCat("scene '", scene.name, "' has no element '", element, "'"));
  if (e->type != SceneElement::Type::kObject || e->object == nullptr) {
    return absl::InvalidArgumentError(absl::StrCat("element '", element, "' is not an object"));
  }
  return e;
}

Eigen::VectorXd ElementConfiguration(const Model& model, const SceneElement& e) {
  Eigen::VectorXd q = NeutralConfiguration(model);
  for (int i = 0; i < model.num_dofs; ++i) {
    if (auto it = e.joint_values.find(model.dof_names[i]); it != e.joint_values.end())
      q[i] = it->second;
  }
  return q;
}

// The connectivity check (see the header): flood fill over drivable cells.
void AppendConnectivityProblems(const SceneDescription& scene,
                                const std::vector<Eigen::AlignedBox3d>& boxes,
                                const Eigen::AlignedBox2d& floor,
                                std::span<const KitchenTarget> targets,
                                const KitchenCheckOptions& options,
                                std::vector<KitchenProblem>& problems) {
  if (targets.empty() || floor.isEmpty()) return;
  const double h = options.grid_resolution, r = options.passage_width / 2;
  const int nx = std::max(1, static_cast<int>(std::floor(floor.sizes().x() / h)));
  const int ny = std::max(1, static_cast<int>(std::floor(floor.sizes().y() / h)));
  std::vector<Eigen::AlignedBox2d> obstacles;
  for (size_t i = 0; i < scene.elements.size(); ++i) {
    const auto& tags = scene.elements[i].tags;
    if (boxes[i].isEmpty() || boxes[i].min().z() >= options.base_clearance) continue;
    if (std::find(tags.begin(), tags.end(), "floor") != tags.end()) continue;
    obstacles.emplace_back(boxes[i].min().head<2>() - Eigen::Vector2d::Constant(r),
                           boxes[i].max().head<2>() + Eigen::Vector2d::Constant(r));
  }
  auto centre = [&](int ix, int iy) {
    return Eigen::Vector2d(floor.min() + h * Eigen::Vector2d(ix + 0.5, iy + 0.5));
  };
  std::vector<char> free(static_cast<size_t>(nx) * ny, 1);
  for (int ix = 0; ix < nx; ++ix) {
    for (int iy = 0; iy < ny; ++iy) {
      const Eigen::Vector2d p = centre(ix, iy);
      for (const auto& o : obstacles) {
        if (o.contains(p)) {
          free[static_cast<size_t>(ix) * ny + iy] = 0;
          break;
        }
      }
    }
  }
  auto cell_of = [&](const KitchenTarget& t) {
    const Eigen::Vector2d c = t.approach_region.center().head<2>();
    const int ix =
        std::clamp(static_cast<int>(std::floor((c.x() - floor.min().x()) / h)), 0, nx - 1);
    const int iy =
        std::clamp(static_cast<int>(std::floor((c.y() - floor.min().y()) / h)), 0, ny - 1);
    return static_cast<size_t>(ix) * ny + iy;
  };
  const size_t start = cell_of(targets[0]);
  std::vector<char> reached(free.size(), 0);
  if (free[start]) {
    std::vector<size_t> stack = {start};
    reached[start] = 1;
    while (!stack.empty()) {
      const size_t c = stack.back();
      stack.pop_back();
      const int ix = static_cast<int>(c / ny), iy = static_cast<int>(c % ny);
      const int next[4][2] = {{ix - 1, iy}, {ix + 1, iy}, {ix, iy - 1}, {ix, iy + 1}};
      for (const auto& [jx, jy] : next) {
        if (jx < 0 || jy < 0 || jx >= nx || jy >= ny) continue;
        const size_t n = static_cast<size_t>(jx) * ny + jy;
        if (free[n] && !reached[n]) {
          reached[n] = 1;
          stack.push_back(n);
        }
      }
    }
  }
  for (const KitchenTarget& t : targets) {
    const size_t c = cell_of(t);
    if (!free[c]) {
      problems.push_back(
          {KitchenProblem::Kind::kConnectivity, t.element, "",
           absl::StrFormat("the centre of the approach region of '%s' has no %.2f m passage",
                           t.element, options.passage_width)});
    } else if (!reached[c]) {
      problems.push_back(
          {KitchenProblem::Kind::kConnectivity, t.element, targets[0].element,
           absl::StrFormat("the approach region of '%s' is not connected to that of '%s' by a "
                           "%.2f m passage",
                           t.element, targets[0].element, options.passage_width)});
    }
  }
}

}  // namespace

std::string_view KitchenTaskKindName(KitchenTaskKind kind) {
  switch (kind) {
    case KitchenTaskKind::kDoor:
      return "door";
    case KitchenTaskKind::kDrawer:
      return "drawer";
    case KitchenTaskKind::kDishwasher:
      return "dishwasher";
    case KitchenTaskKind::kFridge:
      return "fridge";
  }
  return "?";
}

std::string_view KitchenProblemKindName(KitchenProblem::Kind kind) {
  switch (kind) {
    case KitchenProblem::Kind::kOverlap:
      return "overlap";
    case KitchenProblem::Kind::kBounds:
      return "bounds";
    case KitchenProblem::Kind::kTarget:
      return "target";
    case KitchenProblem::Kind::kApproach:
      return "approach";
    case KitchenProblem::Kind::kSweep:
      return "sweep";
    case KitchenProblem::Kind::kReach:
      return "reach";
    case KitchenProblem::Kind::kConnectivity:
      return "connectivity";
  }
  return "?";
}

bool BoxesOverlap(const Eigen::AlignedBox3d& a, const Eigen::AlignedBox3d& b, double tolerance) {
  for (int i = 0; i < 3; ++i) {
    if (std::min(a.max()[i], b.max()[i]) - std::max(a.min()[i], b.min()[i]) <= tolerance)
      return false;
  }
  return true;
}

absl::StatusOr<Eigen::AlignedBox3d> SweptBounds(const SceneDescription& scene,
                                                const std::string& element,
                                                const std::string& joint, int samples) {
  AUTOMOMA_ASSIGN_OR_RETURN(const SceneElement* e, ObjectElement(scene, element));
  const KinematicTree& tree = e->object->tree;
  const JointDescription* j = tree.FindJoint(joint);
  if (j == nullptr || !j->limits) {
    return absl::InvalidArgumentError(
        absl::StrCat("object element '", element, "' has no joint '", joint, "' with limits"));
  }
  if (samples < 2)
    return absl::InvalidArgumentError(absl::StrCat("sweep samples must be >= 2, got ", samples));
  // Links below the joint: its child and, transitively, their children.
  std::set<std::string> moving{j->child_link};
  for (bool grew = true; grew;) {
    grew = false;
    for (const auto& other : tree.joints) {
      if (moving.contains(other.parent_link) && moving.insert(other.child_link).second) grew = true;
    }
  }
  AUTOMOMA_ASSIGN_OR_RETURN(const Model model, CompileModel(tree));
  const int dof = model.DofIndex(joint);
  if (dof < 0)
    return absl::InvalidArgumentError(
        absl::StrCat("joint '", joint, "' of '", element, "' is not a DoF"));
  Eigen::VectorXd q = ElementConfiguration(model, *e);
  Data data(model);
  Eigen::AlignedBox3d box;
  for (int s = 0; s < samples; ++s) {
    q[dof] = j->limits->lower + (j->limits->upper - j->limits->lower) * s / (samples - 1);
    ForwardKinematics(model, data, q, e->X_WE);
    for (const auto& link : tree.links) {
      if (!moving.contains(link.name)) continue;
      const int index = model.LinkIndex(link.name);
      for (const auto& c : link.collisions) {
        AUTOMOMA_ASSIGN_OR_RETURN(const Eigen::AlignedBox3d b,
                                  ShapeBounds(c.geometry, data.X_WL[index] * c.X_LG));
        box.extend(b);
      }
    }
  }
  return box;
}

absl::StatusOr<Eigen::Vector3d> HandlePosition(const SceneDescription& scene,
                                               const std::string& element) {
  AUTOMOMA_ASSIGN_OR_RETURN(const SceneElement* e, ObjectElement(scene, element));
  AUTOMOMA_ASSIGN_OR_RETURN(const Model model, CompileModel(e->object->tree));
  const int link = model.LinkIndex(e->object->handle_link);
  if (link < 0)
    return absl::InvalidArgumentError(
        absl::StrCat("object element '", element, "' has no handle link"));
  Data data(model);
  ForwardKinematics(model, data, ElementConfiguration(model, *e), e->X_WE);
  return Eigen::Vector3d(data.X_WL[link].translation());
}

namespace {

// The grasps the reach check tries: options.reach_grasps by name, or all.
absl::StatusOr<std::vector<const Grasp*>> ReachGrasps(const ObjectDescription& object,
                                                      const KitchenTarget& target,
                                                      const KitchenCheckOptions& options) {
  std::vector<const Grasp*> grasps;
  if (options.reach_grasps.empty()) {
    for (const Grasp& g : object.grasps) grasps.push_back(&g);
  } else {
    for (const std::string& name : options.reach_grasps) {
      auto it = std::find_if(object.grasps.begin(), object.grasps.end(),
                             [&](const Grasp& g) { return g.name == name; });
      if (it == object.grasps.end()) {
        return absl::InvalidArgumentError(
            absl::StrCat("object element '", target.element, "' has no grasp '", name, "'"));
      }
      grasps.push_back(&*it);
    }
  }
  return grasps;
}

// Where the reach IK may put the base: origin in [lo, hi] (W, xy), yaw in
// yaw0 ± delta.
struct ReachBaseBox {
  Eigen::Vector2d lo, hi;
  double yaw0 = 0, delta = 0;
};

// The base origin (footprint centre) keeps the footprint (length a along the
// base's x, width b) inside the region for every yaw in yaw0 ± δ, yaw0 facing
// −x_O. Half extents of the rotated footprint along W x / y:
// a|cos ψ| + b|sin ψ| and a|sin ψ| + b|cos ψ|, maximised over ψ by sampling
// (they are smooth; 17 samples over ±δ).
absl::StatusOr<ReachBaseBox> MakeReachBaseBox(const KitchenTarget& target,
                                              const KitchenCheckOptions& options) {
  const Eigen::Vector3d x_O = target.X_WO.linear().col(0);
  const double yaw0 = std::atan2(-x_O.y(), -x_O.x()), delta = options.reach_yaw_range;
  const double a = options.robot_footprint.x() / 2, b = options.robot_footprint.y() / 2;
  Eigen::Vector2d half = Eigen::Vector2d::Zero();
  for (int k = 0; k <= 16; ++k) {
    const double psi = yaw0 - delta + 2 * delta * k / 16.0;
    half =
        half.cwiseMax(Eigen::Vector2d(a * std::abs(std::cos(psi)) + b * std::abs(std::sin(psi)),
                                      a * std::abs(std::sin(psi)) + b * std::abs(std::cos(psi))));
  }
  const Eigen::Vector2d lo = target.approach_region.min().head<2>() + half;
  const Eigen::Vector2d hi = target.approach_region.max().head<2>() - half;
  if ((hi - lo).minCoeff() < 0) {
    return absl::InvalidArgumentError(absl::StrCat("approach region of '", target.element, "' ",
                                                   BoxText(target.approach_region),
                                                   " cannot hold the base footprint"));
  }
  return ReachBaseBox{lo, hi, yaw0, delta};
}

// The VKC task of `robot` holding `object` (scene element `element`) by
// `grasp`, with `task_joint` actuated. The object is raised by
// `height_margin`: the TCP must be reachable with that much to spare (the
// arm short of full stretch). (One of the tree's VkcTask assemblies; kept on
// its own so a shared one can replace it.)
// The object raised by height_margin: the TCP must be reachable with that
// much to spare (the arm short of full stretch).
absl::StatusOr<VkcTask> ReachVkcTask(const RobotDescription& robot, const ObjectDescription& object,
                                     const SceneElement& element, const Grasp& grasp,
                                     const std::string& task_joint, double height_margin) {
  VkcTaskSpec spec;
  spec.X_W_root = Eigen::Translation3d(0, 0, height_margin) * element.X_WE;
  spec.joint_values = element.joint_values;
  spec.task_joints = {task_joint};
  return MakeVkcTask(robot, object, grasp, spec);
}

}  // namespace

absl::StatusOr<std::vector<GraspReach>> GraspReachOf(const SceneDescription& scene,
                                                     const KitchenTarget& target,
                                                     const RobotDescription& robot,
                                                     const KitchenCheckOptions& options) {
  AUTOMOMA_ASSIGN_OR_RETURN(const SceneElement* e, ObjectElement(scene, target.element));
  const ObjectDescription& object = *e->object;
  const JointDescription* j = object.tree.FindJoint(target.joint);
  if (j == nullptr || !j->limits) {
    return absl::InvalidArgumentError(absl::StrCat(
        "object element '", target.element, "' has no joint '", target.joint, "' with limits"));
  }
  AUTOMOMA_ASSIGN_OR_RETURN(const std::vector<const Grasp*> grasps,
                            ReachGrasps(object, target, options));
  for (double v : options.reach_joint_values) {
    if (v < j->limits->lower - 1e-9 || v > j->limits->upper + 1e-9) {
      return absl::InvalidArgumentError(
          absl::StrFormat("reach joint value %.4f of '%s' is outside [%.4f, %.4f]", v, target.joint,
                          j->limits->lower, j->limits->upper));
    }
  }
  AUTOMOMA_ASSIGN_OR_RETURN(const ReachBaseBox base, MakeReachBaseBox(target, options));

  AUTOMOMA_ASSIGN_OR_RETURN(const Model object_model, CompileModel(object.tree));
  const int handle = object_model.LinkIndex(object.handle_link);
  const int dof = object_model.DofIndex(target.joint);
  Data object_data(object_model);
  Eigen::VectorXd q_object = ElementConfiguration(object_model, *e);

  const VkcRobot vkc_robot = MakeVkcRobot(robot);
  IkOptions ik;
  ik.num_seeds = options.reach_seeds;
  ik.num_threads = 1;
  ik.random_seed = options.reach_random_seed;
  ik.enough_solutions = 1;
  std::vector<GraspReach> out;
  for (const Grasp* g : grasps) {
    AUTOMOMA_ASSIGN_OR_RETURN(const VkcTask task, ReachVkcTask(robot, object, *e, *g, target.joint,
                                                               options.reach_height_margin));
    AUTOMOMA_ASSIGN_OR_RETURN(Vkc vkc, BuildVkc(vkc_robot, object.tree, task));
    if (vkc.num_base_dofs != 3) {
      return absl::InvalidArgumentError(
          absl::StrCat("robot '", robot.name, "' has no planar base (x, y, yaw)"));
    }
    // VKC dof order: base_x, base_y, base_yaw first (vkc.h).
    vkc.model.lower.head<3>() = Eigen::Vector3d(base.lo.x(), base.lo.y(), base.yaw0 - base.delta);
    vkc.model.upper.head<3>() = Eigen::Vector3d(base.hi.x(), base.hi.y(), base.yaw0 + base.delta);
    vkc.model.dof_type[2] = JointType::kRevolute;  // a bounded yaw (the IK wraps continuous DoFs)
    std::vector<IkGoal> goals;
    for (double v : options.reach_joint_values) {
      AUTOMOMA_ASSIGN_OR_RETURN(IkGoal goal,
                                MakeVkcGoal(vkc, std::map<std::string, double>{{target.joint, v}}));
      goals.push_back(std::move(goal));
    }
    AUTOMOMA_ASSIGN_OR_RETURN(const std::vector<IkResult> results, SolveVkcIk(vkc, goals, ik));
    const int grasp_link = object_model.LinkIndex(g->link);
    for (size_t i = 0; i < goals.size(); ++i) {
      GraspReach r;
      r.grasp = g->name;
      r.joint_value = options.reach_joint_values[i];
      if (dof >= 0) q_object[dof] = r.joint_value;
      ForwardKinematics(object_model, object_data, q_object, e->X_WE);
      r.p_W_tcp = (object_data.X_WL[grasp_link >= 0 ? grasp_link : handle] * g->X_HG).translation();
      r.reached = results[i].outcome == IkOutcome::kSuccess;
      r.seeds_tried = results[i].seeds_tried;
      if (r.reached) {
        const Eigen::VectorXd& q = results[i].solutions.front().q;
        r.q_robot.resize(robot.model.num_dofs);
        for (int d = 0; d < robot.model.num_dofs; ++d) {
          const int k = vkc.model.DofIndex(robot.model.dof_names[d]);
          r.q_robot[d] = k >= 0 ? q[k] : 0.0;
        }
      }
      out.push_back(std::move(r));
    }
  }
  return out;
}

namespace {

using Kind = KitchenProblem::Kind;

// The elements' world AABBs (empty, with a bounds problem, where
// ElementBounds fails), and which of them overlap a box.
struct ElementBoxes {
  const SceneDescription& scene;
  std::vector<Eigen::AlignedBox3d> boxes;
  double tol;

  // Elements (other than `self`) whose AABB overlaps `box`.
  std::vector<size_t> Blockers(const Eigen::AlignedBox3d& box, const std::string& self) const {
    std::vector<size_t> out;
    for (size_t i = 0; i < scene.elements.size(); ++i) {
      if (scene.elements[i].name == self || boxes[i].isEmpty()) continue;
      if (BoxesOverlap(box, boxes[i], tol)) out.push_back(i);
    }
    return out;
  }
};

ElementBoxes MeasureElements(const SceneDescription& scene, double tol,
                             std::vector<KitchenProblem>& problems) {
  ElementBoxes out{scene, std::vector<Eigen::AlignedBox3d>(scene.elements.size()), tol};
  for (size_t i = 0; i < scene.elements.size(); ++i) {
    auto b = ElementBounds(scene, scene.elements[i].name);
    if (!b.ok()) {
      problems.push_back(
          {Kind::kBounds, scene.elements[i].name, "", std::string(b.status().message())});
      continue;
    }
    out.boxes[i] = *b;
  }
  return out;
}

// Bounds and overlap problems, element by element; returns the floor's xy extent.
Eigen::AlignedBox2d AppendPlacementProblems(const ElementBoxes& measured,
                                            std::vector<KitchenProblem>& problems) {
  const SceneDescription& scene = measured.scene;
  const std::vector<Eigen::AlignedBox3d>& boxes = measured.boxes;
  const double tol = measured.tol;
  Eigen::AlignedBox2d floor;
  for (size_t i = 0; i < scene.elements.size(); ++i) {
    const SceneElement& e = scene.elements[i];
    if (boxes[i].isEmpty()) continue;
    if (std::find(e.tags.begin(), e.tags.end(), "floor") != e.tags.end()) {
      floor.extend(boxes[i].min().head<2>());
      floor.extend(boxes[i].max().head<2>());
    }
    Eigen::AlignedBox3d grown = scene.bounds;
    grown.min().array() -= tol;
    grown.max().array() += tol;
    if (!grown.contains(boxes[i])) {
      problems.push_back({Kind::kBounds, e.name, "",
                          absl::StrCat("element '", e.name, "' ", BoxText(boxes[i]),
                                       " leaves the scene bounds ", BoxText(scene.bounds))});
    }
    for (size_t k = 0; k < i; ++k) {
      if (boxes[k].isEmpty() || !BoxesOverlap(boxes[i], boxes[k], tol)) continue;
      const Eigen::AlignedBox3d common = boxes[i].intersection(boxes[k]);
      problems.push_back({Kind::kOverlap, e.name, scene.elements[k].name,
                          absl::StrCat("elements '", scene.elements[k].name, "' and '", e.name,
                                       "' overlap in ", BoxText(common))});
    }
  }
  return floor;
}

// False (with a target problem) when the target's element is no object with the joint.
bool CheckTargetElement(const SceneDescription& scene, const KitchenTarget& t,
                        std::vector<KitchenProblem>& problems) {
  const SceneElement* e = scene.FindElement(t.element);
  if (e == nullptr || e->type != SceneElement::Type::kObject || e->object == nullptr) {
    problems.push_back({Kind::kTarget, t.element, "",
                        absl::StrCat("target '", t.element, "' is not an object element")});
    return false;
  }
  if (e->object->tree.FindJoint(t.joint) == nullptr) {
    problems.push_back({Kind::kTarget, t.element, "",
                        absl::StrCat("target '", t.element, "' has no joint '", t.joint, "'")});
    return false;
  }
  return true;
}

// Approach region: big enough, on the floor, free.
void AppendApproachProblems(const ElementBoxes& measured, const Eigen::AlignedBox2d& floor,
                            const KitchenTarget& t, const KitchenCheckOptions& options,
                            std::vector<KitchenProblem>& problems) {
  const double need_long = options.robot_footprint.maxCoeff() + 2 * options.footprint_margin;
  const double need_short = options.robot_footprint.minCoeff() + 2 * options.footprint_margin;
  const Eigen::AlignedBox3d& region = t.approach_region;
  const Eigen::Vector3d size = region.sizes();
  const double long_side = std::max(size.x(), size.y()), short_side = std::min(size.x(), size.y());
  if (region.isEmpty() || long_side < need_long - 1e-9 || short_side < need_short - 1e-9 ||
      size.z() < options.base_clearance - 1e-9) {
    problems.push_back(
        {Kind::kApproach, t.element, "",
         absl::StrFormat("approach region of '%s' is %.3f x %.3f x %.3f m; the base needs "
                         "%.3f x %.3f x %.3f",
                         t.element, size.x(), size.y(), size.z(), need_long, need_short,
                         options.base_clearance)});
  }
  Eigen::AlignedBox2d floor_grown = floor;
  floor_grown.min().array() -= measured.tol;
  floor_grown.max().array() += measured.tol;
  if (floor.isEmpty() ||
      !floor_grown.contains(Eigen::AlignedBox2d(region.min().head<2>(), region.max().head<2>()))) {
    problems.push_back({Kind::kApproach, t.element, "",
                        absl::StrCat("approach region of '", t.element, "' ", BoxText(region),
                                     " leaves the floor")});
  }
  for (size_t i : measured.Blockers(region, t.element)) {
    problems.push_back({Kind::kApproach, t.element, measured.scene.elements[i].name,
                        absl::StrCat("approach region of '", t.element, "' is blocked by '",
                                     measured.scene.elements[i].name, "' in ",
                                     BoxText(region.intersection(measured.boxes[i])))});
  }
}

// Swept volume of the moving links; false (with a target problem) when it cannot be computed.
bool AppendSweepProblems(const ElementBoxes& measured, const KitchenTarget& t,
                         const KitchenCheckOptions& options,
                         std::vector<KitchenProblem>& problems) {
  auto swept = SweptBounds(measured.scene, t.element, t.joint, options.sweep_samples);
  if (!swept.ok()) {
    problems.push_back({Kind::kTarget, t.element, "", std::string(swept.status().message())});
    return false;
  }
  Eigen::AlignedBox3d sweep = *swept;
  sweep.min().array() -= options.sweep_padding;
  sweep.max().array() += options.sweep_padding;
  for (size_t i : measured.Blockers(sweep, t.element)) {
    problems.push_back({Kind::kSweep, t.element, measured.scene.elements[i].name,
                        absl::StrCat("opening '", t.element, "' (", t.joint, ") sweeps into '",
                                     measured.scene.elements[i].name, "' in ",
                                     BoxText(sweep.intersection(measured.boxes[i])))});
  }
  return true;
}

// Height and setback of a wall-cabinet door handle; false (with a target
// problem) when the handle cannot be found.
bool AppendHandleProblems(const SceneDescription& scene, const KitchenTarget& t,
                          const KitchenCheckOptions& options,
                          std::vector<KitchenProblem>& problems) {
  auto handle = HandlePosition(scene, t.element);
  if (!handle.ok()) {
    problems.push_back({Kind::kTarget, t.element, "", std::string(handle.status().message())});
    return false;
  }
  if (handle->z() < options.handle_min_z || handle->z() > options.handle_max_z) {
    problems.push_back(
        {Kind::kReach, t.element, "",
         absl::StrFormat("handle of '%s' at z = %.3f m is outside [%.3f, %.3f]", t.element,
                         handle->z(), options.handle_min_z, options.handle_max_z)});
  }
  // Setback: from the handle to the near edge of the region, along the
  // object's front direction x_O (horizontal).
  const Eigen::AlignedBox3d& region = t.approach_region;
  const Eigen::Vector3d x_O = t.X_WO.linear().col(0);
  double near = std::numeric_limits<double>::infinity();
  for (int c = 0; c < 4; ++c) {
    const Eigen::Vector3d corner((c & 1) ? region.max().x() : region.min().x(),
                                 (c & 2) ? region.max().y() : region.min().y(), handle->z());
    near = std::min(near, (corner - *handle).dot(x_O));
  }
  if (near > options.handle_max_setback) {
    problems.push_back(
        {Kind::kReach, t.element, "",
         absl::StrFormat("handle of '%s' is %.3f m behind its approach region (max %.3f)",
                         t.element, near, options.handle_max_setback)});
  }
  return true;
}

// Every grasp at the start and goal joint values, by the robot's IK.
void AppendGraspReachProblems(const SceneDescription& scene, const KitchenTarget& t,
                              const KitchenCheckOptions& options,
                              std::vector<KitchenProblem>& problems) {
  auto reach = GraspReachOf(scene, t, *options.reach_robot, options);
  if (!reach.ok()) {
    problems.push_back({Kind::kReach, t.element, "", std::string(reach.status().message())});
    return;
  }
  for (const GraspReach& r : *reach) {
    if (r.reached) continue;
    problems.push_back(
        {Kind::kReach, t.element, r.grasp,
         absl::StrFormat("grasp '%s' of '%s' at %s = %.3f (TCP at [%.3f %.3f %.3f]) is out of "
                         "reach of '%s' from its approach region (%d IK seeds)",
                         r.grasp, t.element, t.joint, r.joint_value, r.p_W_tcp.x(), r.p_W_tcp.y(),
                         r.p_W_tcp.z(), options.reach_robot->name, r.seeds_tried)});
  }
}

void AppendTargetProblems(const ElementBoxes& measured, const Eigen::AlignedBox2d& floor,
                          const KitchenTarget& t, const KitchenCheckOptions& options,
                          std::vector<KitchenProblem>& problems) {
  if (!CheckTargetElement(measured.scene, t, problems)) return;
  AppendApproachProblems(measured, floor, t, options, problems);
  if (!AppendSweepProblems(measured, t, options, problems)) return;
  // Reach of a wall-cabinet door handle.
  if (t.kind != KitchenTaskKind::kDoor) return;
  if (!AppendHandleProblems(measured.scene, t, options, problems)) return;
  if (options.reach_robot != nullptr)
    AppendGraspReachProblems(measured.scene, t, options, problems);
}

}  // namespace

std::vector<KitchenProblem> CheckKitchen(const SceneDescription& scene,
                                         std::span<const KitchenTarget> targets,
                                         const KitchenCheckOptions& options) {
  std::vector<KitchenProblem> problems;
  const ElementBoxes measured = MeasureElements(scene, options.contact_tolerance, problems);
  const Eigen::AlignedBox2d floor = AppendPlacementProblems(measured, problems);
  for (const KitchenTarget& t : targets)
    AppendTargetProblems(measured, floor, t, options, problems);
  AppendConnectivityProblems(scene, measured.boxes, floor, targets, options, problems);
  return problems;
}

double FreeFloorArea(const SceneDescription& scene, double base_clearance, double resolution) {
  Eigen::AlignedBox2d floor;
  std::vector<Eigen::AlignedBox2d> blocked;
  for (const auto& e : scene.elements) {
    auto b = ElementBounds(scene, e.name);
    if (!b.ok() || b->isEmpty()) continue;
    const Eigen::AlignedBox2d b2(b->min().head<2>(), b->max().head<2>());
    if (std::find(e.tags.begin(), e.tags.end(), "floor") != e.tags.end()) {
      floor.extend(b2);
    } else if (b->min().z() < base_clearance) {
      blocked.push_back(b2);
    }
  }
  if (floor.isEmpty()) return 0.0;
  const int nx = static_cast<int>(std::floor(floor.sizes().x() / resolution));
  const int ny = static_cast<int>(std::floor(floor.sizes().y() / resolution));
  long free_cells = 0;
  for (int ix = 0; ix < nx; ++ix) {
    for (int iy = 0; iy < ny; ++iy) {
      const Eigen::Vector2d p = floor.min() + resolution * Eigen::Vector2d(ix + 0.5, iy + 0.5);
      bool is_free = true;
      for (const auto& b : blocked) {
        if (b.contains(p)) {
          is_free = false;
          break;
        }
      }
      free_cells += is_free;
    }
  }
  return free_cells * resolution * resolution;
}

}  // namespace automoma
