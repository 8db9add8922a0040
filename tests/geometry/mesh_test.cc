#include "engine/geometry/mesh.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sys/inotify.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <fstream>
#include <numbers>
#include <random>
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
using ::testing::AllOf;
using ::testing::HasSubstr;

std::string TempPath(const std::string& name) {
  return (std::filesystem::path(::testing::TempDir()) / absl::StrCat("automoma_mesh_test_", name))
      .string();
}

void WriteFile(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

// Outward-oriented unit tetrahedron (vertices 0, x, y, z).
constexpr char kTetraObj[] =
    "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n"
    "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";

// COLLADA file with one box geometry of extents (sx, sy, sz) in file units,
// instanced at the origin and at (dx, 0, 0).
std::string ColladaBoxes(const std::string& unit_meter, const std::string& up_axis, double sx,
                         double sy, double sz, double dx) {
  std::string positions;
  for (int i = 0; i < 8; ++i) {
    absl::StrAppend(&positions, (i & 1) ? sx / 2 : -sx / 2, " ", (i & 2) ? sy / 2 : -sy / 2, " ",
                    (i & 4) ? sz / 2 : -sz / 2, " ");
  }
  const std::string unit =
      unit_meter.empty() ? "" : absl::StrCat("<unit name=\"u\" meter=\"", unit_meter, "\"/>");
  return absl::StrCat(
      R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><contributor><author>test</author></contributor>)",
      unit, "<up_axis>", up_axis, R"(</up_axis></asset>
  <library_geometries>
    <geometry id="box" name="box"><mesh>
      <source id="box-pos"><float_array id="box-pos-array" count="24">)",
      positions, R"(</float_array>
        <technique_common><accessor source="#box-pos-array" count="8" stride="3">
          <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
        </accessor></technique_common></source>
      <vertices id="box-vtx"><input semantic="POSITION" source="#box-pos"/></vertices>
      <triangles count="12"><input semantic="VERTEX" source="#box-vtx" offset="0"/>
        <p>0 2 3 0 3 1 4 5 7 4 7 6 0 1 5 0 5 4 2 6 7 2 7 3 0 4 6 0 6 2 1 3 7 1 7 5</p>
      </triangles>
    </mesh></geometry>
  </library_geometries>
  <library_visual_scenes><visual_scene id="scene">
    <node id="a" name="a"><instance_geometry url="#box"/></node>
    <node id="b" name="b"><translate>)",
      dx, R"( 0 0</translate><instance_geometry url="#box"/></node>
  </visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#scene"/></scene>
</COLLADA>
)");
}

void ExpectBox(const Eigen::AlignedBox3d& box, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
               double tol) {
  EXPECT_TRUE((box.min() - lo).norm() < tol) << box.min().transpose() << " vs " << lo.transpose();
  EXPECT_TRUE((box.max() - hi).norm() < tol) << box.max().transpose() << " vs " << hi.transpose();
}

// ---------------------------------------------------------------------------
// Primitives and utilities.

TEST(PrimitiveMeshTest, BoxIsClosedOutwardWithExactVolumeAndArea) {
  const TriangleMesh box = MakeBoxMesh({1.0, 2.0, 3.0});
  EXPECT_EQ(box.num_vertices(), 8);
  EXPECT_EQ(box.num_triangles(), 12);
  EXPECT_TRUE(IsClosed(box));
  const VolumeProperties props = ComputeVolumeProperties(box);
  EXPECT_NEAR(props.volume, 6.0, 1e-12);
  EXPECT_NEAR(props.centroid.norm(), 0.0, 1e-12);
  EXPECT_NEAR(SurfaceArea(box), 2 * (2 + 3 + 6), 1e-12);
  ExpectBox(BoundingBox(box), {-0.5, -1, -1.5}, {0.5, 1, 1.5}, 1e-12);
}

TEST(PrimitiveMeshTest, CylinderVolumeIsThatOfTheInscribedPrism) {
  const int n = 24;
  const TriangleMesh cyl = MakeCylinderMesh(0.3, 2.0, n);
  EXPECT_TRUE(IsClosed(cyl));
  const double polygon_area = 0.5 * n * 0.3 * 0.3 * std::sin(2 * std::numbers::pi / n);
  EXPECT_NEAR(ComputeVolumeProperties(cyl).volume, polygon_area * 2.0, 1e-12);
  ExpectBox(BoundingBox(cyl), {-0.3, -0.3, -1.0}, {0.3, 0.3, 1.0}, 1e-2);
}

