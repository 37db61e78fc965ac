# firmware/boards: the worked example port on QEMU's Cortex-M machines (cross builds only).
#   cortex-m4f -> mps2-an386   (float build, hard float)
#   cortex-m3  -> lm3s6965evb  (fixed-point build, soft float; also runs on mps2-an386)
# Images (<name>-<board>.elf):
#   dct-selftest  the catalogue codec and E2E CRC workload, compared with the host by tests/mcu
#   dct-replay    the firmware on the replay Board (hal/replay), fed a recorded run
#   dct-crypto    AES-128 / AES-CMAC and a SecOC check (firmware/crypto, firmware/secoc):
#                 RFC 4493 MACs and instruction counts
# Every image is checked after the link against the budgets (flash, RAM, stack): the build
# fails when one is exceeded (tools/check_budgets.py).

if(DCT_ARM_CPU STREQUAL "cortex-m4f")
  set(DCT_BOARD mps2-an386)
else()
  set(DCT_BOARD lm3s6965evb)
endif()
set(DCT_BOARD ${DCT_BOARD} PARENT_SCOPE)

# Budgets (docs/porting.md, "Budgets in the build"). The rule: a bound is issue 15's target
# (flash <= 32 KiB, RAM <= 8 KiB) where the figure meets it; where it does not, the figure at
# the commit that set the bound plus at least 10 %, rounded up to a whole KiB (headroom for the
# open parts of issue 15), never above the previous bound (issue 6: 64 KiB, 16 KiB).
#   image     every image, harness included (flash = .text + .data + tables; RAM = .data +
#             .bss + the stack reserve)
#   firmware  the replay image without its replay harness (size_by_module.py)
# Figures when set (after the kParamLimits and stack-reserve cuts):
#   M4F image flash 42316 -> 46 KiB, RAM 11032 -> 12 KiB; firmware flash 38772 -> 42 KiB,
#       firmware RAM 6880: target met, 8 KiB
#   M3  image flash 52924 -> 57 KiB, RAM 11680 -> 13 KiB; firmware flash 49382 -> 54 KiB,
#       firmware RAM 7528: target met, 8 KiB
if(DCT_ARM_CPU STREQUAL "cortex-m4f")
  set(_flash_budget 47104)
  set(_ram_budget 12288)
  set(DCT_FIRMWARE_FLASH_BUDGET_BYTES 43008)
else()
  set(_flash_budget 58368)
  set(_ram_budget 13312)
  set(DCT_FIRMWARE_FLASH_BUDGET_BYTES 55296)
endif()
set(DCT_FIRMWARE_RAM_BUDGET_BYTES 8192)
# New names (not DCT_FLASH_BUDGET_BYTES): a build folder's cache still holds the old bounds.
set(DCT_FLASH_BUDGET_OVERRIDE "" CACHE STRING "Flash budget per image, bytes (empty: the board's)")
set(DCT_RAM_BUDGET_OVERRIDE "" CACHE STRING "RAM budget per image incl. stack (empty: the board's)")
set(DCT_FLASH_BUDGET_BYTES ${_flash_budget})
set(DCT_RAM_BUDGET_BYTES ${_ram_budget})
if(DCT_FLASH_BUDGET_OVERRIDE)
  set(DCT_FLASH_BUDGET_BYTES ${DCT_FLASH_BUDGET_OVERRIDE})
endif()
if(DCT_RAM_BUDGET_OVERRIDE)
  set(DCT_RAM_BUDGET_BYTES ${DCT_RAM_BUDGET_OVERRIDE})
endif()

