# dct-replay-<board>: the firmware (dct_firmware_float on cortex-m4f, dct_firmware_fixed on
# cortex-m3) on the replay Board. Included from firmware/boards/CMakeLists.txt.
if(DCT_ARITHMETIC STREQUAL "fixed")
  set(_fw dct_firmware_fixed)
else()
  set(_fw dct_firmware_float)
endif()
if(TARGET ${_fw})
  # The firmware library's frames belong in the worst-case stack figure.
  target_compile_options(${_fw} PRIVATE -fcallgraph-info=su)
  dct_board_image(dct-replay SOURCES ${CMAKE_CURRENT_LIST_DIR}/replay_main.cpp
                  LIBS ${_fw} dct_replay
                  CI_DIRS ${CMAKE_BINARY_DIR}/firmware/CMakeFiles/${_fw}.dir
                          ${CMAKE_BINARY_DIR}/firmware/isotp/CMakeFiles/dct_isotp.dir
                          ${CMAKE_BINARY_DIR}/firmware/uds/CMakeFiles/dct_uds.dir
                          ${CMAKE_BINARY_DIR}/firmware/secoc/CMakeFiles/dct_secoc.dir
                          ${CMAKE_BINARY_DIR}/firmware/crypto/CMakeFiles/dct_crypto.dir
                  FIRMWARE_BUDGETS --firmware-flash-budget ${DCT_FIRMWARE_FLASH_BUDGET_BYTES}
                                   --firmware-ram-budget ${DCT_FIRMWARE_RAM_BUDGET_BYTES})
  target_include_directories(dct-replay-${DCT_BOARD} PRIVATE ${CMAKE_CURRENT_LIST_DIR})
else()
  message(STATUS "firmware/boards: ${_fw} not defined; dct-replay-${DCT_BOARD} not built")
endif()
