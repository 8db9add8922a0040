# Dataset generation: episode files (HDF5), manifests, jobs, the pipeline.
add_library(automoma_dataset STATIC episode_file.cc job_parser.cc job_validation.cc manifest.cc output_dir.cc pipeline.cc)
target_include_directories(automoma_dataset SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
target_link_libraries(automoma_dataset
  PUBLIC automoma_common automoma_version automoma_files automoma_kinematics automoma_objects automoma_scene
    automoma_vkc
  PRIVATE automoma_yaml ${HDF5_CXX_LIBRARIES} ${HDF5_LIBRARIES} yaml-cpp nlohmann_json::nlohmann_json Threads::Threads)

# The engine/tasks planner behind the pipeline's UnitPlanner seam.
add_library(automoma_dataset_tasks STATIC task_planner.cc)
target_link_libraries(automoma_dataset_tasks PUBLIC automoma_dataset automoma_tasks)
