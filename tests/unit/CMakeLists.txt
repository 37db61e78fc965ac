dct_add_gtest(catalogue_test unit SOURCES catalogue_test.cpp LIBS dct_catalogue)
dct_add_gtest(plant_bridge_test unit SOURCES plant_bridge_test.cpp LIBS dct_sil_bridge)
if(TARGET dct_calibration_file)
  dct_add_gtest(calibration_file_test unit SOURCES calibration_file_test.cpp
    LIBS dct_calibration_file)
endif()
dct_add_gtest(redundant_nv_test unit SOURCES redundant_nv_test.cpp
  LIBS dct_hal_memory dct_hal_host dct_firmware_headers)
dct_add_gtest(can_controller_test unit SOURCES can_controller_test.cpp
  LIBS dct_hal Threads::Threads)
