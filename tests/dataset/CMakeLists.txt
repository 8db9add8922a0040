automoma_add_test(NAME dataset_test SOURCES episode_file_test.cc LIBS automoma_dataset nlohmann_json::nlohmann_json
  LABELS dataset)
