// Sphere models: cuRobo YAML parsing (inline and referenced sphere files,
// buffers, ignore lists, errors by line), binding to robot and VKC models,
// covering-sphere fits (every point of the geometry inside a sphere), world
// centres against FK, Jacobians against PointJacobian and finite
// differences, batches, attached objects.

#include "engine/collision/sphere_model.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>

#include "engine/collision/covering_spheres.h"
#include "engine/common/status_macros.h"
#include "engine/geometry/mesh.h"
#include "engine/kinematics/robot.h"
#include "engine/kinematics/urdf_loader.h"
#include "engine/objects/object_config.h"
#include "engine/vkc/vkc.h"
#include "tests/collision/collision_test_util.h"
#include "tests/common/assets.h"
#include "tests/common/status_matchers.h"

namespace automoma::collision {
namespace {

using ::automoma::testing::StatusIs;
using testing::FrankaUrdf;
using testing::FrankaYaml;
using ::testing::HasSubstr;
using testing::RandomConfiguration;
using testing::SummitFrankaYaml;

std::string WriteTemp(const std::string& name, const std::string& text) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / "automoma_collision_test";
  std::filesystem::create_directories(dir);
  const std::filesystem::path p = dir / name;
  std::ofstream(p) << text;
  return p.string();
}

TEST(CuroboSphereConfig, FrankaV2) {
  SKIP_WITHOUT_SHARED_ASSETS();
  ASSERT_OK_AND_ASSIGN(const SphereConfig config, ReadCuroboSphereConfig(FrankaYaml()));
  EXPECT_EQ(config.num_spheres(), 61);
  EXPECT_EQ(config.num_disabled_spheres, 0);
  EXPECT_EQ(config.spheres.at("panda_link5").size(), 13u);
  EXPECT_EQ(config.spheres.at("panda_hand").size(), 18u);
  EXPECT_EQ(config.collision_link_names.size(), 12u);
  EXPECT_EQ(config.collision_link_names.back(), "attached_object");
  // First sphere of link0: center [0, 0, 0.085], radius 0.03.
  const SphereSpec& s0 = config.spheres.at("panda_link0")[0];
  EXPECT_DOUBLE_EQ(s0.p_LoS_L.z(), 0.085);
  EXPECT_DOUBLE_EQ(s0.radius, 0.03);
  EXPECT_DOUBLE_EQ(config.collision_sphere_buffer, 0.0);
  EXPECT_DOUBLE_EQ(config.self_collision_buffer.at("panda_link0"), 0.1);
  EXPECT_DOUBLE_EQ(config.self_collision_buffer.at("panda_link1"), 0.05);
  EXPECT_DOUBLE_EQ(config.self_collision_buffer.at("panda_hand"), 0.02);
  EXPECT_DOUBLE_EQ(config.self_collision_buffer.at("panda_leftfinger"), 0.01);
  EXPECT_EQ(config.self_collision_buffer.size(), 12u);
  // 33 distinct unordered pairs in self_collision_ignore.
  EXPECT_EQ(config.self_collision_ignore.size(), 33u);
  using P = std::pair<std::string, std::string>;
  EXPECT_THAT(config.self_collision_ignore, ::testing::Contains(P("panda_link4", "panda_link8")));
  EXPECT_THAT(config.self_collision_ignore,
              ::testing::Contains(P("panda_leftfinger", "panda_rightfinger")));
  EXPECT_THAT(config.self_collision_ignore,
              ::testing::Contains(P("attached_object", "panda_rightfinger")));
  EXPECT_EQ(config.extra_collision_spheres.at("attached_object"), 4);
}

TEST(CuroboSphereConfig, ReferencedSphereFileAndPerLinkBuffer) {
  WriteTemp("spheres_ref.yml",
            "collision_spheres:\n"
            "  link_a:\n"
            "    - {center: [0.1, 0.2, 0.3], radius: 0.05}\n"
            "    - {center: [0, 0, 0], radius: -10.0}\n"
            "  link_b:\n"
            "    - {center: [1, 0, 0], radius: 0.02}\n");
  const std::string robot = WriteTemp("robot_ref.yml",
                                      "robot_cfg:\n"
                                      "  kinematics:\n"
                                      "    collision_spheres: spheres_ref.yml\n"
                                      "    collision_sphere_buffer: {link_a: 0.01}\n"
                                      "    self_collision_ignore: {link_a: [link_b, link_b]}\n");
  ASSERT_OK_AND_ASSIGN(const SphereConfig config, ReadCuroboSphereConfig(robot));
  EXPECT_EQ(config.num_spheres(), 2);
  EXPECT_EQ(config.num_disabled_spheres, 1);
  EXPECT_DOUBLE_EQ(config.SphereBuffer("link_a"), 0.01);
  EXPECT_DOUBLE_EQ(config.SphereBuffer("link_b"), 0.0);
  ASSERT_EQ(config.self_collision_ignore.size(), 1u);
  EXPECT_EQ(config.self_collision_ignore[0],
            std::make_pair(std::string("link_a"), std::string("link_b")));
}

TEST(CuroboSphereConfig, Errors) {
  EXPECT_THAT(ParseCuroboSphereConfig("kinematics:\n  collision_spheres: missing_file.yml\n",
                                      "/nonexistent", "r.yml"),
              StatusIs(absl::StatusCode::kNotFound, HasSubstr("missing_file.yml")));
  EXPECT_THAT(
      ParseCuroboSphereConfig("kinematics:\n"
                              "  collision_spheres:\n"
                              "    link_a:\n"
                              "      - {center: [0, 0], radius: 0.1}\n",
                              "", "r.yml"),
      StatusIs(absl::StatusCode::kInvalidArgument,
               HasSubstr("r.yml:4: collision_spheres.link_a[0].center: expected 3 numbers")));
  EXPECT_THAT(ParseCuroboSphereConfig("kinematics:\n"
                                      "  collision_spheres:\n"
                                      "    link_a:\n"
                                      "      - {center: [0, 0, 0], radius: big}\n",
                                      "", "r.yml"),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("radius: expected a finite number, got 'big'")));
  EXPECT_THAT(ParseCuroboSphereConfig("kinematics:\n"
                                      "  collision_spheres:\n"
                                      "    link_a:\n"
                                      "      - {centre: [0, 0, 0], radius: 0.1}\n",
                                      "", "r.yml"),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("unknown key 'centre'")));
  EXPECT_THAT(
      ParseCuroboSphereConfig("kinematics:\n  self_collision_buffer: [1, 2]\n", "", "r.yml"),
      StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("r.yml:2: self_collision_buffer")));
  EXPECT_THAT(ParseCuroboSphereConfig("kinematics: [\n", "", "r.yml"),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("malformed YAML")));
  EXPECT_THAT(ReadCuroboSphereConfig("/nonexistent/robot.yml"),
              StatusIs(absl::StatusCode::kNotFound, HasSubstr("/nonexistent/robot.yml")));
}

