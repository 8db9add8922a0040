#include "engine/collision/self_collision.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include "absl/strings/str_cat.h"
#include "engine/common/random.h"
#include "engine/common/status_macros.h"

namespace automoma::collision {

const char* IgnoreReasonName(IgnoreReason reason) {
  switch (reason) {
    case IgnoreReason::kNone:
      return "none";
    case IgnoreReason::kAdjacent:
      return "adjacent";
    case IgnoreReason::kConfig:
      return "config";
    case IgnoreReason::kSrdf:
      return "srdf";
    case IgnoreReason::kAlwaysColliding:
      return "always_colliding";
    case IgnoreReason::kUser:
      return "user";
  }
  return "unknown";
}

LinkPairMask::LinkPairMask(int num_links)
    : num_links_(num_links),
      reason_(static_cast<size_t>(num_links) * num_links, IgnoreReason::kNone) {}

void LinkPairMask::Ignore(int a, int b, IgnoreReason reason) {
  assert(a >= 0 && a < num_links_ && b >= 0 && b < num_links_);
  if (a == b || reason_[Index(a, b)] != IgnoreReason::kNone) return;
  reason_[Index(a, b)] = reason;
  reason_[Index(b, a)] = reason;
}

int LinkPairMask::num_ignored() const {
  int n = 0;
  for (int a = 0; a < num_links_; ++a) {
    for (int b = a + 1; b < num_links_; ++b) n += reason_[Index(a, b)] != IgnoreReason::kNone;
  }
  return n;
}

LinkPairMask AdjacentLinkMask(const Model& model) {
  const int L = model.num_links;
  LinkPairMask mask(L);
  // group[i]: the first link of i's rigid body (links joined by fixed joints).
  std::vector<int> group(L, 0);
  for (int i = 1; i < L; ++i) group[i] = model.dof_of_link[i] < 0 ? group[model.parent[i]] : i;
  // Rigid bodies joined by one movable joint.
  std::vector<std::pair<int, int>> adjacent_groups;
  for (int i = 1; i < L; ++i) {
    if (model.dof_of_link[i] >= 0) adjacent_groups.emplace_back(group[model.parent[i]], i);
  }
  auto groups_adjacent = [&](int ga, int gb) {
    for (const auto& [p, c] : adjacent_groups) {
      if ((p == ga && c == gb) || (p == gb && c == ga)) return true;
    }
    return false;
  };
  for (int a = 0; a < L; ++a) {
    for (int b = a + 1; b < L; ++b) {
      if (group[a] == group[b] || groups_adjacent(group[a], group[b]))
        mask.Ignore(a, b, IgnoreReason::kAdjacent);
    }
  }
  return mask;
}

void IgnoreNamedPairs(const Model& model,
                      std::span<const std::pair<std::string, std::string>> pairs,
                      IgnoreReason reason, LinkPairMask& mask, std::vector<std::string>* warnings) {
  for (const auto& [n1, n2] : pairs) {
    const int a = model.LinkIndex(n1), b = model.LinkIndex(n2);
    if (a < 0 || b < 0) {
      if (warnings != nullptr) {
        warnings->push_back(absl::StrCat(IgnoreReasonName(reason), " ignore pair (", n1, ", ", n2,
                                         "): link '", a < 0 ? n1 : n2, "' is not a link of model '",
                                         model.name, "'; skipped"));
      }
      continue;
    }
    mask.Ignore(a, b, reason);
  }
}

void IgnoreSrdfPairs(const Model& model, std::span<const DisabledCollision> entries,
                     LinkPairMask& mask, std::vector<std::string>* warnings) {
  std::vector<std::pair<std::string, std::string>> pairs;
  pairs.reserve(entries.size());
  for (const DisabledCollision& e : entries) pairs.emplace_back(e.link1, e.link2);
  IgnoreNamedPairs(model, pairs, IgnoreReason::kSrdf, mask, warnings);
}

int IgnoreAlwaysColliding(const Model& model, const SphereModel& spheres,
                          const AlwaysCollidingOptions& options, LinkPairMask& mask) {
  if (options.num_samples <= 0) return 0;
  const int L = model.num_links;
  std::vector<std::pair<int, int>> candidates;
  for (int a = 0; a < L; ++a) {
    if (spheres.num_link_spheres(a) == 0) continue;
    for (int b = a + 1; b < L; ++b) {
      if (spheres.num_link_spheres(b) > 0 && !mask.ignored(a, b)) candidates.emplace_back(a, b);
    }
  }
  Rng rng(options.seed);
  SphereWorkspace ws(model, spheres);
  Eigen::VectorXd q(model.num_dofs);
  const double* c = ws.centers_W.data();
  for (int sample = 0; sample < options.num_samples && !candidates.empty(); ++sample) {
    for (int d = 0; d < model.num_dofs; ++d) {
      double lo = model.lower[d], hi = model.upper[d];
      if (!std::isfinite(lo) || !std::isfinite(hi)) {
        const double range = model.dof_type[d] == JointType::kPrismatic
                                 ? options.unbounded_prismatic_range
                                 : std::numbers::pi;
        lo = std::isfinite(lo) ? lo : -range;
        hi = std::isfinite(hi) ? hi : range;
        if (lo > hi) std::swap(lo, hi);
      }
      q[d] = rng.Uniform(lo, hi);
    }
    UpdateSpheres(model, spheres, q, ws);
    size_t w = 0;
    for (const auto& [a, b] : candidates) {
      const double buffer = spheres.self_buffer[a] + spheres.self_buffer[b];
      bool touching = false;
      for (int i = spheres.link_begin[a]; i < spheres.link_begin[a + 1] && !touching; ++i) {
        for (int j = spheres.link_begin[b]; j < spheres.link_begin[b + 1]; ++j) {
          const double dx = c[3 * i] - c[3 * j], dy = c[3 * i + 1] - c[3 * j + 1],
                       dz = c[3 * i + 2] - c[3 * j + 2];
          const double reach = spheres.radius[i] + spheres.radius[j] + buffer;
          if (dx * dx + dy * dy + dz * dz < reach * reach) {
            touching = true;
            break;
          }
        }
      }
      if (touching) candidates[w++] = {a, b};
    }
    candidates.resize(w);
  }
  for (const auto& [a, b] : candidates) mask.Ignore(a, b, IgnoreReason::kAlwaysColliding);
  return static_cast<int>(candidates.size());
}

SelfCollisionModel MakeSelfCollisionModel(const SphereModel& spheres, LinkPairMask mask) {
  SelfCollisionModel m;
  for (int i = 0; i < spheres.num_spheres; ++i) {
    for (int j = i + 1; j < spheres.num_spheres; ++j) {
      const int a = spheres.link[i], b = spheres.link[j];
      if (mask.ignored(a, b)) continue;
      m.pair_a.push_back(i);
      m.pair_b.push_back(j);
      m.pair_buffer.push_back(spheres.self_buffer[a] + spheres.self_buffer[b]);
    }
  }
  m.mask = std::move(mask);
  return m;
}

SelfCollisionModel BuildSelfCollisionModel(const Model& model, const SphereModel& spheres,
                                           const SphereConfig* config,
                                           std::span<const DisabledCollision> srdf,
                                           const SelfCollisionOptions& options) {
  LinkPairMask mask =
      options.ignore_adjacent ? AdjacentLinkMask(model) : LinkPairMask(model.num_links);
  std::vector<std::string> warnings;
  if (config != nullptr) {
    IgnoreNamedPairs(model, config->self_collision_ignore, IgnoreReason::kConfig, mask, &warnings);
  }
  IgnoreSrdfPairs(model, srdf, mask, &warnings);
  IgnoreNamedPairs(model, options.ignore_pairs, IgnoreReason::kUser, mask, &warnings);
  IgnoreAlwaysColliding(model, spheres, options.always_colliding, mask);
  SelfCollisionModel m = MakeSelfCollisionModel(spheres, std::move(mask));
  m.warnings = std::move(warnings);
  return m;
}

}  // namespace automoma::collision
