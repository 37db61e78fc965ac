# hal/host: host-side CAN transports (inproc, UDP multicast compatible with python-can,
# Linux SocketCAN), the one address syntax, candump logs, input-file checks, and the dct-dbc
# generator.
# Debian's libmsgpack-dev (C) and libmsgpack-cxx-dev (C++) both install a "msgpack" config
# package; point at the C++ one (msgpackc-cxx).
set(msgpack_DIR /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/msgpackc-cxx CACHE PATH
    "msgpack-cxx (header-only C++ msgpack) CMake package")
find_package(msgpack REQUIRED CONFIG)
if(NOT TARGET msgpackc-cxx)
  message(FATAL_ERROR "msgpack_DIR=${msgpack_DIR} has no msgpackc-cxx target; "
                      "install libmsgpack-cxx-dev (tools/install-deps build)")
endif()

add_library(dct_hal_host STATIC
  src/address.cpp
  src/candump_log.cpp
  src/file_flash.cpp
  src/inproc_bus.cpp
  src/input_file.cpp
  src/socketcan_transport.cpp
  src/transport.cpp
  src/udp_transport.cpp
  src/udp_wire.cpp)
target_include_directories(dct_hal_host PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(dct_hal_host PUBLIC dct_hal dct_catalogue Threads::Threads
                      PRIVATE msgpackc-cxx)
target_compile_definitions(dct_hal_host PRIVATE MSGPACK_NO_BOOST)
target_compile_features(dct_hal_host PUBLIC cxx_std_20)
dct_set_warnings(dct_hal_host)

# The host builds' DCT_ASSERT handler (dct/hal/assert.hpp): file, line, condition, abort().
# Every host user of dct_hal links it (hal/CMakeLists.txt); cross builds link the board's.
add_library(dct_assert_abort STATIC src/assert_abort.cpp)
target_include_directories(dct_assert_abort PRIVATE ${PROJECT_SOURCE_DIR}/hal/include)
dct_set_warnings(dct_assert_abort)

# dct-dbc: the catalogue as a DBC file (docs/dct.dbc). The writer is a library so the unit
# test can compare its output with the committed file.
add_library(dct_dbc_writer STATIC tools/dbc/dbc_writer.cpp tools/dbc/markdown_tables.cpp
  tools/dbc/values_json.cpp)
target_include_directories(dct_dbc_writer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/tools/dbc)
target_link_libraries(dct_dbc_writer PUBLIC dct_catalogue)
target_compile_features(dct_dbc_writer PUBLIC cxx_std_20)
dct_set_warnings(dct_dbc_writer)

add_executable(dct-dbc tools/dbc/main.cpp)
target_link_libraries(dct-dbc PRIVATE dct_dbc_writer dct_hal_host CLI11::CLI11)
dct_set_warnings(dct-dbc)