// Franka URDF (OBJ collision meshes) + the cuRobo spheres.
struct Franka {
  KinematicTree tree;
  Model model;
  SphereConfig config;
};
absl::StatusOr<Franka> LoadFranka() {
  UrdfLoadOptions o;
  o.load_visuals = false;
  Franka f;
  AUTOMOMA_ASSIGN_OR_RETURN(f.tree, LoadUrdfFile(FrankaUrdf(), o));
  AUTOMOMA_ASSIGN_OR_RETURN(f.model, CompileModel(f.tree));
  AUTOMOMA_ASSIGN_OR_RETURN(f.config, ReadCuroboSphereConfig(FrankaYaml()));
  return f;
}

TEST(SphereModel, BindsFrankaSpheresAndMatchesFk) {
  SKIP_WITHOUT_SHARED_ASSETS();
  ASSERT_OK_AND_ASSIGN(const Franka f, LoadFranka());
  SphereModelOptions options;
  options.fit_missing = false;
  ASSERT_OK_AND_ASSIGN(const SphereModel m, BuildSphereModel(f.model, &f.tree, &f.config, options));
  EXPECT_EQ(m.num_spheres, 61);
  EXPECT_EQ(m.num_link_spheres(f.model.LinkIndex("panda_hand")), 18);
  EXPECT_DOUBLE_EQ(m.self_buffer[f.model.LinkIndex("panda_link0")], 0.1);
  EXPECT_EQ(m.source[f.model.LinkIndex("panda_link5")], SphereSource::kConfig);
  EXPECT_EQ(m.source[f.model.LinkIndex("panda_link8")], SphereSource::kNone);
  // Grouped by link, CSR offsets consistent.
  for (int s = 0; s + 1 < m.num_spheres; ++s) EXPECT_LE(m.link[s], m.link[s + 1]);
  EXPECT_EQ(m.link_begin.back(), m.num_spheres);

  std::mt19937_64 rng(7);
  SphereWorkspace ws(f.model, m);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q = RandomConfiguration(f.model, rng);
    UpdateSpheres(f.model, m, q, ws);
    for (int s = 0; s < m.num_spheres; ++s) {
      const Eigen::Vector3d p_L(m.center_L[3 * s], m.center_L[3 * s + 1], m.center_L[3 * s + 2]);
      const Eigen::Vector3d expected = ws.data.X_WL[m.link[s]] * p_L;
      EXPECT_LT((Eigen::Map<const Eigen::Vector3d>(ws.centers_W.data() + 3 * s) - expected).norm(),
                1e-12);
    }
  }
}

