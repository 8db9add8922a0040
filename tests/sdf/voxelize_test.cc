// The voxelizer's overlap tests (engine/sdf/voxelize.h) against an
// independent reference: two closed convex polytopes meet iff an edge of
// one meets the other (every vertex of their intersection lies on an edge
// of one of them), with segment-vs-box by slab clipping and
// segment-vs-triangle by the plane crossing and barycentric coordinates —
// no separating axes. Random cases within 1e-6 of touching are skipped
// (the reference is evaluated shrunk and grown by that much and must agree);
// hand-made cases pin the closed-set convention (touching counts) and the
// edge–edge separations that only the cross-product axes see. Then
// MarkPrimitive's convention, voxel by voxel: a voxel is occupied iff its
// closed cube meets the closed box (the same reference) or sphere (exact
// cube-to-centre distance).

#include "engine/sdf/voxelize.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <random>

#include "engine/sdf/voxel_grid.h"
#include "tests/common/status_matchers.h"

namespace automoma::sdf {
namespace {

using Vec = Eigen::Vector3d;

// ---- Reference.

// Whether segment [p, q] meets the closed axis-aligned box |x − c| ≤ half
// (Liang–Barsky slab clipping).
bool SegmentMeetsBox(const Vec& p, const Vec& q, const Vec& c, const Vec& half) {
  double t0 = 0.0, t1 = 1.0;
  const Vec d = q - p;
  for (int k = 0; k < 3; ++k) {
    const double lo = c[k] - half[k], hi = c[k] + half[k];
    if (d[k] == 0.0) {
      if (p[k] < lo || p[k] > hi) return false;
      continue;
    }
    double ta = (lo - p[k]) / d[k], tb = (hi - p[k]) / d[k];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  return true;
}

// The 8 corners and 12 edges of a box with centre c, rotation R (columns:
// its axes) and half extents h.
std::array<Vec, 8> Corners(const Vec& c, const Eigen::Matrix3d& R, const Vec& h) {
  std::array<Vec, 8> out;
  for (int m = 0; m < 8; ++m) {
    const Vec s((m & 1) ? 1.0 : -1.0, (m & 2) ? 1.0 : -1.0, (m & 4) ? 1.0 : -1.0);
    out[m] = c + R * s.cwiseProduct(h);
  }
  return out;
}
constexpr std::array<std::array<int, 2>, 12> kEdges = {{{0, 1},
                                                        {2, 3},
                                                        {4, 5},
                                                        {6, 7},
                                                        {0, 2},
                                                        {1, 3},
                                                        {4, 6},
                                                        {5, 7},
                                                        {0, 4},
                                                        {1, 5},
                                                        {2, 6},
                                                        {3, 7}}};

// Box A: axis-aligned at the origin, half_a. Box B: centre p, rotation R,
// half_b (the arguments of BoxBoxOverlap).
bool ReferenceBoxBox(const Vec& half_a, const Eigen::Matrix3d& R, const Vec& p, const Vec& half_b) {
  const auto b = Corners(p, R, half_b);
  for (const auto& e : kEdges) {
    if (SegmentMeetsBox(b[e[0]], b[e[1]], Vec::Zero(), half_a)) return true;
  }
  // A's edges in B's frame.
  const auto a = Corners(Vec::Zero(), Eigen::Matrix3d::Identity(), half_a);
  for (const auto& e : kEdges) {
    if (SegmentMeetsBox(R.transpose() * (a[e[0]] - p), R.transpose() * (a[e[1]] - p), Vec::Zero(),
                        half_b)) {
      return true;
    }
  }
  return false;
}

// Whether segment [p, q] meets the closed triangle (a, b, c) (not coplanar).
bool SegmentMeetsTriangle(const Vec& p, const Vec& q, const Vec& a, const Vec& b, const Vec& c) {
  const Vec n = (b - a).cross(c - a);
  const double dp = n.dot(p - a), dq = n.dot(q - a);
  if ((dp > 0 && dq > 0) || (dp < 0 && dq < 0)) return false;
  if (dp == dq) return false;  // parallel (coplanar segments do not occur here)
  const Vec x = p + (dp / (dp - dq)) * (q - p);
  // Barycentric: x on the inner side of the three edges.
  const double s0 = n.dot((b - a).cross(x - a)), s1 = n.dot((c - b).cross(x - b)),
               s2 = n.dot((a - c).cross(x - c));
  return s0 >= 0 && s1 >= 0 && s2 >= 0;
}

bool ReferenceTriangleBox(const Vec& centre, const Vec& half, const Vec& a, const Vec& b,
                          const Vec& c) {
  if (SegmentMeetsBox(a, b, centre, half) || SegmentMeetsBox(b, c, centre, half) ||
      SegmentMeetsBox(c, a, centre, half)) {
    return true;
  }
  const auto box = Corners(centre, Eigen::Matrix3d::Identity(), half);
  for (const auto& e : kEdges) {
    if (SegmentMeetsTriangle(box[e[0]], box[e[1]], a, b, c)) return true;
  }
  return false;
}

// The separating-axis test on the 6 face normals only (no cross products):
// to tell the edge–edge cases apart.
bool FaceAxesOverlap(const Vec& half_a, const Eigen::Matrix3d& R, const Vec& p, const Vec& half_b) {
  const Eigen::Matrix3d A = R.cwiseAbs();
  for (int i = 0; i < 3; ++i) {
    if (std::abs(p[i]) > half_a[i] + A.row(i).dot(half_b)) return false;
    if (std::abs(R.col(i).dot(p)) > half_b[i] + A.col(i).dot(half_a)) return false;
  }
  return true;
}

Eigen::Matrix3d RandomRotation(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized().toRotationMatrix();
}

Vec RandomVector(std::mt19937& rng, double lo, double hi) {
  std::uniform_real_distribution<double> u(lo, hi);
  return Vec(u(rng), u(rng), u(rng));
}

constexpr double kTouch = 1e-6;  // cases closer than this to touching are skipped

// ---- BoxBoxOverlap.

TEST(BoxBoxOverlap, AgreesWithEdgeClippingOnRandomBoxes) {
  std::mt19937 rng(1);
  int overlap = 0, apart = 0, skipped = 0, edge_edge = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    const Vec half_a = RandomVector(rng, 0.05, 1.0), half_b = RandomVector(rng, 0.05, 1.0);
    const Eigen::Matrix3d R = RandomRotation(rng);
    const Vec p = RandomVector(rng, -2.0, 2.0);
    const Vec grow = Vec::Constant(kTouch);
    const bool shrunk = ReferenceBoxBox(half_a - grow, R, p, half_b - grow);
    const bool grown = ReferenceBoxBox(half_a + grow, R, p, half_b + grow);
    if (shrunk != grown) {
      ++skipped;
      continue;
    }
    EXPECT_EQ(BoxBoxOverlap(half_a, R, p, half_b), shrunk)
        << "trial " << trial << " p " << p.transpose();
    (shrunk ? overlap : apart) += 1;
    if (!shrunk && FaceAxesOverlap(half_a, R, p, half_b)) ++edge_edge;
  }
  EXPECT_GT(overlap, 500);
  EXPECT_GT(apart, 500);
  EXPECT_GT(edge_edge, 5) << "some separations are seen only by the edge-edge axes";
  EXPECT_LT(skipped, 20);
}

TEST(BoxBoxOverlap, ClosedBoxesTouchingAndContainedOverlap) {
  const Vec one = Vec::Ones();
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  // Face to face: touching counts, a gap does not.
  EXPECT_TRUE(BoxBoxOverlap(one, I, Vec(2.0, 0, 0), one));
  EXPECT_FALSE(BoxBoxOverlap(one, I, Vec(2.0 + 1e-9, 0, 0), one));
  EXPECT_TRUE(ReferenceBoxBox(one, I, Vec(2.0, 0, 0), one));
  EXPECT_FALSE(ReferenceBoxBox(one, I, Vec(2.0 + 1e-9, 0, 0), one));
  // Corner to corner.
  EXPECT_TRUE(BoxBoxOverlap(one, I, Vec(2.0, 2.0, 2.0), one));
  EXPECT_FALSE(BoxBoxOverlap(one, I, Vec(2.0, 2.0, 2.0 + 1e-9), one));
  // One inside the other, both ways.
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Vec(1, 2, 3).normalized()).toRotationMatrix();
  EXPECT_TRUE(BoxBoxOverlap(one, R, Vec(0.1, -0.1, 0.2), Vec::Constant(0.1)));
  EXPECT_TRUE(BoxBoxOverlap(Vec::Constant(0.1), R, Vec(0.05, 0, 0), Vec::Constant(3.0)));
}

TEST(BoxBoxOverlap, EdgeToEdgeSeparationNeedsTheCrossAxes) {
  // Two unit cubes, B turned slightly (0.1 rad about z, then about x'),
  // moved away along the diagonal (1, 0, 1)/√2: their y edges pass each
  // other. From d ≈ 1.41 on they are apart, but every face axis still
  // overlaps until d ≈ 1.5; only an edge × edge axis separates.
  const Vec half = Vec::Constant(0.5);
  const Eigen::Matrix3d R =
      (Eigen::AngleAxisd(0.1, Vec::UnitZ()) * Eigen::AngleAxisd(0.1, Vec::UnitX()))
          .toRotationMatrix();
  const Vec u = Vec(1, 0, 1).normalized();
  for (const double d : {1.2, 1.3, 1.38}) {
    EXPECT_TRUE(ReferenceBoxBox(half, R, d * u, half)) << d;
    EXPECT_TRUE(BoxBoxOverlap(half, R, d * u, half)) << d;
  }
  for (const double d : {1.42, 1.45}) {
    EXPECT_FALSE(ReferenceBoxBox(half, R, d * u, half)) << d;
    EXPECT_TRUE(FaceAxesOverlap(half, R, d * u, half))
        << d << ": the face axes alone do not separate";
    EXPECT_FALSE(BoxBoxOverlap(half, R, d * u, half)) << d;
  }
  EXPECT_FALSE(FaceAxesOverlap(half, R, 1.6 * u, half));
  EXPECT_FALSE(BoxBoxOverlap(half, R, 1.6 * u, half));
}

// ---- TriangleBoxOverlap.

TEST(TriangleBoxOverlap, AgreesWithEdgeClippingOnRandomTriangles) {
  std::mt19937 rng(2);
  int overlap = 0, apart = 0, skipped = 0, pierced = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    const Vec centre = RandomVector(rng, -0.5, 0.5), half = RandomVector(rng, 0.05, 0.6);
    // Triangles of all sizes around the box (large ones span it).
    const double size = std::uniform_real_distribution<double>(0.1, 3.0)(rng);
    const Vec a = RandomVector(rng, -size, size), b = RandomVector(rng, -size, size),
              c = RandomVector(rng, -size, size);
    const Vec grow = Vec::Constant(kTouch);
    const bool shrunk = ReferenceTriangleBox(centre, half - grow, a, b, c);
    const bool grown = ReferenceTriangleBox(centre, half + grow, a, b, c);
    if (shrunk != grown) {
      ++skipped;
      continue;
    }
    EXPECT_EQ(TriangleBoxOverlap(centre, half, a, b, c), shrunk) << "trial " << trial;
    (shrunk ? overlap : apart) += 1;
    if (shrunk && !SegmentMeetsBox(a, b, centre, half) && !SegmentMeetsBox(b, c, centre, half) &&
        !SegmentMeetsBox(c, a, centre, half)) {
      ++pierced;  // only the box's edges cross the triangle
    }
  }
  EXPECT_GT(overlap, 500);
  EXPECT_GT(apart, 500);
  EXPECT_GT(pierced, 20) << "triangles larger than the box, with no edge inside it";
  EXPECT_LT(skipped, 20);
}

