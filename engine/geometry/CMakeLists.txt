# Geometry: triangle meshes (assimp loading, primitives, utilities), exact
# point-to-mesh distance, and collision-sphere fitting.
add_library(automoma_geometry STATIC
  mesh.cc
  mesh_distance.cc
  sphere_fit.cc
)
target_link_libraries(automoma_geometry PUBLIC automoma_common PRIVATE automoma_files assimp::assimp)
