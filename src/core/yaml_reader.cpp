#include "core/yaml_reader.hpp"

#include <fmt/format.h>
#include <yaml-cpp/eventhandler.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <unordered_map>

#include "core/workcell_config.hpp"

namespace cellguard {

namespace {

std::string join_path(const std::string& parent, std::string_view key) {
  return parent.empty() ? std::string(key) : parent + "." + std::string(key);
}

bool parse_double(const std::string& s, double& out) {
  if (s.empty()) return false;
  char* end = nullptr;
  out = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size();
}

// Rejects a key given twice in one map. It walks the parser's events, not the loaded tree:
// yaml-cpp keeps both pairs in the tree and node[key] answers the first, so an override
// appended at the end of a block would be ignored; and an alias in the tree may point at
// its own ancestor (a tree walk could loop), whereas here an alias is a single event.
class DuplicateKeyCheck : public YAML::EventHandler {
 public:
  explicit DuplicateKeyCheck(std::string_view source) : source_(source) {}
  int document_line() const { return document_line_; }
  bool has_content() const { return has_content_; }  // more than an empty document

  void OnDocumentStart(const YAML::Mark& mark) override { document_line_ = mark.line + 1; }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {
    if (!levels_.empty()) place(nullptr, {});  // a null document is empty
  }
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override { place(nullptr, {}); }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t, const std::string& value) override {
    place(&value, mark);
  }
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    open(false);
  }
  void OnSequenceEnd() override { levels_.pop_back(); }
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    open(true);
  }
  void OnMapEnd() override { levels_.pop_back(); }

 private:
  struct Level {
    bool is_map = false;
    std::string path;        // key path, as YamlValue::path() spells it
    size_t next_item = 0;    // sequences: index of the next item
    bool at_key = true;      // maps: the next node is a key
    std::string key;         // maps: the key of the value that comes next
    std::unordered_map<std::string, YAML::Mark> key_marks;  // maps: where each key is
  };

  void open(bool is_map) {
    Level level;
    level.is_map = is_map;
    level.path = place(nullptr, {});
    levels_.push_back(std::move(level));
  }

  // Puts a node that starts now into its parent and returns the node's key path.
  // `scalar` is the node's text when it is a scalar (only scalar keys are compared).
  std::string place(const std::string* scalar, const YAML::Mark& mark) {
    has_content_ = true;
    if (levels_.empty()) return "";
    Level& parent = levels_.back();
    if (!parent.is_map) return fmt::format("{}[{}]", parent.path, parent.next_item++);
    if (!parent.at_key) {
      parent.at_key = true;
      return join_path(parent.path, parent.key);
    }
    parent.at_key = false;
    parent.key = scalar ? *scalar : std::string();
    if (scalar) check_new_key(parent, mark);
    return parent.path;
  }

  // Line and column, because two keys of a flow map ({fx: 1, fx: 2}) share a line.
  static std::string where(const YAML::Mark& mark) {
    return fmt::format("line {}, column {}", mark.line + 1, mark.column + 1);
  }

  void check_new_key(Level& map, const YAML::Mark& mark) const {
    const auto [first, fresh] = map.key_marks.emplace(map.key, mark);
    if (fresh) return;
    throw ConfigError(fmt::format("{}: {}: duplicate key (first at {}; again at {}); give each key once", source_,
                                  join_path(map.path, map.key), where(first->second), where(mark)));
  }

  std::string source_;
  std::vector<Level> levels_;
  int document_line_ = 0;
  bool has_content_ = false;
};

// Duplicate keys, and a second document with content (YAML::Load reads only the first, so
// the rest of the file would be ignored). Parser errors propagate as YAML::Exception.
void check_structure(const std::string& text, std::string_view source_name) {
  std::istringstream in(text);
  YAML::Parser parser(in);
  DuplicateKeyCheck first(source_name);
  if (!parser.HandleNextDocument(first)) return;
  while (true) {
    DuplicateKeyCheck next(source_name);
    if (!parser.HandleNextDocument(next)) return;
    if (next.has_content())
      throw ConfigError(fmt::format("{}:{}: another YAML document ('---') starts here; a config file holds one",
                                    source_name, next.document_line()));
  }
}

