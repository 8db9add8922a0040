#include "engine/collision/exact_checker.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <map>
#include <set>

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include "absl/strings/str_cat.h"
#include "engine/common/status_macros.h"

namespace automoma::collision {

// ---------------------------------------------------------------------------
// CollisionWorld.

void CollisionWorld::AddBox(std::string name, const Eigen::Vector3d& size,
                            const Eigen::Isometry3d& X_WG) {
  WorldElement e{std::move(name), {}, X_WG, nullptr};
  e.geometry.kind = Geometry::Kind::kBox;
  e.geometry.box_size = size;
  elements.push_back(std::move(e));
}

void CollisionWorld::AddCylinder(std::string name, double radius, double length,
                                 const Eigen::Isometry3d& X_WG) {
  WorldElement e{std::move(name), {}, X_WG, nullptr};
  e.geometry.kind = Geometry::Kind::kCylinder;
  e.geometry.radius = radius;
  e.geometry.length = length;
  elements.push_back(std::move(e));
}

void CollisionWorld::AddSphere(std::string name, double radius, const Eigen::Isometry3d& X_WG) {
  WorldElement e{std::move(name), {}, X_WG, nullptr};
  e.geometry.kind = Geometry::Kind::kSphere;
  e.geometry.radius = radius;
  elements.push_back(std::move(e));
}

std::vector<sdf::EsdfShape> CollisionWorld::ToEsdfShapes() const {
  std::vector<sdf::EsdfShape> shapes;
  shapes.reserve(elements.size());
  for (const WorldElement& e : elements) shapes.push_back({e.geometry, e.X_WG, e.mesh});
  return shapes;
}

// ---------------------------------------------------------------------------
// Internals.

namespace {

using Geom = std::shared_ptr<fcl::CollisionGeometryd>;

struct Box3 {
  Eigen::Vector3d lo, hi;
};

// World-aligned box of a local AABB under X.
Box3 TransformBox(const fcl::AABBd& local, const Eigen::Isometry3d& X) {
  const Eigen::Vector3d c = X * (0.5 * (local.min_ + local.max_));
  const Eigen::Vector3d e = X.linear().cwiseAbs() * (0.5 * (local.max_ - local.min_));
  return {c - e, c + e};
}

bool Overlap(const Box3& a, const Box3& b) {
  return (a.lo.array() <= b.hi.array()).all() && (b.lo.array() <= a.hi.array()).all();
}

double BoxDistance(const Box3& a, const Box3& b) {
  const Eigen::Vector3d gap = (b.lo - a.hi).cwiseMax(a.lo - b.hi).cwiseMax(0.0);
  return gap.norm();
}

absl::StatusOr<Geom> MakeMeshGeom(const geometry::TriangleMesh& mesh) {
  if (mesh.empty()) return absl::InvalidArgumentError("empty mesh");
  auto bvh = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
  std::vector<Eigen::Vector3d> v(mesh.num_vertices());
  std::vector<fcl::Triangle> t(mesh.num_triangles());
  for (int i = 0; i < mesh.num_vertices(); ++i) v[i] = mesh.vertices.row(i).transpose();
  for (int i = 0; i < mesh.num_triangles(); ++i) {
    t[i] = fcl::Triangle(mesh.triangles(i, 0), mesh.triangles(i, 1), mesh.triangles(i, 2));
  }
  bvh->beginModel(static_cast<int>(t.size()), static_cast<int>(v.size()));
  bvh->addSubModel(v, t);
  bvh->endModel();
  bvh->computeLocalAABB();
  return Geom(bvh);
}

// FCL geometry for a Geometry; meshes come from `mesh` or the file (cached).
absl::StatusOr<Geom> MakeGeom(const Geometry& g, const geometry::TriangleMesh* mesh,
                              std::map<std::string, Geom>* mesh_cache) {
  Geom geom;
  switch (g.kind) {
    case Geometry::Kind::kBox:
      if (!(g.box_size.minCoeff() > 0) || !g.box_size.allFinite())
        return absl::InvalidArgumentError("box sizes must be > 0");
      geom = std::make_shared<fcl::Boxd>(g.box_size);
      break;
    case Geometry::Kind::kCylinder:
      if (!(g.radius > 0) || !(g.length > 0))
        return absl::InvalidArgumentError("cylinder radius and length must be > 0");
      geom = std::make_shared<fcl::Cylinderd>(g.radius, g.length);
      break;
    case Geometry::Kind::kSphere:
      if (!(g.radius > 0)) return absl::InvalidArgumentError("sphere radius must be > 0");
      geom = std::make_shared<fcl::Sphered>(g.radius);
      break;
    case Geometry::Kind::kMesh: {
      if (mesh != nullptr) return MakeMeshGeom(*mesh);
      const std::string key = absl::StrCat(g.mesh_path, "|", g.mesh_scale.x(), ",",
                                           g.mesh_scale.y(), ",", g.mesh_scale.z());
      if (auto it = mesh_cache->find(key); it != mesh_cache->end()) return it->second;
      AUTOMOMA_ASSIGN_OR_RETURN(const geometry::TriangleMesh loaded,
                                geometry::LoadMesh(g.mesh_path, g.mesh_scale));
      AUTOMOMA_ASSIGN_OR_RETURN(geom, MakeMeshGeom(loaded));
      (*mesh_cache)[key] = geom;
      return geom;
    }
  }
  geom->computeLocalAABB();
  return geom;
}

// Largest |X_LG · corner| of the local box: a bound on |p_LoP| for P in it.
double RadiusAbout(const fcl::AABBd& local, const Eigen::Isometry3d& X_LG) {
  double r = 0.0;
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d p((c & 1) ? local.max_.x() : local.min_.x(),
                            (c & 2) ? local.max_.y() : local.min_.y(),
                            (c & 4) ? local.max_.z() : local.min_.z());
    r = std::max(r, (X_LG * p).norm());
  }
  return r;
}

// FCL 0.7 returns nearest points in the world frame for shape–shape and
// mesh–mesh pairs, but for mesh–shape pairs in the two objects' local
// frames, mesh point first whatever the argument order. Of the four
// readings, keep the one whose points are `d` apart.
void NearestPointsInWorld(const fcl::DistanceResultd& r, double d, const Eigen::Isometry3d& X_WA,
                          const Eigen::Isometry3d& X_WB, Eigen::Vector3d* p_WA,
                          Eigen::Vector3d* p_WB) {
  const Eigen::Vector3d& n0 = r.nearest_points[0];
  const Eigen::Vector3d& n1 = r.nearest_points[1];
  const Eigen::Vector3d candidates[4][2] = {
      {n0, n1}, {X_WA * n0, X_WB * n1}, {X_WA * n1, X_WB * n0}, {n1, n0}};
  double best = std::numeric_limits<double>::infinity();
  for (const auto& c : candidates) {
    const double err = std::abs((c[0] - c[1]).norm() - std::abs(d));
    if (err < best - 1e-12) {
      best = err;
      *p_WA = c[0];
      *p_WB = c[1];
    }
  }
}

}  // namespace

