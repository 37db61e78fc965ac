# firmware/isotp: ISO 15765-2 (ISO-TP) on classic CAN, normal addressing (library dct_isotp,
# included as "dct/isotp/..."): the N_PDU codec (pdu.cpp, pure functions over bytes) and the
# connection state machine (link.hpp, a template over its buffer sizes). Freestanding C++17
# like the rest of firmware/ (docs/diagnostics.md, "ISO-TP").

add_library(dct_isotp STATIC src/pdu.cpp)
target_include_directories(dct_isotp PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(dct_isotp PUBLIC cxx_std_17)
set_target_properties(dct_isotp PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON
                                           CXX_EXTENSIONS OFF)
target_compile_options(dct_isotp PRIVATE -fno-exceptions -fno-rtti -ffreestanding
                                         -fno-threadsafe-statics)
if(CMAKE_CROSSCOMPILING)
  target_compile_options(dct_isotp PRIVATE -fcallgraph-info=su)
endif()
dct_set_warnings(dct_isotp)
