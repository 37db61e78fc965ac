# firmware/isotp: ISO 15765-2 (ISO-TP) on classic CAN, normal addressing (library dct_isotp,
# included as "dct/isotp/..."): the N_PDU codec (pdu.cpp, pure functions over bytes) and the
# connection state machine (link.hpp, a template over its buffer sizes). Freestanding C++17
# like the rest of firmware/ (docs/diagnostics.md, "ISO-TP").

dct_firmware_library(dct_isotp SOURCES src/pdu.cpp)
