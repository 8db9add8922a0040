add_library(automoma_version STATIC version.cc sha256.cc)
target_link_libraries(automoma_version PUBLIC automoma_common)
target_link_libraries(automoma_engine INTERFACE automoma_version)

# File access through a FileResolver (file_access.h): every loader opens files this way.
add_library(automoma_files STATIC file_access.cc)
target_link_libraries(automoma_files PUBLIC automoma_common)
target_link_libraries(automoma_engine INTERFACE automoma_files)

# The one YAML reader of the config loaders (yaml_reader.h).
add_library(automoma_yaml STATIC yaml_reader.cc)
target_link_libraries(automoma_yaml PUBLIC automoma_common automoma_files yaml-cpp)
target_link_libraries(automoma_engine INTERFACE automoma_yaml)
