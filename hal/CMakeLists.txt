# hal/: the interfaces the firmware depends on, the CAN message catalogue that firmware and
# host share, and (host builds only) the host backends.

# Byte helpers (the one CRC-32, little-endian fields): header-only, freestanding C++17, for
# the firmware's calibration block, the replay format and the host tools alike.
add_library(dct_bytes INTERFACE)
target_include_directories(dct_bytes INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/bytes/include)
target_compile_features(dct_bytes INTERFACE cxx_std_17)

# Interfaces and the catalogue: header-only, freestanding C++17.
add_library(dct_hal INTERFACE)
target_include_directories(dct_hal INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(dct_hal INTERFACE cxx_std_17)
target_link_libraries(dct_hal INTERFACE dct_bytes)

add_library(dct_catalogue INTERFACE)
target_include_directories(dct_catalogue INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/catalogue/include)
target_link_libraries(dct_catalogue INTERFACE dct_hal)

if(NOT CMAKE_CROSSCOMPILING AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/host/CMakeLists.txt)
  add_subdirectory(host)
  target_link_libraries(dct_hal INTERFACE dct_assert_abort)  # DCT_ASSERT's host handler
endif()

# In-memory backends for tests (firmware work).
if(NOT CMAKE_CROSSCOMPILING AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/memory/CMakeLists.txt)
  add_subdirectory(memory)
endif()

# Replay backend (microcontroller port): freestanding part in every build, host recorder on
# the host.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/replay/CMakeLists.txt)
  add_subdirectory(replay)
endif()
