# tests/: GoogleTest suites run by ctest, one folder per label (unit, plant, firmware, sil,
# vm, mcu) plus benchmarks. `ctest -L plant` runs one slice.
include(GoogleTest)

# Every test's scratch files (testing::TempDir()) stay in this build folder: nothing under
# /tmp, and two build folders on one machine never share (or overwrite) a test's outputs.
set(DCT_TEST_TMPDIR ${CMAKE_BINARY_DIR}/test-tmp)
file(MAKE_DIRECTORY ${DCT_TEST_TMPDIR})

# dct_add_gtest(NAME LABEL SOURCES... LIBS ...): one GoogleTest binary, registered test by test.
function(dct_add_gtest name label)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  dct_set_warnings(${name})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  gtest_discover_tests(${name} PROPERTIES LABELS ${label} TIMEOUT ${ARG_TIMEOUT}
                       ENVIRONMENT TEST_TMPDIR=${DCT_TEST_TMPDIR} DISCOVERY_TIMEOUT 60)
endfunction()

file(GLOB _dct_test_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir IN LISTS _dct_test_dirs)
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

# Every benchmark runs once, with the smallest iteration count, so none can rot unseen: the
# figure is not checked (benchmarks measure; tests do not time), only that it runs and exits 0.
# bench_can's ping-pong and bench_sil fix their own counts (min_time 2 s, 3 iterations).
foreach(_bench IN ITEMS bench_can:unit bench_plant:plant firmware_benchmark:firmware
                        bench_sil:sil bench_realtime:sil bench_crypto:unit)
  string(REPLACE ":" ";" _pair ${_bench})
  list(GET _pair 0 _target)
  list(GET _pair 1 _label)
  if(TARGET ${_target})
    add_test(NAME ${_target}_smoke COMMAND ${_target} --benchmark_min_time=0)
    # SkipWithError (e.g. "the SIL run failed") prints this and still exits 0.
    set_tests_properties(${_target}_smoke PROPERTIES LABELS ${_label} TIMEOUT 300
                         FAIL_REGULAR_EXPRESSION "ERROR OCCURRED")
  endif()
endforeach()