TEST(TriangleBoxOverlap, HandMadeCases) {
  const Vec c = Vec::Zero(), h = Vec::Constant(0.5);
  // A big triangle through the middle: no vertex or edge inside the box.
  EXPECT_TRUE(TriangleBoxOverlap(c, h, Vec(-10, -10, 0.1), Vec(10, -10, 0.1), Vec(0, 10, 0.1)));
  // The same plane just above the box: apart; on its top face: touching.
  EXPECT_FALSE(TriangleBoxOverlap(c, h, Vec(-10, -10, 0.5 + 1e-9), Vec(10, -10, 0.5 + 1e-9),
                                  Vec(0, 10, 0.5 + 1e-9)));
  EXPECT_TRUE(TriangleBoxOverlap(c, h, Vec(-10, -10, 0.5), Vec(10, -10, 0.5), Vec(0, 10, 0.5)));
  // A small triangle wholly inside.
  EXPECT_TRUE(TriangleBoxOverlap(c, h, Vec(0.1, 0, 0), Vec(0, 0.1, 0), Vec(0, 0, 0.1)));
  // Tilted, cutting off a corner region without containing the corner: the
  // plane x + y + z = 1.4 meets the box (corner sum 1.5) ...
  EXPECT_TRUE(TriangleBoxOverlap(c, h, Vec(1.4, 0, 0) * 3 - Vec(0, 0, 2.8),
                                 Vec(0, 1.4, 0) * 3 - Vec(0, 0, 2.8), Vec(0, 0, 1.4)));
  // ... the plane x + y + z = 1.6 does not, though its triangle's box
  // overlaps the box (only the normal axis separates).
  EXPECT_FALSE(TriangleBoxOverlap(c, h, Vec(1.6, 0, 0), Vec(0, 1.6, 0), Vec(0, 0, 1.6)));
  // Beside the box in x, overlapping in y and z: apart.
  EXPECT_FALSE(TriangleBoxOverlap(c, h, Vec(0.6, -1, -1), Vec(0.6, 1, -1), Vec(0.7, 0, 1)));
}