struct ExactChecker::Impl {
  struct RobotGeometry {
    int link = -1;
    std::string name;
    Eigen::Isometry3d X_LG = Eigen::Isometry3d::Identity();
    Geom geom;
  };
  struct WorldGeometry {
    std::string name;
    Eigen::Isometry3d X_WG = Eigen::Isometry3d::Identity();
    Geom geom;
    Box3 box;
  };
  Model model;
  std::vector<RobotGeometry> robot;
  std::vector<WorldGeometry> world;
  std::vector<std::pair<int, int>> self_pairs;  // robot geometry indices
  std::vector<double> link_radius;              // per link, bound on |p_LoP| over its geometry
  std::vector<char> link_has_geometry;
  bool check_self = false;

  GeometryPair WorldPair(int g, int w) const {
    const RobotGeometry& r = robot[g];
    return {false, r.link, model.link_names[r.link], r.name, -1, world[w].name, ""};
  }
  GeometryPair SelfPair(int ga, int gb) const {
    const RobotGeometry& a = robot[ga];
    const RobotGeometry& b = robot[gb];
    return {true,  a.link, model.link_names[a.link], a.name, b.link, model.link_names[b.link],
            b.name};
  }

  // Poses and boxes of the robot geometry after FK.
  void Pose(const Data& data, std::vector<Eigen::Isometry3d>& X, std::vector<Box3>& boxes) const {
    X.resize(robot.size());
    boxes.resize(robot.size());
    for (size_t g = 0; g < robot.size(); ++g) {
      X[g] = data.X_WL[robot[g].link] * robot[g].X_LG;
      boxes[g] = TransformBox(robot[g].geom->aabb_local, X[g]);
    }
  }

