# tests/mcu (label mcu): the firmware on emulated Cortex-M cores.
#
# The host build cross-compiles the target images into its own build tree (mcu-cortex-m4f,
# mcu-cortex-m3: the same configuration as the arm-m4f / arm-m3 presets), builds the QEMU TCG
# instruction-count plugin, and mcu_test runs the images under qemu-system-arm and compares
# them with the host. Without the cross toolchain or QEMU the tests skip and say why.
include(ExternalProject)

find_program(DCT_ARM_GCC arm-none-eabi-gcc)
find_program(DCT_ARM_NM arm-none-eabi-nm)
find_program(DCT_QEMU_ARM qemu-system-arm)
find_program(DCT_TIMEOUT timeout)

# QEMU TCG plugin: instructions between two marker addresses (plugin API v1, QEMU 7.2).
add_library(dct_insn_window MODULE plugin/insn_window.c)
set_target_properties(dct_insn_window PROPERTIES C_STANDARD 11 C_EXTENSIONS ON PREFIX lib)
# C, so not dct_set_warnings (its list has C++-only flags); same strictness otherwise.
target_compile_options(dct_insn_window PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                       $<$<BOOL:${DCT_WERROR}>:-Werror>)

set(_mcu_images "")
set(_mcu_done "")  # the cross builds' "done" stamps: newer whenever an image was rebuilt
if(DCT_ARM_GCC)
  # The cross build reads only the top CMakeLists.txt, cmake/, hal/ and firmware/ (see the top
  # CMakeLists.txt). Its build step reruns when one of those files changes, not on every build:
  # a no-op build does no work. A new source file is named in a CMakeLists.txt of hal/ or
  # firmware/, which this (host) build reads too, so the reconfigure re-globs it.
  file(GLOB_RECURSE _mcu_inputs ${PROJECT_SOURCE_DIR}/cmake/* ${PROJECT_SOURCE_DIR}/hal/*
       ${PROJECT_SOURCE_DIR}/firmware/*)
  list(APPEND _mcu_inputs ${PROJECT_SOURCE_DIR}/CMakeLists.txt)
  foreach(cpu cortex-m4f cortex-m3)
    ExternalProject_Add(dct_mcu_${cpu}
      SOURCE_DIR ${PROJECT_SOURCE_DIR}
      BINARY_DIR ${CMAKE_BINARY_DIR}/mcu-${cpu}
      CMAKE_GENERATOR Ninja
      CMAKE_ARGS -DCMAKE_TOOLCHAIN_FILE=${PROJECT_SOURCE_DIR}/cmake/toolchain-arm-none-eabi.cmake
                 -DDCT_ARM_CPU=${cpu} -DCMAKE_BUILD_TYPE=MinSizeRel -DDCT_WERROR=${DCT_WERROR}
                 # No compiler launcher, even one set in the environment: ccache (4.7) does not
                 # store -fcallgraph-info's .ci files, so a cache hit would leave the stack
                 # budget check (check_budgets.py) without its call graph.
                 -DCMAKE_C_COMPILER_LAUNCHER= -DCMAKE_CXX_COMPILER_LAUNCHER=
      BUILD_COMMAND ${CMAKE_COMMAND} --build <BINARY_DIR> -j 2
      BUILD_ALWAYS OFF
      INSTALL_COMMAND ""
      USES_TERMINAL_BUILD ON)
    ExternalProject_Add_StepDependencies(dct_mcu_${cpu} build ${_mcu_inputs})
    ExternalProject_Get_Property(dct_mcu_${cpu} STAMP_DIR)
    list(APPEND _mcu_images dct_mcu_${cpu})
    list(APPEND _mcu_done ${STAMP_DIR}/dct_mcu_${cpu}-done)
  endforeach()
endif()

set(_m4f ${CMAKE_BINARY_DIR}/mcu-cortex-m4f/firmware/boards)
set(_m3 ${CMAKE_BINARY_DIR}/mcu-cortex-m3/firmware/boards)

if(NOT TARGET dct_replay)  # until hal/CMakeLists.txt adds hal/replay itself
  add_subdirectory(${PROJECT_SOURCE_DIR}/hal/replay ${CMAKE_BINARY_DIR}/hal/replay)
endif()

# The launch recorder (a bench run with the I/O recorder, sil/record).
set(_mcu_can_record FALSE)
if(TARGET dct_sil_record)
  set(_mcu_can_record TRUE)
endif()

set(_mcu_sources mcu_selftest_test.cpp qemu_run.cpp budget_test.cpp replay_format_test.cpp)
dct_add_gtest(mcu_test mcu TIMEOUT 180
  SOURCES ${_mcu_sources}
  LIBS dct_catalogue dct_replay_host nlohmann_json::nlohmann_json)
target_include_directories(mcu_test PRIVATE ${PROJECT_SOURCE_DIR}/firmware/boards/selftest)
# The host side of every bit-exact comparison computes with the target's float rules.
target_compile_options(mcu_test PRIVATE -ffp-contract=off)
target_compile_definitions(mcu_test PRIVATE
  DCT_MCU_M4F_DIR="${_m4f}" DCT_MCU_M3_DIR="${_m3}"
  DCT_QEMU_ARM="${DCT_QEMU_ARM}" DCT_ARM_NM="${DCT_ARM_NM}" DCT_TIMEOUT="${DCT_TIMEOUT}"
  DCT_INSN_PLUGIN="$<TARGET_FILE:dct_insn_window>"
  DCT_MCU_HAVE_TOOLCHAIN=$<BOOL:${DCT_ARM_GCC}>)
add_dependencies(mcu_test dct_insn_window ${_mcu_images})
if(_mcu_can_record)
  target_sources(mcu_test PRIVATE mcu_replay_test.cpp)
  target_link_libraries(mcu_test PRIVATE dct_sil_record dct_firmware_float)
  target_compile_definitions(mcu_test PRIVATE
    DCT_MCU_SCENARIO="${PROJECT_SOURCE_DIR}/sil/scenarios/launch_50_flat_two.toml"
    DCT_MCU_ADAPTING_SCENARIO="${PROJECT_SOURCE_DIR}/sil/scenarios/launch_50_flat_one.toml")
  if(TARGET dct-sil AND TARGET dct-tcu AND TARGET dct-plant)  # the SIL's own --record-io
    target_compile_definitions(mcu_test PRIVATE DCT_MCU_SIL="$<TARGET_FILE:dct-sil>")
    add_dependencies(mcu_test dct-sil dct-tcu dct-plant)
  endif()
  # Instruction budget as a build step: the flash/RAM/stack budgets already fail the cross
  # link; this runs the measured replay (QEMU + plugin) after mcu_test is built and fails the
  # build when a step exceeds its budget (float 4000, fixed 4600 instructions, mcu_replay_test.cpp;
  # off in the asan preset: sanitizers change nothing on the target and would only slow the host
  # side down).
  option(DCT_MCU_INSTRUCTION_BUDGET_CHECK "Fail the build when a firmware step exceeds its instruction budget on the M4" ON)
  set(_all "")
  if(DCT_MCU_INSTRUCTION_BUDGET_CHECK)
    set(_all ALL)
  endif()
  # It reruns only when mcu_test, an image or the scenario changed (a stamp file), and its
  # scratch files (TEST_TMPDIR) stay in this build folder.
  set(_budget_tmp ${CMAKE_CURRENT_BINARY_DIR}/instruction-budget-tmp/)
  set(_budget_stamp ${CMAKE_CURRENT_BINARY_DIR}/instruction-budget.stamp)
  add_custom_command(OUTPUT ${_budget_stamp}
    COMMAND ${CMAKE_COMMAND} -E rm -rf ${_budget_tmp}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${_budget_tmp}
    COMMAND ${CMAKE_COMMAND} -E env TEST_TMPDIR=${_budget_tmp}
            $<TARGET_FILE:mcu_test> --gtest_filter=McuReplay.*WithinBudget --gtest_brief=1
    COMMAND ${CMAKE_COMMAND} -E rm -rf ${_budget_tmp}
    COMMAND ${CMAKE_COMMAND} -E touch ${_budget_stamp}
    DEPENDS mcu_test ${_mcu_done} ${PROJECT_SOURCE_DIR}/sil/scenarios/launch_50_flat_two.toml
            ${PROJECT_SOURCE_DIR}/sil/scenarios/launch_50_flat_one.toml
    COMMENT "Firmware instructions per 1 ms step on the emulated Cortex-M4 (budget: float 4000, fixed 4600)"
    USES_TERMINAL)
  add_custom_target(dct_mcu_instruction_budget ${_all} DEPENDS ${_budget_stamp})
else()
  message(STATUS "tests/mcu: plant, SIL board or firmware targets missing; replay tests not built")
endif()
