#pragma once
// The state a kitchen layout is built in (engine/scenegen/kitchen_generator.h):
// the room, the placed elements, the reserved volumes (door sweeps, approach
// regions), the runs' modules and worktops, and the layout's random stream.
// The level recipes (kitchen_recipes_internal.h) drive it; the generator
// writes its elements as scene YAML. Internal to engine/scenegen.

#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/statusor.h"
#include "engine/common/random.h"
#include "engine/scenegen/kitchen_check.h"

namespace automoma::scenegen_internal {

// ---------------------------------------------------------------- randomness
// The SplitMix64 counter stream of engine/common/random.h: z_k =
// Finalize(seed + k·φ64), k = 1, 2, ..., the same numbers on every platform
// and standard library.

class Stream {
 public:
  explicit Stream(uint64_t seed) : state_(seed) {}
  uint64_t Next() { return SplitMix64Next(state_); }
  /// Uniform in [a, b) from the top 53 bits.
  double Uniform(double a, double b) {
    return a + (b - a) * static_cast<double>(Next() >> 11) * 0x1.0p-53;
  }
  /// Uniform in [a, b], rounded to whole centimetres (tidy YAML, exact layout arithmetic in cm).
  double Cm(double a, double b) { return std::round(Uniform(a, b) * 100.0) / 100.0; }
  /// Uniform integer in [lo, hi].
  int Int(int lo, int hi) {
    return lo + static_cast<int>(Next() % static_cast<uint64_t>(hi - lo + 1));
  }
  bool Chance(double p) { return Uniform(0, 1) < p; }
  template <typename T>
  void Shuffle(std::vector<T>& v) {  // Fisher–Yates
    for (int i = static_cast<int>(v.size()) - 1; i > 0; --i) std::swap(v[i], v[Int(0, i)]);
  }

 private:
  uint64_t state_;
};

// ---------------------------------------------------------------- constants
inline constexpr double kWallThickness = 0.10;  // m
inline constexpr double kWallHeight = 2.50;
inline constexpr double kFloorThickness = 0.05;
inline constexpr double kCounterDepth =
    0.60;  // worktop depth of base_cabinet_drawer (URDF: x in [0, 0.6])
inline constexpr double kRegionGap =
    0.03;  // approach region starts this far in front of the furniture
inline constexpr double kIslandHeight = 0.90;
inline constexpr double kTableHeight = 0.75;
inline constexpr double kCabinetGap =
    0.02;  // between a task wall cabinet and its free-edge neighbour
inline constexpr double kTol = 1e-4;

// ---------------------------------------------------------------- objects
enum class ObjectKind { kWallCabinet, kBaseCabinet, kDishwasher, kFridge };

struct ObjectInfo {
  std::string file;            // in object_config_dir
  std::string joint;           // task joint
  Eigen::AlignedBox3d closed;  // AABB in O at the default joint values
  Eigen::AlignedBox3d sweep;   // AABB in O of the moving links over the joint range (SweptBounds)
  Eigen::Vector3d p_OH;        // handle origin in O
};

using ObjectInfos = std::map<ObjectKind, ObjectInfo>;

/// Footprints measured on the object configs themselves (a probe scene with
/// each object at the identity), so the layout follows the configs.
absl::StatusOr<ObjectInfos> MeasureObjects(const std::string& object_dir,
                                           const KitchenCheckOptions& check);

/// Clearance the fridge needs beyond its hinge side (+u) for its door sweep.
double FridgeHingeClearance(const ObjectInfos& objects);

// ---------------------------------------------------------------- geometry
/// The AABB of `local` turned by quarter·π/2 about z and moved to xyz.
Eigen::AlignedBox3d Place(const Eigen::AlignedBox3d& local, const Eigen::Vector3d& xyz,
                          int quarter);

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

struct Module {           // a floor-standing piece of a run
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

/// A piece of a run: an object (its width from its config), or a plain
/// counter of the given width when `first` is empty.
using Piece = std::pair<std::optional<ObjectKind>, double>;

class KitchenLayout {
 public:
  KitchenLayout(const ObjectInfos& objects, const KitchenCheckOptions& check, uint64_t seed);

