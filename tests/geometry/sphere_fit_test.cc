#include "engine/geometry/sphere_fit.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "engine/geometry/mesh_distance.h"
#include "tests/common/assets.h"
#include "tests/common/status_matchers.h"

namespace automoma::geometry {
namespace {

using ::automoma::testing::SharedAsset;
using ::automoma::testing::StatusIs;
using ::testing::HasSubstr;

// Coverage recomputed here, independently of the fitter's own samples:
// fraction of `n` samples (another seed) within b of a sphere.
double IndependentCoverage(const TriangleMesh& mesh, const std::vector<Sphere>& spheres, double b,
                           int n) {
  const SurfaceSamples s = SampleSurface(mesh, n, 987654321);
  int covered = 0;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d p = s.points.row(i).transpose();
    for (const Sphere& sp : spheres) {
      if ((p - sp.p_LoC_L).norm() - sp.radius <= b) {
        ++covered;
        break;
      }
    }
  }
  return static_cast<double>(covered) / n;
}

// Largest r + φ(C) over the spheres, with the exact mesh distance.
double IndependentOvershoot(const TriangleMesh& mesh, const std::vector<Sphere>& spheres) {
  auto distance = MeshDistance::Create(mesh);
  double worst = -1.0;
  for (const Sphere& s : spheres)
    worst = std::max(worst, s.radius + distance->SignedDistance(s.p_LoC_L));
  return worst;
}

void ExpectGoodFit(const std::string& name, const TriangleMesh& mesh, const SphereFit& fit,
                   const SphereFitOptions& o, bool closed) {
  const SphereFitReport& r = fit.report;
  std::printf("[ %-34s ] spheres %4d  coverage %.4f  max gap %.4f  overshoot %+.4f  shift %.4f\n",
              name.c_str(), r.num_spheres, r.coverage, r.max_gap, r.overshoot, r.centroid_shift);
  EXPECT_EQ(r.num_spheres, static_cast<int>(fit.spheres.size()));
  EXPECT_GE(r.coverage, 0.99) << name;
  EXPECT_LE(r.overshoot, o.overshoot + o.max_centroid_shift + 1e-9) << name;
  EXPECT_LE(r.centroid_shift, o.max_centroid_shift + 1e-12) << name;
  for (const Sphere& s : fit.spheres) EXPECT_GE(s.radius, o.min_radius) << name;
  if (closed) {
    // For a closed single-surface mesh the fitter's reports can be checked
    // against plain uniform samples and the exact distance.
    EXPECT_GE(IndependentCoverage(mesh, fit.spheres, o.collision_buffer, 20000), 0.99) << name;
    EXPECT_NEAR(IndependentOvershoot(mesh, fit.spheres), r.overshoot, 1e-9) << name;
  }
}

TEST(SphereFitTest, FrankaCollisionMeshesAreCoveredWithDefaults) {
  SKIP_WITHOUT_SHARED_ASSETS();
  const SphereFitOptions options;
  int total = 0;
  for (const char* name :
       {"link0", "link1", "link2", "link3", "link4", "link5", "link6", "link7", "hand", "finger"}) {
    ASSERT_OK_AND_ASSIGN(
        const TriangleMesh mesh,
        LoadMesh(SharedAsset(absl::StrCat("franka_panda_curobo/meshes/collision/", name, ".obj"))));
    ASSERT_OK_AND_ASSIGN(const SphereFit fit, FitSpheres(mesh, options));
    ExpectGoodFit(name, mesh, fit, options, /*closed=*/true);
    EXPECT_LE(fit.report.num_spheres, 48) << name;
    total += fit.report.num_spheres;
  }
  std::printf("[ franka total ] %d spheres\n", total);
}

TEST(SphereFitTest, SektionMovablePartsAreCoveredWithDefaults) {
  SKIP_WITHOUT_SHARED_ASSETS();
  const SphereFitOptions options;
  const std::string dir = "sektion_cabinet_isaacgymenvs/sektion_cabinet_model/meshes/";
  // The drawer's collision mesh is 7 overlapping convex pieces; the door and
  // its knob are open meshes (inside tests by winding number).
  for (const char* name : {"drawer_handle.obj", "door_right_nob.obj", "door_right.obj",
                           "drawer_convexdecomposition.obj"}) {
    ASSERT_OK_AND_ASSIGN(const TriangleMesh mesh, LoadMesh(SharedAsset(dir + name)));
    ASSERT_OK_AND_ASSIGN(const SphereFit fit, FitSpheres(mesh, options));
    ExpectGoodFit(name, mesh, fit, options, /*closed=*/false);
  }
}

TEST(SphereFitTest, LinkOfPrimitivesWithShrinkStaysInside) {
  LinkDescription link;
  link.name = "tool";
  GeometryInstance box;
  box.geometry.kind = Geometry::Kind::kBox;
  box.geometry.box_size = Eigen::Vector3d(0.2, 0.08, 0.06);
  box.X_LG = Eigen::Translation3d(0.1, 0, 0) * Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ());
  GeometryInstance cyl;
  cyl.geometry.kind = Geometry::Kind::kCylinder;
  cyl.geometry.radius = 0.03;
  cyl.geometry.length = 0.25;
  cyl.X_LG = Eigen::Isometry3d(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()));
  link.collisions = {box, cyl};

  SphereFitOptions options;
  options.overshoot = -0.002;  // shrink: spheres at least 2 mm inside
  ASSERT_OK_AND_ASSIGN(const SphereFit fit, FitLinkSpheres(link, options));
  EXPECT_GE(fit.report.coverage, 0.99);
  EXPECT_LE(fit.report.overshoot, -0.002 + options.max_centroid_shift + 1e-9);
  // Without the centroid shift the spheres are strictly inside.
  options.align_centroid = false;
  ASSERT_OK_AND_ASSIGN(const SphereFit inside, FitLinkSpheres(link, options));
  EXPECT_LE(inside.report.overshoot, -0.002 + 1e-9);
  EXPECT_GE(inside.report.coverage, 0.99);
  EXPECT_EQ(inside.report.centroid_shift, 0.0);
}

