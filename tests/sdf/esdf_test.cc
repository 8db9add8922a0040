#include "engine/sdf/esdf.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstring>
#include <functional>
#include <memory>
#include <numbers>
#include <random>
#include <vector>

#include "engine/geometry/mesh.h"
#include "tests/common/status_matchers.h"

namespace automoma::sdf {
namespace {

using ::automoma::testing::StatusIs;
using ::testing::AllOf;
using ::testing::HasSubstr;

// Exact signed distances (negative inside) in the shape frame G.
double BoxSdf(const Eigen::Vector3d& p, const Eigen::Vector3d& size) {
  const Eigen::Vector3d q = p.cwiseAbs() - size / 2;
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
}
double SphereSdf(const Eigen::Vector3d& p, double r) { return p.norm() - r; }
double CylinderSdf(const Eigen::Vector3d& p, double r, double length) {
  const Eigen::Vector2d q(p.head<2>().norm() - r, std::abs(p.z()) - length / 2);
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
}

Geometry Box(const Eigen::Vector3d& size) {
  Geometry g;
  g.kind = Geometry::Kind::kBox;
  g.box_size = size;
  return g;
}
Geometry Sphere(double r) {
  Geometry g;
  g.kind = Geometry::Kind::kSphere;
  g.radius = r;
  return g;
}
Geometry Cylinder(double r, double length) {
  Geometry g;
  g.kind = Geometry::Kind::kCylinder;
  g.radius = r;
  g.length = length;
  return g;
}

Eigen::Isometry3d RandomPose(std::mt19937_64& rng, double translation) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Eigen::Quaterniond q = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized();
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = q.toRotationMatrix();
  X.translation() = translation * Eigen::Vector3d(u(rng), u(rng), u(rng));
  return X;
}

struct Case {
  const char* name;
  Geometry geometry;
  std::function<double(const Eigen::Vector3d&)> sdf_G;
};

std::vector<Case> Cases() {
  const Eigen::Vector3d size(0.37, 0.21, 0.5);
  return {
      {"box", Box(size), [size](const Eigen::Vector3d& p) { return BoxSdf(p, size); }},
      {"sphere", Sphere(0.23), [](const Eigen::Vector3d& p) { return SphereSdf(p, 0.23); }},
      {"cylinder", Cylinder(0.12, 0.45),
       [](const Eigen::Vector3d& p) { return CylinderSdf(p, 0.12, 0.45); }},
  };
}

// Outside: |φ − d| ≤ h√3/2 everywhere in the node box; inside deeper than
// h√3/2: φ < 0. Several random poses per shape, random query points.
TEST(EsdfAccuracyTest, PrimitivesMatchAnalyticSignedDistance) {
  const double h = 0.02;
  const double half_diagonal = h * std::sqrt(3.0) / 2;
  std::mt19937_64 rng(42);
  for (const Case& c : Cases()) {
    double worst_outside = 0.0, worst_under = 0.0, worst_over = 0.0;
    int outside = 0, deep_inside = 0;
    for (int pose = 0; pose < 6; ++pose) {
      const Eigen::Isometry3d X_WG = RandomPose(rng, 0.05);
      const EsdfShape shape{c.geometry, X_WG, nullptr};
      ASSERT_OK_AND_ASSIGN(const Esdf esdf, BuildEsdf(std::span(&shape, 1), {-0.6, -0.6, -0.6},
                                                      {0.6, 0.6, 0.6}, h, {.num_threads = 2}));
      const Eigen::Isometry3d X_GW = X_WG.inverse();
      std::uniform_real_distribution<double> u(-0.58, 0.58);
      for (int i = 0; i < 20000; ++i) {
        const Eigen::Vector3d p(u(rng), u(rng), u(rng));
        const double d = c.sdf_G(X_GW * p);
        const double phi = esdf.Distance(p);
        if (d > 0.0) {
          ++outside;
          worst_outside = std::max(worst_outside, std::abs(phi - d));
          worst_under = std::max(worst_under, d - phi);
          worst_over = std::max(worst_over, phi - d);
          ASSERT_LE(std::abs(phi - d), half_diagonal)
              << c.name << " pose " << pose << " at " << p.transpose() << " d " << d;
        } else if (d < -half_diagonal) {
          ++deep_inside;
          ASSERT_LT(phi, 0.0) << c.name << " at " << p.transpose() << " d " << d;
        }
      }
    }
    EXPECT_GT(outside, 50000);
    EXPECT_GT(deep_inside, 1000);
    std::printf("[ %-8s ] outside: max |φ−d| = %.2f h (under %.2f h, over %.2f h)\n", c.name,
                worst_outside / h, worst_under / h, worst_over / h);
  }
}

// Whether p is at least `margin` (m) from every face of the interpolation
// cell it lies in (central differences must not straddle a face, where the
// trilinear gradient jumps).
bool AwayFromCellFaces(const GridSpec& spec, const Eigen::Vector3d& p, double margin) {
  for (int a = 0; a < 3; ++a) {
    const double u = (p[a] - spec.origin_W[a]) / spec.resolution - 0.5;
    const double frac = u - std::floor(u);
    if (frac * spec.resolution < margin || (1 - frac) * spec.resolution < margin) return false;
  }
  return true;
}

// The interpolant's gradient against central differences of the
// interpolant (checks the derivative code), and against the exact gradient
// (the unit normal) outside the obstacle, where the distance is smooth. The
// direction from Q to its nearest occupied centre Y deviates from the normal
// by at most θ with cos θ ≥ (d − δ)/(d + δ), δ = h·√3/2 (Y lies within δ of
// the solid, |Q − Y| ≤ d + δ), i.e. θ ≲ 2·sqrt(δ/d): the gradient error of a
// voxel field decays like sqrt(h/d), not h/d.
TEST(EsdfAccuracyTest, GradientMatchesFiniteDifferencesAndSurfaceNormal) {
  const double h = 0.02;
  std::mt19937_64 rng(7);
  for (const Case& c : Cases()) {
    const Eigen::Isometry3d X_WG = RandomPose(rng, 0.05);
    const EsdfShape shape{c.geometry, X_WG, nullptr};
    ASSERT_OK_AND_ASSIGN(const Esdf esdf,
                         BuildEsdf(std::span(&shape, 1), {-0.7, -0.7, -0.7}, {0.7, 0.7, 0.7}, h));
    const Eigen::Isometry3d X_GW = X_WG.inverse();
    std::uniform_real_distribution<double> u(-0.65, 0.65);
    int checked = 0;
    double worst_fd = 0.0, worst_scaled = 0.0;
    const double eps = 1e-6;
    while (checked < 4000) {
      const Eigen::Vector3d p(u(rng), u(rng), u(rng));
      const double d = c.sdf_G(X_GW * p);
      if (d < 2 * h || !AwayFromCellFaces(esdf.spec(), p, 2 * eps)) continue;
      Eigen::Vector3d grad;
      esdf.Distance(p, &grad);
      Eigen::Vector3d fd, exact;
      for (int a = 0; a < 3; ++a) {
        const Eigen::Vector3d e = eps * Eigen::Vector3d::Unit(a);
        fd[a] = (esdf.Distance(p + e) - esdf.Distance(p - e)) / (2 * eps);
        exact[a] = (c.sdf_G(X_GW * (p + e)) - c.sdf_G(X_GW * (p - e))) / (2 * eps);
      }
      worst_fd = std::max(worst_fd, (fd - grad).norm());
      const double error = (grad - exact).norm();
      worst_scaled = std::max(worst_scaled, error / std::sqrt(h / d));
      ++checked;
    }
    EXPECT_LT(worst_fd, 1e-6) << c.name;
    // |∇φ − ∇d| ≤ 2·sqrt(δ/d) = 1.86·sqrt(h/d).
    EXPECT_LT(worst_scaled, 2.0 * std::sqrt(std::sqrt(3.0) / 2)) << c.name;
    std::printf("[ %-8s ] max |∇φ − FD| = %.1e, max |∇φ − ∇d| / sqrt(h/d) = %.2f\n", c.name,
                worst_fd, worst_scaled);
  }
}

TEST(EsdfTest, NodeValuesFollowTheConvention) {
  // Box faces at ±0.1 fall inside the voxels [0.05, 0.1] and [0.1, 0.15]:
  // both cubes meet the closed box (the face is their shared wall... the
  // one at [0.1, 0.15] touches it), so centres up to ±0.125 are occupied.
  const EsdfShape shape{Box({0.2, 0.2, 0.2}), Eigen::Isometry3d::Identity(), nullptr};
  const double h = 0.05;
  ASSERT_OK_AND_ASSIGN(const Esdf esdf,
                       BuildEsdf(std::span(&shape, 1), {-0.5, -0.5, -0.5}, {0.5, 0.5, 0.5}, h));
  EXPECT_EQ(esdf.spec().dims, Eigen::Vector3i(20, 20, 20));
  // Centre x of voxel i is −0.475 + 0.05 i. Occupied: |x| ≤ 0.125 (i = 7..12).
  EXPECT_FLOAT_EQ(esdf.at(12, 10, 10), 0.0f);    // outermost occupied: zero
  EXPECT_FLOAT_EQ(esdf.at(11, 10, 10), -0.05f);  // one voxel deeper
  EXPECT_FLOAT_EQ(esdf.at(10, 10, 10), -0.10f);
  EXPECT_FLOAT_EQ(esdf.at(13, 10, 10), 0.05f);  // first free: distance to a centre
  EXPECT_FLOAT_EQ(esdf.at(16, 10, 10), 0.20f);
  // Diagonal: exact Euclidean distance to the nearest occupied centre.
  EXPECT_FLOAT_EQ(esdf.at(15, 15, 10), static_cast<float>(std::sqrt(2.0) * 3 * h));
}

TEST(EsdfTest, EmptySceneIsFarEverywhere) {
  ASSERT_OK_AND_ASSIGN(const Esdf esdf, BuildEsdf({}, {0, 0, 0}, {1, 2, 2}, 0.1));
  const double diagonal = 3.0;
  for (float v : esdf.values()) ASSERT_FLOAT_EQ(v, diagonal);
  Eigen::Vector3d grad;
  EXPECT_NEAR(esdf.Distance({0.5, 0.5, 0.5}, &grad), diagonal, 1e-6);
  EXPECT_NEAR(grad.norm(), 0.0, 1e-9);
}

TEST(EsdfTest, BatchQueryEqualsSingleQueriesAndChecksSizes) {
  const EsdfShape shapes[] = {
      {Sphere(0.2), Eigen::Isometry3d(Eigen::Translation3d(0.1, 0, 0)), nullptr},
      {Box({0.1, 0.5, 0.1}), Eigen::Isometry3d(Eigen::Translation3d(-0.3, 0.2, 0)), nullptr}};
  ASSERT_OK_AND_ASSIGN(const Esdf esdf,
                       BuildEsdf(shapes, {-0.5, -0.5, -0.5}, {0.5, 0.5, 0.5}, 0.03));
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-0.8, 0.8);  // some outside the box
  const int n = 257;
  std::vector<double> points(3 * n), distance(n), gradient(3 * n), distance_only(n);
  for (auto& x : points) x = u(rng);
  ASSERT_OK(esdf.DistanceBatch(points, distance, gradient));
  ASSERT_OK(esdf.DistanceBatch(points, distance_only));
  for (int q = 0; q < n; ++q) {
    Eigen::Vector3d g;
    const double d =
        esdf.Distance(Eigen::Vector3d(points[3 * q], points[3 * q + 1], points[3 * q + 2]), &g);
    ASSERT_EQ(distance[q], d);
    ASSERT_EQ(distance_only[q], d);
    ASSERT_EQ(Eigen::Vector3d(gradient[3 * q], gradient[3 * q + 1], gradient[3 * q + 2]), g);
  }
  std::vector<double> short_distance(n - 1);
  EXPECT_THAT(esdf.DistanceBatch(points, short_distance),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("DistanceBatch")));
  std::vector<double> short_gradient(3);
  EXPECT_THAT(esdf.DistanceBatch(points, distance, short_gradient),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("gradient")));
  Eigen::Vector3d g;
  EXPECT_TRUE(std::isnan(esdf.Distance(Eigen::Vector3d(NAN, 0, 0), &g)));
  EXPECT_TRUE(std::isnan(g.x()));
}

