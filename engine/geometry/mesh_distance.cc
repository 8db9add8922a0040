#include "engine/geometry/mesh_distance.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "absl/status/status.h"

namespace automoma::geometry {

Eigen::Vector3d ClosestPointOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                       const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return a;
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return a + (d1 / (d1 - d3)) * ab;
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return a + (d2 / (d2 - d6)) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {
    return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  }
  const double denom = va + vb + vc;
  if (!(denom > 0.0)) {  // degenerate triangle: fall back to its edges
    Eigen::Vector3d best = a;
    double best_d = (p - a).squaredNorm();
    for (const auto& [u, v] : {std::pair{a, b}, std::pair{b, c}, std::pair{c, a}}) {
      const Eigen::Vector3d uv = v - u;
      const double len2 = uv.squaredNorm();
      const double s = len2 > 0.0 ? std::clamp((p - u).dot(uv) / len2, 0.0, 1.0) : 0.0;
      const Eigen::Vector3d q = u + s * uv;
      if ((p - q).squaredNorm() < best_d) {
        best_d = (p - q).squaredNorm();
        best = q;
      }
    }
    return best;
  }
  const double v = vb / denom, w = vc / denom;
  return a + v * ab + w * ac;
}

absl::StatusOr<MeshDistance> MeshDistance::Create(TriangleMesh mesh) {
  if (mesh.empty()) return absl::InvalidArgumentError("MeshDistance needs a non-empty mesh");
  if (mesh.triangles.minCoeff() < 0 || mesh.triangles.maxCoeff() >= mesh.num_vertices()) {
    return absl::InvalidArgumentError("mesh triangle index out of range");
  }
  MeshDistance out;
  out.mesh_ = std::move(mesh);
  const int m = out.mesh_.num_triangles();
  std::vector<Eigen::Vector3d> centroids(m);
  for (int t = 0; t < m; ++t) {
    centroids[t] = (out.mesh_.vertices.row(out.mesh_.triangles(t, 0)) +
                    out.mesh_.vertices.row(out.mesh_.triangles(t, 1)) +
                    out.mesh_.vertices.row(out.mesh_.triangles(t, 2)))
                       .transpose() /
                   3.0;
  }
  out.order_.resize(m);
  for (int t = 0; t < m; ++t) out.order_[t] = t;
  out.nodes_.reserve(2 * (m / 4 + 1));
  out.Build(0, m, centroids);
  return out;
}

int MeshDistance::Build(int begin, int end, std::vector<Eigen::Vector3d>& centroids) {
  const int id = static_cast<int>(nodes_.size());
  nodes_.push_back({});
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  Eigen::Vector3d clo = lo, chi = hi;
  for (int i = begin; i < end; ++i) {
    const int t = order_[i];
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d v = mesh_.vertices.row(mesh_.triangles(t, k)).transpose();
      lo = lo.cwiseMin(v);
      hi = hi.cwiseMax(v);
    }
    clo = clo.cwiseMin(centroids[t]);
    chi = chi.cwiseMax(centroids[t]);
  }
  nodes_[id].lo = lo;
  nodes_[id].hi = hi;
  constexpr int kLeafSize = 4;
  if (end - begin <= kLeafSize) {
    nodes_[id].first = begin;
    nodes_[id].count = end - begin;
    return id;
  }
  int axis = 0;
  (chi - clo).maxCoeff(&axis);
  const int mid = (begin + end) / 2;
  std::nth_element(order_.begin() + begin, order_.begin() + mid, order_.begin() + end,
                   [&](int x, int y) { return centroids[x][axis] < centroids[y][axis]; });
  const int left = Build(begin, mid, centroids);
  const int right = Build(mid, end, centroids);
  nodes_[id].first = left;
  nodes_[id].count = 0;
  nodes_[id].right = right;
  return id;
}

namespace {
double BoxDistanceSquared(const Eigen::Vector3d& p, const Eigen::Vector3d& lo,
                          const Eigen::Vector3d& hi) {
  return (lo - p).cwiseMax(p - hi).cwiseMax(0.0).squaredNorm();
}
}  // namespace

MeshDistance::Closest MeshDistance::FindClosest(const Eigen::Vector3d& p_MoQ_M) const {
  Closest best;
  double best_d2 = std::numeric_limits<double>::infinity();
  // Depth of a median-split tree is ≤ log2(M) + 1; 64 levels cover any mesh.
  int stack[128];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[stack[--top]];
    if (BoxDistanceSquared(p_MoQ_M, node.lo, node.hi) >= best_d2) continue;
    if (node.count > 0) {
      for (int i = node.first; i < node.first + node.count; ++i) {
        const int t = order_[i];
        const Eigen::Vector3d c =
            ClosestPointOnTriangle(p_MoQ_M, mesh_.vertices.row(mesh_.triangles(t, 0)).transpose(),
                                   mesh_.vertices.row(mesh_.triangles(t, 1)).transpose(),
                                   mesh_.vertices.row(mesh_.triangles(t, 2)).transpose());
        const double d2 = (c - p_MoQ_M).squaredNorm();
        if (d2 < best_d2) {
          best_d2 = d2;
          best.p_MoC_M = c;
          best.triangle = t;
        }
      }
      continue;
    }
    // Visit the nearer child first (pushed last).
    const Node& l = nodes_[node.first];
    const Node& r = nodes_[node.right];
    const double dl = BoxDistanceSquared(p_MoQ_M, l.lo, l.hi);
    const double dr = BoxDistanceSquared(p_MoQ_M, r.lo, r.hi);
    if (dl < dr) {
      stack[top++] = node.right;
      stack[top++] = node.first;
    } else {
      stack[top++] = node.first;
      stack[top++] = node.right;
    }
  }
  best.distance = std::sqrt(best_d2);
  return best;
}

double MeshDistance::SignedDistance(const Eigen::Vector3d& p_MoQ_M) const {
  const double d = Distance(p_MoQ_M);
  return IsInside(mesh_, p_MoQ_M) ? -d : d;
}

}  // namespace automoma::geometry
