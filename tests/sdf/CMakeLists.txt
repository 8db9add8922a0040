automoma_add_test(NAME edt_test SOURCES edt_test.cc LIBS automoma_sdf)
automoma_add_test(NAME esdf_test SOURCES esdf_test.cc LIBS automoma_sdf automoma_geometry)
automoma_add_test(NAME octomap_io_test SOURCES octomap_io_test.cc LIBS automoma_sdf octomap octomath)
automoma_add_test(NAME voxelize_test SOURCES voxelize_test.cc LIBS automoma_sdf automoma_geometry)