// Outside the node box the field continues as a continuous lower bound on
// the distance to the obstacles inside, with a gradient.
TEST(EsdfTest, ExtensionOutsideTheBoxIsContinuousAndALowerBound) {
  const Eigen::Vector3d size(0.3, 0.3, 0.3);
  const EsdfShape shape{Box(size), Eigen::Isometry3d::Identity(), nullptr};
  const double h = 0.02;
  ASSERT_OK_AND_ASSIGN(const Esdf esdf,
                       BuildEsdf(std::span(&shape, 1), {-0.5, -0.5, -0.5}, {0.5, 0.5, 0.5}, h));
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  int outside = 0;
  for (int i = 0; i < 5000; ++i) {
    const Eigen::Vector3d p(u(rng), u(rng), u(rng));
    if ((p.cwiseAbs().array() < 0.49).all()) continue;
    ++outside;
    Eigen::Vector3d grad;
    const double phi = esdf.Distance(p, &grad);
    EXPECT_LE(phi, BoxSdf(p, size) + h * std::sqrt(3.0) / 2) << p.transpose();
    EXPECT_GT(phi, 0.0);
    Eigen::Vector3d fd;
    for (int a = 0; a < 3; ++a) {
      const Eigen::Vector3d e = 1e-6 * Eigen::Vector3d::Unit(a);
      fd[a] = (esdf.Distance(p + e) - esdf.Distance(p - e)) / 2e-6;
    }
    EXPECT_LT((fd - grad).norm(), 1e-3) << p.transpose();
  }
  EXPECT_GT(outside, 3000);
  // Continuity across the node-box face x = 0.49.
  const Eigen::Vector3d on_face(0.49, 0.1, -0.2);
  EXPECT_NEAR(esdf.Distance(on_face + Eigen::Vector3d(1e-9, 0, 0)),
              esdf.Distance(on_face - Eigen::Vector3d(1e-9, 0, 0)), 1e-7);
}

