automoma_add_test(NAME mesh_test SOURCES mesh_test.cc LIBS automoma_geometry)
