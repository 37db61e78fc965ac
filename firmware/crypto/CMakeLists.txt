# firmware/crypto: AES-128 (FIPS-197) and AES-CMAC (RFC 4493) for the firmware, library
# dct_crypto, included as "dct/crypto/...". Freestanding C++17 like the rest of firmware/: no
# heap, no exceptions, no RTTI, no OS, only <cstddef>/<cstdint>. Built for the host and for
# every Cortex-M image (the cross build adds it through firmware/CMakeLists.txt).

# Speed over size for this library alone (the images are MinSizeRel, -Os): see docs/secoc.md.
dct_firmware_library(dct_crypto OPTIMIZE_FOR_SPEED SOURCES src/aes128.cpp src/cmac.cpp)
