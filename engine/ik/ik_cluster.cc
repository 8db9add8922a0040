#include "engine/ik/ik_cluster.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <numbers>

#include "engine/common/random.h"

namespace automoma {
namespace {

double WrapAngle(double a) {
  a = std::remainder(a, 2.0 * std::numbers::pi);  // [−π, π]
  return a <= -std::numbers::pi ? a + 2.0 * std::numbers::pi : a;
}

// Squared distance, to avoid square roots in the inner loops.
double Distance2(const JointMetric& m, const Eigen::Ref<const Eigen::VectorXd>& a,
                 const Eigen::Ref<const Eigen::VectorXd>& b) {
  double s = 0.0;
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    double d = a[i] - b[i];
    if (m.continuous[i]) d = WrapAngle(d);
    d *= m.weights[i];
    s += d * d;
  }
  return s;
}

}  // namespace

JointMetric JointMetric::ForModel(const Model& model) { return ForModel(model, Eigen::VectorXd()); }

JointMetric JointMetric::ForModel(const Model& model, const Eigen::VectorXd& weights) {
  JointMetric m;
  m.weights = weights.size() == 0 ? Eigen::VectorXd::Ones(model.num_dofs) : weights;
  m.continuous.resize(model.num_dofs);
  for (int d = 0; d < model.num_dofs; ++d)
    m.continuous[d] = model.dof_type[d] == JointType::kContinuous;
  return m;
}

double JointMetric::Distance(const Eigen::Ref<const Eigen::VectorXd>& a,
                             const Eigen::Ref<const Eigen::VectorXd>& b) const {
  assert(a.size() == b.size() && a.size() == weights.size());
  return std::sqrt(Distance2(*this, a, b));
}

std::vector<int> UniqueColumns(const JointMetric& metric,
                               const Eigen::Ref<const Eigen::MatrixXd>& Q, double threshold) {
  std::vector<int> kept;
  const double t2 = threshold * threshold;
  for (int j = 0; j < Q.cols(); ++j) {
    bool unique = true;
    for (int k : kept) {
      if (Distance2(metric, Q.col(j), Q.col(k)) <= t2) {
        unique = false;
        break;
      }
    }
    if (unique) kept.push_back(j);
  }
  return kept;
}