TEST(EsdfTest, MeshObstaclesAreConservativeAndFilledWhenClosed) {
  const double h = 0.025;
  const Eigen::Isometry3d X_WG(Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 1, 0).normalized()));
  const Eigen::Vector3d size(0.4, 0.3, 0.5);
  auto box_mesh = std::make_shared<const geometry::TriangleMesh>(geometry::MakeBoxMesh(size));
  Geometry mesh_geometry;
  mesh_geometry.kind = Geometry::Kind::kMesh;
  const EsdfShape as_mesh{mesh_geometry, X_WG, box_mesh};
  ASSERT_OK_AND_ASSIGN(const Esdf esdf,
                       BuildEsdf(std::span(&as_mesh, 1), {-0.5, -0.5, -0.5}, {0.5, 0.5, 0.5}, h));
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(-0.45, 0.45);
  const double half_diagonal = h * std::sqrt(3.0) / 2;
  for (int i = 0; i < 20000; ++i) {
    const Eigen::Vector3d p(u(rng), u(rng), u(rng));
    const double d = BoxSdf(X_WG.inverse() * p, size);
    const double phi = esdf.Distance(p);
    if (d > 0) {
      ASSERT_LE(std::abs(phi - d), half_diagonal) << p.transpose();
    } else if (d < -half_diagonal) {
      ASSERT_LT(phi, 0.0) << "interior not filled at " << p.transpose();
    }
  }
  EXPECT_LT(esdf.Distance(Eigen::Vector3d::Zero()), -0.1);

  // An open mesh (one triangle missing) is surface-only under kAuto, and
  // filled with the winding number on request.
  auto open = std::make_shared<geometry::TriangleMesh>(geometry::MakeSphereMesh(0.3, 3));
  open->triangles.conservativeResize(open->triangles.rows() - 1, 3);
  const EsdfShape open_shape{mesh_geometry, Eigen::Isometry3d::Identity(), open};
  ASSERT_OK_AND_ASSIGN(const Esdf shell, BuildEsdf(std::span(&open_shape, 1), {-0.5, -0.5, -0.5},
                                                   {0.5, 0.5, 0.5}, h));
  EXPECT_GT(shell.Distance(Eigen::Vector3d::Zero()), 0.2);
  ASSERT_OK_AND_ASSIGN(const Esdf filled,
                       BuildEsdf(std::span(&open_shape, 1), {-0.5, -0.5, -0.5}, {0.5, 0.5, 0.5}, h,
                                 {.mesh_fill = MeshFill::kWindingNumber}));
  EXPECT_LT(filled.Distance(Eigen::Vector3d::Zero()), -0.25);
}