  static bool Collide(const Geom& a, const Eigen::Isometry3d& Xa, const Geom& b,
                      const Eigen::Isometry3d& Xb, CheckResult* out) {
    fcl::CollisionRequestd request(1, true);
    fcl::CollisionResultd result;
    ++out->num_narrow_phase;
    if (fcl::collide(a.get(), Xa, b.get(), Xb, request, result) == 0) return false;
    out->in_collision = true;
    if (result.numContacts() > 0) {
      const fcl::Contactd& c = result.getContact(0);
      out->penetration_depth = std::max(0.0, c.penetration_depth);
      out->p_WC = c.pos;
    }
    return true;
  }

  void CheckWorld(const std::vector<Eigen::Isometry3d>& X, const std::vector<Box3>& boxes,
                  CheckResult* out) const {
    for (size_t g = 0; g < robot.size(); ++g) {
      for (size_t w = 0; w < world.size(); ++w) {
        if (!Overlap(boxes[g], world[w].box)) continue;
        if (Collide(robot[g].geom, X[g], world[w].geom, world[w].X_WG, out)) {
          out->pair = WorldPair(static_cast<int>(g), static_cast<int>(w));
          return;
        }
      }
    }
  }

  void CheckSelf(const std::vector<Eigen::Isometry3d>& X, const std::vector<Box3>& boxes,
                 CheckResult* out) const {
    for (const auto& [a, b] : self_pairs) {
      if (!Overlap(boxes[a], boxes[b])) continue;
      if (Collide(robot[a].geom, X[a], robot[b].geom, X[b], out)) {
        out->pair = SelfPair(a, b);
        return;
      }
    }
  }
};

absl::StatusOr<ExactChecker> ExactChecker::Create(const KinematicTree& tree, const Model& model,
                                                  const CollisionWorld& world,
                                                  const LinkPairMask* self_mask,
                                                  const ExactCheckerOptions& options) {
  auto impl = std::make_shared<Impl>();
  impl->model = model;
  if (self_mask != nullptr && self_mask->num_links() != model.num_links) {
    return absl::InvalidArgumentError(absl::StrCat("ExactChecker: self-collision mask has ",
                                                   self_mask->num_links(), " links, the model ",
                                                   model.num_links));
  }
  std::set<int> excluded;
  for (const std::string& name : options.exclude_links) {
    const int l = model.LinkIndex(name);
    if (l < 0) {
      return absl::InvalidArgumentError(absl::StrCat(
          "ExactChecker: excluded link '", name, "' is not a link of model '", model.name, "'"));
    }
    excluded.insert(l);
  }
  std::map<std::string, Geom> mesh_cache;
  impl->link_radius.assign(model.num_links, 0.0);
  impl->link_has_geometry.assign(model.num_links, 0);
  for (int l = 0; l < model.num_links; ++l) {
    if (excluded.contains(l)) continue;
    const LinkDescription* link = tree.FindLink(model.link_names[l]);
    if (link == nullptr) continue;
    for (size_t i = 0; i < link->collisions.size(); ++i) {
      const GeometryInstance& gi = link->collisions[i];
      auto geom = MakeGeom(gi.geometry, nullptr, &mesh_cache);
      if (!geom.ok()) {
        return absl::Status(geom.status().code(),
                            absl::StrCat("ExactChecker: link '", link->name, "' collision '",
                                         gi.name, "': ", geom.status().message()));
      }
      const std::string name = gi.name.empty() ? absl::StrCat("#", i) : gi.name;
      impl->robot.push_back({l, name, gi.X_LG, *geom});
      impl->link_radius[l] =
          std::max(impl->link_radius[l], RadiusAbout((*geom)->aabb_local, gi.X_LG));
      impl->link_has_geometry[l] = 1;
    }
  }
  for (const WorldElement& e : world.elements) {
    auto geom = MakeGeom(e.geometry, e.mesh.get(), &mesh_cache);
    if (!geom.ok()) {
      return absl::Status(
          geom.status().code(),
          absl::StrCat("ExactChecker: world element '", e.name, "': ", geom.status().message()));
    }
    impl->world.push_back({e.name, e.X_WG, *geom, TransformBox((*geom)->aabb_local, e.X_WG)});
  }
  impl->check_self = options.check_self && self_mask != nullptr;
  if (impl->check_self) {
    for (size_t a = 0; a < impl->robot.size(); ++a) {
      for (size_t b = a + 1; b < impl->robot.size(); ++b) {
        if (!self_mask->ignored(impl->robot[a].link, impl->robot[b].link)) {
          impl->self_pairs.emplace_back(static_cast<int>(a), static_cast<int>(b));
        }
      }
    }
  }
  return ExactChecker(std::move(impl));
}

