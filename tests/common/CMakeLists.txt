automoma_add_test(NAME common_test SOURCES sha256_test.cc LIBS automoma_version)