find_program(DCT_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
find_program(DCT_PYTHON3 python3)

if(NOT TARGET dct_replay)  # until hal/CMakeLists.txt adds hal/replay itself
  add_subdirectory(${PROJECT_SOURCE_DIR}/hal/replay ${CMAKE_BINARY_DIR}/hal/replay)
endif()

set(_common ${CMAKE_CURRENT_SOURCE_DIR}/common)
add_library(dct_board_runtime OBJECT
  common/startup.cpp common/semihosting.cpp common/console.cpp common/assert_handler.cpp)
target_include_directories(dct_board_runtime PUBLIC ${_common})
target_link_libraries(dct_board_runtime PRIVATE dct_hal)  # dct/hal/assert.hpp
target_compile_options(dct_board_runtime PRIVATE -fcallgraph-info=su)
dct_set_warnings(dct_board_runtime)

function(dct_board_image name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;DEFINES;CI_DIRS;FIRMWARE_BUDGETS" ${ARGN})
  set(image ${name}-${DCT_BOARD})
  add_executable(${image} ${ARG_SOURCES} $<TARGET_OBJECTS:dct_board_runtime>)
  target_include_directories(${image} PRIVATE ${_common})
  target_link_libraries(${image} PRIVATE ${ARG_LIBS})
  target_compile_definitions(${image} PRIVATE ${ARG_DEFINES})
  target_compile_options(${image} PRIVATE -fcallgraph-info=su)
  set(ld ${CMAKE_CURRENT_SOURCE_DIR}/${DCT_BOARD}/memory.ld)
  target_link_options(${image} PRIVATE -nostartfiles -L${_common} -T${ld}
                      -Wl,-Map=$<TARGET_FILE_DIR:${image}>/${image}.map)
  set_target_properties(${image} PROPERTIES LINK_DEPENDS "${ld};${_common}/sections.ld")
  dct_set_warnings(${image})
  set(ci_args "")
  foreach(dir IN LISTS ARG_CI_DIRS)
    list(APPEND ci_args --ci-dir ${dir})
  endforeach()
  add_custom_command(TARGET ${image} POST_BUILD
    COMMAND ${DCT_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/tools/check_budgets.py
            --elf $<TARGET_FILE:${image}> --size-tool ${CMAKE_SIZE} --nm-tool ${CMAKE_NM}
            --ci-dir ${CMAKE_CURRENT_BINARY_DIR}/CMakeFiles/${image}.dir
            --ci-dir ${CMAKE_CURRENT_BINARY_DIR}/CMakeFiles/dct_board_runtime.dir ${ci_args}
            --flash-budget ${DCT_FLASH_BUDGET_BYTES} --ram-budget ${DCT_RAM_BUDGET_BYTES}
            ${ARG_FIRMWARE_BUDGETS}
            --report $<TARGET_FILE_DIR:${image}>/${image}.budget.json
    VERBATIM)
endfunction()

dct_board_image(dct-selftest SOURCES selftest/selftest_main.cpp
                LIBS dct_catalogue dct_replay)
target_include_directories(dct-selftest-${DCT_BOARD} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/selftest)

# The same workload with FMA contraction allowed (GCC's default): on the M4F its float
# results differ from the host's; tests/mcu shows it, docs/porting.md explains it.
if(DCT_ARM_CPU STREQUAL "cortex-m4f")
  dct_board_image(dct-selftest-fma SOURCES selftest/selftest_main.cpp
                  LIBS dct_catalogue dct_replay)
  target_include_directories(dct-selftest-fma-${DCT_BOARD} PRIVATE
                             ${CMAKE_CURRENT_SOURCE_DIR}/selftest)
  target_compile_options(dct-selftest-fma-${DCT_BOARD} PRIVATE -ffp-contract=fast)
endif()

# dct-crypto: AES-128 / AES-CMAC on the target, checked and counted by tests/crypto (mcu).
dct_board_image(dct-crypto SOURCES crypto/crypto_main.cpp LIBS dct_secoc dct_crypto
                CI_DIRS ${CMAKE_BINARY_DIR}/firmware/crypto/CMakeFiles/dct_crypto.dir
                        ${CMAKE_BINARY_DIR}/firmware/secoc/CMakeFiles/dct_secoc.dir)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/replay/CMakeLists.txt)
  include(${CMAKE_CURRENT_SOURCE_DIR}/replay/CMakeLists.txt)
endif()
