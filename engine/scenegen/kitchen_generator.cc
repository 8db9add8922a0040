#include "engine/scenegen/kitchen_generator.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <optional>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "engine/common/status_macros.h"
#include "engine/kinematics/robot.h"

namespace automoma {
namespace {

namespace fs = std::filesystem;

// ---------------------------------------------------------------- randomness
// SplitMix64 finalizer (Steele, Lea & Flood, OOPSLA 2014). A stream is the
// counter sequence Finalize(seed + k·φ64), k = 1, 2, ...: the same numbers on
// every platform and standard library.
constexpr uint64_t kGolden = 0x9E3779B97F4A7C15ULL;
uint64_t Finalize(uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

class Stream {
 public:
  explicit Stream(uint64_t seed) : seed_(seed) {}
  uint64_t Next() { return Finalize(seed_ + kGolden * ++counter_); }
  /// Uniform in [a, b) from the top 53 bits.
  double Uniform(double a, double b) { return a + (b - a) * static_cast<double>(Next() >> 11) * 0x1.0p-53; }
  /// Uniform in [a, b], rounded to whole centimetres (tidy YAML, exact layout arithmetic in cm).
  double Cm(double a, double b) { return std::round(Uniform(a, b) * 100.0) / 100.0; }
  /// Uniform integer in [lo, hi].
  int Int(int lo, int hi) { return lo + static_cast<int>(Next() % static_cast<uint64_t>(hi - lo + 1)); }
  bool Chance(double p) { return Uniform(0, 1) < p; }
  template <typename T>
  void Shuffle(std::vector<T>& v) {  // Fisher–Yates
    for (int i = static_cast<int>(v.size()) - 1; i > 0; --i) std::swap(v[i], v[Int(0, i)]);
  }

 private:
  uint64_t seed_;
  uint64_t counter_ = 0;
};

// ---------------------------------------------------------------- constants
constexpr double kWallThickness = 0.10;  // m
constexpr double kWallHeight = 2.50;
constexpr double kFloorThickness = 0.05;
constexpr double kCounterDepth = 0.60;    // worktop depth of base_cabinet_drawer (URDF: x in [0, 0.6])
constexpr double kRegionGap = 0.03;       // approach region starts this far in front of the furniture
constexpr double kIslandHeight = 0.90;
constexpr double kTableHeight = 0.75;
constexpr double kCabinetGap = 0.02;      // between a task wall cabinet and its free-edge neighbour
constexpr double kTol = 1e-4;

// ---------------------------------------------------------------- objects
enum class ObjectKind { kWallCabinet, kBaseCabinet, kDishwasher, kFridge };

struct ObjectInfo {
  std::string file;  // in object_config_dir
  std::string joint;  // task joint
  Eigen::AlignedBox3d closed;  // AABB in O at the default joint values
  Eigen::AlignedBox3d sweep;   // AABB in O of the moving links over the joint range (SweptBounds)
  Eigen::Vector3d p_OH;        // handle origin in O
};

using ObjectInfos = std::map<ObjectKind, ObjectInfo>;

// Footprints measured on the object configs themselves (a probe scene with
// each object at the identity), so the layout follows the configs.
absl::StatusOr<ObjectInfos> MeasureObjects(const std::string& object_dir, const KitchenCheckOptions& check) {
  const std::vector<std::pair<ObjectKind, std::string>> files = {{ObjectKind::kWallCabinet, "wall_cabinet.yaml"},
                                                                  {ObjectKind::kBaseCabinet, "base_cabinet_drawer.yaml"},
                                                                  {ObjectKind::kDishwasher, "dishwasher.yaml"},
                                                                  {ObjectKind::kFridge, "fridge.yaml"}};
  std::string yaml = "name: probe\nbounds: {min: [-5, -5, -5], max: [5, 5, 5]}\nelements:\n";
  for (size_t i = 0; i < files.size(); ++i) {
    if (!fs::exists(fs::path(object_dir) / files[i].second)) {
      return absl::NotFoundError(absl::StrCat("object config '", (fs::path(object_dir) / files[i].second).string(),
                                              "' not found"));
    }
    absl::StrAppend(&yaml, "  - {name: o", i, ", type: object, config: ", files[i].second, ", xyz: [0, 0, 0]}\n");
  }
  AUTOMOMA_ASSIGN_OR_RETURN(const SceneDescription probe, ParseScene(yaml, object_dir, "scenegen object probe"));
  ObjectInfos infos;
  for (size_t i = 0; i < files.size(); ++i) {
    const std::string name = absl::StrCat("o", i);
    const SceneElement& e = *probe.FindElement(name);
    if (e.object->task_joints.empty()) {
      return absl::InvalidArgumentError(absl::StrCat("object config '", files[i].second, "' has no task joint"));
    }
    ObjectInfo info;
    info.file = files[i].second;
    info.joint = e.object->task_joints[0];
    AUTOMOMA_ASSIGN_OR_RETURN(info.closed, ElementBounds(probe, name));
    AUTOMOMA_ASSIGN_OR_RETURN(info.sweep, SweptBounds(probe, name, info.joint, check.sweep_samples));
    info.sweep.min().array() -= check.sweep_padding;
    info.sweep.max().array() += check.sweep_padding;
    AUTOMOMA_ASSIGN_OR_RETURN(info.p_OH, HandlePosition(probe, name));
    infos[files[i].first] = info;
  }
  return infos;
}

// ---------------------------------------------------------------- geometry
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

Eigen::AlignedBox3d Place(const Eigen::AlignedBox3d& local, const Eigen::Vector3d& xyz, int quarter) {
  const Eigen::Matrix3d R = QuarterTurn(quarter);
  Eigen::AlignedBox3d out;
  for (int c = 0; c < 8; ++c) out.extend(xyz + R * local.corner(static_cast<Eigen::AlignedBox3d::CornerType>(c)));
  return out;
}

Eigen::AlignedBox3d Inflated(Eigen::AlignedBox3d b, double xy) {
  b.min().head<2>().array() -= xy;
  b.max().head<2>().array() += xy;
  return b;
}

// A wall of the room seen from inside: points P(t, d) = corner + t·u + d·n
// (t along the wall, d out of it into the room). Objects on it get yaw
// quarter·π/2, which turns their x to n and their y to u.
struct Side {
  char id = 'N';
  Eigen::Vector2d corner, u, n;
  int quarter = 0;
  double length = 0;

  Eigen::Vector3d At(double t, double d, double z) const {
    const Eigen::Vector2d p = corner + t * u + d * n;
    return {p.x(), p.y(), z};
  }
};

Side MakeSide(char id, double Lx, double Ly) {
  switch (id) {
    case 'N': return {id, {-Lx / 2, Ly / 2}, {1, 0}, {0, -1}, 3, Lx};
    case 'E': return {id, {Lx / 2, Ly / 2}, {0, -1}, {-1, 0}, 2, Ly};
    case 'S': return {id, {Lx / 2, -Ly / 2}, {-1, 0}, {0, 1}, 1, Lx};
    default: return {'W', {-Lx / 2, -Ly / 2}, {0, 1}, {1, 0}, 0, Ly};
  }
}

// ---------------------------------------------------------------- layout
struct Elem {
  std::string name;
  enum class Type { kBox, kCylinder, kObject } type = Type::kBox;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  // box, in its frame
  double radius = 0, length = 0;                   // cylinder
  std::optional<ObjectKind> object;
  Eigen::Vector3d xyz = Eigen::Vector3d::Zero();
  int quarter = 0;
  std::vector<std::string> tags;
  Eigen::AlignedBox3d box;  // expected world AABB
};

struct Module {  // a floor-standing piece of a run
  double t0 = 0, t1 = 0;  // span along the wall
  double front = 0;       // extent out of the wall (handles included)
  double top = 0;         // height
};

struct PendingTarget {
  std::string element;
  ObjectKind object;
  KitchenTaskKind kind;
  char side;
  double t_centre;
  Eigen::AlignedBox3d region;
};

struct Worktop {
  Eigen::AlignedBox2d xy;
  double z;
};

class Layout {
 public:
  Layout(const ObjectInfos& objects, const KitchenCheckOptions& check, uint64_t seed)
      : objects_(objects), check_(check), rng_(seed) {
    region_depth_ = check.robot_footprint.maxCoeff() + 2 * check.footprint_margin + 0.03;
    region_width_ = check.robot_footprint.maxCoeff() + 2 * check.footprint_margin + 0.08;
  }

  Stream& rng() { return rng_; }
  const std::vector<Elem>& elems() const { return elems_; }
  const std::vector<PendingTarget>& targets() const { return targets_; }
  double Lx() const { return Lx_; }
  double Ly() const { return Ly_; }
  const std::string& failure() const { return failure_; }
  bool failed() const { return !failure_.empty(); }
  void Fail(std::string why) {
    if (failure_.empty()) failure_ = std::move(why);
  }
  const Side& side(char id) const { return sides_.at(id); }

  void Room(double Lx, double Ly, const std::string& walls) {
    Lx_ = Lx;
    Ly_ = Ly;
    for (char id : std::string("NESW")) sides_[id] = MakeSide(id, Lx, Ly);
    const double T = kWallThickness;
    AddBox("floor", {Lx + 2 * T, Ly + 2 * T, kFloorThickness}, {0, 0, -kFloorThickness / 2}, 0, {"floor"});
    for (char id : walls) {
      const bool ns = id == 'N' || id == 'S';
      const double sign = (id == 'N' || id == 'E') ? 1 : -1;
      const Eigen::Vector3d size = ns ? Eigen::Vector3d(Lx + 2 * T, T, kWallHeight) : Eigen::Vector3d(T, Ly, kWallHeight);
      const Eigen::Vector3d xyz = ns ? Eigen::Vector3d(0, sign * (Ly + T) / 2, kWallHeight / 2)
                                     : Eigen::Vector3d(sign * (Lx + T) / 2, 0, kWallHeight / 2);
      AddBox(absl::StrCat("wall_", WallName(id)), size, xyz, 0, {"wall"});
      walls_.push_back(id);
    }
  }
  const std::vector<char>& walls() const { return walls_; }

  // ---- runs
  /// A plain counter (box) of width w starting at t0 on `side`.
  void Counter(char side_id, double t0, double w) {
    const Side& s = side(side_id);
    const double h = CabinetHeight();
    const std::string name = absl::StrCat("counter_", std::string(1, side_id), "_", modules_[side_id].size());
    const Elem& e = AddBox(name, {kCounterDepth, w, h}, s.At(t0 + w / 2, kCounterDepth / 2, h / 2), s.quarter,
                           {"counter", RunTag(side_id)});
    modules_[side_id].push_back({t0, t0 + w, kCounterDepth, h});
    worktops_.push_back({Flat(e.box), h});
  }

  /// A floor-standing object (base cabinet, dishwasher, fridge) whose
  /// carcass starts at t0; returns its width along the wall.
  double FloorObject(char side_id, double t0, ObjectKind kind) {
    const Side& s = side(side_id);
    const ObjectInfo& info = objects_.at(kind);
    const double t_root = t0 - info.closed.min().y();
    const std::string base = kind == ObjectKind::kBaseCabinet  ? "base_cabinet"
                             : kind == ObjectKind::kDishwasher ? "dishwasher"
                                                               : "fridge";
    const std::string name = absl::StrCat(base, "_", std::string(1, side_id), "_", modules_[side_id].size());
    std::vector<std::string> tags = {kind == ObjectKind::kBaseCabinet ? "counter" : "appliance", base,
                                     RunTag(side_id)};
    const Elem& e = AddObject(name, kind, s.At(t_root, 0, 0), s.quarter, tags);
    const double w = info.closed.sizes().y();
    modules_[side_id].push_back({t0, t0 + w, info.closed.max().x(), info.closed.max().z()});
    if (kind == ObjectKind::kBaseCabinet) {
      worktops_.push_back({Flat(Place(Eigen::AlignedBox3d(Eigen::Vector3d(0, info.closed.min().y(), 0),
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

  double Width(ObjectKind kind) const { return objects_.at(kind).closed.sizes().y(); }
  double CabinetHeight() const { return objects_.at(ObjectKind::kBaseCabinet).closed.max().z(); }

  /// Lays out `pieces` (ObjectKind, or a counter of the given width when
  /// kind is empty) from t0 along +u; returns the end.
  double Run(char side_id, double t0, const std::vector<std::pair<std::optional<ObjectKind>, double>>& pieces) {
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

  /// Front of the run (handles included) over the span [a, b] along the wall.
  double FrontOver(char side_id, double a, double b) const {
    double f = 0;
    auto it = modules_.find(side_id);
    if (it == modules_.end()) return f;
    for (const Module& m : it->second) {
      if (m.t1 > a + kTol && m.t0 < b - kTol) f = std::max(f, m.front);
    }
    return f;
  }

  /// Highest module under [a, b] (0 when none).
  double TopOver(char side_id, double a, double b) const {
    double top = 0;
    auto it = modules_.find(side_id);
    if (it == modules_.end()) return top;
    for (const Module& m : it->second) {
      if (m.t1 > a + kTol && m.t0 < b - kTol) top = std::max(top, m.top);
    }
    return top;
  }

  // ---- wall cabinets
  /// The task wall cabinet, centred somewhere over [a, b] on `side`, with its
  /// handle at a random reachable height. False when no spot works.
  bool TaskWallCabinet(char side_id, double a, double b) {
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
      const double setback = FrontOver(side_id, t - region_width_ / 2, t + region_width_ / 2) + kRegionGap -
                             info.p_OH.x();
      if (Free(body, 0, true) && Free(sweep, 0, true) && setback <= check_.handle_max_setback - 0.01 &&
          TopOver(side_id, t - half, t + half) + 0.05 < body.min().z()) {
        candidates.push_back(t);
      }
    }
    if (candidates.empty()) return false;
    const double t = candidates[rng_.Int(0, static_cast<int>(candidates.size()) - 1)];
    const Elem& e =
        AddObject(kTaskWallCabinet, ObjectKind::kWallCabinet, s.At(t, 0, wall_cabinet_z_[side_id]), s.quarter,
                  {"task", "wall_cabinet", RunTag(side_id)});
    PendingTarget task{kTaskWallCabinet, ObjectKind::kWallCabinet, KitchenTaskKind::kDoor, side_id, t, {}};
    targets_.insert(targets_.begin(), task);
    Reserve(Place(info.sweep, e.xyz, e.quarter));
    task_t_ = t;
    return true;
  }

  /// Up to `count` more wall cabinets over the run [a, b] on `side`, at the
  /// run's cabinet height, each free of everything placed and reserved.
  /// Next to the task cabinet's free edge they keep kCabinetGap.
  int WallCabinets(char side_id, double a, double b, int count) {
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
      if (!Free(body, 0, true) || TopOver(side_id, t - w / 2, t + w / 2) + 0.05 >= body.min().z()) continue;
      AddObject(absl::StrCat("wall_cabinet_", std::string(1, side_id), "_", wall_cabinet_count_++), ObjectKind::kWallCabinet, xyz,
                s.quarter, {"wall_cabinet", RunTag(side_id)});
      ++placed;
    }
    return placed;
  }

  // ---- approach regions
  /// Computes and reserves every target's approach region; fails the layout
  /// when one is blocked by an element other than its own object.
  void ApproachRegions() {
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

  // ---- free-standing furniture and clutter
  /// A box (or cylinder when radius > 0) placed uniformly in the room
  /// interior, `clearance` (xy) from every element (but the walls when
  /// `against_walls`: it may stand against one) and free of reservations.
  bool FreeStanding(const std::string& name, const Eigen::Vector3d& size, double radius, double clearance,
                    bool against_walls, std::vector<std::string> tags, int tries = 200) {
    for (int i = 0; i < tries; ++i) {
      const int quarter = radius > 0 ? 0 : rng_.Int(0, 1);
      const Eigen::Vector3d extent = quarter ? Eigen::Vector3d(size.y(), size.x(), size.z()) : size;
      const Eigen::Vector3d xyz(rng_.Cm(-Lx_ / 2 + extent.x() / 2, Lx_ / 2 - extent.x() / 2),
                                rng_.Cm(-Ly_ / 2 + extent.y() / 2, Ly_ / 2 - extent.y() / 2), size.z() / 2);
      const Eigen::AlignedBox3d box(xyz - extent / 2, xyz + extent / 2);
      if (!Free(Inflated(box, clearance), 0, false, /*walls=*/!against_walls) || !Free(box, 0, true)) continue;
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
  const Eigen::AlignedBox3d& last_box() const { return last_; }

  /// Chairs beside the last free-standing piece (the table), free of everything.
  int Chairs(int count) {
    const Eigen::AlignedBox3d table = last_;
    const Eigen::Vector3d size(0.44, 0.44, 0.90);
    const Eigen::Vector3d c = table.center();
    std::vector<Eigen::Vector3d> spots = {{table.min().x() - 0.05 - size.x() / 2, c.y(), size.z() / 2},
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

  void AddWorktop(const Eigen::AlignedBox3d& box) { worktops_.push_back({Flat(box), box.max().z()}); }

  /// Small boxes/cylinders standing on worktops (counters, cabinet tops,
  /// island, table), clear of sweeps, regions and other elements.
  int WorktopClutter(int count) {
    int placed = 0;
    for (int i = 0; i < 60 * count && placed < count && !worktops_.empty(); ++i) {
      const Worktop& w = worktops_[rng_.Int(0, static_cast<int>(worktops_.size()) - 1)];
      const bool cylinder = rng_.Chance(0.5);
      const Eigen::Vector3d size = cylinder ? Eigen::Vector3d::Constant(2 * rng_.Cm(0.04, 0.10))
                                            : Eigen::Vector3d(rng_.Cm(0.08, 0.25), rng_.Cm(0.08, 0.25), 0);
      const double h = rng_.Cm(0.08, 0.32);
      if (w.xy.sizes().x() < size.x() + 0.06 || w.xy.sizes().y() < size.y() + 0.06) continue;
      const Eigen::Vector3d xyz(rng_.Cm(w.xy.min().x() + size.x() / 2 + 0.03, w.xy.max().x() - size.x() / 2 - 0.03),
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

  /// Bins and boxes on the floor against the walls.
  int FloorClutter(int count) {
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

  /// True when `box` (inflated by `margin` in xy) touches no element (floor
  /// aside; walls too unless `walls` is false) and, with `reservations`, no
  /// reserved region or sweep.
  bool Free(const Eigen::AlignedBox3d& box, double margin, bool reservations, bool walls = true) const {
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

  void Reserve(const Eigen::AlignedBox3d& box) { reserved_.push_back(box); }

 private:
  static std::string WallName(char id) {
    switch (id) {
      case 'N': return "north";
      case 'E': return "east";
      case 'S': return "south";
      default: return "west";
    }
  }
  static std::string RunTag(char id) { return absl::StrCat("run_", WallName(id)); }
  static Eigen::AlignedBox2d Flat(const Eigen::AlignedBox3d& b) { return {b.min().head<2>(), b.max().head<2>()}; }
  static Eigen::AlignedBox3d Round(const Eigen::AlignedBox3d& b) {
    auto r = [](const Eigen::Vector3d& v) { return Eigen::Vector3d((v * 1e4).array().round() / 1e4); };
    return {r(b.min()), r(b.max())};
  }
  char sides_of_task() const {
    for (const auto& t : targets_) {
      if (t.element == kTaskWallCabinet) return t.side;
    }
    return 0;
  }

  const Elem& AddBox(const std::string& name, const Eigen::Vector3d& size, const Eigen::Vector3d& xyz, int quarter,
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
  const Elem& AddCylinder(const std::string& name, double radius, double length, const Eigen::Vector3d& xyz,
                          std::vector<std::string> tags) {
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
  const Elem& AddObject(const std::string& name, ObjectKind kind, const Eigen::Vector3d& xyz, int quarter,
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

  const ObjectInfos& objects_;
  const KitchenCheckOptions& check_;
  Stream rng_;
  double region_depth_ = 0, region_width_ = 0;
  double Lx_ = 0, Ly_ = 0;
  std::map<char, Side> sides_;
  std::vector<char> walls_;
  std::vector<Elem> elems_;
  std::vector<Eigen::AlignedBox3d> reserved_;
  std::vector<PendingTarget> targets_;
  std::vector<Worktop> worktops_;
  std::map<char, std::vector<Module>> modules_;
  std::map<char, double> wall_cabinet_z_;
  std::optional<double> task_t_;
  int wall_cabinet_count_ = 0;
  int clutter_count_ = 0;
  Eigen::AlignedBox3d last_;
  std::string failure_;
};

using Piece = std::pair<std::optional<ObjectKind>, double>;
Piece Obj(ObjectKind k) { return {k, 0.0}; }
Piece Plain(double w) { return {std::nullopt, w}; }

double PiecesLength(const Layout& layout, const std::vector<Piece>& pieces) {
  double len = 0;
  for (const auto& [kind, w] : pieces) len += kind ? layout.Width(*kind) : w;
  return len;
}

// Clearance the fridge needs beyond its hinge side (+u) for its door sweep.
double FridgeHingeClearance(const ObjectInfos& objects) {
  const ObjectInfo& f = objects.at(ObjectKind::kFridge);
  return f.sweep.max().y() - f.closed.max().y() + 0.02;
}

// Room dimensions: a seed-only draw (r_x, r_y in [0, 1)) scaled per level,
// so the room of a seed shrinks as the level rises.
struct RoomDraw {
  double rx, ry;
};

void BuildLevel(int level, const RoomDraw& room, const ObjectInfos& objects, Layout& L) {
  Stream& rng = L.rng();
  auto dims = [&](double x0, double y0) {
    return std::pair<double, double>{std::round((x0 + 0.4 * room.rx) * 100) / 100,
                                     std::round((y0 + 0.4 * room.ry) * 100) / 100};
  };
  const ObjectKind kBase = ObjectKind::kBaseCabinet, kDish = ObjectKind::kDishwasher, kFridge = ObjectKind::kFridge;

  if (level == 1) {
    const auto [Lx, Ly] = dims(4.8, 4.4);
    L.Room(Lx, Ly, "N");
    const double w = rng.Cm(1.2, 2.4);
    const double t0 = rng.Cm(0.6, Lx - w - 0.6);
    L.Run('N', t0, {Plain(w)});
    if (!L.TaskWallCabinet('N', t0, t0 + w)) L.Fail("no spot for the task wall cabinet");
    L.ApproachRegions();
    return;
  }
  if (level == 6) {
    // Galley: north run (with the fridge at the open east end), south run,
    // closed at the west end.
    std::vector<Piece> north = {Obj(kBase), Obj(kBase), Obj(kDish), Plain(rng.Cm(0.6, 0.9))};
    rng.Shuffle(north);
    north.push_back(Obj(kFridge));
    std::vector<Piece> south = {Obj(kBase), Obj(kBase), Plain(rng.Cm(0.6, 1.2)), Plain(rng.Cm(0.6, 0.9))};
    rng.Shuffle(south);
    const double len_n = PiecesLength(L, north), len_s = PiecesLength(L, south);
    const double Lx = std::max(len_n + FridgeHingeClearance(objects) + rng.Cm(0.1, 0.5), len_s);
    auto front = [&](const std::vector<Piece>& pieces) {
      double f = kCounterDepth;
      for (const auto& [kind, w] : pieces) {
        if (kind) f = std::max(f, objects.at(*kind).closed.max().x());
      }
      return f;
    };
    const double gap = rng.Cm(1.20, 1.40);
    const double Ly = std::round((front(north) + gap + front(south)) * 1e4) / 1e4;
    L.Room(std::round(Lx * 100) / 100, Ly, "NSW");
    const double end_n = L.Run('N', 0.0, north);
    const double fridge_w = L.Width(kFridge);
    const double t0_s = L.side('S').length - len_s;  // south run ends at the west wall
    L.Run('S', t0_s, south);
    if (!L.TaskWallCabinet('N', 0.0, end_n - fridge_w)) L.Fail("no spot for the task wall cabinet");
    L.WallCabinets('N', 0.0, end_n - fridge_w, rng.Int(1, 2));
    L.WallCabinets('S', t0_s, t0_s + len_s, rng.Int(2, 3));
    L.ApproachRegions();
    if (L.WorktopClutter(rng.Int(11, 13)) < 11) L.Fail("not enough worktop clutter");
    L.FloorClutter(1);
    return;
  }

  // Levels 2–5: a north run from the west corner.
  std::vector<Piece> north;
  const auto [Lx, Ly] = level == 2 ? dims(4.6, 4.2) : dims(4.4, 4.0);
  if (level == 2) {
    L.Room(Lx, Ly, "NW");
    north = {Obj(kBase), Obj(kBase), Plain(rng.Cm(0.6, 1.2))};
    if (rng.Chance(0.5)) {
      north.push_back(Obj(kBase));
    } else if (rng.Chance(0.5)) {
      north.push_back(Plain(rng.Cm(0.6, 0.9)));
    }
    rng.Shuffle(north);
  } else {
    L.Room(Lx, Ly, level == 3 ? "NWE" : "NESW");
    north = {Obj(kBase), Obj(kBase), Obj(kDish), Plain(rng.Cm(0.6, 0.9))};
    rng.Shuffle(north);
    north.push_back(Obj(kFridge));
  }
  const double end_n = L.Run('N', 0.0, north);
  const double cabinets_end = level == 2 ? end_n : end_n - L.Width(kFridge);
  if (level >= 3 && end_n + FridgeHingeClearance(objects) > Lx) L.Fail("no room for the fridge door");
  if (!L.TaskWallCabinet('N', 0.0, cabinets_end)) L.Fail("no spot for the task wall cabinet");
  const int cabinets = L.WallCabinets('N', 0.0, cabinets_end, level == 2 ? rng.Int(1, 2) : 2);
  if (level >= 3 && cabinets < 1) L.Fail("no second wall cabinet");
  if (level >= 4) {
    // A short west run (L shape) from the south corner.
    std::vector<Piece> west = {Obj(kBase), Plain(rng.Cm(0.6, 1.2))};
    rng.Shuffle(west);
    const double t0 = rng.Cm(0.0, 0.3);
    L.Run('W', t0, west);
  }
  L.ApproachRegions();
  if (level >= 4) {
    // Level 5 shares the room with a table: a smaller island, a narrower aisle.
    const Eigen::Vector3d island = level == 4 ? Eigen::Vector3d(rng.Cm(1.2, 1.8), rng.Cm(0.7, 0.9), kIslandHeight)
                                              : Eigen::Vector3d(rng.Cm(1.0, 1.4), rng.Cm(0.6, 0.8), kIslandHeight);
    if (!L.FreeStanding("island", island, 0, level == 4 ? 0.8 : 0.6, false, {"island", "counter"})) {
      L.Fail("no room for the island");
    }
    L.AddWorktop(L.last_box());
  }
  if (level >= 5) {
    bool placed;
    if (rng.Chance(0.5)) {
      const double r = rng.Cm(0.35, 0.45);
      placed = L.FreeStanding("table", {2 * r, 2 * r, kTableHeight}, r, 0.5, true, {"furniture", "table"});
    } else {
      placed = L.FreeStanding("table", {rng.Cm(0.8, 1.2), rng.Cm(0.6, 0.8), kTableHeight}, 0, 0.5, true,
                              {"furniture", "table"});
    }
    if (!placed) {
      L.Fail("no room for the table");
      return;
    }
    Eigen::AlignedBox3d top = L.last_box();
    // Inset 0.3 of the half-size: the square inscribed in a round top has half-side r/√2 ≈ 0.71 r.
    top.min().head<2>() += 0.3 * top.sizes().head<2>() / 2;
    top.max().head<2>() -= 0.3 * top.sizes().head<2>() / 2;
    L.Chairs(2);
    L.AddWorktop(top);
    if (L.WorktopClutter(rng.Int(4, 6)) < 4) L.Fail("not enough worktop clutter");
    if (L.FloorClutter(rng.Int(1, 2)) < 1) L.Fail("no floor clutter");
  }
}

// ---------------------------------------------------------------- YAML
std::string Num(double v) {
  std::string s = absl::StrFormat("%.4f", v);
  while (!s.empty() && s.back() == '0') s.pop_back();
  if (!s.empty() && s.back() == '.') s.pop_back();
  if (s == "-0") return std::string(1, '0');  // (not s = "0": g++ 12 -Wrestrict false positive)
  return s;
}
std::string Vec(const Eigen::Vector3d& v) { return absl::StrCat("[", Num(v.x()), ", ", Num(v.y()), ", ", Num(v.z()), "]"); }
std::string Yaw(int quarter) {
  static const char* kYaw[4] = {"0", "1.5707963267949", "3.14159265358979", "-1.5707963267949"};
  return kYaw[quarter & 3];
}

std::string ToYaml(const Layout& L, const ObjectInfos& objects, const std::string& name, int level, uint64_t seed,
                   uint64_t layout_seed, int attempt, const std::string& object_prefix) {
  std::string y;
  absl::StrAppend(&y, "# ", name, ": procedural kitchen, level ", level, ", seed ", seed,
                  " (layout stream ", absl::StrFormat("0x%016x", layout_seed), ", attempt ", attempt, ").\n",
                  "# Generated by `automoma scene generate --level ", level, " --seed ", seed,
                  "` (engine/scenegen/kitchen_generator.h); do not edit by hand.\n",
                  "# Task object: element `", kTaskWallCabinet, "` (tag task), joint door_joint.\n",
                  "# Targets (element, kind, joint, approach region min..max in W, m):\n");
  for (const PendingTarget& t : L.targets()) {
    absl::StrAppend(&y, "#   ", t.element, " ", std::string(KitchenTaskKindName(t.kind)), " ", objects.at(t.object).joint, " ",
                    Vec(t.region.min()), "..", Vec(t.region.max()), "\n");
  }
  const double T = kWallThickness;
  absl::StrAppend(&y, "name: ", name, "\n");
  absl::StrAppend(&y, "bounds: {min: ", Vec({-L.Lx() / 2 - T, -L.Ly() / 2 - T, -kFloorThickness}),
                  ", max: ", Vec({L.Lx() / 2 + T, L.Ly() / 2 + T, kWallHeight}), "}\n");
  absl::StrAppend(&y, "elements:\n");
  for (const Elem& e : L.elems()) {
    absl::StrAppend(&y, "  - {name: ", e.name);
    switch (e.type) {
      case Elem::Type::kBox: absl::StrAppend(&y, ", type: box, size: ", Vec(e.size)); break;
      case Elem::Type::kCylinder:
        absl::StrAppend(&y, ", type: cylinder, radius: ", Num(e.radius), ", length: ", Num(e.length));
        break;
      case Elem::Type::kObject:
        absl::StrAppend(&y, ", type: object, config: ", object_prefix, objects.at(*e.object).file);
        break;
    }
    absl::StrAppend(&y, ", xyz: ", Vec(e.xyz));
    if (e.quarter != 0) absl::StrAppend(&y, ", rpy: [0, 0, ", Yaw(e.quarter), "]");
    if (e.object) absl::StrAppend(&y, ", joints: {", objects.at(*e.object).joint, ": 0}");
    absl::StrAppend(&y, ", tags: [", absl::StrJoin(e.tags, ", "), "]}\n");
  }
  return y;
}

}  // namespace

std::string KitchenSceneName(int level, uint64_t seed) {
  return seed == 0 ? absl::StrCat("kitchen_level", level) : absl::StrCat("kitchen_level", level, "_seed", seed);
}

absl::StatusOr<GeneratedKitchen> GenerateKitchen(const KitchenOptions& options) {
  if (options.level < kMinKitchenLevel || options.level > kMaxKitchenLevel) {
    return absl::InvalidArgumentError(absl::StrCat("kitchen level must be in [", kMinKitchenLevel, ", ",
                                                   kMaxKitchenLevel, "], got ", options.level));
  }
  if (options.max_attempts < 1) {
    return absl::InvalidArgumentError(absl::StrCat("max_attempts must be >= 1, got ", options.max_attempts));
  }
  if (options.object_config_dir.empty() || options.scene_dir.empty()) {
    return absl::InvalidArgumentError("object_config_dir and scene_dir must be given");
  }
  const fs::path object_dir = fs::absolute(options.object_config_dir);
  const fs::path scene_dir = fs::absolute(options.scene_dir);
  AUTOMOMA_ASSIGN_OR_RETURN(const ObjectInfos objects, MeasureObjects(object_dir.string(), options.check));
  KitchenCheckOptions check = options.check;
  std::optional<RobotDescription> robot;
  if (check.reach_robot == nullptr) {
    const fs::path robot_path = options.robot_config.empty()
                                    ? (object_dir / ".." / "robots" / "summit_franka.yaml").lexically_normal()
                                    : fs::absolute(options.robot_config);
    if (!fs::exists(robot_path)) {
      return absl::NotFoundError(absl::StrCat("robot config '", robot_path.string(), "' not found"));
    }
    AUTOMOMA_ASSIGN_OR_RETURN(robot, LoadRobotConfig(robot_path.string()));
    check.reach_robot = &*robot;
  }
  std::string prefix = fs::path(fs::relative(object_dir, scene_dir)).generic_string();
  if (prefix.empty() || prefix == ".") {
    prefix = "";
  } else {
    prefix += "/";
  }

  Stream room_stream(Finalize(options.seed ^ 0x6B69746368656E00ULL));  // seed only: same room draw for every level
  const RoomDraw room{room_stream.Uniform(0, 1), room_stream.Uniform(0, 1)};
  const std::string name = KitchenSceneName(options.level, options.seed);
  std::string last_problems;
  for (int attempt = 0; attempt < options.max_attempts; ++attempt) {
    const uint64_t layout_seed =
        Finalize(Finalize(options.seed + kGolden * static_cast<uint64_t>(options.level)) + static_cast<uint64_t>(attempt));
    Layout layout(objects, options.check, layout_seed);
    BuildLevel(options.level, room, objects, layout);
    if (layout.failed()) {
      last_problems = layout.failure();
      continue;
    }
    GeneratedKitchen out;
    out.yaml = ToYaml(layout, objects, name, options.level, options.seed, layout_seed, attempt, prefix);
    AUTOMOMA_ASSIGN_OR_RETURN(out.scene, ParseScene(out.yaml, scene_dir.string(), name + ".yaml"));
    for (const PendingTarget& t : layout.targets()) {
      KitchenTarget target;
      target.element = t.element;
      target.object_config = prefix + objects.at(t.object).file;
      target.kind = t.kind;
      target.joint = objects.at(t.object).joint;
      target.X_WO = out.scene.FindElement(t.element)->X_WE;
      target.approach_region = t.region;
      out.targets.push_back(std::move(target));
    }
    const std::vector<KitchenProblem> problems = CheckKitchen(out.scene, out.targets, check);
    if (!problems.empty()) {
      std::vector<std::string> lines;
      for (const auto& p : problems) lines.push_back(p.message);
      last_problems = absl::StrJoin(lines, "; ");
      continue;
    }
    out.attempts = attempt + 1;
    out.layout_seed = layout_seed;
    out.free_floor_area = FreeFloorArea(out.scene, options.check.base_clearance);
    if (options.level == 6) {
      double north = std::numeric_limits<double>::infinity(), south = -north;
      for (const auto& e : out.scene.elements) {
        const bool n = std::find(e.tags.begin(), e.tags.end(), "run_north") != e.tags.end();
        const bool s = std::find(e.tags.begin(), e.tags.end(), "run_south") != e.tags.end();
        if (!n && !s) continue;
        AUTOMOMA_ASSIGN_OR_RETURN(const Eigen::AlignedBox3d b, ElementBounds(out.scene, e.name));
        if (b.min().z() >= options.check.base_clearance) continue;  // wall cabinets
        if (n) north = std::min(north, b.min().y());
        if (s) south = std::max(south, b.max().y());
      }
      out.galley_width = north - south;
    }
    return out;
  }
  return absl::InternalError(absl::StrCat("no valid level-", options.level, " kitchen for seed ", options.seed, " in ",
                                          options.max_attempts, " attempts; last: ", last_problems));
}

}  // namespace automoma
