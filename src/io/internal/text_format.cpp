#include "io/internal/text_format.hpp"

#include <fmt/format.h>

#include <cmath>
#include <fstream>

#include "core/config_error.hpp"

namespace cellguard::io::internal {

std::string exact(double value) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, value);
  return std::string(buf, r.ptr);
}

std::string yaml_quote(std::string_view text) {
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      out += fmt::format("\\x{:02x}", static_cast<unsigned char>(c));
    } else {
      out += c;
    }
  }
  return out + "\"";
}

namespace {

std::string trim(std::string_view s) {
  size_t a = 0, b = s.size();
  while (a < b && (s[a] == ' ' || s[a] == '\t')) ++a;
  while (b > a && (s[b - 1] == ' ' || s[b - 1] == '\t' || s[b - 1] == '\r')) --b;
  return std::string(s.substr(a, b - a));
}

}  // namespace

CsvFile read_csv(const std::filesystem::path& path, std::string display) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(fmt::format("{}: cannot open file", display));
  CsvFile f{path, std::move(display), {}};
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    if (t.find('"') != std::string::npos)
      throw ConfigError(fmt::format("{}:{}: quotes are not allowed in recording CSV files", f.display, n));
    CsvRow row{n, {}};
    size_t start = 0;
    while (true) {
      const size_t comma = t.find(',', start);
      row.fields.push_back(trim(std::string_view(t).substr(start, comma == std::string::npos ? std::string::npos : comma - start)));
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
    f.rows.push_back(std::move(row));
  }
  if (f.rows.empty()) throw ConfigError(fmt::format("{}: empty file (expected a header row)", f.display));
  return f;
}

void csv_fail(const CsvFile& f, const CsvRow& row, std::string_view column, std::string_view message) {
  throw ConfigError(fmt::format("{}:{}: {}: {}", f.display, row.line, column, message));
}

double csv_number(const CsvFile& f, const CsvRow& row, size_t col, std::string_view column) {
  const std::string& s = row.fields[col];
  double v = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || r.ec != std::errc() || r.ptr != s.data() + s.size() || !std::isfinite(v))
    csv_fail(f, row, column, fmt::format("expected a finite number, got '{}'", s));
  return v;
}

int64_t csv_integer(const CsvFile& f, const CsvRow& row, size_t col, std::string_view column, int64_t lo) {
  const std::string& s = row.fields[col];
  int64_t v = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || r.ec != std::errc() || r.ptr != s.data() + s.size() || v < lo)
    csv_fail(f, row, column, fmt::format("expected an integer >= {}, got '{}'", lo, s));
  return v;
}

void csv_expect_header(const CsvFile& f, const std::vector<std::string>& expected) {
  const CsvRow& h = f.rows.front();
  if (h.fields == expected) return;
  std::string want, got;
  for (const auto& e : expected) want += (want.empty() ? "" : ",") + e;
  for (const auto& e : h.fields) got += (got.empty() ? "" : ",") + e;
  throw ConfigError(fmt::format("{}:{}: header: expected '{}', got '{}'", f.display, h.line, want, got));
}

std::string safe_name(std::string_view id) {
  std::string out;
  for (const char c : id) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
                    c == '-' || c == '.';
    out += ok ? c : '_';
  }
  if (out.empty() || out == "." || out == "..") out = "_" + out;
  return out;
}

}  // namespace cellguard::io::internal
