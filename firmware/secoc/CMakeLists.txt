# firmware/secoc: SecOC-style authentication of CAN PDUs (library dct_secoc, included as
# "dct/secoc/..."): truncated AES-CMAC over Data ID, payload and freshness value, freshness
# counters with AUTOSAR's reconstruction from the truncated value, and the per-node key file.
# Freestanding C++17 like the rest of firmware/ (docs/secoc.md).

dct_firmware_library(dct_secoc SOURCES src/secured_pdu.cpp src/key_file.cpp src/secured_frame.cpp
                                         src/key_store.cpp)
target_link_libraries(dct_secoc PUBLIC dct_crypto dct_catalogue dct_hal dct_bytes)
