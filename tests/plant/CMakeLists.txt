# tests/plant: physics checks of the plant (label plant) and its benchmark (not a ctest test).
dct_add_gtest(plant_test plant
  SOURCES
    convergence_test.cpp
    energy_test.cpp
    hydraulics_test.cpp
    stick_slip_test.cpp
  LIBS dct_plant)
target_include_directories(plant_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

add_executable(bench_plant bench_plant.cpp)
target_link_libraries(bench_plant PRIVATE dct_plant benchmark::benchmark)
target_include_directories(bench_plant PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
dct_set_warnings(bench_plant)
