# Dataset generation: episode files (HDF5), manifests, jobs.
add_library(automoma_dataset STATIC episode_file.cc)
target_include_directories(automoma_dataset SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
target_link_libraries(automoma_dataset PUBLIC automoma_common automoma_version PRIVATE ${HDF5_CXX_LIBRARIES} ${HDF5_LIBRARIES})
