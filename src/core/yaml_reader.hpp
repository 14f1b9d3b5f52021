#pragma once
// Strict YAML reading shared by every config format (workcell, scenario, recording).
// Each value knows its file and key path, so errors read
//   workcell.yaml: sensors[2].intrinsics.fx: expected a number > 0, got -3
// and MapReader::finish() rejects unknown keys with a did-you-mean hint.
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <filesystem>
#include <memory>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/config_error.hpp"
#include "core/geometry.hpp"

namespace cellguard {

// Positions in configs (poses, bounds, objects) must lie within this distance of the
// origin; anything farther is a units or typing mistake (and would overflow grid maths).
inline constexpr double kMaxCoordinate_m = 1000.0;

class YamlValue {
 public:
  YamlValue(YAML::Node node, std::shared_ptr<const std::string> file, std::string path);

  const std::string& path() const { return path_; }
  const std::string& file() const { return *file_; }
  const YAML::Node& node() const { return node_; }
  bool is_map() const { return node_.IsMap(); }
  bool is_sequence() const { return node_.IsSequence(); }
  bool is_scalar() const { return node_.IsScalar(); }

  // "file: path: message"
  [[noreturn]] void fail(std::string_view message) const;
  // "file: path: expected <expected>, got <what this value is>"
  [[noreturn]] void fail_expected(std::string_view expected) const;
  std::string describe() const;  // the scalar's text, "a map", "a list of N items", "nothing"

  double number() const;                           // any finite number
  double positive() const;                         // > 0
  double non_negative() const;                     // >= 0
  double number_in(double lo, double hi) const;    // lo <= x <= hi
  int integer() const;
  int integer_at_least(int lo) const;
  int integer_in(int lo, int hi) const;            // lo <= x <= hi
  bool boolean() const;
  std::string string() const;                      // a non-empty scalar
  std::string one_of(const std::vector<std::string>& choices) const;
  std::vector<double> numbers() const;             // a list of numbers
  std::vector<double> numbers(size_t n) const;     // exactly n numbers
  Vec3d vec3() const;
  // Three coordinates, each within +-kMaxCoordinate_m: a place in a workcell, not a typo.
  Vec3d position() const;
  std::vector<YamlValue> items() const;            // elements of a list: path[i]
  // A file path; relative ones resolve against base_dir; "${shared}" expands to shared_dir().
  std::filesystem::path path_value(const std::filesystem::path& base_dir) const;

  // Pose from {translation_m, rpy_rad} | {translation_m, quaternion_wxyz} |
  // {position_m, look_at_m[, up]} | {matrix: 4x4 rows}. Rejects non-rigid matrices.
  Pose3d pose() const;

 private:
  YAML::Node node_;
  std::shared_ptr<const std::string> file_;
  std::string path_;
};

// Reads a map key by key and remembers what was read; finish() rejects the rest.
class MapReader {
 public:
  explicit MapReader(const YamlValue& value);  // fails unless value is a map
  // A missing key names an unread key of this map that looks like a typo of it.
  YamlValue required(std::string_view key);
  // "missing required key: a or b" when a map needs one of several keys and has none; with
  // the typo hint of the first of them that has a near-miss unread key.
  [[noreturn]] void fail_missing_one_of(std::initializer_list<std::string_view> keys) const;
  std::optional<YamlValue> optional(std::string_view key);
  bool has(std::string_view key) const;
  void finish() const;  // throws on the first unknown key, with a did-you-mean hint
  const YamlValue& value() const { return value_; }

 private:
  YamlValue value_;
  std::vector<std::string> known_;
};

// Configs are a few KiB; the cap keeps a mistaken path (a log, a device, a pipe) from eating
// memory or hanging the start-up.
inline constexpr std::uintmax_t kMaxConfigFileBytes = std::uintmax_t{4} << 20;  // 4 MiB

// Parses text (syntax errors become ConfigError "file:line:col: ..."). A key given twice in one
// map, or a second YAML document, is a ConfigError too: yaml-cpp would silently keep only one.
YamlValue parse_yaml(std::string_view text, std::string_view source_name);
// The whole file as text. It must be a regular file (after symlinks) of at most
// kMaxConfigFileBytes; anything else is a ConfigError naming the file and the problem.
std::string read_config_file(const std::filesystem::path& file);
// Reads and parses a file, with the errors of both.
YamlValue parse_yaml_file(const std::filesystem::path& file);

size_t edit_distance(std::string_view a, std::string_view b);

}  // namespace cellguard
