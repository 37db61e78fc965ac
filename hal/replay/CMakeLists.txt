# hal/replay: the replay record (format, streaming reader, replay Board; freestanding, used
# on the target) and, in host builds, the recorder that writes it.
add_library(dct_replay INTERFACE)
target_include_directories(dct_replay INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(dct_replay INTERFACE dct_hal)

if(NOT CMAKE_CROSSCOMPILING)
  add_library(dct_replay_host STATIC host/src/recorder.cpp host/src/record_file.cpp)
  target_include_directories(dct_replay_host PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/host/include)
  target_link_libraries(dct_replay_host PUBLIC dct_replay)
  dct_set_warnings(dct_replay_host)
endif()