TEST(PrimitiveMeshTest, SphereVerticesLieOnTheSphereAndVolumeConverges) {
  const TriangleMesh sphere = MakeSphereMesh(0.5, 3);
  EXPECT_EQ(sphere.num_triangles(), 20 * 64);
  EXPECT_TRUE(IsClosed(sphere));
  for (int i = 0; i < sphere.num_vertices(); ++i) {
    ASSERT_NEAR(sphere.vertices.row(i).norm(), 0.5, 1e-12);
  }
  const double exact = 4.0 / 3.0 * std::numbers::pi * 0.125;
  const double volume = ComputeVolumeProperties(sphere).volume;
  EXPECT_LT(volume, exact);
  EXPECT_GT(volume, 0.98 * exact);
}

TEST(PrimitiveMeshTest, MeshFromGeometryRejectsDegenerateSizes) {
  Geometry g;
  g.kind = Geometry::Kind::kBox;
  g.box_size = {1, 0, 1};
  EXPECT_THAT(MeshFromGeometry(g), StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("box")));
  g.kind = Geometry::Kind::kCylinder;
  g.radius = 0.1;
  g.length = -1;
  EXPECT_THAT(MeshFromGeometry(g),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("cylinder")));
  g.kind = Geometry::Kind::kSphere;
  g.radius = 0.2;
  ASSERT_OK_AND_ASSIGN(const TriangleMesh sphere, MeshFromGeometry(g));
  EXPECT_NEAR(BoundingBox(sphere).max().maxCoeff(), 0.2, 1e-12);
}

TEST(MeshUtilityTest, OpenMeshIsNotClosed) {
  TriangleMesh box = MakeBoxMesh({1, 1, 1});
  box.triangles.conservativeResize(11, 3);  // drop one triangle
  EXPECT_FALSE(IsClosed(box));
  TriangleMesh flipped = MakeBoxMesh({1, 1, 1});
  std::swap(flipped.triangles(0, 1), flipped.triangles(0, 2));  // one inconsistent face
  EXPECT_FALSE(IsClosed(flipped));
}

TEST(MeshUtilityTest, TransformAndAppend) {
  TriangleMesh a = MakeBoxMesh({1, 1, 1});
  const Eigen::Isometry3d X_WB(Eigen::Translation3d(2, 0, 0) *
                               Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()));
  const TriangleMesh b = TransformMesh(a, X_WB);
  AppendMesh(b, &a);
  EXPECT_EQ(a.num_vertices(), 16);
  EXPECT_EQ(a.num_triangles(), 24);
  EXPECT_TRUE(IsClosed(a));
  const VolumeProperties props = ComputeVolumeProperties(a);
  EXPECT_NEAR(props.volume, 2.0, 1e-12);
  EXPECT_NEAR(props.centroid.x(), 1.0, 1e-12);
}

TEST(MeshUtilityTest, SurfaceSamplesAreUniformOverArea) {
  const TriangleMesh box = MakeBoxMesh({1.0, 2.0, 3.0});
  const int n = 60000;
  const SurfaceSamples s = SampleSurface(box, n, 7);
  ASSERT_EQ(s.points.rows(), n);
  // Per axis: the fraction of samples on the two faces normal to it.
  const Eigen::Vector3d half(0.5, 1.0, 1.5);
  const Eigen::Vector3d face_area(2 * 6.0, 2 * 3.0, 2 * 2.0);  // faces ⟂ x, y, z
  Eigen::Vector3d count = Eigen::Vector3d::Zero();
  for (int i = 0; i < n; ++i) {
    int axis = -1;
    for (int k = 0; k < 3; ++k) {
      if (std::abs(std::abs(s.points(i, k)) - half[k]) < 1e-12) axis = k;
    }
    ASSERT_GE(axis, 0) << "sample " << i << " is not on the surface";
    EXPECT_NEAR(s.normals.row(i).cwiseAbs()[axis], 1.0, 1e-12);
    EXPECT_GT(s.normals(i, axis) * s.points(i, axis), 0.0);  // outward
    count[axis] += 1;
  }
  for (int k = 0; k < 3; ++k) {
    const double p = face_area[k] / 22.0;
    const double sigma = std::sqrt(n * p * (1 - p));
    EXPECT_NEAR(count[k], n * p, 4 * sigma) << "axis " << k;
  }
  // Deterministic per seed.
  EXPECT_TRUE(SampleSurface(box, 10, 7).points.isApprox(s.points.topRows(10)));
  EXPECT_FALSE(SampleSurface(box, 10, 8).points.isApprox(s.points.topRows(10)));
}

