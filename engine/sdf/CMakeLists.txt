# Signed distance fields: voxel grids, voxelization, exact EDT, ESDF build and
# trilinear queries, OctoMap input.
add_library(automoma_sdf STATIC
  edt.cc
  esdf.cc
  octomap_io.cc
  voxel_grid.cc
  voxelize.cc
)
target_link_libraries(automoma_sdf
  PUBLIC automoma_common automoma_geometry
  PRIVATE Threads::Threads octomap octomath)
