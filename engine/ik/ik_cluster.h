#pragma once
// Joint-space distance, uniqueness filtering and k-means++ clustering of IK
// solutions (DESIGN.md §3 step 2): a compact, diverse set of start/goal
// configurations for trajectory optimization.
//
// Weighted joint distance between configurations a, b (size n):
//   d(a, b) = sqrt( Σ_i (w_i · Δ_i)² ),  Δ_i = a_i − b_i, wrapped into
//   (−π, π] for continuous DoFs (their angles are equal modulo 2π).
// Cost O(n).

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "engine/kinematics/model.h"

namespace automoma {

struct JointMetric {
  Eigen::VectorXd weights;       // w_i > 0, size n
  std::vector<bool> continuous;  // size n; wrapped differences where true

  /// Unit weights, continuous flags from model.dof_type.
  static JointMetric ForModel(const Model& model);
  /// Given weights (size model.num_dofs; empty = 1), continuous flags from the model.
  static JointMetric ForModel(const Model& model, const Eigen::VectorXd& weights);

  double Distance(const Eigen::Ref<const Eigen::VectorXd>& a,
                  const Eigen::Ref<const Eigen::VectorXd>& b) const;
};

/// Greedy uniqueness: walks the columns of Q (n × N) in order and keeps
/// column j when d(Q_j, Q_k) > threshold for every kept k. Returns the kept
/// column indices, increasing. Kept columns are pairwise farther apart than
/// `threshold`. O(N · kept · n).
std::vector<int> UniqueColumns(const JointMetric& metric,
                               const Eigen::Ref<const Eigen::MatrixXd>& Q, double threshold);

struct Clustering {
  std::vector<int> representatives;  // column indices of Q, increasing; at most min(K, N)
  std::vector<int> assignment;       // per column of Q: index into representatives
  std::vector<int> cluster_size;     // per representative
};

/// k-means++ seeding (D² sampling with a SplitMix/xoshiro stream from
/// `seed`) followed by at most `iterations` Lloyd steps on d(·,·). Centroids
/// average the weighted coordinates; a continuous DoF's centroid is the
/// circular mean atan2(Σ sin, Σ cos). Each cluster is represented by its
/// member nearest to the centroid (ties: lower index), so representatives
/// are actual columns of Q (e.g. IK solutions within tolerance); an emptied
/// cluster is re-seeded with the point farthest from its centroid. With
/// N ≤ K every column is its own cluster. Deterministic for a given seed.
/// O(iterations · N · K · n).
Clustering KMeansPlusPlus(const JointMetric& metric, const Eigen::Ref<const Eigen::MatrixXd>& Q,
                          int K, uint64_t seed, int iterations = 30);

}  // namespace automoma