TEST(EsdfTest, ThinObstaclesNeverVanish) {
  // A 5 mm plate between the voxel centres (z = ±0.01) of a 2 cm grid, and a
  // 3 mm rod: centre sampling would lose both.
  const EsdfShape shapes[] = {
      {Box({0.4, 0.4, 0.005}), Eigen::Isometry3d::Identity(), nullptr},
      {Cylinder(0.0015, 0.3), Eigen::Isometry3d(Eigen::Translation3d(0.0, 0.0, 0.1)), nullptr},
      {Sphere(0.002), Eigen::Isometry3d(Eigen::Translation3d(0.2, 0.2, 0.2)), nullptr}};
  ASSERT_OK_AND_ASSIGN(const Esdf esdf,
                       BuildEsdf(shapes, {-0.3, -0.3, -0.3}, {0.3, 0.3, 0.3}, 0.02));
  const double half_diagonal = 0.01 * std::sqrt(3.0);
  EXPECT_LE(esdf.Distance({0.05, -0.07, 0.0}), half_diagonal);
  EXPECT_LE(esdf.Distance({0.0, 0.0, 0.2}), half_diagonal);
  EXPECT_LE(esdf.Distance({0.2, 0.2, 0.2}), half_diagonal);
  EXPECT_GT(esdf.Distance({0.15, 0.15, 0.1}), 0.05);
}

