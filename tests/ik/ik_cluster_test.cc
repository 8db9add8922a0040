// Joint metric, uniqueness and k-means++ clustering on synthetic point sets
// with known structure (blobs, wrapped angles), fixed seeds.

#include "engine/ik/ik_cluster.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <set>

namespace automoma {
namespace {

JointMetric Metric(int n, std::vector<bool> continuous = {}) {
  JointMetric m;
  m.weights = Eigen::VectorXd::Ones(n);
  m.continuous = continuous.empty() ? std::vector<bool>(n, false) : continuous;
  return m;
}

// `per_blob` points around each centre, spread σ.
Eigen::MatrixXd Blobs(const std::vector<Eigen::VectorXd>& centres, int per_blob, double sigma,
                      std::mt19937& rng) {
  const int n = static_cast<int>(centres[0].size());
  Eigen::MatrixXd Q(n, centres.size() * per_blob);
  std::normal_distribution<double> g(0.0, sigma);
  int j = 0;
  for (int k = 0; k < per_blob; ++k) {
    for (const Eigen::VectorXd& c : centres) {  // interleaved, so blob order is not column order
      for (int i = 0; i < n; ++i) Q(i, j) = c[i] + g(rng);
      ++j;
    }
  }
  return Q;
}

TEST(JointMetric, WeightsAndWrapsContinuousDofs) {
  JointMetric m = Metric(3, {false, true, false});
  m.weights << 2.0, 1.0, 0.5;
  Eigen::Vector3d a(0.0, std::numbers::pi - 0.01, 0.0), b(0.1, -std::numbers::pi + 0.01, 0.4);
  EXPECT_NEAR(m.Distance(a, b), std::sqrt(0.2 * 0.2 + 0.02 * 0.02 + 0.2 * 0.2), 1e-12);
  EXPECT_NEAR(m.Distance(a, a), 0.0, 1e-15);
  EXPECT_NEAR(m.Distance(a, b), m.Distance(b, a), 1e-15);
}

TEST(UniqueColumns, KeepsPairwiseSeparatedCoverOfAll) {
  std::mt19937 rng(1);
  const JointMetric m = Metric(4);
  Eigen::MatrixXd Q = Eigen::MatrixXd::Random(4, 300) * 0.5;
  const double t = 0.3;
  const std::vector<int> kept = UniqueColumns(m, Q, t);
  ASSERT_FALSE(kept.empty());
  EXPECT_EQ(kept[0], 0);
  EXPECT_TRUE(std::is_sorted(kept.begin(), kept.end()));
  for (size_t a = 0; a < kept.size(); ++a) {
    for (size_t b = 0; b < a; ++b) EXPECT_GT(m.Distance(Q.col(kept[a]), Q.col(kept[b])), t);
  }
  // Every dropped column is within t of a kept column before it.
  std::set<int> kept_set(kept.begin(), kept.end());
  for (int j = 0; j < Q.cols(); ++j) {
    if (kept_set.contains(j)) continue;
    bool covered = false;
    for (int k : kept) covered |= k < j && m.Distance(Q.col(j), Q.col(k)) <= t;
    EXPECT_TRUE(covered) << j;
  }
  EXPECT_EQ(UniqueColumns(m, Q, 0.0).size(), 300u);
}

TEST(KMeansPlusPlus, FindsSeparatedBlobsAndPicksMembersNearTheCentroid) {
  std::mt19937 rng(2);
  std::vector<Eigen::VectorXd> centres = {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(3, 0, 0),
                                          Eigen::Vector3d(0, 3, 0), Eigen::Vector3d(0, 0, 3)};
  const Eigen::MatrixXd Q = Blobs(centres, 25, 0.1, rng);
  const JointMetric m = Metric(3);
  const Clustering c = KMeansPlusPlus(m, Q, 4, 7);
  ASSERT_EQ(c.representatives.size(), 4u);
  EXPECT_TRUE(std::is_sorted(c.representatives.begin(), c.representatives.end()));
  EXPECT_EQ(c.cluster_size, std::vector<int>({25, 25, 25, 25}));
  // Each cluster is one blob (columns j ≡ blob j mod 4).
  for (int j = 0; j < Q.cols(); ++j) EXPECT_EQ(c.assignment[j], c.assignment[j % 4]) << j;
  // The representative is the member nearest to its blob's mean.
  for (size_t k = 0; k < 4; ++k) {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    int count = 0;
    for (int j = 0; j < Q.cols(); ++j) {
      if (c.assignment[j] == static_cast<int>(k)) {
        mean += Q.col(j);
        ++count;
      }
    }
    mean /= count;
    int nearest = -1;
    double best = INFINITY;
    for (int j = 0; j < Q.cols(); ++j) {
      if (c.assignment[j] == static_cast<int>(k) && m.Distance(Q.col(j), mean) < best) {
        best = m.Distance(Q.col(j), mean);
        nearest = j;
      }
    }
    EXPECT_EQ(c.representatives[k], nearest);
  }
  // Deterministic for a seed.
  const Clustering again = KMeansPlusPlus(m, Q, 4, 7);
  EXPECT_EQ(again.representatives, c.representatives);
  EXPECT_EQ(again.assignment, c.assignment);
}

TEST(KMeansPlusPlus, ContinuousDofUsesCircularMean) {
  // One blob straddles ±π on a continuous DoF, another sits at 0.
  std::mt19937 rng(3);
  std::normal_distribution<double> g(0.0, 0.05);
  Eigen::MatrixXd Q(2, 40);
  for (int j = 0; j < 40; ++j) {
    double a = (j % 2 == 0) ? std::numbers::pi + g(rng) : g(rng);
    a = std::remainder(a, 2 * std::numbers::pi);
    Q(0, j) = a;
    Q(1, j) = g(rng);
  }
  const JointMetric m = Metric(2, {true, false});
  const Clustering c = KMeansPlusPlus(m, Q, 2, 11);
  ASSERT_EQ(c.representatives.size(), 2u);
  for (int j = 0; j < 40; ++j) EXPECT_EQ(c.assignment[j], c.assignment[j % 2]) << j;
  EXPECT_EQ(c.cluster_size, std::vector<int>({20, 20}));
}

TEST(KMeansPlusPlus, FewerPointsThanClustersKeepsAll) {
  const Eigen::MatrixXd Q = Eigen::MatrixXd::Random(3, 4);
  const Clustering c = KMeansPlusPlus(Metric(3), Q, 10, 1);
  EXPECT_EQ(c.representatives, std::vector<int>({0, 1, 2, 3}));
  EXPECT_EQ(c.cluster_size, std::vector<int>({1, 1, 1, 1}));
  EXPECT_TRUE(KMeansPlusPlus(Metric(3), Eigen::MatrixXd(3, 0), 3, 1).representatives.empty());
}

TEST(KMeansPlusPlus, AtMostKRepresentativesOnUniformData) {
  std::mt19937 rng(4);
  const Eigen::MatrixXd Q = Eigen::MatrixXd::Random(7, 500);
  for (int K : {1, 2, 5, 20}) {
    const Clustering c = KMeansPlusPlus(Metric(7), Q, K, 5);
    EXPECT_LE(static_cast<int>(c.representatives.size()), K);
    EXPECT_GE(static_cast<int>(c.representatives.size()), K - 1);
    int total = 0;
    for (int s : c.cluster_size) total += s;
    EXPECT_EQ(total, 500);
    std::set<int> distinct(c.representatives.begin(), c.representatives.end());
    EXPECT_EQ(distinct.size(), c.representatives.size());
  }
}

}  // namespace
}  // namespace automoma
