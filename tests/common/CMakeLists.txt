automoma_add_test(NAME common_test SOURCES sha256_test.cc LIBS automoma_version)
automoma_add_test(NAME common_stop_test SOURCES stop_test.cc LIBS automoma_common Threads::Threads)
automoma_add_test(NAME common_random_test SOURCES random_test.cc LIBS automoma_common)