TEST(MeshUtilityTest, WindingNumberInsideTestMatchesAnalyticShapes) {
  const Eigen::Isometry3d X_WB(Eigen::Translation3d(0.1, -0.2, 0.3) *
                               Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()));
  const Eigen::Vector3d size(0.4, 0.6, 0.8);
  const TriangleMesh box = TransformMesh(MakeBoxMesh(size), X_WB);
  const TriangleMesh sphere = MakeSphereMesh(0.5, 4);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-0.8, 0.8);
  int inside_box = 0, inside_sphere = 0;
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector3d p(u(rng), u(rng), u(rng));
    const Eigen::Vector3d p_B = X_WB.inverse() * p;
    const double box_margin = (p_B.cwiseAbs() - size / 2).maxCoeff();
    if (std::abs(box_margin) > 1e-3) {
      const bool truth = box_margin < 0;
      EXPECT_EQ(IsInside(box, p), truth) << p.transpose();
      inside_box += truth;
    }
    // The icosphere is inscribed: its faces sit up to ~0.3% of r inside.
    const double r = p.norm();
    if (r < 0.49 || r > 0.501) {
      EXPECT_EQ(IsInside(sphere, p), r < 0.49) << p.transpose();
      inside_sphere += r < 0.49;
    }
  }
  EXPECT_GT(inside_box, 50);
  EXPECT_GT(inside_sphere, 200);
  // Flipped orientation: winding −1, still inside.
  TriangleMesh flipped = sphere;
  flipped.triangles.col(1).swap(flipped.triangles.col(2));
  EXPECT_NEAR(WindingNumber(flipped, Eigen::Vector3d::Zero()), -1.0, 1e-9);
  EXPECT_TRUE(IsInside(flipped, Eigen::Vector3d::Zero()));
}

// The lattice rows run exactly through box edges, vertices and faces, the
// degenerate cases of ray casting; a miscounted crossing would leak "inside"
// to the end of a row.
TEST(MeshUtilityTest, LatticeInsideMaskIsExactIncludingDegenerateRays) {
  Lattice lattice;
  lattice.origin = Eigen::Vector3d(-1.0, -1.0, -1.0);
  lattice.spacing = 0.125;
  lattice.dims = Eigen::Vector3i(17, 17, 17);
  // Axis-aligned box whose faces lie on lattice planes, plus an overlapping
  // rotated box, plus a far sphere: a union with touching/overlapping parts.
  TriangleMesh mesh = TransformMesh(MakeBoxMesh({1.0, 0.5, 0.75}),
                                    Eigen::Isometry3d(Eigen::Translation3d(0, 0, 0.125)));
  const Eigen::Isometry3d X_WR(Eigen::Translation3d(0.25, 0.25, 0) *
                               Eigen::AngleAxisd(std::numbers::pi / 4, Eigen::Vector3d::UnitZ()));
  const Eigen::Vector3d rotated_size(0.5, 0.5, 0.5);
  AppendMesh(TransformMesh(MakeBoxMesh(rotated_size), X_WR), &mesh);
  const TriangleMesh sphere = TransformMesh(
      MakeSphereMesh(0.2, 3), Eigen::Isometry3d(Eigen::Translation3d(-0.6, 0.6, -0.6)));
  AppendMesh(sphere, &mesh);
  ASSERT_TRUE(IsClosed(mesh));

  std::vector<std::uint8_t> mask(lattice.size(), 0);
  MarkInsideLattice(mesh, lattice, mask);
  int checked = 0, inside = 0;
  for (int k = 0; k < 17; ++k) {
    for (int j = 0; j < 17; ++j) {
      for (int i = 0; i < 17; ++i) {
        const Eigen::Vector3d p = lattice.origin + lattice.spacing * Eigen::Vector3d(i, j, k);
        const Eigen::Vector3d pa = p - Eigen::Vector3d(0, 0, 0.125);
        const double da = (pa.cwiseAbs() - Eigen::Vector3d(0.5, 0.25, 0.375)).maxCoeff();
        const double dr = ((X_WR.inverse() * p).cwiseAbs() - rotated_size / 2).maxCoeff();
        const double ds = (p - Eigen::Vector3d(-0.6, 0.6, -0.6)).norm() - 0.2;
        const bool marked = mask[i + 17 * (j + 17 * k)] != 0;
        const double margin = std::min({da, dr, ds});
        if (std::abs(da) < 1e-9 || std::abs(dr) < 1e-9 || (ds > -0.01 && ds < 0.001)) {
          // On a boundary: either answer, but never a leak far outside.
          continue;
        }
        EXPECT_EQ(marked, margin < 0) << "i,j,k = " << i << "," << j << "," << k;
        ++checked;
        inside += marked;
      }
    }
  }
  EXPECT_GT(checked, 4000);
  EXPECT_GT(inside, 100);
  // Boundary points of the axis-aligned box: each row through a face edge is
  // either fully in or fully out over the box's x range (no half-counted ray).
  for (int k = 0; k < 17; ++k) {
    for (int j = 0; j < 17; ++j) {
      for (int i = 0; i < 17; ++i) {
        const Eigen::Vector3d p = lattice.origin + lattice.spacing * Eigen::Vector3d(i, j, k);
        const double d =
            ((p - Eigen::Vector3d(0, 0, 0.125)).cwiseAbs() - Eigen::Vector3d(0.5, 0.25, 0.375))
                .maxCoeff();
        const double dr = ((X_WR.inverse() * p).cwiseAbs() - rotated_size / 2).maxCoeff();
        if (d > 1e-9 && dr > 1e-9 && (p - Eigen::Vector3d(-0.6, 0.6, -0.6)).norm() > 0.21) {
          EXPECT_EQ(mask[i + 17 * (j + 17 * k)], 0) << "leak at " << p.transpose();
        }
      }
    }
  }
}

