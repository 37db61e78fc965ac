# One warning policy for every target of the project.
# DCT_WERROR turns warnings into errors (CI and the presets set it).
option(DCT_WERROR "Treat compiler warnings as errors" OFF)

function(dct_set_warnings target)
  target_compile_options(${target} PRIVATE
    -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wsign-conversion
    -Wdouble-promotion -Wnon-virtual-dtor -Wold-style-cast -Wcast-align
    -Wnull-dereference -Wimplicit-fallthrough)
  if(DCT_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
