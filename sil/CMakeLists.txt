# sil/: the SIL processes (dct-plant, dct-tcu, dct-sil), their lockstep protocol, scenarios,
# results (trace.csv, metrics.json, bus.log) and the launch report. See docs/sil.md.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bridge/CMakeLists.txt)
  add_subdirectory(bridge)
endif()

# Every SIL binary lands in build/<preset>/sil/ so scripts and tests find them.
set(DCT_SIL_BIN_DIR ${CMAKE_BINARY_DIR}/sil CACHE INTERNAL "Where the SIL executables go")

# Scenario files, trace and metrics writers, the lockstep protocol: no plant, no firmware.
add_library(dct_sil_core STATIC
  core/src/scenario.cpp
  core/src/trace.cpp
  core/src/launch_metrics.cpp
  core/src/comfort_metrics.cpp
  core/src/lockstep.cpp
  core/src/faults.cpp
  core/src/pacer.cpp
  core/src/realtime_scheduling.cpp
  core/src/bus_log.cpp
  core/src/tcu_runner.cpp
  core/src/progress.cpp
  core/src/observer.cpp
  core/src/crash_safe_file.cpp
  core/src/launch_figures.cpp
  core/src/keys.cpp)
target_include_directories(dct_sil_core PUBLIC core/include)
target_link_libraries(dct_sil_core PUBLIC dct_catalogue dct_hal_host dct_plant_profile dct_secoc
                      tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json Threads::Threads)
target_compile_features(dct_sil_core PUBLIC cxx_std_20)
dct_set_warnings(dct_sil_core)

# The host Board the firmware runs on in the TCU process (the HAL interfaces), and the I/O
# adapter that authenticates the wiring stand-ins at the SIL's boundary (dct_secoc).
add_library(dct_sil_board STATIC board/src/sil_board.cpp board/src/stand_in_secoc.cpp)
target_include_directories(dct_sil_board PUBLIC board/include)
target_link_libraries(dct_sil_board PUBLIC dct_hal dct_catalogue dct_secoc)
target_compile_features(dct_sil_board PUBLIC cxx_std_20)
dct_set_warnings(dct_sil_board)

# The plant process's work: scenario driver, plant model, bridge, records, loops.
if(TARGET dct_plant AND TARGET dct_sil_bridge)
  add_library(dct_sil_plant_node STATIC
    plant_node/src/plant_core.cpp
    plant_node/src/plant_runner.cpp)
  target_include_directories(dct_sil_plant_node PUBLIC plant_node/include)
  target_link_libraries(dct_sil_plant_node PUBLIC dct_sil_core dct_sil_bridge dct_plant)
  dct_set_warnings(dct_sil_plant_node)
endif()

# The plant alone, driven by a scenario's [open_loop] actuator profiles: dct-plant-sim.
if(TARGET dct_sil_plant_node)
  add_executable(dct-plant-sim apps/dct_plant_sim_main.cpp)
  target_link_libraries(dct-plant-sim PRIVATE dct_sil_plant_node CLI11::CLI11)
  set_target_properties(dct-plant-sim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${DCT_SIL_BIN_DIR})
  dct_set_warnings(dct-plant-sim)
endif()

# The firmware on the SIL board, both arithmetics in one library (chosen at run time by
# dct-tcu --arithmetic; each is its own compile-time build of the same sources).
if(TARGET dct_firmware_float AND TARGET dct_firmware_fixed AND TARGET dct_replay_host)
  add_library(dct_sil_tcu_node STATIC
    tcu/src/calibration_choice.cpp
    tcu/src/firmware_stepper.cpp)
  target_include_directories(dct_sil_tcu_node PUBLIC tcu/include)
  target_link_libraries(dct_sil_tcu_node PUBLIC dct_sil_core dct_sil_board dct_firmware_float
                        dct_firmware_fixed dct_replay_host)
  dct_set_warnings(dct_sil_tcu_node)
endif()

