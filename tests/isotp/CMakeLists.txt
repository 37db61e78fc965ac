# tests/isotp: ISO 15765-2 in firmware (firmware/isotp), label firmware: every frame type,
# block size and STmin both ways, padding, timeouts, wrong SN and unexpected frames.
dct_add_gtest(isotp_test firmware SOURCES isotp_test.cpp LIBS dct_isotp)
