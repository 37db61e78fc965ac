# tests/firmware: the TCU firmware (label firmware).
dct_add_gtest(firmware_application_test firmware
  SOURCES application_test.cpp
  LIBS dct_firmware_float dct_firmware_fixed dct_hal_memory)