// " (is 'voxel_sise_m' on line 12 a typo of it?)" when an unread key of `map` is within a
// small edit distance of the missing `key`, else "". Stricter than finish()'s did-you-mean
// (distance <= len/3, at least 1), because the candidate may be a real key read later.
std::string typo_hint(const YAML::Node& map, std::string_view key, const std::vector<std::string>& known) {
  std::string best;
  int best_line = 0;
  size_t best_d = std::max<size_t>(1, key.size() / 3) + 1;
  for (const auto& kv : map) {
    const std::string k = kv.first.Scalar();
    if (std::find(known.begin(), known.end(), k) != known.end()) continue;
    const size_t d = edit_distance(k, key);
    if (d < best_d) best_d = d, best = k, best_line = kv.first.Mark().line + 1;
  }
  return best.empty() ? "" : fmt::format(" (is '{}' on line {} a typo of it?)", best, best_line);
}

std::string_view file_kind(std::filesystem::file_type type) {
  using std::filesystem::file_type;
  switch (type) {
    case file_type::directory: return "a directory";
    case file_type::fifo: return "a FIFO (named pipe)";
    case file_type::character: return "a character device";
    case file_type::block: return "a block device";
    case file_type::socket: return "a socket";
    default: return "not a regular file";
  }
}

// Checked before opening: opening a FIFO blocks until a writer comes, and a device such as
// /dev/zero never ends. status() follows symlinks, so a link to a device is caught too.
void require_regular_file(const std::filesystem::path& file) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(file, ec);
  if (st.type() == fs::file_type::not_found)
    throw ConfigError(fmt::format("{}: cannot open file (no such file)", file.string()));
  if (ec) throw ConfigError(fmt::format("{}: cannot open file ({})", file.string(), ec.message()));
  if (st.type() == fs::file_type::regular) return;
  throw ConfigError(fmt::format("{}: is {}, expected a YAML config file", file.string(), file_kind(st.type())));
}

// `how_big` is "is 5000000 bytes, more" or, when the size is not known, "holds more".
[[noreturn]] void fail_too_large(const std::filesystem::path& file, std::string_view how_big) {
  throw ConfigError(fmt::format("{}: {} than the {} MiB a config file may have", file.string(), how_big,
                                kMaxConfigFileBytes >> 20));
}

// Reads at most the cap even when the size on disk said less (a file still growing, or one
// like /proc's that reports size 0).
std::string read_capped(std::ifstream& in, const std::filesystem::path& file) {
  std::string text;
  char chunk[1 << 16];
  while (in.read(chunk, sizeof chunk) || in.gcount() > 0) {
    text.append(chunk, size_t(in.gcount()));
    if (text.size() > kMaxConfigFileBytes) fail_too_large(file, "holds more");
  }
  if (in.bad()) throw ConfigError(fmt::format("{}: read error", file.string()));
  return text;
}

}  // namespace

size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

YamlValue::YamlValue(YAML::Node node, std::shared_ptr<const std::string> file, std::string path)
    : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)) {}

void YamlValue::fail(std::string_view message) const {
  if (path_.empty()) throw ConfigError(fmt::format("{}: {}", *file_, message));
  throw ConfigError(fmt::format("{}: {}: {}", *file_, path_, message));
}

void YamlValue::fail_expected(std::string_view expected) const {
  fail(fmt::format("expected {}, got {}", expected, describe()));
}

std::string YamlValue::describe() const {
  if (!node_.IsDefined() || node_.IsNull()) return "nothing";
  if (node_.IsMap()) return "a map";
  if (node_.IsSequence()) return node_.size() == 1 ? "a list of 1 item" : fmt::format("a list of {} items", node_.size());
  const std::string s = node_.Scalar();
  return s.empty() ? "an empty string" : s;
}

double YamlValue::number() const {
  double v = 0;
  if (!node_.IsScalar() || !parse_double(node_.Scalar(), v) || !std::isfinite(v))
    fail_expected("a number");
  return v;
}

double YamlValue::positive() const {
  double v = 0;
  if (!node_.IsScalar() || !parse_double(node_.Scalar(), v) || !std::isfinite(v) || !(v > 0))
    fail_expected("a number > 0");
  return v;
}

double YamlValue::non_negative() const {
  double v = 0;
  if (!node_.IsScalar() || !parse_double(node_.Scalar(), v) || !std::isfinite(v) || v < 0)
    fail_expected("a number >= 0");
  return v;
}

double YamlValue::number_in(double lo, double hi) const {
  double v = 0;
  if (!node_.IsScalar() || !parse_double(node_.Scalar(), v) || !std::isfinite(v) || v < lo || v > hi)
    fail_expected(fmt::format("a number in [{}, {}]", lo, hi));
  return v;
}