const Model& ExactChecker::model() const { return impl_->model; }
int ExactChecker::num_robot_geometries() const { return static_cast<int>(impl_->robot.size()); }
int ExactChecker::num_world_geometries() const { return static_cast<int>(impl_->world.size()); }
int ExactChecker::num_self_pairs() const { return static_cast<int>(impl_->self_pairs.size()); }

uint64_t ExactChecker::ApproxBytes() const {
  const Impl& m = *impl_;
  uint64_t bytes = sizeof(Impl) + m.self_pairs.size() * sizeof(m.self_pairs[0]) +
                   m.link_radius.size() * (sizeof(double) + 1) +
                   m.model.num_links * (sizeof(Eigen::Isometry3d) + 128) + m.model.num_dofs * 64;
  std::set<const fcl::CollisionGeometryd*> seen;
  auto geom_bytes = [&](const Geom& g) -> uint64_t {
    if (!g || !seen.insert(g.get()).second) return 0;
    if (const auto* bvh = dynamic_cast<const fcl::BVHModel<fcl::OBBRSSd>*>(g.get())) {
      return sizeof(*bvh) + static_cast<uint64_t>(bvh->num_vertices) * sizeof(fcl::Vector3d) +
             static_cast<uint64_t>(bvh->num_tris) * sizeof(fcl::Triangle) +
             static_cast<uint64_t>(bvh->getNumBVs()) * sizeof(fcl::BVNode<fcl::OBBRSSd>) +
             static_cast<uint64_t>(bvh->num_tris) * sizeof(unsigned int);  // primitive indices
    }
    return 256;  // a primitive shape
  };
  for (const auto& r : m.robot) bytes += sizeof(r) + r.name.size() + geom_bytes(r.geom);
  for (const auto& w : m.world) bytes += sizeof(w) + w.name.size() + geom_bytes(w.geom);
  return bytes;
}

CheckResult ExactChecker::CheckWorld(const Eigen::Ref<const Eigen::VectorXd>& q, Data& data) const {
  ForwardKinematics(impl_->model, data, q);
  std::vector<Eigen::Isometry3d> X;
  std::vector<Box3> boxes;
  impl_->Pose(data, X, boxes);
  CheckResult r;
  impl_->CheckWorld(X, boxes, &r);
  return r;
}

CheckResult ExactChecker::CheckSelf(const Eigen::Ref<const Eigen::VectorXd>& q, Data& data) const {
  ForwardKinematics(impl_->model, data, q);
  std::vector<Eigen::Isometry3d> X;
  std::vector<Box3> boxes;
  impl_->Pose(data, X, boxes);
  CheckResult r;
  if (impl_->check_self) impl_->CheckSelf(X, boxes, &r);
  return r;
}

CheckResult ExactChecker::Check(const Eigen::Ref<const Eigen::VectorXd>& q, Data& data) const {
  ForwardKinematics(impl_->model, data, q);
  std::vector<Eigen::Isometry3d> X;
  std::vector<Box3> boxes;
  impl_->Pose(data, X, boxes);
  CheckResult r;
  impl_->CheckWorld(X, boxes, &r);
  if (!r.in_collision && impl_->check_self) impl_->CheckSelf(X, boxes, &r);
  return r;
}

