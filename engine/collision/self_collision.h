#pragma once
// Self-collision: which link pairs are checked, and the flat sphere-pair
// table the self-collision cost (sphere_cost.h) and the exact checker
// (exact_checker.h) share.
//
// A LinkPairMask marks unordered link pairs (a, b) of one Model as ignored,
// with the first reason that ignored them:
//  - kAdjacent: a and b lie in the same rigid body or in two rigid bodies
//    joined by one movable joint. A rigid body is a maximal set of links
//    joined by fixed joints (locked joints included, they are fixed in the
//    Model), so "adjacent" reaches through fixed joints: panda_link6 and
//    panda_hand (link7 —fixed→ link8 —fixed→ hand) are adjacent.
//  - kConfig: listed in a cuRobo self_collision_ignore block.
//  - kSrdf: a MoveIt SRDF <disable_collisions link1= link2= reason=/>.
//  - kAlwaysColliding: touching in every one of many random configurations
//    (IgnoreAlwaysColliding): such pairs are built into each other, so a
//    cost on them would only fight the robot's own shape.
//  - kUser: added by the caller.
//
// Sphere pair table: every pair of spheres (i < j) on links a ≠ b whose
// link pair is not ignored, with buffer b_ij = self_buffer[a] +
// self_buffer[b] (per-link self_collision_buffer, as cuRobo inflates each
// sphere by its link's buffer). The pair penetrates by
//   d_ij = r_i + r_j + b_ij − |p_WoSi_W − p_WoSj_W|   (m; > 0 = collision).

#include <cstdint>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "engine/collision/sphere_model.h"
#include "engine/kinematics/model.h"
#include "engine/kinematics/srdf.h"

namespace automoma::collision {

enum class IgnoreReason : std::uint8_t {
  kNone = 0,
  kAdjacent,
  kConfig,
  kSrdf,
  kAlwaysColliding,
  kUser
};

/// Name of a reason ("adjacent", "config", ...).
const char* IgnoreReasonName(IgnoreReason reason);

/// Symmetric num_links × num_links table of ignored link pairs.
class LinkPairMask {
 public:
  LinkPairMask() = default;
  explicit LinkPairMask(int num_links);

  int num_links() const { return num_links_; }
  /// True when the pair is not checked. a == b is always ignored.
  bool ignored(int a, int b) const { return a == b || reason_[Index(a, b)] != IgnoreReason::kNone; }
  IgnoreReason reason(int a, int b) const { return reason_[Index(a, b)]; }
  /// Marks (a, b); an already ignored pair keeps its first reason.
  void Ignore(int a, int b, IgnoreReason reason);
  /// Number of ignored unordered pairs a < b.
  int num_ignored() const;

 private:
  size_t Index(int a, int b) const { return static_cast<size_t>(a) * num_links_ + b; }
  int num_links_ = 0;
  std::vector<IgnoreReason> reason_;
};

/// The mask with every adjacent pair (see the header comment) ignored.
/// O(num_links²).
LinkPairMask AdjacentLinkMask(const Model& model);

/// Marks named pairs. A name that is not a link of the model is skipped
/// and reported in `warnings` (cuRobo and MoveIt files often name links of
/// other variants, e.g. attached_object). O(pairs · num_links).
void IgnoreNamedPairs(const Model& model,
                      std::span<const std::pair<std::string, std::string>> pairs,
                      IgnoreReason reason, LinkPairMask& mask,
                      std::vector<std::string>* warnings = nullptr);

// SRDF parsing lives with the robot description (kinematics/srdf.h).
using ::automoma::DisabledCollision;
using ::automoma::ParseSrdfDisabledCollisions;
using ::automoma::ReadSrdfDisabledCollisions;

/// Marks SRDF pairs (kSrdf); unknown links are warnings as in IgnoreNamedPairs.
void IgnoreSrdfPairs(const Model& model, std::span<const DisabledCollision> entries,
                     LinkPairMask& mask, std::vector<std::string>* warnings = nullptr);

struct AlwaysCollidingOptions {
  int num_samples = 1000;  // random configurations
  std::uint64_t seed = 0x5eed;
  /// Sampling range for DoFs with infinite limits: [-π, π] for revolute and
  /// continuous, ±this (m) for prismatic (base x/y do not change self-collision).
  double unbounded_prismatic_range = 1.0;
};

/// Marks (kAlwaysColliding) every pair not yet ignored whose spheres touch
/// (some sphere pair has d_ij > 0) in all num_samples configurations, drawn
/// uniformly within the joint limits (seeded, deterministic). Returns the
/// number of pairs marked. Links without spheres are never marked.
/// Cost: O(samples · (links + candidate sphere pairs)); candidates shrink to
/// the pairs touching in every sample so far.
int IgnoreAlwaysColliding(const Model& model, const SphereModel& spheres,
                          const AlwaysCollidingOptions& options, LinkPairMask& mask);

/// The flat sphere-pair table (see the header comment).
struct SelfCollisionModel {
  LinkPairMask mask;
  std::vector<int> pair_a, pair_b;  // sphere indices, pair_a[p] < pair_b[p]
  std::vector<double> pair_buffer;  // b_ij (m)
  std::vector<std::string> warnings;
  int num_pairs() const { return static_cast<int>(pair_a.size()); }
};

/// The pair table for `mask`. O(S²).
SelfCollisionModel MakeSelfCollisionModel(const SphereModel& spheres, LinkPairMask mask);

struct SelfCollisionOptions {
  bool ignore_adjacent = true;
  /// Detect always-colliding pairs (num_samples 0 = off).
  AlwaysCollidingOptions always_colliding;
  /// Extra pairs to ignore (kUser), by link name.
  std::vector<std::pair<std::string, std::string>> ignore_pairs;
};

/// Mask + table in one call: adjacent pairs, config->self_collision_ignore
/// (may be null), SRDF entries (may be empty), options.ignore_pairs, then
/// always-colliding pairs, then the table. Unknown names become warnings.
SelfCollisionModel BuildSelfCollisionModel(const Model& model, const SphereModel& spheres,
                                           const SphereConfig* config,
                                           std::span<const DisabledCollision> srdf,
                                           const SelfCollisionOptions& options = {});

}  // namespace automoma::collision
