# tests/vm: real SocketCAN inside a QEMU guest running Debian's own kernel (issue 5).
# One ctest test (label vm) boots the guest once; the GoogleTest binary then asserts on the
# results, so it is registered with add_test, not test by test.
set(_vm_out ${CMAKE_CURRENT_BINARY_DIR}/vm-check)
# The standard two-clutch launch; override with -DDCT_VM_SCENARIO=FILE.
set(DCT_VM_SCENARIO ${PROJECT_SOURCE_DIR}/sil/scenarios/launch_two_clutch.toml
    CACHE FILEPATH "Scenario the VM check runs in the guest and over UDP on the host")
set(_vm_timeout_s 200)  # the check itself aims at < 3 min on a 2-core machine

add_library(dct_vm_candump_log STATIC candump_log.cpp)
target_include_directories(dct_vm_candump_log PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
dct_set_warnings(dct_vm_candump_log)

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
  message(STATUS "tests/vm: ${_vm_missing} not there yet; the vm test checks the VM machinery only")
  add_executable(vm_check_test vm_smoke_test.cpp candump_log_test.cpp)
  target_compile_definitions(vm_check_test PRIVATE
    DCT_VM_CHECK_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/vm-check" DCT_VM_OUT_DIR="${_vm_out}")
else()
  add_executable(vm_check_test vm_check_test.cpp candump_log_test.cpp)
  target_compile_definitions(vm_check_test PRIVATE
    DCT_VM_CHECK_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/vm-check" DCT_VM_OUT_DIR="${_vm_out}"
    DCT_SIL_EXE="$<TARGET_FILE:dct-sil>" DCT_PLANT_EXE="$<TARGET_FILE:dct-plant>"
    DCT_TCU_EXE="$<TARGET_FILE:dct-tcu>" DCT_SOCKETCAN_TEST_EXE="$<TARGET_FILE:socketcan_test>"
    DCT_VM_SCENARIO="${DCT_VM_SCENARIO}")
  target_link_libraries(vm_check_test PRIVATE nlohmann_json::nlohmann_json)
  # The guest runs the binaries; make sure they are built before the test binary is.
  add_dependencies(vm_check_test ${_vm_needs})
endif()
target_link_libraries(vm_check_test PRIVATE dct_vm_candump_log GTest::gtest GTest::gtest_main)
dct_set_warnings(vm_check_test)
add_test(NAME vm_socketcan COMMAND vm_check_test)
set_tests_properties(vm_socketcan PROPERTIES LABELS vm TIMEOUT ${_vm_timeout_s})
