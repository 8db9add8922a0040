# Scenes: YAML scene files → world-frame obstacle shapes and ESDFs.
add_library(automoma_scene STATIC scene.cc)
target_link_libraries(automoma_scene PUBLIC automoma_common automoma_kinematics automoma_objects automoma_sdf
  automoma_geometry automoma_files PRIVATE automoma_yaml yaml-cpp)
