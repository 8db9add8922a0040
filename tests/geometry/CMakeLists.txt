automoma_add_test(NAME mesh_test SOURCES mesh_test.cc LIBS automoma_geometry automoma_files)
automoma_add_test(NAME sphere_fit_test SOURCES sphere_fit_test.cc LIBS automoma_geometry)
