#pragma once
// The mcu tests' scratch files (records, instruction counts): one folder per process, because
// ctest -j runs this suite's tests as parallel processes, removed when the process ends, so a
// user who runs mcu_test by hand (docs/porting.md) leaves nothing in the temporary folder.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <system_error>

namespace dct::mcu_test {

inline std::string ScratchPath(const std::string& name) {
  struct Folder {
    std::filesystem::path path;
    Folder()
        : path(std::filesystem::path(::testing::TempDir()) / ("mcu_" + std::to_string(getpid()))) {
      std::filesystem::create_directories(path);
    }
    ~Folder() {
      std::error_code ignored;  // nothing to report at exit
      std::filesystem::remove_all(path, ignored);
    }
  };
  static const Folder folder;
  return (folder.path / name).string();
}

}  // namespace dct::mcu_test