TEST(SphereModel, BufferIsAddedToRadiiAndUnknownLinksAreReported) {
  SKIP_WITHOUT_SHARED_ASSETS();
  ASSERT_OK_AND_ASSIGN(Franka f, LoadFranka());
  f.config.collision_sphere_buffer = 0.005;
  f.config.link_sphere_buffer["panda_hand"] = -0.001;
  ASSERT_OK_AND_ASSIGN(const SphereModel m,
                       BuildSphereModel(f.model, &f.tree, &f.config, testing::NoFit()));
  const int hand = f.model.LinkIndex("panda_hand"), link0 = f.model.LinkIndex("panda_link0");
  EXPECT_DOUBLE_EQ(m.radius[m.link_begin[link0]], 0.03 + 0.005);
  EXPECT_DOUBLE_EQ(m.radius[m.link_begin[hand]], 0.023 - 0.001);

  f.config.spheres["ghost_link"] = {{Eigen::Vector3d::Zero(), 0.1}};
  EXPECT_THAT(BuildSphereModel(f.model, &f.tree, &f.config),
              StatusIs(absl::StatusCode::kNotFound,
                       HasSubstr("link 'ghost_link' has 1 spheres but is not a link")));
  SphereModelOptions skip;
  skip.skip_unknown_config_links = true;
  skip.fit_missing = false;
  ASSERT_OK_AND_ASSIGN(const SphereModel m2, BuildSphereModel(f.model, &f.tree, &f.config, skip));
  EXPECT_EQ(m2.num_spheres, 61);
  EXPECT_THAT(m2.warnings, ::testing::Contains(HasSubstr("ghost_link")));
  EXPECT_THAT(BuildSphereModel(f.model, &f.tree, &f.config, testing::ExcludeLinks({"nope"})),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("excluded link 'nope'")));
}

// Uniform points in the solid of a primitive (in G).
Eigen::Vector3d PointIn(const Geometry& g, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  if (g.kind == Geometry::Kind::kBox)
    return 0.5 * g.box_size.cwiseProduct(Eigen::Vector3d(u(rng), u(rng), u(rng)));
  for (;;) {
    const Eigen::Vector3d p(u(rng), u(rng), u(rng));
    if (g.kind == Geometry::Kind::kSphere && p.norm() <= 1.0) return g.radius * p;
    if (g.kind == Geometry::Kind::kCylinder && p.head<2>().norm() <= 1.0) {
      return Eigen::Vector3d(g.radius * p.x(), g.radius * p.y(), 0.5 * g.length * p.z());
    }
  }
}

bool Covered(const std::vector<SphereSpec>& spheres, const Eigen::Vector3d& p) {
  for (const SphereSpec& s : spheres) {
    if ((p - s.p_LoS_L).norm() <= s.radius) return true;
  }
  return false;
}

