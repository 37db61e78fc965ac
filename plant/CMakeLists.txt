# plant/: the powertrain and hydraulics model (see docs/plant-model.md).
add_library(dct_plant_io INTERFACE)
target_include_directories(dct_plant_io INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
