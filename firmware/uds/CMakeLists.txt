# firmware/uds: the ISO 14229-1 (UDS) server (library dct_uds, included as "dct/uds/..."):
# services, the fault memory (DTC table and status bits), SecurityAccess and the DIDs, over
# bytes (no HAL). Freestanding C++17 like the rest of firmware/ (docs/diagnostics.md).

dct_firmware_library(dct_uds SOURCES src/server.cpp src/dtc_memory.cpp src/security.cpp
                     src/data_identifiers.cpp)