DistanceResult ExactChecker::WorldDistance(const Eigen::Ref<const Eigen::VectorXd>& q,
                                           Data& data) const {
  ForwardKinematics(impl_->model, data, q);
  std::vector<Eigen::Isometry3d> X;
  std::vector<Box3> boxes;
  impl_->Pose(data, X, boxes);
  DistanceResult out;
  fcl::DistanceRequestd request(true, true);
  for (size_t g = 0; g < impl_->robot.size(); ++g) {
    for (size_t w = 0; w < impl_->world.size(); ++w) {
      if (BoxDistance(boxes[g], impl_->world[w].box) >= out.distance) continue;
      fcl::DistanceResultd result;
      ++out.num_narrow_phase;
      const double d = fcl::distance(impl_->robot[g].geom.get(), X[g], impl_->world[w].geom.get(),
                                     impl_->world[w].X_WG, request, result);
      if (d < out.distance) {
        out.distance = d;
        out.pair = impl_->WorldPair(static_cast<int>(g), static_cast<int>(w));
        NearestPointsInWorld(result, d, X[g], impl_->world[w].X_WG, &out.p_WA, &out.p_WB);
      }
    }
  }
  return out;
}

double ExactChecker::DisplacementBound(const Eigen::Ref<const Eigen::VectorXd>& q0,
                                       const Eigen::Ref<const Eigen::VectorXd>& q1) const {
  const Model& m = impl_->model;
  assert(q0.size() == m.num_dofs && q1.size() == m.num_dofs);
  double bound = 0.0;
  for (int l = 0; l < m.num_links; ++l) {
    if (!impl_->link_has_geometry[l]) continue;
    double reach = impl_->link_radius[l];  // bound on |P − o_k| for the current k
    double b = 0.0;
    for (int k = l; k >= 0; k = m.parent[k]) {
      const int d = m.dof_of_link[k];
      if (d >= 0) {
        const double delta = std::abs(m.dof_multiplier[k] * (q1[d] - q0[d]));
        b += m.joint_type[k] == JointType::kPrismatic ? delta : delta * reach;
      }
      reach += m.X_PJ[k].translation().norm();
      if (d >= 0 && m.joint_type[k] == JointType::kPrismatic) {
        reach += std::max(std::abs(m.dof_multiplier[k] * q0[d] + m.dof_offset[k]),
                          std::abs(m.dof_multiplier[k] * q1[d] + m.dof_offset[k]));
      }
    }
    bound = std::max(bound, b);
  }
  return bound;
}

MotionCheckResult ExactChecker::CheckMotion(const Eigen::Ref<const Eigen::VectorXd>& q0,
                                            const Eigen::Ref<const Eigen::VectorXd>& q1, Data& data,
                                            const MotionCheckOptions& options) const {
  MotionCheckResult out;
  out.displacement_bound = DisplacementBound(q0, q1);
  const double resolution = options.resolution > 0 ? options.resolution : 0.01;
  const double wanted = std::ceil(out.displacement_bound / resolution);
  int steps =
      std::max(1, wanted > options.max_steps ? options.max_steps : static_cast<int>(wanted));
  out.step_limited = wanted > options.max_steps;
  out.num_steps = steps;
  const double half_step_travel = out.displacement_bound / (2.0 * steps);
  Eigen::VectorXd q(q0.size());
  bool whole = true;
  for (int i = 0; i <= steps; ++i) {
    const double tau = static_cast<double>(i) / steps;
    if (tau > options.max_tau) {
      whole = false;
      break;
    }
    q = q0 + tau * (q1 - q0);
    ++out.num_checked;
    CheckResult r = Check(q, data);
    if (r.in_collision) {
      out.in_collision = true;
      out.tau = tau;
      out.contact = std::move(r);
      out.certified = false;
      return out;
    }
    if (options.certify)
      out.min_clearance = std::min(out.min_clearance, WorldDistance(q, data).distance);
  }
  out.certified =
      options.certify && whole && !out.step_limited && out.min_clearance > half_step_travel;
  return out;
}

}  // namespace automoma::collision