// ---------------------------------------------------------------------------
// Loading.

TEST(LoadMeshTest, MissingFileIsNotFoundAndNamesThePath) {
  const std::string path = TempPath("does_not_exist.stl");
  EXPECT_THAT(LoadMesh(path), StatusIs(absl::StatusCode::kNotFound, HasSubstr(path)));
}

TEST(LoadMeshTest, ResolverIsAskedBeforeTheFileIsOpened) {
  namespace fs = std::filesystem;
  const fs::path root = TempPath("rooted_root");
  fs::create_directories(root);
  const std::string inside = (root / "tri.obj").string();
  const std::string outside = TempPath("rooted_outside_tri.obj");
  WriteFile(inside, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  WriteFile(outside, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  const RootedFileResolver files({root.string()});
  ASSERT_OK_AND_ASSIGN(const TriangleMesh mesh, LoadMesh(inside, Eigen::Vector3d::Ones(), &files));
  EXPECT_EQ(mesh.triangles.rows(), 1);
  EXPECT_OK(LoadMesh(outside).status());  // no resolver: every path
  EXPECT_THAT(
      LoadMesh(outside, Eigen::Vector3d::Ones(), &files),
      StatusIs(absl::StatusCode::kPermissionDenied, HasSubstr("mesh file '" + outside + "'")));
  fs::remove_all(root);
  fs::remove(outside);
}

// How many times files in `dir` were opened while `load` ran (inotify).
int OpensDuring(const std::filesystem::path& dir, const std::function<void()>& load) {
  const int fd = inotify_init1(IN_NONBLOCK | IN_CLOEXEC);
  EXPECT_GE(fd, 0);
  EXPECT_GE(inotify_add_watch(fd, dir.c_str(), IN_OPEN), 0);
  load();
  int opens = 0;
  alignas(inotify_event) char buffer[4096];
  for (ssize_t n; (n = read(fd, buffer, sizeof(buffer))) > 0;) {
    for (char* p = buffer; p < buffer + n;) {
      const auto* event = reinterpret_cast<const inotify_event*>(p);
      if (event->mask & IN_OPEN) ++opens;
      p += sizeof(inotify_event) + event->len;
    }
  }
  close(fd);
  return opens;
}

// Issue 14: a mesh inside the roots made assimp open files outside them (an
// OBJ's material library here). Files a mesh references must lie in its own
// folder and pass the resolver; the mesh still loads without them.
TEST(LoadMeshTest, FilesAMeshReferencesStayInItsFolder) {
  namespace fs = std::filesystem;
  const fs::path root = TempPath("referenced_root");
  const fs::path outside = TempPath("referenced_outside");
  fs::create_directories(root);
  fs::create_directories(outside);
  WriteFile((outside / "evil.mtl").string(), "newmtl evil\nKd 1 0 0\n");
  WriteFile((root / "good.mtl").string(), "newmtl good\nKd 0 1 0\n");
  const std::string tri = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  WriteFile((root / "escape.obj").string(),
            "mtllib " + (outside / "evil.mtl").string() + "\nusemtl evil\n" + tri);
  WriteFile((root / "relative.obj").string(),
            "mtllib ../" + outside.filename().string() + "/evil.mtl\nusemtl evil\n" + tri);
  WriteFile((root / "local.obj").string(), "mtllib good.mtl\nusemtl good\n" + tri);
  const RootedFileResolver files({root.string()});
  for (const char* name : {"escape.obj", "relative.obj"}) {
    for (const FileResolver* resolver :
         {static_cast<const FileResolver*>(nullptr), static_cast<const FileResolver*>(&files)}) {
      EXPECT_EQ(OpensDuring(outside,
                            [&] {
                              ASSERT_OK_AND_ASSIGN(const TriangleMesh mesh,
                                                   LoadMesh((root / name).string(),
                                                            Eigen::Vector3d::Ones(), resolver));
                              EXPECT_EQ(mesh.num_triangles(), 1);
                            }),
                0)
          << name << (resolver ? " with" : " without") << " a resolver opened a file outside";
    }
  }
  // The detector sees opens: a material library beside the mesh is read.
  EXPECT_GE(
      OpensDuring(
          root,
          [&] {
            EXPECT_OK(
                LoadMesh((root / "local.obj").string(), Eigen::Vector3d::Ones(), &files).status());
          }),
      2);
  fs::remove_all(root);
  fs::remove_all(outside);
}

// fuzz_mesh found two PLY headers that make assimp 5.2 loop forever; they
// are refused before assimp sees them, and a well-formed PLY still loads.
// And an OFF file cut short, on which assimp's triangulation aborted the
// process: now an error.
// fuzz_mesh: a malformed Collada file on which assimp dereferences null.
// The import runs in a child process, so the crash is this mesh's error and
// the caller (a server) lives on; the next mesh loads as usual.
TEST(LoadMeshTest, AnImporterCrashIsTheMeshsErrorNotTheProcesss) {
  const std::string bytes = ::automoma::testing::FileText(
      ::automoma::testing::ProjectFile("tests/fuzz/corpus/mesh/found_assimp_collada_segv.bin"));
  ASSERT_GT(bytes.size(), 1u);
  const std::string path = TempPath("segv.dae");
  WriteFile(path, bytes.substr(1));  // byte 0 picks the harness's file extension
  EXPECT_THAT(LoadMesh(path), StatusIs(absl::StatusCode::kInvalidArgument,
                                       AllOf(HasSubstr(path), HasSubstr("importer crashed"))));
  const std::string obj = TempPath("after_crash.obj");
  WriteFile(obj, kTetraObj);
  ASSERT_OK_AND_ASSIGN(const TriangleMesh mesh, LoadMesh(obj));
  EXPECT_EQ(mesh.num_triangles(), 4);
}

TEST(LoadMeshTest, AnOffFileCutShortIsAnErrorNotAnAbort) {
  const std::string bytes = ::automoma::testing::FileText(::automoma::testing::ProjectFile(
      "tests/fuzz/corpus/mesh/found_assimp_off_triangulate_abort.bin"));
  ASSERT_GT(bytes.size(), 1u);
  const std::string path = TempPath("cut_short.off");
  WriteFile(path, bytes.substr(1));  // byte 0 picks the harness's file extension
  EXPECT_THAT(LoadMesh(path), StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr(path)));
  // A format outside the supported list is refused by name, not guessed.
  const std::string unknown = TempPath("tetra.xyz");
  WriteFile(unknown, "ply\nformat ascii 1.0\n");
  EXPECT_THAT(LoadMesh(unknown),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("unsupported format '.xyz'")));
  WriteFile(path, "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n");
  ASSERT_OK_AND_ASSIGN(const TriangleMesh mesh, LoadMesh(path));
  EXPECT_EQ(mesh.num_triangles(), 4);
}

