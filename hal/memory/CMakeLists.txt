# hal/memory: in-memory HAL backends for host tests (header-only, allocation-free).
add_library(dct_hal_memory INTERFACE)
target_include_directories(dct_hal_memory INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(dct_hal_memory INTERFACE dct_hal)
target_compile_features(dct_hal_memory INTERFACE cxx_std_17)
