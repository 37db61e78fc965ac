dct_add_gtest(catalogue_test unit SOURCES catalogue_test.cpp LIBS dct_catalogue)
dct_add_gtest(plant_bridge_test unit SOURCES plant_bridge_test.cpp LIBS dct_sil_bridge)