TEST(LoadMeshTest, PlyHeadersAssimpWouldHangOnAreRefused) {
  for (const char* finding : {"found_assimp_ply_hang.bin", "found_assimp_ply_truncated_hang.bin",
                              "found_assimp_ply_bad_magic_hang.bin"}) {
    const std::string bytes = ::automoma::testing::FileText(
        ::automoma::testing::ProjectFile(std::string("tests/fuzz/corpus/mesh/") + finding));
    ASSERT_GT(bytes.size(), 1u) << finding;
    const std::string path = TempPath(std::string(finding) + ".ply");
    WriteFile(path, bytes.substr(1));  // byte 0 picks the harness's file extension
    EXPECT_THAT(LoadMesh(path), StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("PLY")))
        << finding;
  }
  const std::string path = TempPath("tetra.ply");
  WriteFile(path,
            "ply\nformat ascii 1.0\ncomment a unit tetrahedron\nelement vertex 4\n"
            "property float x\nproperty float y\nproperty float z\nelement face 4\n"
            "property list uchar int vertex_indices\nend_header\n"
            "0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n");
  ASSERT_OK_AND_ASSIGN(const TriangleMesh mesh, LoadMesh(path));
  EXPECT_EQ(mesh.num_triangles(), 4);
  EXPECT_NEAR(ComputeVolumeProperties(mesh).volume, 1.0 / 6.0, 1e-12);
  WriteFile(path, "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\n");
  EXPECT_THAT(LoadMesh(path),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("no end_header")));
}

