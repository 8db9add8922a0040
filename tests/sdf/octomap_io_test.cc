#include "engine/sdf/octomap_io.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <tuple>

#include <octomap/ColorOcTree.h>
#include <octomap/OcTree.h>

#include "absl/strings/str_cat.h"
#include "engine/sdf/esdf.h"
#include "tests/common/status_matchers.h"

namespace automoma::sdf {
namespace {

using ::automoma::testing::StatusIs;
using ::testing::HasSubstr;

std::string TempPath(const std::string& name) {
  return (std::filesystem::path(::testing::TempDir()) / absl::StrCat("automoma_octomap_", name))
      .string();
}

// Occupied: a one-cell-thick 4×4 slab of 5 cm cells at z = 0.525 (too thin
// to prune) and one isolated cell; one explicitly free cell.
void FillTree(octomap::OcTree* tree) {
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      tree->updateNode(octomap::point3d(0.025f + 0.05f * i, 0.025f + 0.05f * j, 0.525f), true);
    }
  }
  tree->updateNode(octomap::point3d(-0.475f, 0.325f, 0.125f), true);
  tree->updateNode(octomap::point3d(0.325f, 0.325f, 0.325f), false);
}

std::set<std::tuple<int, int, int>> CellKeys(const OctomapCells& cells) {
  std::set<std::tuple<int, int, int>> keys;
  for (const OccupiedCell& c : cells.cells) {
    EXPECT_NEAR(c.size, 0.05, 1e-6);
    keys.emplace(static_cast<int>(std::floor(c.p_MoC_M.x() / 0.05)),
                 static_cast<int>(std::floor(c.p_MoC_M.y() / 0.05)),
                 static_cast<int>(std::floor(c.p_MoC_M.z() / 0.05)));
  }
  return keys;
}

std::set<std::tuple<int, int, int>> ExpectedKeys() {
  std::set<std::tuple<int, int, int>> keys;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) keys.emplace(i, j, 10);
  keys.emplace(-10, 6, 2);
  return keys;
}

TEST(OctomapIoTest, BinaryRoundTripGivesTheOccupiedCells) {
  octomap::OcTree tree(0.05);
  FillTree(&tree);
  const std::string path = TempPath("map.bt");
  ASSERT_TRUE(tree.writeBinary(path));
  ASSERT_OK_AND_ASSIGN(const OctomapCells cells, LoadOctomap(path));
  EXPECT_EQ(cells.tree_type, "OcTree");
  EXPECT_NEAR(cells.resolution, 0.05, 1e-9);
  EXPECT_EQ(CellKeys(cells), ExpectedKeys());
}

TEST(OctomapIoTest, FullTreeRoundTripForOcTreeAndColorOcTree) {
  octomap::OcTree tree(0.05);
  FillTree(&tree);
  const std::string path = TempPath("map.ot");
  ASSERT_TRUE(tree.write(path));
  ASSERT_OK_AND_ASSIGN(const OctomapCells cells, LoadOctomap(path));
  EXPECT_EQ(cells.tree_type, "OcTree");
  EXPECT_EQ(CellKeys(cells), ExpectedKeys());

  octomap::ColorOcTree color(0.05);
  color.updateNode(octomap::point3d(0.125f, 0.125f, 0.125f), true);
  const std::string color_path = TempPath("color.ot");
  ASSERT_TRUE(color.write(color_path));
  ASSERT_OK_AND_ASSIGN(const OctomapCells color_cells, LoadOctomap(color_path));
  EXPECT_EQ(color_cells.tree_type, "ColorOcTree");
  ASSERT_EQ(color_cells.cells.size(), 1u);
  EXPECT_TRUE(color_cells.cells[0].p_MoC_M.isApprox(Eigen::Vector3d(0.125, 0.125, 0.125), 1e-6));
}