TEST(EsdfTest, ErrorsNameTheProblem) {
  Geometry missing;
  missing.kind = Geometry::Kind::kMesh;
  missing.mesh_path = "/nonexistent/dir/counter.glb";
  const EsdfShape shape{missing, Eigen::Isometry3d::Identity(), nullptr};
  EXPECT_THAT(BuildEsdf(std::span(&shape, 1), {0, 0, 0}, {1, 1, 1}, 0.1),
              StatusIs(absl::StatusCode::kNotFound, HasSubstr("/nonexistent/dir/counter.glb")));
  EXPECT_THAT(BuildEsdf({}, {0, 0, 0}, {1, 1, 1}, 0.0),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("resolution")));
  EXPECT_THAT(BuildEsdf({}, {0, 0, 0}, {1, -1, 1}, 0.1),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("max > min")));
  EXPECT_THAT(BuildEsdf({}, {0, 0, 0}, {100, 100, 100}, 0.01),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("exceeds")));
  const EsdfShape bad_box{Box({0.1, 0.0, 0.1}), Eigen::Isometry3d::Identity(), nullptr};
  EXPECT_THAT(BuildEsdf(std::span(&bad_box, 1), {0, 0, 0}, {1, 1, 1}, 0.1),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("box")));
}

TEST(GridSpecTest, DimsCoverTheBox) {
  ASSERT_OK_AND_ASSIGN(const GridSpec spec, MakeGridSpec({-2.5, -2.5, 0}, {2.5, 2.5, 5}, 0.02));
  EXPECT_EQ(spec.dims, Eigen::Vector3i(250, 250, 250));
  ASSERT_OK_AND_ASSIGN(const GridSpec odd, MakeGridSpec({0, 0, 0}, {1.01, 0.001, 1}, 0.1));
  EXPECT_EQ(odd.dims, Eigen::Vector3i(11, 2, 10));
  EXPECT_TRUE(odd.max_corner_W().isApprox(Eigen::Vector3d(1.1, 0.2, 1.0)));
  EXPECT_TRUE(odd.VoxelCentre(0, 1, 9).isApprox(Eigen::Vector3d(0.05, 0.15, 0.95)));
}