TEST(LoadMeshTest, UnreadableFileIsInvalidArgument) {
  const std::string path = TempPath("garbage.dae");
  WriteFile(path, "<COLLADA this is not xml");
  EXPECT_THAT(LoadMesh(path), StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr(path)));
  const std::string empty_obj = TempPath("empty.obj");
  WriteFile(empty_obj, "# nothing\nv 0 0 0\n");
  EXPECT_THAT(LoadMesh(empty_obj),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr(empty_obj)));
  EXPECT_THAT(LoadMesh(::testing::TempDir()),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("not a regular file")));
  const std::string obj = TempPath("tetra_scale.obj");
  WriteFile(obj, kTetraObj);
  EXPECT_THAT(LoadMesh(obj, {1, 0, 1}),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("scale")));
}

TEST(LoadMeshTest, ObjWithScaleAndMirroring) {
  const std::string path = TempPath("tetra.obj");
  WriteFile(path, kTetraObj);
  ASSERT_OK_AND_ASSIGN(const TriangleMesh mesh, LoadMesh(path));
  EXPECT_EQ(mesh.num_vertices(), 4);
  EXPECT_EQ(mesh.num_triangles(), 4);
  EXPECT_TRUE(IsClosed(mesh));
  EXPECT_NEAR(ComputeVolumeProperties(mesh).volume, 1.0 / 6.0, 1e-12);

  ASSERT_OK_AND_ASSIGN(const TriangleMesh scaled, LoadMesh(path, {2.0, 3.0, 0.5}));
  ExpectBox(BoundingBox(scaled), {0, 0, 0}, {2.0, 3.0, 0.5}, 1e-12);
  EXPECT_NEAR(ComputeVolumeProperties(scaled).volume, 0.5, 1e-12);
  // A mirroring scale keeps the normals outward (positive volume).
  ASSERT_OK_AND_ASSIGN(const TriangleMesh mirrored, LoadMesh(path, {-1.0, 1.0, 1.0}));
  EXPECT_NEAR(ComputeVolumeProperties(mirrored).volume, 1.0 / 6.0, 1e-12);
  ExpectBox(BoundingBox(mirrored), {-1, 0, 0}, {0, 1, 1}, 1e-12);
}