TEST(CoveringSpheres, PrimitivesAreCoveredIncludingCornersAndRims) {
  std::mt19937_64 rng(11);
  Eigen::Isometry3d X_LG = Eigen::Isometry3d::Identity();
  X_LG.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  X_LG.translation() = Eigen::Vector3d(0.1, -0.2, 0.3);
  std::vector<Geometry> shapes;
  for (const Eigen::Vector3d& size :
       {Eigen::Vector3d(0.72, 0.4, 0.26), Eigen::Vector3d(0.72, 0.61, 0.02),
        Eigen::Vector3d(0.022, 0.026, 0.054)}) {
    Geometry g;
    g.kind = Geometry::Kind::kBox;
    g.box_size = size;
    shapes.push_back(g);
  }
  for (const auto& [r, l] : {std::pair{0.127, 0.09}, std::pair{0.058, 0.2}, std::pair{0.3, 0.01}}) {
    Geometry g;
    g.kind = Geometry::Kind::kCylinder;
    g.radius = r;
    g.length = l;
    shapes.push_back(g);
  }
  Geometry ball;
  ball.kind = Geometry::Kind::kSphere;
  ball.radius = 0.07;
  shapes.push_back(ball);
  for (const Geometry& g : shapes) {
    ASSERT_OK_AND_ASSIGN(const std::vector<SphereSpec> spheres, FitCoveringSpheres(g, X_LG));
    EXPECT_GE(spheres.size(), 1u);
    EXPECT_LE(spheres.size(), 32u);
    int uncovered = 0;
    for (int i = 0; i < 20000; ++i) uncovered += !Covered(spheres, X_LG * PointIn(g, rng));
    // Box corners and cylinder rim points, the hardest to cover.
    if (g.kind == Geometry::Kind::kBox) {
      for (int c = 0; c < 8; ++c) {
        const Eigen::Vector3d corner = 0.5 * g.box_size.cwiseProduct(Eigen::Vector3d(
                                                 c & 1 ? 1 : -1, c & 2 ? 1 : -1, c & 4 ? 1 : -1));
        uncovered += !Covered(spheres, X_LG * corner);
      }
    }
    if (g.kind == Geometry::Kind::kCylinder) {
      for (int k = 0; k < 360; ++k) {
        const double a = k * std::numbers::pi / 180;
        for (double z : {-0.5, 0.5}) {
          uncovered += !Covered(
              spheres,
              X_LG * Eigen::Vector3d(g.radius * std::cos(a), g.radius * std::sin(a), z * g.length));
        }
      }
    }
    EXPECT_EQ(uncovered, 0) << "kind " << static_cast<int>(g.kind) << ", " << spheres.size()
                            << " spheres";
  }
  Geometry bad;
  bad.kind = Geometry::Kind::kBox;
  bad.box_size = Eigen::Vector3d(0.1, 0.0, 0.1);
  EXPECT_THAT(FitCoveringSpheres(bad, X_LG),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("box sizes")));
}

TEST(CoveringSpheres, FrankaMeshesAreCovered) {
  SKIP_WITHOUT_SHARED_ASSETS();
  ASSERT_OK_AND_ASSIGN(const Franka f, LoadFranka());
  ASSERT_OK_AND_ASSIGN(const SphereModel m,
                       BuildSphereModel(f.model, &f.tree, nullptr, testing::Covering()));
  int links = 0;
  for (const LinkDescription& link : f.tree.links) {
    if (link.collisions.empty()) continue;
    const int l = f.model.LinkIndex(link.name);
    ASSERT_GE(l, 0);
    EXPECT_EQ(m.source[l], SphereSource::kFitted) << link.name;
    std::vector<SphereSpec> spheres;
    for (int s = m.link_begin[l]; s < m.link_begin[l + 1]; ++s) {
      spheres.push_back(
          {Eigen::Vector3d(m.center_L[3 * s], m.center_L[3 * s + 1], m.center_L[3 * s + 2]),
           m.radius[s]});
    }
    for (const GeometryInstance& g : link.collisions) {
      ASSERT_OK_AND_ASSIGN(const geometry::TriangleMesh mesh,
                           geometry::MeshFromGeometry(g.geometry));
      const geometry::SurfaceSamples samples = geometry::SampleSurface(mesh, 5000, 3);
      int uncovered = 0;
      for (int i = 0; i < samples.points.rows(); ++i) {
        uncovered += !Covered(spheres, g.X_LG * Eigen::Vector3d(samples.points.row(i).transpose()));
      }
      for (int i = 0; i < mesh.num_vertices(); ++i) {
        uncovered += !Covered(spheres, g.X_LG * Eigen::Vector3d(mesh.vertices.row(i).transpose()));
      }
      EXPECT_EQ(uncovered, 0) << link.name;
    }
    ++links;
  }
  EXPECT_EQ(links, 11);
}

