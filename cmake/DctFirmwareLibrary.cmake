# dct_firmware_library(<name> [OPTIMIZE_FOR_SPEED] SOURCES <src>...): a static library of
# firmware code, built like the rest of firmware/: freestanding C++17 with no heap, exceptions,
# RTTI or thread-safe statics, public headers in ./include (included as "dct/<module>/..."),
# the project's warnings. In cross builds each object also writes its stack-usage call graph
# (-fcallgraph-info=su), so the library's frames count in the images' worst-case stack figure.
# OPTIMIZE_FOR_SPEED compiles the library at -O2 inside the -Os images (hot inner loops).

# The code-generation flags of every firmware translation unit.
set(DCT_FIRMWARE_FLAGS -fno-exceptions -fno-rtti -ffreestanding -fno-threadsafe-statics)

function(dct_firmware_library name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "OPTIMIZE_FOR_SPEED" "" "SOURCES")
  if(NOT arg_SOURCES OR arg_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "dct_firmware_library(${name}): give SOURCES (got: ${ARGN})")
  endif()
  add_library(${name} STATIC ${arg_SOURCES})
  target_include_directories(${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_compile_features(${name} PUBLIC cxx_std_17)
  set_target_properties(${name} PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON
                                           CXX_EXTENSIONS OFF)
  target_compile_options(${name} PRIVATE ${DCT_FIRMWARE_FLAGS})
  if(CMAKE_CROSSCOMPILING)
    target_compile_options(${name} PRIVATE -fcallgraph-info=su)
    if(arg_OPTIMIZE_FOR_SPEED)
      target_compile_options(${name} PRIVATE -O2)
    endif()
  endif()
  dct_set_warnings(${name})
endfunction()