TEST(SphereFitTest, GreedyCoverNeedsFewerSpheresThanKMeans) {
  SKIP_WITHOUT_SHARED_ASSETS();
  ASSERT_OK_AND_ASSIGN(const TriangleMesh mesh,
                       LoadMesh(SharedAsset("franka_panda_curobo/meshes/collision/link1.obj")));
  SphereFitOptions options;
  options.align_centroid = false;
  ASSERT_OK_AND_ASSIGN(const SphereFit greedy, FitSpheres(mesh, options));
  options.method = SphereFitMethod::kKMeans;
  ASSERT_OK_AND_ASSIGN(const SphereFit kmeans, FitSpheres(mesh, options));
  std::printf("[ link1 ] greedy %d spheres (coverage %.4f), k-means %d (coverage %.4f)\n",
              greedy.report.num_spheres, greedy.report.coverage, kmeans.report.num_spheres,
              kmeans.report.coverage);
  EXPECT_GE(kmeans.report.coverage, 0.99);
  EXPECT_LT(2 * greedy.report.num_spheres, kmeans.report.num_spheres);
}

TEST(SphereFitTest, EvaluateSpheresMatchesHandComputedCases) {
  const TriangleMesh box = MakeBoxMesh({0.2, 0.2, 0.2});
  // One sphere at the centre of radius 0.1 touches the faces; corners are
  // 0.1·√3 − 0.1 = 0.0732 m away.
  const std::vector<Sphere> one = {{Eigen::Vector3d::Zero(), 0.1}};
  const SphereFitReport all = EvaluateSpheres(box, one, 0.075, 20000, 3);
  EXPECT_EQ(all.coverage, 1.0);
  EXPECT_NEAR(all.max_gap, 0.1 * std::sqrt(3.0) - 0.1, 2e-3);
  EXPECT_NEAR(all.overshoot, 0.0, 1e-12);
  const SphereFitReport part = EvaluateSpheres(box, one, 0.02, 20000, 3);
  // Covered: points within 0.12 of the centre on a face at distance 0.1, a
  // disk of radius sqrt(0.12² − 0.1²) = 0.0663 on each 0.2 × 0.2 face.
  EXPECT_NEAR(part.coverage, M_PI * (0.12 * 0.12 - 0.01) / 0.04, 0.01);
  const std::vector<Sphere> off = {{Eigen::Vector3d(0.05, 0, 0), 0.1}};
  EXPECT_NEAR(EvaluateSpheres(box, off, 0.02, 1000, 3).overshoot, 0.05, 1e-12);
}

TEST(SphereFitTest, ErrorsAreSpecific) {
  EXPECT_THAT(FitSpheres(TriangleMesh{}),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("non-empty")));
  const TriangleMesh box = MakeBoxMesh({0.1, 0.1, 0.1});
  SphereFitOptions bad;
  bad.collision_buffer = 0.0;
  EXPECT_THAT(FitSpheres(box, bad),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("collision_buffer")));
  bad = {};
  bad.overshoot = -0.02;
  EXPECT_THAT(FitSpheres(box, bad),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("overshoot")));
  // A 1 mm sheet cannot hold a 2 mm sphere after shrinking.
  SphereFitOptions shrink;
  shrink.overshoot = -0.004;
  EXPECT_THAT(FitSpheres(MakeBoxMesh({0.1, 0.1, 0.001}), shrink),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("too thin")));
  LinkDescription empty;
  empty.name = "ghost";
  EXPECT_THAT(FitLinkSpheres(empty),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("ghost")));
  LinkDescription missing;
  missing.name = "m";
  GeometryInstance g;
  g.geometry.kind = Geometry::Kind::kMesh;
  g.geometry.mesh_path = "/no/such/link.stl";
  missing.collisions = {g};
  EXPECT_THAT(FitLinkSpheres(missing),
              StatusIs(absl::StatusCode::kNotFound, HasSubstr("/no/such/link.stl")));
}

}  // namespace
}  // namespace automoma::geometry
