dct_add_gtest(catalogue_test unit SOURCES catalogue_test.cpp LIBS dct_catalogue)
