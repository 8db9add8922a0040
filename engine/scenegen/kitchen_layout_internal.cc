#include "engine/scenegen/kitchen_layout_internal.h"

#include <algorithm>
#include <filesystem>

#include "absl/strings/str_cat.h"
#include "engine/common/status_macros.h"
#include "engine/scene/scene.h"
#include "engine/scenegen/kitchen_generator.h"

namespace automoma::scenegen_internal {
namespace {

namespace fs = std::filesystem;

// R_z(k·π/2) exactly.
Eigen::Matrix3d QuarterTurn(int k) {
  const int c[4] = {1, 0, -1, 0}, s[4] = {0, 1, 0, -1};
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  R(0, 0) = c[k & 3];
  R(0, 1) = -s[k & 3];
  R(1, 0) = s[k & 3];
  R(1, 1) = c[k & 3];
  return R;
}

Eigen::AlignedBox3d Inflated(Eigen::AlignedBox3d b, double xy) {
  b.min().head<2>().array() -= xy;
  b.max().head<2>().array() += xy;
  return b;
}

Side MakeSide(char id, double Lx, double Ly) {
  switch (id) {
    case 'N':
      return {id, {-Lx / 2, Ly / 2}, {1, 0}, {0, -1}, 3, Lx};
    case 'E':
      return {id, {Lx / 2, Ly / 2}, {0, -1}, {-1, 0}, 2, Ly};
    case 'S':
      return {id, {Lx / 2, -Ly / 2}, {-1, 0}, {0, 1}, 1, Lx};
    default:
      return {'W', {-Lx / 2, -Ly / 2}, {0, 1}, {1, 0}, 0, Ly};
  }
}

std::string WallName(char id) {
  switch (id) {
    case 'N':
      return "north";
    case 'E':
      return "east";
    case 'S':
      return "south";
    default:
      return "west";
  }
}
std::string RunTag(char id) { return absl::StrCat("run_", WallName(id)); }
Eigen::AlignedBox2d Flat(const Eigen::AlignedBox3d& b) {
  return {b.min().head<2>(), b.max().head<2>()};
}
Eigen::AlignedBox3d Round(const Eigen::AlignedBox3d& b) {
  auto r = [](const Eigen::Vector3d& v) {
    return Eigen::Vector3d((v * 1e4).array().round() / 1e4);
  };
  return {r(b.min()), r(b.max())};
}

}  // namespace

absl::StatusOr<ObjectInfos> MeasureObjects(const std::string& object_dir,
                                           const KitchenCheckOptions& check) {
  const std::vector<std::pair<ObjectKind, std::string>> files = {
      {ObjectKind::kWallCabinet, "wall_cabinet.yaml"},
      {ObjectKind::kBaseCabinet, "base_cabinet_drawer.yaml"},
      {ObjectKind::kDishwasher, "dishwasher.yaml"},
      {ObjectKind::kFridge, "fridge.yaml"}};
  std::string yaml = "name: probe\nbounds: {min: [-5, -5, -5], max: [5, 5, 5]}\nelements:\n";
  for (size_t i = 0; i < files.size(); ++i) {
    if (!fs::exists(fs::path(object_dir) / files[i].second)) {
      return absl::NotFoundError(absl::StrCat(
          "object config '", (fs::path(object_dir) / files[i].second).string(), "' not found"));
    }
    absl::StrAppend(&yaml, "  - {name: o", i, ", type: object, config: ", files[i].second,
                    ", xyz: [0, 0, 0]}\n");
  }
  AUTOMOMA_ASSIGN_OR_RETURN(const SceneDescription probe,
                            ParseScene(yaml, object_dir, "scenegen object probe"));
  ObjectInfos infos;
  for (size_t i = 0; i < files.size(); ++i) {
    const std::string name = absl::StrCat("o", i);
    const SceneElement& e = *probe.FindElement(name);
    if (e.object->task_joints.empty()) {
      return absl::InvalidArgumentError(
          absl::StrCat("object config '", files[i].second, "' has no task joint"));
    }
    ObjectInfo info;
    info.file = files[i].second;
    info.joint = e.object->task_joints[0];
    AUTOMOMA_ASSIGN_OR_RETURN(info.closed, ElementBounds(probe, name));
    AUTOMOMA_ASSIGN_OR_RETURN(info.sweep,
                              SweptBounds(probe, name, info.joint, check.sweep_samples));
    info.sweep.min().array() -= check.sweep_padding;
    info.sweep.max().array() += check.sweep_padding;
    AUTOMOMA_ASSIGN_OR_RETURN(info.p_OH, HandlePosition(probe, name));
    infos[files[i].first] = info;
  }
  return infos;
}

double FridgeHingeClearance(const ObjectInfos& objects) {
  const ObjectInfo& f = objects.at(ObjectKind::kFridge);
  return f.sweep.max().y() - f.closed.max().y() + 0.02;
}

Eigen::AlignedBox3d Place(const Eigen::AlignedBox3d& local, const Eigen::Vector3d& xyz,
                          int quarter) {
  const Eigen::Matrix3d R = QuarterTurn(quarter);
  Eigen::AlignedBox3d out;
  for (int c = 0; c < 8; ++c)
    out.extend(xyz + R * local.corner(static_cast<Eigen::AlignedBox3d::CornerType>(c)));
  return out;
}

KitchenLayout::KitchenLayout(const ObjectInfos& objects, const KitchenCheckOptions& check,
                             uint64_t seed)
    : objects_(objects), check_(check), rng_(seed) {
  region_depth_ = check.robot_footprint.maxCoeff() + 2 * check.footprint_margin + 0.03;
  region_width_ = check.robot_footprint.maxCoeff() + 2 * check.footprint_margin + 0.08;
}

double KitchenLayout::PiecesLength(const std::vector<Piece>& pieces) const {
  double len = 0;
  for (const auto& [kind, w] : pieces) len += kind ? Width(*kind) : w;
  return len;
}

void KitchenLayout::Room(double Lx, double Ly, const std::string& walls) {
  Lx_ = Lx;
  Ly_ = Ly;
  for (char id : std::string("NESW")) sides_[id] = MakeSide(id, Lx, Ly);
  const double T = kWallThickness;
  AddBox("floor", {Lx + 2 * T, Ly + 2 * T, kFloorThickness}, {0, 0, -kFloorThickness / 2}, 0,
         {"floor"});
  for (char id : walls) {
    const bool ns = id == 'N' || id == 'S';
    const double sign = (id == 'N' || id == 'E') ? 1 : -1;
    const Eigen::Vector3d size =
        ns ? Eigen::Vector3d(Lx + 2 * T, T, kWallHeight) : Eigen::Vector3d(T, Ly, kWallHeight);
    const Eigen::Vector3d xyz = ns ? Eigen::Vector3d(0, sign * (Ly + T) / 2, kWallHeight / 2)
                                   : Eigen::Vector3d(sign * (Lx + T) / 2, 0, kWallHeight / 2);
    AddBox(absl::StrCat("wall_", WallName(id)), size, xyz, 0, {"wall"});
    walls_.push_back(id);
  }
}

void KitchenLayout::Counter(char side_id, double t0, double w) {
  const Side& s = side(side_id);
  const double h = CabinetHeight();
  const std::string name =
      absl::StrCat("counter_", std::string(1, side_id), "_", modules_[side_id].size());
  const Elem& e = AddBox(name, {kCounterDepth, w, h}, s.At(t0 + w / 2, kCounterDepth / 2, h / 2),
                         s.quarter, {"counter", RunTag(side_id)});
  modules_[side_id].push_back({t0, t0 + w, kCounterDepth, h});
  worktops_.push_back({Flat(e.box), h});
}

double KitchenLayout::FloorObject(char side_id, double t0, ObjectKind kind) {
  const Side& s = side(side_id);
  const ObjectInfo& info = objects_.at(kind);
  const double t_root = t0 - info.closed.min().y();
  const std::string base = kind == ObjectKind::kBaseCabinet  ? "base_cabinet"
                           : kind == ObjectKind::kDishwasher ? "dishwasher"
                                                             : "fridge";
  const std::string name =
      absl::StrCat(base, "_", std::string(1, side_id), "_", modules_[side_id].size());
  std::vector<std::string> tags = {kind == ObjectKind::kBaseCabinet ? "counter" : "appliance", base,
                                   RunTag(side_id)};
  const Elem& e = AddObject(name, kind, s.At(t_root, 0, 0), s.quarter, tags);
  const double w = info.closed.sizes().y();
  modules_[side_id].push_back({t0, t0 + w, info.closed.max().x(), info.closed.max().z()});
  if (kind == ObjectKind::kBaseCabinet) {
    worktops_.push_back(
        {Flat(Place(Eigen::AlignedBox3d(Eigen::Vector3d(0, info.closed.min().y(), 0),
                                        Eigen::Vector3d(kCounterDepth, info.closed.max().y(), 0)),
                    e.xyz, e.quarter)),
         info.closed.max().z()});
  }
  const KitchenTaskKind task = kind == ObjectKind::kBaseCabinet  ? KitchenTaskKind::kDrawer
                               : kind == ObjectKind::kDishwasher ? KitchenTaskKind::kDishwasher
                                                                 : KitchenTaskKind::kFridge;
  targets_.push_back({name, kind, task, side_id, t0 + w / 2, {}});
  Reserve(Place(info.sweep, e.xyz, e.quarter));
  return w;
}

double KitchenLayout::Run(char side_id, double t0, const std::vector<Piece>& pieces) {
  double t = t0;
  for (const auto& [kind, w] : pieces) {
    if (kind) {
      t += FloorObject(side_id, t, *kind);
    } else {
      Counter(side_id, t, w);
      t += w;
    }
  }
  return t;
}

// The largest `field` of the side's modules that overlap (a, b); 0 for none.
double KitchenLayout::MaxOver(char side_id, double a, double b, double Module::*field) const {
  double most = 0;
  auto it = modules_.find(side_id);
  if (it == modules_.end()) return most;
  for (const Module& m : it->second) {
    if (m.t1 > a + kTol && m.t0 < b - kTol) most = std::max(most, m.*field);
  }
  return most;
}

double KitchenLayout::FrontOver(char side_id, double a, double b) const {
  return MaxOver(side_id, a, b, &Module::front);
}

double KitchenLayout::TopOver(char side_id, double a, double b) const {
  return MaxOver(side_id, a, b, &Module::top);
}

bool KitchenLayout::TaskWallCabinet(char side_id, double a, double b) {
  const ObjectInfo& info = objects_.at(ObjectKind::kWallCabinet);
  const Side& s = side(side_id);
  const double half = info.closed.sizes().y() / 2;
  const double z_handle = rng_.Cm(check_.handle_min_z + 0.02, check_.handle_max_z - 0.02);
  wall_cabinet_z_[side_id] = z_handle - info.p_OH.z();
  std::vector<double> candidates;
  for (double t = std::ceil((a + half) * 100) / 100; t <= b - half + 1e-9; t += 0.05) {
    const Eigen::Vector3d xyz = s.At(t, 0, wall_cabinet_z_[side_id]);
    const Eigen::AlignedBox3d body = Place(info.closed, xyz, s.quarter);
    const Eigen::AlignedBox3d sweep = Place(info.sweep, xyz, s.quarter);
    const double setback = FrontOver(side_id, t - region_width_ / 2, t + region_width_ / 2) +
                           kRegionGap - info.p_OH.x();
    if (Free(body, 0, true) && Free(sweep, 0, true) &&
        setback <= check_.handle_max_setback - 0.01 &&
        TopOver(side_id, t - half, t + half) + 0.05 < body.min().z()) {
      candidates.push_back(t);
    }
  }
  if (candidates.empty()) return false;
  const double t = candidates[rng_.Int(0, static_cast<int>(candidates.size()) - 1)];
  const Elem& e =
      AddObject(kTaskWallCabinet, ObjectKind::kWallCabinet, s.At(t, 0, wall_cabinet_z_[side_id]),
                s.quarter, {"task", "wall_cabinet", RunTag(side_id)});
  PendingTarget task{
      kTaskWallCabinet, ObjectKind::kWallCabinet, KitchenTaskKind::kDoor, side_id, t, {}};
  targets_.insert(targets_.begin(), task);
  Reserve(Place(info.sweep, e.xyz, e.quarter));
  task_t_ = t;
  return true;
}

int KitchenLayout::WallCabinets(char side_id, double a, double b, int count) {
  const ObjectInfo& info = objects_.at(ObjectKind::kWallCabinet);
  const Side& s = side(side_id);
  const double w = info.closed.sizes().y();
  if (!wall_cabinet_z_.contains(side_id)) wall_cabinet_z_[side_id] = rng_.Cm(1.30, 1.40);
  const double z = wall_cabinet_z_[side_id];
  std::vector<double> slots;
  if (side_id == sides_of_task() && task_t_) {
    // Flush runs on both sides of the task cabinet, on its grid.
    for (double t = *task_t_ - w - kCabinetGap; t - w / 2 >= a - 1e-9; t -= w) slots.push_back(t);
    for (double t = *task_t_ + w; t + w / 2 <= b + 1e-9; t += w) slots.push_back(t);
  } else {
    for (double t = a + w / 2; t + w / 2 <= b + 1e-9; t += w) slots.push_back(t);
  }
  rng_.Shuffle(slots);
  int placed = 0;
  for (double t : slots) {
    if (placed == count) break;
    const Eigen::Vector3d xyz = s.At(t, 0, z);
    const Eigen::AlignedBox3d body = Place(info.closed, xyz, s.quarter);
    if (!Free(body, 0, true) || TopOver(side_id, t - w / 2, t + w / 2) + 0.05 >= body.min().z())
      continue;
    AddObject(absl::StrCat("wall_cabinet_", std::string(1, side_id), "_", wall_cabinet_count_++),
              ObjectKind::kWallCabinet, xyz, s.quarter, {"wall_cabinet", RunTag(side_id)});
    ++placed;
  }
  return placed;
}

void KitchenLayout::ApproachRegions() {
  for (PendingTarget& t : targets_) {
    const Side& s = side(t.side);
    double a = t.t_centre - region_width_ / 2;
    a = std::clamp(a, 0.0, s.length - region_width_);
    const double b = a + region_width_;
    const double d0 = FrontOver(t.side, a, b) + kRegionGap;
    Eigen::AlignedBox3d region;
    region.extend(s.At(a, d0, 0));
    region.extend(s.At(b, d0 + region_depth_, check_.base_clearance));
    t.region = Round(region);
    for (const Elem& e : elems_) {
      if (e.name != t.element && BoxesOverlap(t.region, e.box, kTol)) {
        Fail(absl::StrCat("approach region of ", t.element, " blocked by ", e.name));
      }
    }
    Reserve(t.region);
  }
}

bool KitchenLayout::FreeStanding(const std::string& name, const Eigen::Vector3d& size,
                                 double radius, double clearance, bool against_walls,
                                 std::vector<std::string> tags, int tries) {
  for (int i = 0; i < tries; ++i) {
    const int quarter = radius > 0 ? 0 : rng_.Int(0, 1);
    const Eigen::Vector3d extent = quarter ? Eigen::Vector3d(size.y(), size.x(), size.z()) : size;
    const Eigen::Vector3d xyz(rng_.Cm(-Lx_ / 2 + extent.x() / 2, Lx_ / 2 - extent.x() / 2),
                              rng_.Cm(-Ly_ / 2 + extent.y() / 2, Ly_ / 2 - extent.y() / 2),
                              size.z() / 2);
    const Eigen::AlignedBox3d box(xyz - extent / 2, xyz + extent / 2);
    if (!Free(Inflated(box, clearance), 0, false, /*walls=*/!against_walls) || !Free(box, 0, true))
      continue;
    if (radius > 0) {
      AddCylinder(name, radius, size.z(), xyz, tags);
    } else {
      AddBox(name, size, xyz, quarter, tags);
    }
    last_ = box;
    return true;
  }
  return false;
}

int KitchenLayout::Chairs(int count) {
  const Eigen::AlignedBox3d table = last_;
  const Eigen::Vector3d size(0.44, 0.44, 0.90);
  const Eigen::Vector3d c = table.center();
  std::vector<Eigen::Vector3d> spots = {
      {table.min().x() - 0.05 - size.x() / 2, c.y(), size.z() / 2},
      {table.max().x() + 0.05 + size.x() / 2, c.y(), size.z() / 2},
      {c.x(), table.min().y() - 0.05 - size.y() / 2, size.z() / 2},
      {c.x(), table.max().y() + 0.05 + size.y() / 2, size.z() / 2}};
  rng_.Shuffle(spots);
  int placed = 0;
  for (const auto& xyz : spots) {
    if (placed == count) break;
    Eigen::Vector3d p(std::round(xyz.x() * 1e4) / 1e4, std::round(xyz.y() * 1e4) / 1e4, xyz.z());
    const Eigen::AlignedBox3d box(p - size / 2, p + size / 2);
    if (!Free(Inflated(box, 0.02), 0, true)) continue;
    AddBox(absl::StrCat("chair_", placed), size, p, 0, {"furniture", "chair"});
    ++placed;
  }
  return placed;
}

void KitchenLayout::AddWorktop(const Eigen::AlignedBox3d& box) {
  worktops_.push_back({Flat(box), box.max().z()});
}

int KitchenLayout::WorktopClutter(int count) {
  int placed = 0;
  for (int i = 0; i < 60 * count && placed < count && !worktops_.empty(); ++i) {
    const Worktop& w = worktops_[rng_.Int(0, static_cast<int>(worktops_.size()) - 1)];
    const bool cylinder = rng_.Chance(0.5);
    const Eigen::Vector3d size = cylinder
                                     ? Eigen::Vector3d::Constant(2 * rng_.Cm(0.04, 0.10))
                                     : Eigen::Vector3d(rng_.Cm(0.08, 0.25), rng_.Cm(0.08, 0.25), 0);
    const double h = rng_.Cm(0.08, 0.32);
    if (w.xy.sizes().x() < size.x() + 0.06 || w.xy.sizes().y() < size.y() + 0.06) continue;
    const Eigen::Vector3d xyz(
        rng_.Cm(w.xy.min().x() + size.x() / 2 + 0.03, w.xy.max().x() - size.x() / 2 - 0.03),
        rng_.Cm(w.xy.min().y() + size.y() / 2 + 0.03, w.xy.max().y() - size.y() / 2 - 0.03),
        w.z + h / 2);
    const Eigen::Vector3d extent(size.x(), size.y(), h);
    const Eigen::AlignedBox3d box(xyz - extent / 2, xyz + extent / 2);
    if (!Free(Inflated(box, 0.02), 0, true)) continue;
    const std::string name = absl::StrCat("clutter_", clutter_count_++);
    if (cylinder) {
      AddCylinder(name, size.x() / 2, h, xyz, {"clutter"});
    } else {
      AddBox(name, extent, xyz, 0, {"clutter"});
    }
    ++placed;
  }
  return placed;
}

int KitchenLayout::FloorClutter(int count) {
  int placed = 0;
  for (int i = 0; i < 80 * count && placed < count && !walls_.empty(); ++i) {
    const Side& s = side(walls_[rng_.Int(0, static_cast<int>(walls_.size()) - 1)]);
    const bool cylinder = rng_.Chance(0.5);
    const double depth = cylinder ? 2 * rng_.Cm(0.15, 0.20) : rng_.Cm(0.30, 0.50);
    const double width = cylinder ? depth : rng_.Cm(0.30, 0.50);
    const double h = cylinder ? rng_.Cm(0.50, 0.70) : rng_.Cm(0.30, 0.60);
    const double t = rng_.Cm(width / 2 + 0.02, s.length - width / 2 - 0.02);
    const Eigen::Vector3d xyz = s.At(t, depth / 2, h / 2);  // against the wall
    Eigen::AlignedBox3d box;
    box.extend(s.At(t - width / 2, 0, 0));
    box.extend(s.At(t + width / 2, depth, h));
    if (!Free(box, 0, true)) continue;
    const std::string name = absl::StrCat("clutter_", clutter_count_++);
    if (cylinder) {
      AddCylinder(name, depth / 2, h, xyz, {"clutter"});
    } else {
      AddBox(name, Eigen::Vector3d(depth, width, h), xyz, s.quarter, {"clutter"});
    }
    ++placed;
  }
  return placed;
}

bool KitchenLayout::Free(const Eigen::AlignedBox3d& box, double margin, bool reservations,
                         bool walls) const {
  const Eigen::AlignedBox3d b = Inflated(box, margin);
  for (const Elem& e : elems_) {
    if (e.name == "floor" || (!walls && !e.tags.empty() && e.tags[0] == "wall")) continue;
    if (BoxesOverlap(b, e.box, kTol)) return false;
  }
  if (reservations) {
    for (const auto& r : reserved_) {
      if (BoxesOverlap(b, r, kTol)) return false;
    }
  }
  return true;
}

char KitchenLayout::sides_of_task() const {
  for (const auto& t : targets_) {
    if (t.element == kTaskWallCabinet) return t.side;
  }
  return 0;
}

const Elem& KitchenLayout::AddBox(const std::string& name, const Eigen::Vector3d& size,
                                  const Eigen::Vector3d& xyz, int quarter,
                                  std::vector<std::string> tags) {
  Elem e;
  e.name = name;
  e.type = Elem::Type::kBox;
  e.size = size;
  e.xyz = xyz;
  e.quarter = quarter;
  e.tags = std::move(tags);
  e.box = Place(Eigen::AlignedBox3d(-size / 2, size / 2), xyz, quarter);
  elems_.push_back(std::move(e));
  return elems_.back();
}

const Elem& KitchenLayout::AddCylinder(const std::string& name, double radius, double length,
                                       const Eigen::Vector3d& xyz, std::vector<std::string> tags) {
  Elem e;
  e.name = name;
  e.type = Elem::Type::kCylinder;
  e.radius = radius;
  e.length = length;
  e.xyz = xyz;
  e.tags = std::move(tags);
  const Eigen::Vector3d half(radius, radius, length / 2);
  e.box = Eigen::AlignedBox3d(xyz - half, xyz + half);
  elems_.push_back(std::move(e));
  return elems_.back();
}

const Elem& KitchenLayout::AddObject(const std::string& name, ObjectKind kind,
                                     const Eigen::Vector3d& xyz, int quarter,
                                     std::vector<std::string> tags) {
  Elem e;
  e.name = name;
  e.type = Elem::Type::kObject;
  e.object = kind;
  e.xyz = xyz;
  e.quarter = quarter;
  e.tags = std::move(tags);
  e.box = Place(objects_.at(kind).closed, xyz, quarter);
  elems_.push_back(std::move(e));
  return elems_.back();
}

}  // namespace automoma::scenegen_internal