namespace {

// k-means++ seeding (D² sampling): K centres from the columns of Q.
Eigen::MatrixXd SeedCentres(const JointMetric& metric, const Eigen::Ref<const Eigen::MatrixXd>& Q,
                            int K, uint64_t seed) {
  const int N = static_cast<int>(Q.cols());
  Rng rng(seed, 0x6b6d65616e73ull);
  Eigen::MatrixXd C(Q.rows(), K);
  std::vector<double> d2(N, std::numeric_limits<double>::infinity());
  int first = static_cast<int>(rng.Uniform() * N);
  first = std::min(first, N - 1);
  C.col(0) = Q.col(first);
  for (int c = 1; c < K; ++c) {
    double total = 0.0;
    for (int j = 0; j < N; ++j) {
      d2[j] = std::min(d2[j], Distance2(metric, Q.col(j), C.col(c - 1)));
      total += d2[j];
    }
    int pick = N - 1;
    if (total > 0.0) {
      const double u = rng.Uniform() * total;
      double acc = 0.0;
      for (int j = 0; j < N; ++j) {
        acc += d2[j];
        if (u < acc) {
          pick = j;
          break;
        }
      }
    } else {
      pick = c % N;
    }
    C.col(c) = Q.col(pick);
  }
  return C;
}

// Assigns every column to its nearest centre; true when any assignment changed.
bool AssignToNearest(const JointMetric& metric, const Eigen::Ref<const Eigen::MatrixXd>& Q,
                     const Eigen::MatrixXd& C, std::vector<int>& assign) {
  bool changed = false;
  for (int j = 0; j < static_cast<int>(Q.cols()); ++j) {
    int best = 0;
    double best_d = std::numeric_limits<double>::infinity();
    for (int c = 0; c < C.cols(); ++c) {
      const double d = Distance2(metric, Q.col(j), C.col(c));
      if (d < best_d) {
        best_d = d;
        best = c;
      }
    }
    if (assign[j] != best) {
      assign[j] = best;
      changed = true;
    }
  }
  return changed;
}

// Centroids of the clusters (circular means for continuous DoFs); an empty
// cluster is re-seeded with the point farthest from its centroid.
void UpdateCentroids(const JointMetric& metric, const Eigen::Ref<const Eigen::MatrixXd>& Q,
                     Eigen::MatrixXd& C, std::vector<int>& assign) {
  const int N = static_cast<int>(Q.cols()), n = static_cast<int>(Q.rows()),
            K = static_cast<int>(C.cols());
  std::vector<int> count(K, 0);
  for (int j = 0; j < N; ++j) ++count[assign[j]];
  for (int c = 0; c < K; ++c) {
    if (count[c] == 0) {
      int far = 0;
      double far_d = -1.0;
      for (int j = 0; j < N; ++j) {
        const double d = Distance2(metric, Q.col(j), C.col(assign[j]));
        if (d > far_d) {
          far_d = d;
          far = j;
        }
      }
      C.col(c) = Q.col(far);
      assign[far] = c;
      continue;
    }
    for (int i = 0; i < n; ++i) {
      double s = 0.0, ss = 0.0, sc = 0.0;
      for (int j = 0; j < N; ++j) {
        if (assign[j] != c) continue;
        if (metric.continuous[i]) {
          ss += std::sin(Q(i, j));
          sc += std::cos(Q(i, j));
        } else {
          s += Q(i, j);
        }
      }
      C(i, c) = metric.continuous[i] ? std::atan2(ss, sc) : s / count[c];
    }
  }
}

// Representatives (the member nearest to each centroid), clusters ordered by
// their representative's index.
Clustering Representatives(const JointMetric& metric, const Eigen::Ref<const Eigen::MatrixXd>& Q,
                           const Eigen::MatrixXd& C, const std::vector<int>& assign) {
  const int N = static_cast<int>(Q.cols()), K = static_cast<int>(C.cols());
  std::vector<int> rep(K, -1);
  std::vector<double> rep_d(K, std::numeric_limits<double>::infinity());
  for (int j = 0; j < N; ++j) {
    const int c = assign[j];
    const double d = Distance2(metric, Q.col(j), C.col(c));
    if (d < rep_d[c]) {
      rep_d[c] = d;
      rep[c] = j;
    }
  }
  std::vector<int> order;
  for (int c = 0; c < K; ++c) {
    if (rep[c] >= 0) order.push_back(c);
  }
  std::sort(order.begin(), order.end(), [&](int a, int b) { return rep[a] < rep[b]; });
  Clustering out;
  std::vector<int> new_index(K, -1);
  for (int k = 0; k < static_cast<int>(order.size()); ++k) {
    new_index[order[k]] = k;
    out.representatives.push_back(rep[order[k]]);
  }
  out.cluster_size.assign(order.size(), 0);
  out.assignment.resize(N);
  for (int j = 0; j < N; ++j) {
    out.assignment[j] = new_index[assign[j]];
    ++out.cluster_size[out.assignment[j]];
  }
  return out;
}

}  // namespace

Clustering KMeansPlusPlus(const JointMetric& metric, const Eigen::Ref<const Eigen::MatrixXd>& Q,
                          int K, uint64_t seed, int iterations) {
  const int N = static_cast<int>(Q.cols());
  Clustering out;
  if (N == 0 || K <= 0) return out;
  if (N <= K) {
    for (int j = 0; j < N; ++j) {
      out.representatives.push_back(j);
      out.assignment.push_back(j);
      out.cluster_size.push_back(1);
    }
    return out;
  }
  Eigen::MatrixXd C = SeedCentres(metric, Q, K, seed);
  std::vector<int> assign(N, -1);
  for (int it = 0; it < std::max(1, iterations); ++it) {
    if (!AssignToNearest(metric, Q, C, assign) && it > 0) break;
    UpdateCentroids(metric, Q, C, assign);
  }
  return Representatives(metric, Q, C, assign);
}

}  // namespace automoma
