#pragma once
// Shared by the core config tests: a minimal valid workcell (the testbed's 176 x 144 px range
// camera over a 2 m x 2 m x 2 m volume) and the helpers that edit and load it.
#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <string>

#include "core/config_error.hpp"
#include "core/workcell_config.hpp"

namespace cellguard::config_test {

inline constexpr const char* kMinimalWorkcell = R"(version: 1
name: test
bounds_m: {min: [-1, -1, 0], max: [1, 1, 2]}
voxel_size_m: 0.05
sensors:
  - id: cam
    modality: range
    resolution: {width_px: 176, height_px: 144}
    intrinsics: {fx: 220, fy: 231, cx: 87.5, cy: 71.5}
    T_world_sensor: {translation_m: [0, 0, 2], rpy_rad: [3.14159, 0, 0]}
)";

// s with the first `from` replaced by `to` (a test failure if `from` is absent).
inline std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto pos = s.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  if (pos != std::string::npos) s.replace(pos, from.size(), to);
  return s;
}

// The ConfigError message f throws, or "(no error)".
inline std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

// The message of loading `yaml` as the workcell file "workcell.yaml".
inline std::string workcell_error(const std::string& yaml) {
  return error_of([&] { load_workcell_text(yaml, "workcell.yaml", std::filesystem::temp_directory_path()); });
}

}  // namespace cellguard::config_test
