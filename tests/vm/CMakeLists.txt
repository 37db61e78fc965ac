# tests/vm: real SocketCAN inside a QEMU guest running Debian's own kernel (issue 5).
# One ctest test (label vm) boots the guest once; the GoogleTest binary then asserts on the
# results, so it is registered with add_test, not test by test. Run it alone with
#   ctest --preset release -L vm --output-on-failure
# or by hand: tests/vm/vm-check --help.
if(NOT DEFINED DCT_VM_SCENARIO)
  # The standard two-clutch launch; override with -DDCT_VM_SCENARIO=FILE.
  set(DCT_VM_SCENARIO ${PROJECT_SOURCE_DIR}/sil/scenarios/launch_50_flat_two.toml)
endif()
set(_vm_out ${CMAKE_CURRENT_BINARY_DIR}/vm-check)
set(_vm_timeout_s 240)  # the check aims at < 3 min on this 2-core machine, downloads cached

add_library(dct_vm_logs STATIC candump_log.cpp lockstep_view.cpp)
target_include_directories(dct_vm_logs PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dct_vm_logs PUBLIC dct_catalogue)
dct_set_warnings(dct_vm_logs)

set(_vm_needs dct-sil dct-plant dct-tcu socketcan_test)
set(_vm_missing "")
foreach(t IN LISTS _vm_needs)
  if(NOT TARGET ${t})
    list(APPEND _vm_missing ${t})
  endif()
endforeach()
if(NOT EXISTS ${DCT_VM_SCENARIO})
  list(APPEND _vm_missing ${DCT_VM_SCENARIO})
endif()
if(_vm_missing)
  message(STATUS "tests/vm: no vm test: ${_vm_missing} missing from this tree")
  return()
endif()

add_executable(vm_check_test vm_check_test.cpp candump_log_test.cpp lockstep_view_test.cpp)
target_compile_definitions(vm_check_test PRIVATE
  DCT_VM_CHECK_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/vm-check" DCT_VM_OUT_DIR="${_vm_out}"
  DCT_SIL_EXE="$<TARGET_FILE:dct-sil>" DCT_PLANT_EXE="$<TARGET_FILE:dct-plant>"
  DCT_TCU_EXE="$<TARGET_FILE:dct-tcu>" DCT_SOCKETCAN_TEST_EXE="$<TARGET_FILE:socketcan_test>"
  DCT_VM_SCENARIO="${DCT_VM_SCENARIO}")
target_link_libraries(vm_check_test PRIVATE dct_vm_logs nlohmann_json::nlohmann_json
                      GTest::gtest GTest::gtest_main)
dct_set_warnings(vm_check_test)
# The guest runs these binaries: build them before the test binary.
add_dependencies(vm_check_test ${_vm_needs})
add_test(NAME vm_socketcan COMMAND vm_check_test)
set_tests_properties(vm_socketcan PROPERTIES LABELS vm TIMEOUT ${_vm_timeout_s})
