# tests/can: the CAN layer. unit = pure (codec, E2E, transports in memory, DBC, bus load);
# sil = against real external peers (python-can in a private network namespace, canmatrix,
# can-utils, tshark). socketcan_test is separate so the VM check can run it against vcan0.
dct_add_gtest(can_codec_test unit
  SOURCES codec_test.cpp e2e_test.cpp frames_test.cpp
  LIBS dct_catalogue)
dct_add_gtest(can_transport_test unit
  SOURCES inproc_bus_test.cpp address_test.cpp udp_wire_test.cpp candump_log_test.cpp
  LIBS dct_hal_host)