// Issue #14: LoadScene finished its ESDF seconds after a 1 ms deadline. The
// build polls its stop (between shapes, per line of each transform) and
// says why it stopped; a stop that never fires leaves the field bit for bit.
TEST(EsdfTest, AStoppedBuildSaysWhyAndAnUnfiredStopChangesNothing) {
  const EsdfShape shapes[] = {
      {Box({0.4, 0.3, 0.2}), Eigen::Isometry3d::Identity(), nullptr},
      {Sphere(0.15), Eigen::Isometry3d(Eigen::Translation3d(0.5, 0.2, 0.1)), nullptr}};
  const Eigen::Vector3d lo(-1, -1, -0.5), hi(1, 1, 0.5);
  const std::atomic<bool> cancelled{true};
  EXPECT_THAT(BuildEsdf(shapes, lo, hi, 0.02, {}, StopCondition{}.WithFlag(&cancelled)).status(),
              StatusIs(absl::StatusCode::kCancelled, ::testing::_));
  EXPECT_THAT(BuildEsdf(shapes, lo, hi, 0.02, {}, StopCondition{}.WithBudget(-1.0)).status(),
              StatusIs(absl::StatusCode::kDeadlineExceeded, ::testing::_));
  ASSERT_OK_AND_ASSIGN(const GridSpec spec, MakeGridSpec(lo, hi, 0.02));
  OccupancyGrid occupancy(spec, 0);
  for (const EsdfShape& shape : shapes) ASSERT_OK(MarkShape(shape, &occupancy));
  EXPECT_THAT(ComputeEsdf(occupancy, 2, StopCondition{}.WithFlag(&cancelled)).status(),
              StatusIs(absl::StatusCode::kCancelled, ::testing::_));
  // A stop polled from inside the transforms: it fires on its 50th poll.
  std::atomic<int> polls{0};
  EXPECT_THAT(ComputeEsdf(occupancy, 2, StopCondition{}.WithCallback([&] {
                return ++polls > 50;
              })).status(),
              StatusIs(absl::StatusCode::kCancelled, ::testing::_));
  EXPECT_GT(polls.load(), 50);

  EsdfOptions two;
  two.num_threads = 2;
  ASSERT_OK_AND_ASSIGN(const Esdf plain, BuildEsdf(shapes, lo, hi, 0.02, two));
  const std::atomic<bool> never{false};
  ASSERT_OK_AND_ASSIGN(const Esdf watched,
                       BuildEsdf(shapes, lo, hi, 0.02, two,
                                 StopCondition{}.WithFlag(&never).WithBudget(600).WithCallback(
                                     [] { return false; })));
  ASSERT_EQ(plain.values().size(), watched.values().size());
  EXPECT_EQ(std::memcmp(plain.values().data(), watched.values().data(),
                        plain.values().size() * sizeof(float)),
            0);
}

// Issue #14: a grid above kMaxEsdfVoxels is refused before it is allocated
// (a 40 m × 40 m × 3 m room at 2 cm is 600M voxels, 5 GB while building).
TEST(EsdfTest, AGridAboveTheVoxelLimitIsRefusedBeforeAllocating) {
  EXPECT_THAT(BuildEsdf({}, {-20, -20, 0}, {20, 20, 3}, 0.02).status(),
              StatusIs(absl::StatusCode::kResourceExhausted,
                       AllOf(HasSubstr("kMaxEsdfVoxels"), HasSubstr("2000 x 2000 x 150"))));
  ASSERT_OK_AND_ASSIGN(const GridSpec spec, MakeGridSpec({-20, -20, 0}, {20, 20, 3}, 0.02));
  EXPECT_THAT(CheckEsdfSize(spec), StatusIs(absl::StatusCode::kResourceExhausted, ::testing::_));
  ASSERT_OK_AND_ASSIGN(const GridSpec fits, MakeGridSpec({-2.5, -2, 0}, {2.5, 2, 2.5}, 0.02));
  EXPECT_OK(CheckEsdfSize(fits));
}

}  // namespace
}  // namespace automoma::sdf
