add_library(automoma_objects STATIC object_config.cc)
target_link_libraries(automoma_objects PUBLIC automoma_common automoma_files automoma_kinematics
  PRIVATE automoma_yaml yaml-cpp)
