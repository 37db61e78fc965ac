# firmware/: the TCU application (issue 3). Freestanding C++17: no heap, no exceptions, no
# RTTI, no OS or libc I/O. Two static libraries, one per arithmetic, from the same sources:
#   dct_firmware_float   tcu::FloatArith instantiations
#   dct_firmware_fixed   tcu::FixedArith instantiations (defines DCT_TCU_ARITH_FIXED for users,
#                        so tcu::Application<Board> defaults to fixed point)
# Application<Board, Arith> itself is header glue (firmware/include/dct/tcu/application.hpp).

add_library(dct_firmware_headers INTERFACE)
target_include_directories(dct_firmware_headers INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(dct_firmware_headers INTERFACE dct_hal dct_catalogue dct_isotp dct_uds
                                                     dct_secoc)
target_compile_features(dct_firmware_headers INTERFACE cxx_std_17)
# Bit-reproducible float: no fused multiply-add anywhere firmware code is compiled, including
# the header glue compiled in users' translation units (the M4 would otherwise emit vfma).
target_compile_options(dct_firmware_headers INTERFACE -ffp-contract=off)

# DCT_FIRMWARE_FLAGS and dct_firmware_library(): cmake/DctFirmwareLibrary.cmake.
foreach(arith float fixed)
  add_library(dct_firmware_${arith} STATIC src/instantiate_${arith}.cpp)
  target_link_libraries(dct_firmware_${arith} PUBLIC dct_firmware_headers)
  set_target_properties(dct_firmware_${arith} PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON
                                                         CXX_EXTENSIONS OFF)
  target_compile_options(dct_firmware_${arith} PRIVATE ${DCT_FIRMWARE_FLAGS})
  dct_set_warnings(dct_firmware_${arith})
endforeach()
target_compile_definitions(dct_firmware_fixed INTERFACE DCT_TCU_ARITH_FIXED=1)

# dct_firmware: the build's arithmetic, chosen by DCT_ARITHMETIC (the cross toolchain sets
# float for cortex-m4f, fixed for cortex-m3); float when unset.
if(DCT_ARITHMETIC STREQUAL "fixed")
  add_library(dct_firmware ALIAS dct_firmware_fixed)
else()
  add_library(dct_firmware ALIAS dct_firmware_float)
endif()

# AES-128 / AES-CMAC (dct_crypto, "dct/crypto/"): the firmware's message authentication.
add_subdirectory(crypto)
# SecOC-style authenticated PDUs, freshness and the key file (dct_secoc, "dct/secoc/").
add_subdirectory(secoc)
# ISO 15765-2 transport for the diagnostics (dct_isotp, "dct/isotp/").
add_subdirectory(isotp)
# The UDS server, fault memory and DIDs (dct_uds, "dct/uds/").
add_subdirectory(uds)

# Board support for microcontroller targets (cross builds only).
if(CMAKE_CROSSCOMPILING AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/boards/CMakeLists.txt)
  add_subdirectory(boards)
endif()
