# tests/firmware: the TCU firmware (label firmware).
dct_add_gtest(firmware_application_test firmware
  SOURCES application_test.cpp diagnostic_port_test.cpp
  LIBS dct_firmware_float dct_firmware_fixed dct_hal_memory)
dct_add_gtest(firmware_plausibility_test firmware
  SOURCES plausibility_test.cpp
  LIBS dct_firmware_float dct_firmware_fixed dct_hal_memory)
dct_add_gtest(firmware_adaptation_test firmware
  SOURCES adaptation_test.cpp
  LIBS dct_firmware_float dct_firmware_fixed dct_hal_memory)
dct_add_gtest(firmware_thermal_test firmware
  SOURCES thermal_test.cpp
  LIBS dct_firmware_float dct_firmware_fixed dct_hal_memory)

# Closed-loop launches, the development probe, issue 11's launch targets and the step
# benchmarks run on the bench (sil/bench: the firmware on the SIL board against the plant,
# catalogue frames between).
set(_fw_bench FALSE)
if(TARGET dct_sil_bench AND TARGET dct_sil_record)
  set(_fw_bench TRUE)
  set(_fw_scenarios DCT_SIL_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/sil/scenarios")
  add_executable(launch_probe launch_probe.cpp)
  target_link_libraries(launch_probe PRIVATE dct_sil_bench)
  target_compile_definitions(launch_probe PRIVATE ${_fw_scenarios})
  dct_set_warnings(launch_probe)
  # Its arguments are range-checked (a 1000 % grade once ran with exit 0) and --help works.
  add_test(NAME launch_probe_refuses_a_1000_percent_grade COMMAND launch_probe 0.5 1000 1 float)
  add_test(NAME launch_probe_help COMMAND launch_probe --help)
  set_tests_properties(launch_probe_refuses_a_1000_percent_grade PROPERTIES LABELS firmware
    PASS_REGULAR_EXPRESSION "GRADE_PERCENT '1000' is not a number in -40..40")
  set_tests_properties(launch_probe_help PROPERTIES LABELS firmware
    PASS_REGULAR_EXPRESSION "usage: launch_probe PEDAL_1 GRADE_PERCENT")
  # Issue 11's targets on a launch (sil/core metrics over the bench's rows) and the table tool.
  add_library(dct_firmware_launch_targets STATIC launch_targets.cpp)
  target_link_libraries(dct_firmware_launch_targets PUBLIC dct_sil_bench)
  target_include_directories(dct_firmware_launch_targets PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(dct_firmware_launch_targets PRIVATE ${_fw_scenarios})
  dct_set_warnings(dct_firmware_launch_targets)
  add_executable(launch_table launch_table.cpp)
  target_link_libraries(launch_table PRIVATE dct_firmware_launch_targets)
  dct_set_warnings(launch_table)
endif()

# Issue 11's pressure step (10-90 %): the firmware's pressure loop on the plant's hydraulics.
add_executable(pressure_step pressure_step.cpp)
target_link_libraries(pressure_step PRIVATE dct_firmware_float dct_plant)
dct_set_warnings(pressure_step)

dct_add_gtest(firmware_blocks_test firmware
  SOURCES fixed_point_test.cpp interpolation_pi_test.cpp calibration_test.cpp actuation_test.cpp
  LIBS dct_firmware_float dct_firmware_fixed)

dct_add_gtest(firmware_rx_test firmware
  SOURCES rx_monitor_test.cpp task_supervisor_test.cpp
  LIBS dct_firmware_float dct_firmware_fixed)

dct_add_gtest(firmware_launch_test firmware
  SOURCES launch_controller_test.cpp
  LIBS dct_firmware_float dct_firmware_fixed)

if(_fw_bench)
  dct_add_gtest(firmware_launch_target_test firmware
    SOURCES launch_target_test.cpp
    LIBS dct_firmware_launch_targets)
  # The slip torque cap's balance bound against a low ECU torque estimate (strategy item 6).
  dct_add_gtest(firmware_slip_cap_test firmware
    SOURCES slip_cap_test.cpp
    LIBS dct_firmware_launch_targets)
  dct_add_gtest(firmware_closed_loop_test firmware SOURCES closed_loop_test.cpp LIBS dct_sil_bench)
  target_compile_definitions(firmware_closed_loop_test PRIVATE ${_fw_scenarios})
  # The graceful safe state: a fault during a launch opened along the ramp vs at once.
  dct_add_gtest(firmware_safe_ramp_test firmware SOURCES safe_ramp_test.cpp LIBS dct_sil_bench)
  target_compile_definitions(firmware_safe_ramp_test PRIVATE ${_fw_scenarios})
  dct_add_gtest(firmware_prefill_safety_test firmware
    SOURCES prefill_safety_test.cpp LIBS dct_sil_bench)
  target_compile_definitions(firmware_prefill_safety_test PRIVATE ${_fw_scenarios})
  dct_add_gtest(firmware_adaptation_bench_test firmware
    SOURCES adaptation_bench_test.cpp LIBS dct_sil_bench)
  target_compile_definitions(firmware_adaptation_bench_test PRIVATE ${_fw_scenarios})
endif()

# No allocation at run time (operator new replaced, malloc/calloc/realloc wrapped at link time).
dct_add_gtest(firmware_no_alloc_test firmware
  SOURCES no_alloc_test.cpp
  LIBS dct_firmware_float dct_firmware_fixed dct_hal_memory)
target_link_options(firmware_no_alloc_test PRIVATE
  -Wl,--wrap=malloc -Wl,--wrap=calloc -Wl,--wrap=realloc)

# ... and none at link time: the firmware libraries reference no allocator/exception/RTTI.
add_test(NAME firmware_link_check
         COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM}
                 "-DLIBS=$<TARGET_FILE:dct_firmware_float>;$<TARGET_FILE:dct_firmware_fixed>"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_firmware_symbols.cmake)
set_tests_properties(firmware_link_check PROPERTIES LABELS firmware TIMEOUT 60)

# The check can fail: a canary library with malloc and throw must be rejected.
add_library(firmware_link_check_canary STATIC link_check_canary.cpp)
dct_set_warnings(firmware_link_check_canary)
add_test(NAME firmware_link_check_rejects_canary
         COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM}
                 "-DLIBS=$<TARGET_FILE:firmware_link_check_canary>"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_firmware_symbols.cmake)
