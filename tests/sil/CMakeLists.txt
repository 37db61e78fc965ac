# tests/sil: the SIL's own pieces (scenario files, trace and metrics, the lockstep protocol
# over the in-process bus) and whole launches through the dct-plant / dct-tcu / dct-sil
# processes (label sil).
dct_add_gtest(sil_core_test sil
  SOURCES scenario_test.cpp trace_metrics_test.cpp comfort_metrics_test.cpp lockstep_test.cpp sil_board_test.cpp
          fault_injection_test.cpp
  LIBS dct_sil_core dct_sil_board)
target_compile_definitions(sil_core_test PRIVATE
  DCT_SIL_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/sil/scenarios")

# Whole launches through the three programs (they must be built first).
if(TARGET dct-sil)
  dct_add_gtest(sil_process_test sil
                SOURCES sil_process_test.cpp sil_tools_test.cpp sil_exit_codes_test.cpp
                        node_options_test.cpp
                LIBS dct_sil_core dct_sil_bridge dct_sil_app_common dct_can_test_support)
  target_compile_definitions(sil_process_test PRIVATE
    DCT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    DCT_SIL_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/sil/scenarios"
    DCT_SIL_BIN_DIR="${DCT_SIL_BIN_DIR}"
    DCT_SIL_DIGEST_FILE="${CMAKE_CURRENT_SOURCE_DIR}/trace_digests.txt"
    DCT_DBC_BIN="$<TARGET_FILE:dct-dbc>"
    DCT_PLANT_SIM_BIN="$<TARGET_FILE:dct-plant-sim>")
  add_dependencies(sil_process_test dct-sil dct-plant dct-tcu dct-calibration dct-dbc dct-plant-sim)
endif()

# Benchmark (not a test): real-time factor of the standard launch, in-process and over UDP.
if(TARGET dct-sil)
  add_executable(bench_sil sil_benchmark.cpp)
  target_link_libraries(bench_sil PRIVATE dct_sil_bench benchmark::benchmark GTest::gtest
                        nlohmann_json::nlohmann_json dct_can_test_support)
  target_compile_definitions(bench_sil PRIVATE
    DCT_SIL_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/sil/scenarios"
    DCT_SIL_BIN_DIR="${DCT_SIL_BIN_DIR}")
  add_dependencies(bench_sil dct-sil dct-plant dct-tcu)
  dct_set_warnings(bench_sil)

  # Benchmark: the real-time SIL's wake-up lateness against a bare 1 kHz loop, same seconds.
  add_executable(bench_realtime realtime_pacing_benchmark.cpp)
  target_link_libraries(bench_realtime PRIVATE dct_sil_bench benchmark::benchmark GTest::gtest
                        nlohmann_json::nlohmann_json Threads::Threads dct_can_test_support)
  target_compile_definitions(bench_realtime PRIVATE
    DCT_SIL_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/sil/scenarios"
    DCT_SIL_BIN_DIR="${DCT_SIL_BIN_DIR}")
  dct_set_warnings(bench_realtime)
endif()

# The behaviour digest of every standard scenario in lockstep (trace_digest_test.cpp).
if(TARGET dct_sil_bench)
  dct_add_gtest(sil_digest_test sil SOURCES trace_digest_test.cpp LIBS dct_sil_bench)
  # A UDS session during the standard launch leaves its trace byte-identical.
  dct_add_gtest(uds_bench_test sil SOURCES uds_bench_test.cpp LIBS dct_sil_bench)
  target_compile_definitions(uds_bench_test PRIVATE
    DCT_SIL_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/sil/scenarios")
  target_compile_definitions(sil_digest_test PRIVATE
    DCT_SIL_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/sil/scenarios"
    DCT_SIL_DIGEST_FILE="${CMAKE_CURRENT_SOURCE_DIR}/trace_digests.txt")
endif()

# The report (sil/report/make_report.py) on synthetic runs with known table cells and on one
# real dct-sil --inproc run (Debian's python3 with matplotlib, tools/packages/sil.txt).
add_test(NAME sil_report_test COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/report_test.py -v)
set_tests_properties(sil_report_test PROPERTIES LABELS sil)
if(TARGET dct-sil)
  set_tests_properties(sil_report_test PROPERTIES ENVIRONMENT "DCT_SIL_BIN_DIR=${DCT_SIL_BIN_DIR}")
endif()

# Outputs that stay whole when a run ends hard: kill -9 / SIGSTOP of either child, SIGINT /
# SIGTERM of dct-sil, over UDP (private network namespace) and in-process (docs/sil.md,
# "Outputs when a run ends early").
if(TARGET dct-sil)
  add_test(NAME sil_crash_outputs_test
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/crash_outputs_test.py -v)
  set_tests_properties(sil_crash_outputs_test PROPERTIES LABELS sil TIMEOUT 300
                       ENVIRONMENT "DCT_SIL_BIN_DIR=${DCT_SIL_BIN_DIR}")
  # Real time: a stall of either process (SIGSTOP for 20 ms) is the bench's, not a TCU fault;
  # a plant stopped for 300 ms is still one (docs/sil.md, "Real-time mode").
  add_test(NAME sil_realtime_stall_test
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/realtime_stall_test.py -v)
  set_tests_properties(sil_realtime_stall_test PROPERTIES LABELS sil TIMEOUT 300
                       ENVIRONMENT "DCT_SIL_BIN_DIR=${DCT_SIL_BIN_DIR}")
  # A python-can node sending frames of the plant's, the TCU's and an unknown id into a
  # lockstep run: named on both sides, logged, and the trace unchanged (docs/sil.md).
  add_test(NAME sil_bench_intrusion_test
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/bench_intrusion_test.py -v)
  set_tests_properties(sil_bench_intrusion_test PROPERTIES LABELS sil TIMEOUT 300
                       ENVIRONMENT "DCT_SIL_BIN_DIR=${DCT_SIL_BIN_DIR}")
  # TCU_ADAPTATION in bus.log, decoded with canmatrix from docs/dct.dbc, equals the
  # firmware's adaptation state over two launches of one vehicle (docs/controller.md).
  add_test(NAME sil_adaptation_bus_test
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/adaptation_bus_test.py -v)
  set_tests_properties(sil_adaptation_bus_test PROPERTIES LABELS sil TIMEOUT 120
                       ENVIRONMENT "DCT_SIL_BIN_DIR=${DCT_SIL_BIN_DIR}")
  # The thermal derating in the hot-clutch scenario against the nominal launch, and
  # TCU_CLUTCH_THERMAL in bus.log (docs/controller.md, "Thermal derating").
  add_test(NAME sil_thermal_derating_test
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/thermal_derating_test.py -v)
  set_tests_properties(sil_thermal_derating_test PROPERTIES LABELS sil TIMEOUT 120
                       ENVIRONMENT "DCT_SIL_BIN_DIR=${DCT_SIL_BIN_DIR}")
# SecOC against a python-can attacker (forged and replayed VEHICLE_STATUS) on the UDP bus of a
# real-time run in a private network namespace, and the control run with the key
# (docs/secoc.md, "The SIL attack test").
  add_test(NAME sil_secoc_attack_test
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/secoc_attack_test.py)
  set_tests_properties(sil_secoc_attack_test PROPERTIES LABELS sil TIMEOUT 300
                       SKIP_RETURN_CODE 77 ENVIRONMENT "DCT_SIL_BIN_DIR=${DCT_SIL_BIN_DIR}")
# The wiring stand-ins' SecOC at the SIL's boundary against a python-can forger and replayer
# of TCU_SOLENOID_CMD and PT_CLUTCH_FAST, and the control with the keys (docs/secoc.md, "The
# wiring stand-ins").
  add_test(NAME sil_stand_in_attack_test
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/stand_in_attack_test.py)
  set_tests_properties(sil_stand_in_attack_test PROPERTIES LABELS sil TIMEOUT 300
                       SKIP_RETURN_CODE 77 ENVIRONMENT "DCT_SIL_BIN_DIR=${DCT_SIL_BIN_DIR}")
endif()

# The diagnostics against python3-scapy's UDS / ISO-TP client on the UDP bus, during a
# dct-sil run at real-time pace, in a private network namespace (docs/diagnostics.md).
if(TARGET dct-sil)
  dct_add_gtest(uds_scapy_test sil SOURCES uds_scapy_test.cpp LIBS dct_can_test_support
                TIMEOUT 300)
  target_compile_definitions(uds_scapy_test PRIVATE
    DCT_SIL_BIN_DIR="${DCT_SIL_BIN_DIR}"
    DCT_UDS_SCAPY_CLIENT="${CMAKE_CURRENT_SOURCE_DIR}/uds_scapy_client.py")
  add_dependencies(uds_scapy_test dct-sil dct-plant dct-tcu)
endif()
