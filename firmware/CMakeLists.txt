# firmware/: the TCU application (filled in by the firmware work; see issue 3).

# Board support for microcontroller targets (cross builds only).
if(CMAKE_CROSSCOMPILING AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/boards/CMakeLists.txt)
  add_subdirectory(boards)
endif()