set_tests_properties(firmware_link_check_rejects_canary PROPERTIES LABELS firmware TIMEOUT 60
                     WILL_FAIL TRUE)

# Benchmarks (not tests): ns per step (Google Benchmark) and instructions per step (callgrind).
if(_fw_bench)
  add_executable(firmware_benchmark firmware_benchmark.cpp)
  target_link_libraries(firmware_benchmark PRIVATE dct_sil_record dct_replay_host
                        dct_firmware_float dct_firmware_fixed benchmark::benchmark)
  add_executable(firmware_step_count step_count.cpp)
  target_link_libraries(firmware_step_count PRIVATE dct_sil_record dct_replay_host
                        dct_firmware_float dct_firmware_fixed)
  foreach(t firmware_benchmark firmware_step_count)
    target_compile_definitions(${t} PRIVATE
      DCT_SIL_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/sil/scenarios")
    dct_set_warnings(${t})
  endforeach()
  add_test(NAME firmware_step_count_help COMMAND firmware_step_count --help)
  set_tests_properties(firmware_step_count_help PROPERTIES LABELS firmware
    PASS_REGULAR_EXPRESSION "usage: firmware_step_count float\\|fixed STEPS")
endif()

add_executable(firmware_param_table param_table.cpp)
target_link_libraries(firmware_param_table PRIVATE dct_firmware_headers)
dct_set_warnings(firmware_param_table)
dct_add_gtest(firmware_docs_test firmware SOURCES docs_test.cpp LIBS dct_firmware_headers)
target_compile_definitions(firmware_docs_test PRIVATE
  DCT_CONTROLLER_DOC="${PROJECT_SOURCE_DIR}/docs/controller.md")

# DCT_ASSERT's compile-time half: Lit<Q<F>> of a value outside Q<F> does not compile; the same
# file with a literal that fits does (so the failing compile fails for that reason).
set(_lit_cmd ${CMAKE_CXX_COMPILER} -std=c++17 -fsyntax-only
    -I${PROJECT_SOURCE_DIR}/firmware/include -I${PROJECT_SOURCE_DIR}/hal/include
    ${CMAKE_CURRENT_SOURCE_DIR}/compile_fail/lit_out_of_range.cpp)
add_test(NAME firmware_lit_out_of_range_does_not_compile COMMAND ${_lit_cmd})
set_tests_properties(firmware_lit_out_of_range_does_not_compile PROPERTIES LABELS firmware
  PASS_REGULAR_EXPRESSION "LiteralOutOfRange")
add_test(NAME firmware_lit_in_range_compiles COMMAND ${_lit_cmd} -DDCT_LITERAL_FITS)
set_tests_properties(firmware_lit_in_range_compiles PROPERTIES LABELS firmware)
