#pragma once
// Exact point-to-mesh distance with an axis-aligned bounding-box tree.

#include <vector>

#include <Eigen/Core>

#include "absl/status/statusor.h"
#include "engine/geometry/mesh.h"

namespace automoma::geometry {

/// Closest-point queries against one triangle mesh (frame M, metres). The
/// tree is built once (median split on triangle centroids along the longest
/// axis, ≤ 4 triangles per leaf); queries are const, allocation-free and
/// thread-safe. Immutable after Create().
class MeshDistance {
 public:
  struct Closest {
    double distance = 0.0;                              // |p_MoQ − p_MoC|, m, ≥ 0
    Eigen::Vector3d p_MoC_M = Eigen::Vector3d::Zero();  // closest surface point C
    int triangle = -1;                                  // triangle holding C
  };

  /// Builds the tree. O(M log M). InvalidArgument for an empty mesh.
  static absl::StatusOr<MeshDistance> Create(TriangleMesh mesh);

  /// The closest surface point to Q (Ericson's point–triangle test per
  /// visited leaf, branch-and-bound on box distances). O(log M) typical,
  /// O(M) worst case; no allocation.
  Closest FindClosest(const Eigen::Vector3d& p_MoQ_M) const;

  /// Unsigned distance from Q to the surface (m).
  double Distance(const Eigen::Vector3d& p_MoQ_M) const { return FindClosest(p_MoQ_M).distance; }

  /// Signed distance, negative inside: −Distance when |winding number| ≥ ½
  /// (robust to overlapping closed parts). O(M) for the sign.
  double SignedDistance(const Eigen::Vector3d& p_MoQ_M) const;

  const TriangleMesh& mesh() const { return mesh_; }

 private:
  struct Node {
    Eigen::Vector3d lo = Eigen::Vector3d::Zero();
    Eigen::Vector3d hi = Eigen::Vector3d::Zero();
    int first = 0;   // leaf: first index into order_; inner: left child node
    int count = 0;   // leaf: number of triangles (> 0); inner: 0
    int right = -1;  // inner: right child node
  };
  MeshDistance() = default;
  int Build(int begin, int end, std::vector<Eigen::Vector3d>& centroids);

  TriangleMesh mesh_;
  std::vector<int> order_;  // triangle ids, leaves own contiguous ranges
  std::vector<Node> nodes_;
};

/// Closest point to P on triangle ABC (Ericson, Real-Time Collision Detection
/// §5.1.5). O(1).
Eigen::Vector3d ClosestPointOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                       const Eigen::Vector3d& b, const Eigen::Vector3d& c);

}  // namespace automoma::geometry