  Stream& rng() { return rng_; }
  const std::vector<Elem>& elems() const { return elems_; }
  const std::vector<PendingTarget>& targets() const { return targets_; }
  double Lx() const { return Lx_; }
  double Ly() const { return Ly_; }
  const std::string& failure() const { return failure_; }
  bool failed() const { return !failure_.empty(); }
  /// Marks the layout invalid; the first reason is kept.
  void Fail(std::string why) {
    if (failure_.empty()) failure_ = std::move(why);
  }
  const Side& side(char id) const { return sides_.at(id); }

  /// The floor and the walls `walls` (of "NESW") of an Lx × Ly room.
  void Room(double Lx, double Ly, const std::string& walls);

  // ---- runs
  double Width(ObjectKind kind) const { return objects_.at(kind).closed.sizes().y(); }
  /// Along-the-wall length of `pieces`.
  double PiecesLength(const std::vector<Piece>& pieces) const;
  /// Lays out `pieces` from t0 along +u; returns the end.
  double Run(char side_id, double t0, const std::vector<Piece>& pieces);

  // ---- wall cabinets
  /// The task wall cabinet, centred somewhere over [a, b] on `side`, with its
  /// handle at a random reachable height. False when no spot works.
  bool TaskWallCabinet(char side_id, double a, double b);
  /// Up to `count` more wall cabinets over the run [a, b] on `side`, at the
  /// run's cabinet height, each free of everything placed and reserved.
  /// Next to the task cabinet's free edge they keep kCabinetGap.
  int WallCabinets(char side_id, double a, double b, int count);

  // ---- approach regions
  /// Computes and reserves every target's approach region; fails the layout
  /// when one is blocked by an element other than its own object.
  void ApproachRegions();

  // ---- free-standing furniture and clutter
  /// A box (or cylinder when radius > 0) placed uniformly in the room
  /// interior, `clearance` (xy) from every element (but the walls when
  /// `against_walls`: it may stand against one) and free of reservations.
  bool FreeStanding(const std::string& name, const Eigen::Vector3d& size, double radius,
                    double clearance, bool against_walls, std::vector<std::string> tags,
                    int tries = 200);
  const Eigen::AlignedBox3d& last_box() const { return last_; }
  /// Chairs beside the last free-standing piece (the table), free of everything.
  int Chairs(int count);
  void AddWorktop(const Eigen::AlignedBox3d& box);
  /// Small boxes/cylinders standing on worktops (counters, cabinet tops,
  /// island, table), clear of sweeps, regions and other elements.
  int WorktopClutter(int count);
  /// Bins and boxes on the floor against the walls.
  int FloorClutter(int count);

 private:
  /// A plain counter (box) of width w starting at t0 on `side`.
  void Counter(char side_id, double t0, double w);
  /// A floor-standing object (base cabinet, dishwasher, fridge) whose
  /// carcass starts at t0; returns its width along the wall.
  double FloorObject(char side_id, double t0, ObjectKind kind);
  double CabinetHeight() const { return objects_.at(ObjectKind::kBaseCabinet).closed.max().z(); }
  /// Front of the run (handles included) over the span [a, b] along the wall.
  double FrontOver(char side_id, double a, double b) const;
  /// Highest module under [a, b] (0 when none).
  double TopOver(char side_id, double a, double b) const;
  double MaxOver(char side_id, double a, double b, double Module::*field) const;
  /// True when `box` (inflated by `margin` in xy) touches no element (floor
  /// aside; walls too unless `walls` is false) and, with `reservations`, no
  /// reserved region or sweep.
  bool Free(const Eigen::AlignedBox3d& box, double margin, bool reservations,
            bool walls = true) const;
  void Reserve(const Eigen::AlignedBox3d& box) { reserved_.push_back(box); }
  char sides_of_task() const;

  const Elem& AddBox(const std::string& name, const Eigen::Vector3d& size,
                     const Eigen::Vector3d& xyz, int quarter, std::vector<std::string> tags);
  const Elem& AddCylinder(const std::string& name, double radius, double length,
                          const Eigen::Vector3d& xyz, std::vector<std::string> tags);
  const Elem& AddObject(const std::string& name, ObjectKind kind, const Eigen::Vector3d& xyz,
                        int quarter, std::vector<std::string> tags);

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

}  // namespace automoma::scenegen_internal