TEST(LoadMeshTest, AsciiStlSoupBecomesIndexedClosedMesh) {
  const std::string path = TempPath("tetra.stl");
  const double v[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const int f[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  std::string text = "solid tetra\n";
  for (const auto& t : f) {
    absl::StrAppend(&text, " facet normal 0 0 0\n  outer loop\n");
    for (int k = 0; k < 3; ++k) {
      absl::StrAppend(&text, "   vertex ", v[t[k]][0], " ", v[t[k]][1], " ", v[t[k]][2], "\n");
    }
    absl::StrAppend(&text, "  endloop\n endfacet\n");
  }
  absl::StrAppend(&text, "endsolid tetra\n");
  WriteFile(path, text);
  ASSERT_OK_AND_ASSIGN(const TriangleMesh mesh, LoadMesh(path));
  EXPECT_EQ(mesh.num_triangles(), 4);
  EXPECT_TRUE(IsClosed(mesh));
  EXPECT_NEAR(ComputeVolumeProperties(mesh).volume, 1.0 / 6.0, 1e-12);
}

// assimp stores float coordinates: compare to ~1e-7 relative.
TEST(LoadMeshTest, ColladaInCentimetresLoadsInMetresAndMergesNodes) {
  // Box 100 × 200 × 400 cm instanced at x = 0 and x = 300 cm; Z_UP.
  const std::string path = TempPath("boxes_cm.dae");
  WriteFile(path, ColladaBoxes("0.01", "Z_UP", 100, 200, 400, 300));
  ASSERT_OK_AND_ASSIGN(const TriangleMesh mesh, LoadMesh(path));
  EXPECT_EQ(mesh.num_triangles(), 24);
  // Metres, axes as written (the Z_UP → Y_UP rotation is not applied).
  ExpectBox(BoundingBox(mesh), {-0.5, -1.0, -2.0}, {3.5, 1.0, 2.0}, 1e-6);
  EXPECT_TRUE(IsClosed(mesh));
  EXPECT_NEAR(ComputeVolumeProperties(mesh).volume, 2 * 1.0 * 2.0 * 4.0, 1e-5);

  // With a URDF scale on top.
  ASSERT_OK_AND_ASSIGN(const TriangleMesh scaled, LoadMesh(path, {0.5, 0.5, 0.5}));
  ExpectBox(BoundingBox(scaled), {-0.25, -0.5, -1.0}, {1.75, 0.5, 1.0}, 1e-6);
}

TEST(LoadMeshTest, ColladaWithoutUnitIsMetresAndYUpIsUntouched) {
  const std::string path = TempPath("boxes_m.dae");
  WriteFile(path, ColladaBoxes("", "Y_UP", 1, 2, 4, 3));
  ASSERT_OK_AND_ASSIGN(const TriangleMesh mesh, LoadMesh(path));
  ExpectBox(BoundingBox(mesh), {-0.5, -1.0, -2.0}, {3.5, 1.0, 2.0}, 1e-6);
  const std::string inches = TempPath("boxes_in.dae");
  WriteFile(inches, ColladaBoxes("0.0254", "Y_UP", 10, 20, 40, 30));
  ASSERT_OK_AND_ASSIGN(const TriangleMesh in_mesh, LoadMesh(inches));
  ExpectBox(BoundingBox(in_mesh), 0.254 * Eigen::Vector3d(-0.5, -1.0, -2.0),
            0.254 * Eigen::Vector3d(3.5, 1.0, 2.0), 1e-6);
}

TEST(LoadMeshTest, GlbKitchenCounterHasPlausibleExtents) {
  SKIP_WITHOUT_SHARED_ASSETS();
  const std::string path =
      SharedAsset("habitat_replicacad_test/kitchen_counter/kitchen_counter.glb");
  ASSERT_OK_AND_ASSIGN(const TriangleMesh mesh, LoadMesh(path));
  EXPECT_GT(mesh.num_triangles(), 100);
  const Eigen::Vector3d extent = BoundingBox(mesh).sizes();
  // glTF is Y-up: a counter ~1 m high (y), ~0.7 m deep (x), ~3 m long (z).
  EXPECT_GT(extent.y(), 0.8);
  EXPECT_LT(extent.y(), 1.2);
  EXPECT_GT(extent.x(), 0.5);
  EXPECT_LT(extent.x(), 1.0);
  EXPECT_GT(extent.z(), 2.5);
  EXPECT_LT(extent.z(), 3.5);
}

TEST(LoadMeshTest, FrankaCollisionMeshesAreClosedAndLinkSized) {
  SKIP_WITHOUT_SHARED_ASSETS();
  for (const char* name :
       {"link0", "link1", "link2", "link3", "link4", "link5", "link6", "link7", "hand", "finger"}) {
    const std::string path =
        SharedAsset(absl::StrCat("franka_panda_curobo/meshes/collision/", name, ".obj"));
    ASSERT_OK_AND_ASSIGN(const TriangleMesh mesh, LoadMesh(path));
    EXPECT_TRUE(IsClosed(mesh)) << name;
    EXPECT_GT(ComputeVolumeProperties(mesh).volume, 0.0) << name;
    const double extent = BoundingBox(mesh).sizes().maxCoeff();
    EXPECT_GT(extent, 0.04) << name;
    EXPECT_LT(extent, 0.35) << name;
  }
}

TEST(LoadMeshTest, SameMeshAsStlAndObjAgrees) {
  SKIP_WITHOUT_SHARED_ASSETS();
  const std::string dir = SharedAsset("sektion_cabinet_isaacgymenvs/sektion_cabinet_model/meshes/");
  ASSERT_OK_AND_ASSIGN(const TriangleMesh obj, LoadMesh(dir + "door_right.obj"));
  ASSERT_OK_AND_ASSIGN(const TriangleMesh stl, LoadMesh(dir + "door_right.stl"));
  EXPECT_EQ(obj.num_triangles(), stl.num_triangles());
  EXPECT_LT((BoundingBox(obj).min() - BoundingBox(stl).min()).norm(), 1e-5);
  EXPECT_LT((BoundingBox(obj).max() - BoundingBox(stl).max()).norm(), 1e-5);
  EXPECT_NEAR(SurfaceArea(obj), SurfaceArea(stl), 1e-6);
}

// ---------------------------------------------------------------------------
// Distance.

TEST(MeshDistanceTest, TreeAgreesWithBruteForce) {
  TriangleMesh mesh = MakeSphereMesh(0.3, 3);
  AppendMesh(TransformMesh(MakeBoxMesh({0.2, 0.5, 0.1}),
                           Eigen::Isometry3d(Eigen::Translation3d(0.4, 0.1, 0) *
                                             Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitY()))),
             &mesh);
  ASSERT_OK_AND_ASSIGN(const MeshDistance tree, MeshDistance::Create(mesh));
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 500; ++i) {
    const Eigen::Vector3d p(u(rng), u(rng), u(rng));
    double brute = std::numeric_limits<double>::infinity();
    for (int t = 0; t < mesh.num_triangles(); ++t) {
      const Eigen::Vector3d c =
          ClosestPointOnTriangle(p, mesh.vertices.row(mesh.triangles(t, 0)).transpose(),
                                 mesh.vertices.row(mesh.triangles(t, 1)).transpose(),
                                 mesh.vertices.row(mesh.triangles(t, 2)).transpose());
      brute = std::min(brute, (c - p).norm());
    }
    const MeshDistance::Closest closest = tree.FindClosest(p);
    ASSERT_NEAR(closest.distance, brute, 1e-12) << p.transpose();
    EXPECT_NEAR((closest.p_MoC_M - p).norm(), closest.distance, 1e-12);
  }
  EXPECT_LT(tree.SignedDistance(Eigen::Vector3d::Zero()), -0.29);
  EXPECT_NEAR(tree.SignedDistance(Eigen::Vector3d(0, 0, 1)), 0.7, 1e-12);
  EXPECT_THAT(MeshDistance::Create(TriangleMesh{}),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("non-empty")));
}

TEST(MeshDistanceTest, ClosestPointOnTriangleRegions) {
  const Eigen::Vector3d a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
  EXPECT_TRUE(ClosestPointOnTriangle({-1, -1, 0}, a, b, c).isApprox(a));
  EXPECT_TRUE(ClosestPointOnTriangle({2, -0.5, 0}, a, b, c).isApprox(b));
  EXPECT_TRUE(ClosestPointOnTriangle({0.5, -1, 3}, a, b, c).isApprox(Eigen::Vector3d(0.5, 0, 0)));
  EXPECT_TRUE(ClosestPointOnTriangle({1, 1, 0}, a, b, c).isApprox(Eigen::Vector3d(0.5, 0.5, 0)));
  EXPECT_TRUE(
      ClosestPointOnTriangle({0.2, 0.3, -2}, a, b, c).isApprox(Eigen::Vector3d(0.2, 0.3, 0)));
  // Degenerate (collinear) triangle.
  EXPECT_TRUE(ClosestPointOnTriangle({0.5, 1, 0}, a, b, Eigen::Vector3d(2, 0, 0))
                  .isApprox(Eigen::Vector3d(0.5, 0, 0)));
}

}  // namespace
}  // namespace automoma::geometry