# The TCU calibration as a file (the NV image dct-tcu --calibration reads) and its tool.
if(TARGET dct_sil_tcu_node)
  add_library(dct_calibration_file STATIC calibration/src/image.cpp
    calibration/src/toml_calibration.cpp)
  target_include_directories(dct_calibration_file PUBLIC calibration/include)
  target_link_libraries(dct_calibration_file PUBLIC dct_sil_tcu_node tomlplusplus::tomlplusplus)
  dct_set_warnings(dct_calibration_file)
  add_executable(dct-calibration calibration/src/dct_calibration_main.cpp)
  target_link_libraries(dct-calibration PRIVATE dct_calibration_file dct_sil_core CLI11::CLI11)
  set_target_properties(dct-calibration PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${DCT_SIL_BIN_DIR})
  dct_set_warnings(dct-calibration)
endif()

# The one bench: plant core and TCU stepper in one process, direct or lockstep, observed.
if(TARGET dct_sil_plant_node AND TARGET dct_sil_tcu_node)
  add_library(dct_sil_bench STATIC bench/src/bench.cpp)
  target_include_directories(dct_sil_bench PUBLIC bench/include)
  target_link_libraries(dct_sil_bench PUBLIC dct_sil_plant_node dct_sil_tcu_node
                        PRIVATE Threads::Threads)
  dct_set_warnings(dct_sil_bench)
endif()

# The launch recorder for the target replay (docs/porting.md) and its tool, dct-mcu-record.
if(TARGET dct_sil_bench)
  add_library(dct_sil_record STATIC record/src/record_launch.cpp)
  target_include_directories(dct_sil_record PUBLIC record/include)
  target_link_libraries(dct_sil_record PUBLIC dct_replay dct_sil_bench)
  dct_set_warnings(dct_sil_record)
  add_executable(dct-mcu-record record/src/dct_mcu_record_main.cpp)
  target_link_libraries(dct-mcu-record PRIVATE dct_sil_record dct_replay_host dct_sil_app_common)
  set_target_properties(dct-mcu-record PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${DCT_SIL_BIN_DIR})
  dct_set_warnings(dct-mcu-record)
endif()

# The three processes. Binaries in build/<preset>/sil/ (DCT_SIL_BIN_DIR).
if(TARGET dct_sil_plant_node AND TARGET dct_sil_tcu_node)
  # Shared command-line pieces: option structures, checks, exit codes.
  add_library(dct_sil_app_common STATIC apps/app_common.cpp apps/node_options.cpp)
  target_include_directories(dct_sil_app_common PUBLIC apps)
  target_link_libraries(dct_sil_app_common PUBLIC dct_sil_core CLI11::CLI11)
  dct_set_warnings(dct_sil_app_common)
  # dct-sil's orchestration: its options, the two kinds of run, the summary.
  add_library(dct_sil_orchestrator STATIC
    apps/sil_options.cpp
    apps/output_folder.cpp
    apps/child_process.cpp
    apps/stop_watch.cpp
    apps/run_over_bus.cpp
    apps/run_inproc.cpp
    apps/run_summary.cpp)
  target_link_libraries(dct_sil_orchestrator PUBLIC dct_sil_app_common dct_sil_bench
                        dct_calibration_file Threads::Threads)
  dct_set_warnings(dct_sil_orchestrator)
  foreach(app plant tcu sil)
    add_executable(dct-${app} apps/dct_${app}_main.cpp)
    target_link_libraries(dct-${app} PRIVATE dct_sil_app_common)
    set_target_properties(dct-${app} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${DCT_SIL_BIN_DIR})
    dct_set_warnings(dct-${app})
  endforeach()
  target_link_libraries(dct-plant PRIVATE dct_sil_plant_node)
  target_link_libraries(dct-tcu PRIVATE dct_sil_tcu_node dct_calibration_file)
  target_link_libraries(dct-sil PRIVATE dct_sil_orchestrator)
endif()