TEST(SphereModel, JacobiansMatchPointJacobianAndFiniteDifferences) {
  ASSERT_OK_AND_ASSIGN(const RobotDescription robot, LoadRobotConfig(SummitFrankaYaml()));
  const Model& model = robot.model;
  ASSERT_OK_AND_ASSIGN(const SphereModel m,
                       BuildSphereModel(model, &robot.tree, nullptr, testing::Covering()));
  ASSERT_GT(m.num_spheres, 30);
  SphereWorkspace ws(model, m), ws2(model, m);
  std::mt19937_64 rng(3);
  const int n = model.num_dofs;
  Matrix6Xd J6(6, n);
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::VectorXd q = RandomConfiguration(model, rng);
    UpdateSpheres(model, m, q, ws);
    ComputeSphereJacobians(model, m, ws.data, ws.centers_W.data(), ws.jacobians.data());
    for (int s = 0; s < m.num_spheres; ++s) {
      const Eigen::Map<const Eigen::Matrix3Xd> Js(ws.jacobians.data() + 3 * n * s, 3, n);
      const Eigen::Vector3d p_L(m.center_L[3 * s], m.center_L[3 * s + 1], m.center_L[3 * s + 2]);
      PointJacobian(model, ws.data, m.link[s], p_L, J6);
      EXPECT_LT((Js - J6.topRows<3>()).cwiseAbs().maxCoeff(), 1e-12);
    }
    // Central differences of the centres.
    const double h = 1e-6;
    for (int d = 0; d < n; ++d) {
      Eigen::VectorXd qp = q, qm = q;
      qp[d] += h;
      qm[d] -= h;
      UpdateSpheres(model, m, qp, ws2);
      const std::vector<double> cp = ws2.centers_W;
      UpdateSpheres(model, m, qm, ws2);
      for (int s = 0; s < m.num_spheres; ++s) {
        for (int a = 0; a < 3; ++a) {
          const double fd = (cp[3 * s + a] - ws2.centers_W[3 * s + a]) / (2 * h);
          EXPECT_NEAR(ws.jacobians[3 * n * s + 3 * d + a], fd, 1e-7);
        }
      }
    }
  }
}

TEST(SphereModel, SummitFrankaFitsEveryCollisionLinkAndCanMixWithCuroboSpheres) {
  ASSERT_OK_AND_ASSIGN(const RobotDescription robot, LoadRobotConfig(SummitFrankaYaml()));
  ASSERT_OK_AND_ASSIGN(const SphereModel fitted,
                       BuildSphereModel(robot.model, &robot.tree, nullptr, testing::Covering()));
  for (const LinkDescription& link : robot.tree.links) {
    const int l = robot.model.LinkIndex(link.name);
    EXPECT_EQ(fitted.num_link_spheres(l) > 0, !link.collisions.empty()) << link.name;
  }
  if (!::automoma::testing::HaveSharedAssets())
    GTEST_SKIP() << "no shared assets for the cuRobo spheres";
  // The Panda-like arm uses the Franka frames: cuRobo spheres bind by name,
  // the base and wheels are fitted.
  ASSERT_OK_AND_ASSIGN(const SphereConfig config, ReadCuroboSphereConfig(FrankaYaml()));
  ASSERT_OK_AND_ASSIGN(const SphereModel mixed,
                       BuildSphereModel(robot.model, &robot.tree, &config, testing::Covering()));
  EXPECT_EQ(mixed.source[robot.model.LinkIndex("panda_link3")], SphereSource::kConfig);
  EXPECT_EQ(mixed.source[robot.model.LinkIndex("base_link")], SphereSource::kFitted);
  EXPECT_EQ(mixed.source[robot.model.LinkIndex("front_left_wheel_link")], SphereSource::kFitted);
  int config_spheres = 0;
  for (int s = 0; s < mixed.num_spheres; ++s)
    config_spheres += mixed.source[mixed.link[s]] == SphereSource::kConfig;
  EXPECT_EQ(config_spheres, 61);
}

