#pragma once
// Helpers shared by the io tests.
#include <unistd.h>

#include <filesystem>
#include <string>

namespace cellguard::test {

// A fresh, empty folder under the system temp dir, unique per test process.
inline std::filesystem::path fresh_temp_dir(const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() / ("cellguard_io_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

inline std::filesystem::path shared_depth_dir() { return std::filesystem::path(CELLGUARD_SHARED_DIR) / "data" / "depth"; }

}  // namespace cellguard::test
