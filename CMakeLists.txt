# DCT launch-control TCU and its plant.
#
# Host build (default): everything, with tests and benchmarks.
# Cross build (-DCMAKE_TOOLCHAIN_FILE=cmake/toolchain-arm-none-eabi.cmake): only what a
# microcontroller gets: the HAL interfaces, the CAN message catalogue and the firmware.
cmake_minimum_required(VERSION 3.25)
project(dct_tcu VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(DctWarnings)
include(DctFirmwareLibrary)

if(CMAKE_CROSSCOMPILING)
  add_subdirectory(hal)
  add_subdirectory(firmware)
  return()
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(Threads REQUIRED)

enable_testing()

add_subdirectory(hal)
add_subdirectory(firmware)
add_subdirectory(plant)
add_subdirectory(sil)
add_subdirectory(tests)