TEST(SphereModel, VkcObjectLinksCarryFittedSpheres) {
  ASSERT_OK_AND_ASSIGN(const RobotDescription robot, LoadRobotConfig(SummitFrankaYaml()));
  ASSERT_OK_AND_ASSIGN(
      const ObjectDescription object,
      LoadObjectConfig(::automoma::testing::ProjectFile("configs/objects/wall_cabinet.yaml")));
  ASSERT_FALSE(object.grasps.empty());
  VkcTask task;
  task.fixed_link = object.fixed_link;
  task.object_joint_values = object.default_joint_values;
  task.X_WO = testing::Translation(1.0, 0.0, 0.8);
  task.grasp_link = object.grasps[0].link;
  task.X_HE = object.grasps[0].X_HG;
  task.task_joints = object.task_joints;
  ASSERT_OK_AND_ASSIGN(const Vkc vkc, BuildVkc(MakeVkcRobot(robot), object.tree, task));
  ASSERT_OK_AND_ASSIGN(const SphereModel m,
                       BuildSphereModel(vkc.model, &vkc.tree, nullptr, testing::Covering()));
  int object_links_with_geometry = 0;
  for (const VkcObjectLink& ol : vkc.object_links) {
    const LinkDescription* original = object.tree.FindLink(ol.name);
    ASSERT_NE(original, nullptr);
    if (original->collisions.empty()) continue;
    ++object_links_with_geometry;
    EXPECT_EQ(m.source[ol.link], SphereSource::kFitted) << ol.name;
    // Fitting is equivariant: the VKC link's spheres are the original link's
    // spheres mapped by X_NewOld.
    std::vector<SphereSpec> expected;
    for (const GeometryInstance& g : original->collisions) {
      ASSERT_OK_AND_ASSIGN(const std::vector<SphereSpec> s, FitCoveringSpheres(g.geometry, g.X_LG));
      expected.insert(expected.end(), s.begin(), s.end());
    }
    ASSERT_EQ(m.num_link_spheres(ol.link), static_cast<int>(expected.size())) << ol.name;
    for (int i = 0; i < m.num_link_spheres(ol.link); ++i) {
      const int s = m.link_begin[ol.link] + i;
      const Eigen::Vector3d c(m.center_L[3 * s], m.center_L[3 * s + 1], m.center_L[3 * s + 2]);
      EXPECT_LT((c - ol.X_NewOld * expected[i].p_LoS_L).norm(), 1e-9) << ol.name;
      EXPECT_NEAR(m.radius[s], expected[i].radius, 1e-12);
    }
  }
  EXPECT_GT(object_links_with_geometry, 0);
  // The default fitter is the covering one: the same spheres.
  ASSERT_OK_AND_ASSIGN(const SphereModel by_default,
                       BuildSphereModel(vkc.model, &vkc.tree, nullptr));
  EXPECT_EQ(by_default.num_spheres, m.num_spheres);
}

// Fraction of area-uniform surface samples of the link's collision geometry
// within `buffer` of one of its spheres (independent of the fitter's report).
double SurfaceCoverage(const LinkDescription& link, const SphereModel& m, int l, double buffer) {
  std::vector<SphereSpec> spheres;
  for (int s = m.link_begin[l]; s < m.link_begin[l + 1]; ++s) {
    spheres.push_back(
        {Eigen::Vector3d(m.center_L[3 * s], m.center_L[3 * s + 1], m.center_L[3 * s + 2]),
         m.radius[s] + buffer});
  }
  geometry::TriangleMesh merged;
  for (const GeometryInstance& g : link.collisions) {
    auto mesh = geometry::MeshFromGeometry(g.geometry);
    EXPECT_TRUE(mesh.ok()) << mesh.status();
    geometry::AppendMesh(geometry::TransformMesh(*mesh, g.X_LG), &merged);
  }
  const geometry::SurfaceSamples samples = geometry::SampleSurface(merged, 4000, 99);
  int covered = 0;
  for (int i = 0; i < samples.points.rows(); ++i)
    covered += Covered(spheres, samples.points.row(i).transpose());
  return double(covered) / samples.points.rows();
}

