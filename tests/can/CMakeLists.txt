# tests/can: the CAN layer. unit = pure (codec, E2E, transports in memory, DBC, bus load);
# sil = against real external peers (python-can in a private network namespace, canmatrix,
# can-utils, tshark). socketcan_test is separate so the VM check can run it against vcan0.
dct_add_gtest(can_codec_test unit
  SOURCES codec_test.cpp e2e_test.cpp frames_test.cpp
  LIBS dct_catalogue)
dct_add_gtest(can_transport_test unit
  SOURCES inproc_bus_test.cpp address_test.cpp udp_wire_test.cpp candump_log_test.cpp
  LIBS dct_hal_host)
add_library(dct_can_test_support STATIC support/netns.cpp support/child_process.cpp
  support/socket_watch.cpp)
target_include_directories(dct_can_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
dct_set_warnings(dct_can_test_support)
dct_add_gtest(can_udp_python_test sil
  SOURCES udp_python_test.cpp
  LIBS dct_hal_host dct_can_test_support)
# Copied into the VM by tests/vm (target name is part of that contract): statically linked
# when not sanitizing, so the guest needs no libraries.
dct_add_gtest(socketcan_test unit SOURCES socketcan_test.cpp LIBS dct_hal_host TIMEOUT 120)
if(NOT CMAKE_CXX_FLAGS MATCHES "sanitize")
  target_link_options(socketcan_test PRIVATE -static)
endif()
dct_add_gtest(can_dbc_test unit
  SOURCES dbc_test.cpp bus_load_test.cpp
  LIBS dct_dbc_writer dct_catalogue)
target_compile_definitions(can_dbc_test PRIVATE DCT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
dct_add_gtest(can_tools_test sil
  SOURCES canmatrix_test.cpp log_tools_test.cpp
  LIBS dct_catalogue dct_hal_host dct_can_test_support)
target_compile_definitions(can_tools_test PRIVATE DCT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Benchmark (not a ctest test): see docs/can-bus.md for the figures and the command.
add_executable(bench_can bench_can.cpp)
target_link_libraries(bench_can PRIVATE dct_hal_host dct_catalogue dct_can_test_support
                      benchmark::benchmark)
dct_set_warnings(bench_can)
