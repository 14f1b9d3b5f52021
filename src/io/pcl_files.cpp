#include "io/pcl_files.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>

#include "core/config_error.hpp"

namespace cellguard::io {

namespace {

std::string read_all(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ConfigError(fmt::format("{}: cannot open file", file.string()));
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct PcdField {
  std::string name;
  int size = 4;
  char type = 'F';
  int count = 1;
};

struct PcdHeader {
  std::vector<PcdField> fields;
  int width = 0, height = 1;
  int64_t points = -1;
  std::string data;
  size_t data_offset = 0;  // first byte after the DATA line
};

std::vector<std::string> words(const std::string& line) {
  std::istringstream ss(line);
  std::vector<std::string> out;
  for (std::string w; ss >> w;) out.push_back(w);
  return out;
}

int to_int(const std::string& s, const std::filesystem::path& file, std::string_view key) {
  int v = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (r.ec != std::errc() || r.ptr != s.data() + s.size() || v < 0)
    throw ConfigError(fmt::format("{}: PCD header {}: expected a non-negative integer, got '{}'", file.string(), key, s));
  return v;
}

PcdHeader parse_header(const std::string& text, const std::filesystem::path& file) {
  PcdHeader h;
  size_t pos = 0;
  while (pos < text.size()) {
    const size_t eol = text.find('\n', pos);
    if (eol == std::string::npos) break;
    const std::string line = text.substr(pos, eol - pos);
    pos = eol + 1;
    const auto w = words(line);
    if (w.empty() || w[0][0] == '#') continue;
    const std::string& key = w[0];
    const std::vector<std::string> rest(w.begin() + 1, w.end());
    if (key == "FIELDS") {
      for (const auto& n : rest) h.fields.push_back({n});
    } else if (key == "SIZE" || key == "TYPE" || key == "COUNT") {
      if (rest.size() != h.fields.size())
        throw ConfigError(fmt::format("{}: PCD header {}: expected {} entries (one per field), got {}", file.string(),
                                      key, h.fields.size(), rest.size()));
      for (size_t i = 0; i < rest.size(); ++i) {
        if (key == "SIZE") h.fields[i].size = to_int(rest[i], file, key);
        if (key == "COUNT") h.fields[i].count = to_int(rest[i], file, key);
        if (key == "TYPE") h.fields[i].type = rest[i].empty() ? '?' : rest[i][0];
      }
    } else if (key == "WIDTH" && rest.size() == 1) {
      h.width = to_int(rest[0], file, key);
    } else if (key == "HEIGHT" && rest.size() == 1) {
      h.height = to_int(rest[0], file, key);
    } else if (key == "POINTS" && rest.size() == 1) {
      h.points = to_int(rest[0], file, key);
    } else if (key == "DATA" && rest.size() == 1) {
      h.data = rest[0];
      h.data_offset = pos;
      break;
    }
  }
  if (h.data.empty()) throw ConfigError(fmt::format("{}: PCD header: missing DATA line", file.string()));
  if (h.points < 0) h.points = int64_t(h.width) * h.height;
  if (h.points != int64_t(h.width) * h.height)
    throw ConfigError(fmt::format("{}: PCD header: POINTS {} != WIDTH x HEIGHT {} x {}", file.string(), h.points,
                                  h.width, h.height));
  return h;
}

// LZF (liblzf) decompression, as PCL's binary_compressed uses. Bounds-checked: corrupt
// input is an error, never an out-of-range access.
std::vector<unsigned char> lzf_decompress(const unsigned char* in, size_t in_len, size_t out_len,
                                          const std::filesystem::path& file) {
  std::vector<unsigned char> out(out_len);
  size_t ip = 0, op = 0;
  auto corrupt = [&] { return ConfigError(fmt::format("{}: PCD binary_compressed data is corrupt", file.string())); };
  while (ip < in_len) {
    const unsigned ctrl = in[ip++];
    if (ctrl < 32) {  // literal run of ctrl + 1 bytes
      const size_t n = ctrl + 1;
      if (ip + n > in_len || op + n > out_len) throw corrupt();
      std::memcpy(&out[op], &in[ip], n);
      ip += n, op += n;
      continue;
    }
    size_t len = ctrl >> 5;  // back reference
    if (len == 7) {
      if (ip >= in_len) throw corrupt();
      len += in[ip++];
    }
    if (ip >= in_len) throw corrupt();
    const size_t back = ((ctrl & 0x1f) << 8) + in[ip++] + 1;
    len += 2;
    if (back > op || op + len > out_len) throw corrupt();
    for (size_t i = 0; i < len; ++i, ++op) out[op] = out[op - back];  // may overlap
  }
  if (op != out_len) throw corrupt();
  return out;
}

struct XyzOffsets {
  int field[3] = {-1, -1, -1};
};

XyzOffsets find_xyz(const PcdHeader& h, const std::filesystem::path& file) {
  XyzOffsets o;
  for (size_t i = 0; i < h.fields.size(); ++i)
    for (int a = 0; a < 3; ++a)
      if (h.fields[i].name == std::string(1, "xyz"[a])) o.field[a] = int(i);
  for (int a = 0; a < 3; ++a) {
    if (o.field[a] < 0) throw ConfigError(fmt::format("{}: PCD: no field '{}'", file.string(), "xyz"[a]));
    const PcdField& f = h.fields[size_t(o.field[a])];
    if (f.type != 'F' || f.size != 4 || f.count != 1)
      throw ConfigError(fmt::format("{}: PCD field {}: expected TYPE F SIZE 4 COUNT 1, got TYPE {} SIZE {} COUNT {}",
                                    file.string(), f.name, f.type, f.size, f.count));
  }
  return o;
}

void read_ascii(const std::string& text, const PcdHeader& h, const XyzOffsets& o, PointCloudXyz& c,
                const std::filesystem::path& file) {
  std::istringstream in(text.substr(h.data_offset));
  size_t values_per_point = 0;
  for (const auto& f : h.fields) values_per_point += size_t(f.count);
  std::vector<std::string> vals(values_per_point);
  for (auto& p : c.points) {
    for (auto& v : vals)
      if (!(in >> v)) throw ConfigError(fmt::format("{}: PCD ascii data: fewer points than the header says", file.string()));
    for (int a = 0; a < 3; ++a) {
      size_t idx = 0;
      for (int i = 0; i < o.field[a]; ++i) idx += size_t(h.fields[size_t(i)].count);
      const std::string& s = vals[idx];
      p[a] = (s == "nan" || s == "NaN") ? std::nanf("") : std::strtof(s.c_str(), nullptr);
    }
  }
}

}  // namespace

PointCloudXyz read_pcd_xyz(const std::filesystem::path& file) {
  const std::string text = read_all(file);
  const PcdHeader h = parse_header(text, file);
  const XyzOffsets o = find_xyz(h, file);
  PointCloudXyz c;
  c.width = h.width;
  c.height = h.height;
  c.points.assign(size_t(h.points), Vec3f::Constant(std::nanf("")));
  const size_t n = size_t(h.points);
  size_t point_bytes = 0;
  std::vector<size_t> field_offset;  // within a point record (binary) or per-field block start (compressed)
  for (const auto& f : h.fields) {
    field_offset.push_back(point_bytes);
    point_bytes += size_t(f.size) * size_t(f.count);
  }
  const auto* data = reinterpret_cast<const unsigned char*>(text.data()) + h.data_offset;
  const size_t avail = text.size() - h.data_offset;
  if (h.data == "ascii") {
    read_ascii(text, h, o, c, file);
  } else if (h.data == "binary") {
    if (avail < n * point_bytes) throw ConfigError(fmt::format("{}: PCD binary data truncated", file.string()));
    for (size_t i = 0; i < n; ++i)
      for (int a = 0; a < 3; ++a) std::memcpy(&c.points[i][a], data + i * point_bytes + field_offset[size_t(o.field[a])], 4);
  } else if (h.data == "binary_compressed") {
    uint32_t sizes[2];
    if (avail < 8) throw ConfigError(fmt::format("{}: PCD binary_compressed data truncated", file.string()));
    std::memcpy(sizes, data, 8);
    if (avail - 8 < sizes[0] || sizes[1] != n * point_bytes)
      throw ConfigError(fmt::format("{}: PCD binary_compressed sizes inconsistent (compressed {}, raw {}, expected raw {})",
                                    file.string(), sizes[0], sizes[1], n * point_bytes));
    const auto raw = lzf_decompress(data + 8, sizes[0], sizes[1], file);
    // Field-major layout: all x, then all y, ...; each block starts at n * field_offset.
    for (size_t i = 0; i < n; ++i)
      for (int a = 0; a < 3; ++a) std::memcpy(&c.points[i][a], raw.data() + n * field_offset[size_t(o.field[a])] + i * 4, 4);
  } else {
    throw ConfigError(fmt::format("{}: PCD DATA: expected ascii, binary or binary_compressed, got {}", file.string(), h.data));
  }
  return c;
}

namespace {

double xml_number(const std::string& block, std::string_view tag, const std::filesystem::path& file) {
  const std::string open = fmt::format("<{}>", tag), close = fmt::format("</{}>", tag);
  const size_t a = block.find(open);
  const size_t b = a == std::string::npos ? a : block.find(close, a);
  if (b == std::string::npos) throw ConfigError(fmt::format("{}: depth.{}: missing", file.string(), tag));
  const std::string s = block.substr(a + open.size(), b - a - open.size());
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end == s.c_str() || !std::isfinite(v))
    throw ConfigError(fmt::format("{}: depth.{}: expected a number, got '{}'", file.string(), tag, s));
  return v;
}

}  // namespace

DepthCameraModel read_openni_depth_xml(const std::filesystem::path& file) {
  const std::string text = read_all(file);
  const size_t a = text.find("<depth>");
  const size_t b = a == std::string::npos ? a : text.find("</depth>", a);
  if (b == std::string::npos) throw ConfigError(fmt::format("{}: expected a <depth> element", file.string()));
  const std::string block = text.substr(a, b - a);
  DepthCameraModel m;
  m.intrinsics.fx = xml_number(block, "focal_length_x", file);
  m.intrinsics.fy = xml_number(block, "focal_length_y", file);
  m.intrinsics.cx = xml_number(block, "principal_point_x", file);
  m.intrinsics.cy = xml_number(block, "principal_point_y", file);
  const double m_per_unit = xml_number(block, "z_multiplication_factor", file);
  if (!(m_per_unit > 0) || !(m.intrinsics.fx > 0) || !(m.intrinsics.fy > 0))
    throw ConfigError(fmt::format("{}: expected focal lengths and z_multiplication_factor > 0", file.string()));
  m.units_per_m = 1.0 / m_per_unit;
  return m;
}

}  // namespace cellguard::io