TEST(SphereModel, GreedyFitCoversSummitFrankaWithinTheBuffer) {
  ASSERT_OK_AND_ASSIGN(const RobotDescription robot, LoadRobotConfig(SummitFrankaYaml()));
  SphereModelOptions options;  // buffer 1 cm
  options.fitter = SphereFitter::kGreedyCover;
  ASSERT_OK_AND_ASSIGN(const SphereModel greedy,
                       BuildSphereModel(robot.model, &robot.tree, nullptr, options));
  ASSERT_OK_AND_ASSIGN(const SphereModel covering,
                       BuildSphereModel(robot.model, &robot.tree, nullptr, testing::Covering()));
  for (const LinkDescription& link : robot.tree.links) {
    if (link.collisions.empty()) continue;
    const int l = robot.model.LinkIndex(link.name);
    EXPECT_EQ(greedy.source[l], SphereSource::kFitted);
    EXPECT_EQ(greedy.fit_report[l].num_spheres, greedy.num_link_spheres(l));
    EXPECT_GE(greedy.fit_report[l].coverage, 0.99) << link.name;
    EXPECT_GE(SurfaceCoverage(link, greedy, l, options.fit.collision_buffer), 0.99) << link.name;
    // Covering spheres contain the surface: full coverage without a buffer.
    EXPECT_EQ(covering.fit_report[l].coverage, 1.0) << link.name;
    EXPECT_LE(covering.fit_report[l].max_gap, 0.0) << link.name;
    EXPECT_EQ(SurfaceCoverage(link, covering, l, 0.0), 1.0) << link.name;
    std::printf(
        "[   INFO   ] %-24s greedy %3d spheres (coverage %.4f, overshoot %.4f m) | covering %3d "
        "(overshoot %.4f m)\n",
        link.name.c_str(), greedy.num_link_spheres(l), greedy.fit_report[l].coverage,
        greedy.fit_report[l].overshoot, covering.num_link_spheres(l),
        covering.fit_report[l].overshoot);
  }
  std::printf("[   INFO   ] summit_franka: %d greedy spheres, %d covering spheres\n",
              greedy.num_spheres, covering.num_spheres);
}

TEST(SphereModel, AttachAndRemoveObjectSpheres) {
  ASSERT_OK_AND_ASSIGN(const RobotDescription robot, LoadRobotConfig(SummitFrankaYaml()));
  ASSERT_OK_AND_ASSIGN(SphereModel m,
                       BuildSphereModel(robot.model, &robot.tree, nullptr, testing::Covering()));
  const int before = m.num_spheres;
  const int tcp = robot.model.LinkIndex("panda_tcp");
  const Eigen::Isometry3d X_LO = testing::Translation(0, 0, 0.05);
  const std::vector<SphereSpec> cup = {{Eigen::Vector3d(0, 0, 0), 0.04},
                                       {Eigen::Vector3d(0, 0, 0.06), 0.04}};
  ASSERT_OK(AttachSpheres(m, tcp, X_LO, cup));
  EXPECT_EQ(m.num_spheres, before + 2);
  EXPECT_EQ(m.source[tcp], SphereSource::kAttached);
  SphereWorkspace ws(robot.model, m);
  UpdateSpheres(robot.model, m, robot.retract_config, ws);
  const int s = m.link_begin[tcp] + 1;
  const Eigen::Vector3d expected = ws.data.X_WL[tcp] * X_LO * cup[1].p_LoS_L;
  EXPECT_LT((Eigen::Map<const Eigen::Vector3d>(ws.centers_W.data() + 3 * s) - expected).norm(),
            1e-12);
  EXPECT_THAT(AttachSpheres(m, 999, X_LO, cup),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("out of range")));
  RemoveLinkSpheres(m, tcp);
  EXPECT_EQ(m.num_spheres, before);
  EXPECT_EQ(m.num_link_spheres(tcp), 0);
}

TEST(SphereModel, BatchCentresMatchSingleAndIgnoreThreadCount) {
  ASSERT_OK_AND_ASSIGN(const RobotDescription robot, LoadRobotConfig(SummitFrankaYaml()));
  ASSERT_OK_AND_ASSIGN(const SphereModel m,
                       BuildSphereModel(robot.model, &robot.tree, nullptr, testing::Covering()));
  std::mt19937_64 rng(5);
  Eigen::MatrixXd Q(robot.model.num_dofs, 37);
  for (int k = 0; k < Q.cols(); ++k) Q.col(k) = RandomConfiguration(robot.model, rng);
  Eigen::MatrixXd C1, C3;
  ComputeSphereCentersBatch(robot.model, m, Q, C1, 1);
  ComputeSphereCentersBatch(robot.model, m, Q, C3, 3);
  EXPECT_EQ(C1, C3);
  SphereWorkspace ws(robot.model, m);
  for (int k = 0; k < Q.cols(); ++k) {
    UpdateSpheres(robot.model, m, Q.col(k), ws);
    EXPECT_EQ(C1.col(k), Eigen::Map<const Eigen::VectorXd>(ws.centers_W.data(), 3 * m.num_spheres));
  }
}

}  // namespace
}  // namespace automoma::collision