int YamlValue::integer() const {
  double v = 0;
  if (!node_.IsScalar() || !parse_double(node_.Scalar(), v) || v != std::floor(v) ||
      std::abs(v) > 2e9)
    fail_expected("an integer");
  return int(v);
}

int YamlValue::integer_at_least(int lo) const {
  double v = 0;
  if (!node_.IsScalar() || !parse_double(node_.Scalar(), v) || v != std::floor(v) || v < lo ||
      v > 2e9)
    fail_expected(fmt::format("an integer >= {}", lo));
  return int(v);
}

int YamlValue::integer_in(int lo, int hi) const {
  double v = 0;
  if (!node_.IsScalar() || !parse_double(node_.Scalar(), v) || v != std::floor(v) || v < lo || v > hi)
    fail_expected(fmt::format("an integer in [{}, {}]", lo, hi));
  return int(v);
}

bool YamlValue::boolean() const {
  if (node_.IsScalar()) {
    const std::string& s = node_.Scalar();
    if (s == "true") return true;
    if (s == "false") return false;
  }
  fail_expected("true or false");
}

std::string YamlValue::string() const {
  if (!node_.IsScalar() || node_.Scalar().empty()) fail_expected("a non-empty string");
  return node_.Scalar();
}

std::string YamlValue::one_of(const std::vector<std::string>& choices) const {
  std::string list;
  for (size_t i = 0; i < choices.size(); ++i)
    list += (i ? (i + 1 == choices.size() ? " or " : ", ") : "") + ("'" + choices[i] + "'");
  if (!node_.IsScalar()) fail_expected("one of " + list);
  const std::string s = node_.Scalar();
  if (std::find(choices.begin(), choices.end(), s) == choices.end()) fail_expected("one of " + list);
  return s;
}

std::vector<YamlValue> YamlValue::items() const {
  if (!node_.IsSequence()) fail_expected("a list");
  std::vector<YamlValue> out;
  for (size_t i = 0; i < node_.size(); ++i)
    out.emplace_back(node_[i], file_, fmt::format("{}[{}]", path_, i));
  return out;
}

std::vector<double> YamlValue::numbers() const {
  if (!node_.IsSequence()) fail_expected("a list of numbers");
  std::vector<double> out;
  for (const auto& item : items()) out.push_back(item.number());
  return out;
}

std::vector<double> YamlValue::numbers(size_t n) const {
  if (!node_.IsSequence() || node_.size() != n) fail_expected(fmt::format("a list of {} numbers", n));
  return numbers();
}

Vec3d YamlValue::vec3() const {
  const auto v = numbers(3);
  return {v[0], v[1], v[2]};
}

Vec3d YamlValue::position() const {
  const Vec3d p = vec3();
  if (p.cwiseAbs().maxCoeff() > kMaxCoordinate_m)
    fail(fmt::format("expected three coordinates within +-{} m, got [{}, {}, {}]", kMaxCoordinate_m, p.x(), p.y(), p.z()));
  return p;
}

std::filesystem::path YamlValue::path_value(const std::filesystem::path& base_dir) const {
  std::string s = string();
  const std::string token = "${shared}";
  if (const auto pos = s.find(token); pos != std::string::npos)
    s.replace(pos, token.size(), shared_dir().string());
  std::filesystem::path p(s);
  if (p.is_relative()) p = base_dir / p;
  return p.lexically_normal();
}

