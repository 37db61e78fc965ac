# tests/fuzz: libFuzzer targets for every parser of outside bytes (docs/fuzzing.md). Each
# target is one source, NAME_fuzz.cpp, defining LLVMFuzzerTestOneInput.
#   DCT_FUZZ=ON (the `fuzz` preset, clang): fuzz_NAME, linked with libFuzzer; tools/run-fuzz
#       runs them.
#   otherwise: fuzz_NAME_corpus, the same source with corpus_main.cpp, and the unit test
#       fuzz_corpus_NAME that replays the committed seed corpus tests/fuzz/corpus/NAME.
option(DCT_FUZZ "Build the libFuzzer targets (clang; the fuzz preset)" OFF)
add_custom_target(dct_fuzzers)

function(dct_add_fuzz_target name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  if(DCT_FUZZ)
    set(target fuzz_${name})
    add_executable(${target} ${name}_fuzz.cpp)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
    add_dependencies(dct_fuzzers ${target})
  else()
    set(target fuzz_${name}_corpus)
    add_executable(${target} ${name}_fuzz.cpp corpus_main.cpp)
    add_test(NAME fuzz_corpus_${name}
             COMMAND ${target} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
    set_tests_properties(fuzz_corpus_${name} PROPERTIES LABELS unit TIMEOUT 120)
  endif()
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${target} PRIVATE ${ARG_LIBS})
  target_compile_features(${target} PRIVATE cxx_std_20)
  dct_set_warnings(${target})
endfunction()

dct_add_fuzz_target(udp_wire LIBS dct_hal_host)
dct_add_fuzz_target(candump_line LIBS dct_hal_host)
dct_add_fuzz_target(can_rx LIBS dct_firmware_float dct_firmware_fixed dct_sil_bridge dct_sil_board)
dct_add_fuzz_target(secoc_verify LIBS dct_secoc)
dct_add_fuzz_target(secoc_key_file LIBS dct_secoc)
dct_add_fuzz_target(scenario_toml LIBS dct_sil_core dct_plant dct_sil_tcu_node)
dct_add_fuzz_target(calibration_image LIBS dct_calibration_file)
dct_add_fuzz_target(calibration_toml LIBS dct_calibration_file)
dct_add_fuzz_target(replay_record LIBS dct_replay_host)
dct_add_fuzz_target(nv_copies LIBS dct_hal_memory)
