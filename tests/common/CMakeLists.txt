automoma_add_test(NAME common_test SOURCES sha256_test.cc LIBS automoma_version)
automoma_add_test(NAME common_file_access_test SOURCES file_access_test.cc LIBS automoma_files LABELS common)
automoma_add_test(NAME common_yaml_reader_test SOURCES yaml_reader_test.cc LIBS automoma_yaml LABELS common)