Pose3d YamlValue::pose() const {
  MapReader m(*this);
  Pose3d T = Pose3d::Identity();
  if (auto mat = m.optional("matrix")) {
    const auto rows = mat->items();
    if (rows.size() != 4) mat->fail_expected("a 4x4 matrix (4 rows of 4 numbers)");
    Mat4d M;
    for (int r = 0; r < 4; ++r) {
      const auto row = rows[size_t(r)].numbers(4);
      for (int c = 0; c < 4; ++c) M(r, c) = row[size_t(c)];
    }
    if (!is_rigid_transform(M, 1e-4))
      mat->fail("expected a rigid transform (orthonormal rotation, det +1, last row 0 0 0 1), got a matrix that is not");
    if (M.block<3, 1>(0, 3).cwiseAbs().maxCoeff() > kMaxCoordinate_m)
      mat->fail(fmt::format("expected a translation within +-{} m", kMaxCoordinate_m));
    T.matrix() = M;
    // Re-orthonormalise the tolerated rounding so downstream math sees an exact rotation.
    Eigen::JacobiSVD<Mat3d> svd(T.linear(), Eigen::ComputeFullU | Eigen::ComputeFullV);
    T.linear() = svd.matrixU() * svd.matrixV().transpose();
  } else if (auto pos = m.optional("position_m")) {
    const Vec3d eye = pos->position();
    auto target = m.required("look_at_m");
    const Vec3d at = target.position();
    Vec3d up = Vec3d::UnitZ();
    if (auto u = m.optional("up")) up = u->vec3();
    try {
      T = look_at(eye, at, up);
    } catch (const std::invalid_argument& e) {
      target.fail(fmt::format("expected a point different from position_m and not straight along 'up', got {}", target.describe()));
    }
  } else {
    auto t = m.required("translation_m");
    T.translation() = t.position();
    if (auto rpy = m.optional("rpy_rad")) {
      T.linear() = rotation_from_rpy(rpy->vec3());
    } else if (auto q = m.optional("quaternion_wxyz")) {
      const auto v = q->numbers(4);
      Eigen::Quaterniond quat(v[0], v[1], v[2], v[3]);
      const double n = quat.norm();
      if (std::abs(n - 1.0) > 1e-3) q->fail(fmt::format("expected a unit quaternion, got norm {:.6g}", n));
      T.linear() = quat.normalized().toRotationMatrix();
    }
  }
  m.finish();
  return T;
}

MapReader::MapReader(const YamlValue& value) : value_(value) {
  if (!value.is_map()) value.fail_expected("a map");
}

bool MapReader::has(std::string_view key) const {
  return bool(value_.node()[std::string(key)]);
}

YamlValue MapReader::required(std::string_view key) {
  known_.emplace_back(key);
  const YAML::Node child = value_.node()[std::string(key)];
  YamlValue v(child, std::make_shared<const std::string>(value_.file()), join_path(value_.path(), key));
  if (!child) v.fail("missing required key" + typo_hint(value_.node(), key, known_));
  return v;
}

void MapReader::fail_missing_one_of(std::initializer_list<std::string_view> keys) const {
  std::string names, hint;
  for (const auto key : keys) {
    names += (names.empty() ? "" : " or ") + std::string(key);
    if (hint.empty()) hint = typo_hint(value_.node(), key, known_);
  }
  value_.fail("missing required key: " + names + hint);
}

std::optional<YamlValue> MapReader::optional(std::string_view key) {
  known_.emplace_back(key);
  const YAML::Node child = value_.node()[std::string(key)];
  if (!child) return std::nullopt;
  return YamlValue(child, std::make_shared<const std::string>(value_.file()), join_path(value_.path(), key));
}

void MapReader::finish() const {
  for (const auto& kv : value_.node()) {
    const std::string key = kv.first.Scalar();
    if (std::find(known_.begin(), known_.end(), key) != known_.end()) continue;
    std::string best;
    size_t best_d = 1000;
    for (const auto& k : known_) {
      const size_t d = edit_distance(key, k);
      if (d < best_d) best_d = d, best = k;
    }
    YamlValue v(kv.second, std::make_shared<const std::string>(value_.file()), join_path(value_.path(), key));
    if (!best.empty() && best_d <= std::max<size_t>(2, key.size() / 3))
      v.fail(fmt::format("unknown key (did you mean '{}'?)", best));
    v.fail("unknown key");
  }
}

YamlValue parse_yaml(std::string_view text, std::string_view source_name) {
  auto file = std::make_shared<const std::string>(source_name);
  try {
    const std::string text_copy(text);
    check_structure(text_copy, source_name);
    return YamlValue(YAML::Load(text_copy), file, "");
  } catch (const YAML::Exception& e) {
    throw ConfigError(fmt::format("{}:{}:{}: YAML syntax error: {}", source_name, e.mark.line + 1,
                                  e.mark.column + 1, e.msg));
  }
}

std::string read_config_file(const std::filesystem::path& file) {
  require_regular_file(file);
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(file, ec);
  if (!ec && size > kMaxConfigFileBytes) fail_too_large(file, fmt::format("is {} bytes, more", size));
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ConfigError(fmt::format("{}: cannot open file", file.string()));
  return read_capped(in, file);
}

YamlValue parse_yaml_file(const std::filesystem::path& file) { return parse_yaml(read_config_file(file), file.string()); }

}  // namespace cellguard
