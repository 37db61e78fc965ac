# tests/plant: physics checks of the plant (label plant) and its benchmark (not a ctest test).
dct_add_gtest(plant_test plant
  SOURCES
    bad_input_test.cpp
    coast_down_test.cpp
    convergence_test.cpp
    determinism_test.cpp
    energy_test.cpp
    engine_intervention_test.cpp
    grade_start_test.cpp
    hill_hold_test.cpp
    hydraulics_test.cpp
    modal_test.cpp
    stick_slip_test.cpp
    thermal_test.cpp
    variation_test.cpp
  LIBS dct_plant)
target_include_directories(plant_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# The bad-scenario test runs the offline tool.
target_compile_definitions(plant_test PRIVATE DCT_PLANT_SIM="$<TARGET_FILE:dct-plant-sim>")
add_dependencies(plant_test dct-plant-sim)

add_executable(bench_plant bench_plant.cpp)
target_link_libraries(bench_plant PRIVATE dct_plant benchmark::benchmark)
target_include_directories(bench_plant PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
dct_set_warnings(bench_plant)
