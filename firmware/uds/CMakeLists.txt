# firmware/uds: the ISO 14229-1 (UDS) server (library dct_uds, included as "dct/uds/..."):
# services, the fault memory (DTC table and status bits), SecurityAccess and the DIDs, over
# bytes (no HAL). Freestanding C++17 like the rest of firmware/ (docs/diagnostics.md).

add_library(dct_uds STATIC src/server.cpp src/dtc_memory.cpp src/security.cpp
                           src/data_identifiers.cpp)
target_include_directories(dct_uds PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(dct_uds PUBLIC cxx_std_17)
set_target_properties(dct_uds PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON
                                         CXX_EXTENSIONS OFF)
target_compile_options(dct_uds PRIVATE -fno-exceptions -fno-rtti -ffreestanding
                                       -fno-threadsafe-statics)
if(CMAKE_CROSSCOMPILING)
  target_compile_options(dct_uds PRIVATE -fcallgraph-info=su)
endif()
dct_set_warnings(dct_uds)