// ---- MarkPrimitive: occupied iff the closed cube meets the closed solid.

// Voxel (i, j, k)'s cube meets the solid per `meets`, except within kTouch
// of touching (`meets` taken at ±kTouch).
template <class Meets>
void ExpectOccupancy(const OccupancyGrid& grid, Meets meets) {
  const GridSpec& s = grid.spec;
  const Vec half = Vec::Constant(0.5 * s.resolution);
  int occupied = 0, empty = 0;
  for (int k = 0; k < s.dims.z(); ++k) {
    for (int j = 0; j < s.dims.y(); ++j) {
      for (int i = 0; i < s.dims.x(); ++i) {
        const Vec centre = s.VoxelCentre(i, j, k);
        const bool lo = meets(centre, half - Vec::Constant(kTouch)),
                   hi = meets(centre, half + Vec::Constant(kTouch));
        if (lo != hi) continue;
        EXPECT_EQ(grid.at(i, j, k) != 0, lo) << "voxel " << i << " " << j << " " << k;
        (lo ? occupied : empty) += 1;
      }
    }
  }
  EXPECT_GT(occupied, 20);
  EXPECT_GT(empty, 20);
}

TEST(MarkPrimitive, BoxMarksExactlyTheVoxelsItsClosedSolidMeets) {
  ASSERT_OK_AND_ASSIGN(const GridSpec spec, MakeGridSpec(Vec(-1, -1, -1), Vec(1, 1, 1), 0.1));
  Geometry box;
  box.kind = Geometry::Kind::kBox;
  box.box_size = Vec(0.9, 0.35, 0.6);
  Eigen::Isometry3d X_WG = Eigen::Isometry3d::Identity();
  X_WG.linear() = Eigen::AngleAxisd(0.6, Vec(1, -2, 0.5).normalized()).toRotationMatrix();
  X_WG.translation() = Vec(0.13, -0.07, 0.21);
  OccupancyGrid grid(spec);
  MarkPrimitive(box, X_WG, &grid);
  ExpectOccupancy(grid, [&](const Vec& centre, const Vec& half) {
    // Voxel A (axis-aligned at its centre) against the box B in A's frame.
    return ReferenceBoxBox(half, X_WG.linear(), X_WG.translation() - centre, 0.5 * box.box_size);
  });
}

TEST(MarkPrimitive, SphereMarksExactlyTheVoxelsWithinItsRadius) {
  ASSERT_OK_AND_ASSIGN(const GridSpec spec, MakeGridSpec(Vec(-1, -1, -1), Vec(1, 1, 1), 0.1));
  Geometry ball;
  ball.kind = Geometry::Kind::kSphere;
  ball.radius = 0.43;
  Eigen::Isometry3d X_WG = Eigen::Isometry3d::Identity();
  X_WG.translation() = Vec(0.11, -0.23, 0.05);
  OccupancyGrid grid(spec);
  MarkPrimitive(ball, X_WG, &grid);
  ExpectOccupancy(grid, [&](const Vec& centre, const Vec& half) {
    const Vec nearest = X_WG.translation().cwiseMax(centre - half).cwiseMin(centre + half);
    return (nearest - X_WG.translation()).norm() <= ball.radius;
  });
}

}  // namespace
}  // namespace automoma::sdf