TEST(OctomapIoTest, PrunedLeavesAreCoarserCells) {
  octomap::OcTree tree(0.05);
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j)
      for (int k = 0; k < 2; ++k)
        tree.updateNode(
            octomap::point3d(0.025f + 0.05f * i, 0.025f + 0.05f * j, 0.025f + 0.05f * k), true);
  tree.prune();
  const std::string path = TempPath("pruned.bt");
  ASSERT_TRUE(tree.writeBinary(path));
  ASSERT_OK_AND_ASSIGN(const OctomapCells cells, LoadOctomap(path));
  ASSERT_EQ(cells.cells.size(), 1u);
  EXPECT_NEAR(cells.cells[0].size, 0.1, 1e-6);
  EXPECT_TRUE(cells.cells[0].p_MoC_M.isApprox(Eigen::Vector3d(0.05, 0.05, 0.05), 1e-6));
}

TEST(OctomapIoTest, CellsMarkTheGridAndFeedTheEsdf) {
  octomap::OcTree tree(0.05);
  FillTree(&tree);
  const std::string path = TempPath("esdf.bt");
  ASSERT_TRUE(tree.writeBinary(path));
  ASSERT_OK_AND_ASSIGN(const OctomapCells cells, LoadOctomap(path));

  // A grid of the octree's 5 cm pitch shifted by half a cell: each cell's
  // cube meets exactly 2×2×2 voxel cubes.
  ASSERT_OK_AND_ASSIGN(const GridSpec spec,
                       MakeGridSpec({-0.525, -0.025, -0.025}, {0.475, 0.475, 0.775}, 0.05));
  OccupancyGrid grid(spec, 0);
  MarkOctomapCells(cells, Eigen::Isometry3d::Identity(), &grid);
  int occupied = 0;
  for (auto v : grid.data) occupied += v;
  EXPECT_EQ(occupied, 5 * 5 * 2 + 8);  // slab 4×4 cells → 5×5×2 voxels; lone cell → 8

  // Finer grid: occupied voxel centres are within the cells; far ones free.
  ASSERT_OK_AND_ASSIGN(const GridSpec fine,
                       MakeGridSpec({-0.6, -0.1, -0.1}, {0.5, 0.5, 0.7}, 0.02));
  OccupancyGrid fine_grid(fine, 0);
  MarkOctomapCells(cells, Eigen::Isometry3d::Identity(), &fine_grid);
  ASSERT_OK_AND_ASSIGN(const Esdf esdf, ComputeEsdf(fine_grid, 2));
  EXPECT_LT(esdf.Distance({0.1, 0.1, 0.525}), 0.0);        // inside the slab
  EXPECT_LT(esdf.Distance({-0.475, 0.325, 0.125}), 0.01);  // the lone cell
  EXPECT_NEAR(esdf.Distance({0.1, 0.1, 0.3}), 0.5 - 0.3, 0.02 * std::sqrt(3.0) / 2);
  EXPECT_GT(esdf.Distance({0.325, 0.325, 0.325}), 0.1);  // the free cell is free

  // A map pose moves the cells.
  const Eigen::Isometry3d X_WM(Eigen::Translation3d(0.0, 0.0, -0.4));
  OccupancyGrid moved(fine, 0);
  MarkOctomapCells(cells, X_WM, &moved);
  ASSERT_OK_AND_ASSIGN(const Esdf moved_esdf, ComputeEsdf(moved, 1));
  EXPECT_LT(moved_esdf.Distance({0.1, 0.1, 0.125}), 0.0);
  EXPECT_GT(moved_esdf.Distance({0.1, 0.1, 0.525}), 0.3);
}

TEST(OctomapIoTest, ErrorsNameTheFile) {
  const std::string missing = TempPath("missing.bt");
  EXPECT_THAT(LoadOctomap(missing), StatusIs(absl::StatusCode::kNotFound, HasSubstr(missing)));
  const std::string garbage = TempPath("garbage.bt");
  std::ofstream(garbage) << "not an octree";
  EXPECT_THAT(LoadOctomap(garbage),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr(garbage)));
  const std::string garbage_ot = TempPath("garbage.ot");
  std::ofstream(garbage_ot) << "# Octomap OcTree file\nid Nonsense\n";
  EXPECT_THAT(LoadOctomap(garbage_ot),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr(garbage_ot)));
  const std::string wrong_ext = TempPath("map.txt");
  std::ofstream(wrong_ext) << "x";
  EXPECT_THAT(LoadOctomap(wrong_ext),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr(".bt or .ot")));
}

}  // namespace
}  // namespace automoma::sdf
