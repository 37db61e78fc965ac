# plant/: the powertrain and hydraulics model (see docs/plant-model.md).
add_library(dct_plant_io INTERFACE)
target_include_directories(dct_plant_io INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)

# The scenario profile type and its TOML reader, used by the scenario model (sil/core) and the
# plant's inputs (no Eigen: the SIL core links it without the plant model).
add_library(dct_plant_profile STATIC src/profile.cpp src/profile_toml.cpp)
target_link_libraries(dct_plant_profile PUBLIC dct_plant_io tomlplusplus::tomlplusplus)
target_compile_features(dct_plant_profile PUBLIC cxx_std_20)
dct_set_warnings(dct_plant_profile)

add_library(dct_plant
  src/engine.cpp
  src/hydraulic_circuit.cpp
  src/linear_model.cpp
  src/hill_hold.cpp
  src/mechanics.cpp
  src/param_table.cpp
  src/params.cpp
  src/params_toml.cpp
  src/plant.cpp
  src/variation.cpp
)
target_include_directories(dct_plant PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(dct_plant PUBLIC dct_plant_io Eigen3::Eigen tomlplusplus::tomlplusplus)
target_compile_features(dct_plant PUBLIC cxx_std_20)
dct_set_warnings(dct_plant)

# The plant alone from a scenario file (dct-plant-sim) is a bench tool: sil/CMakeLists.txt.
