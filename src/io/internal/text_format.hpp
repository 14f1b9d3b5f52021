#pragma once
// Small text helpers for the recording index files (CSV rows, YAML scalars). Internal to io.
#include <charconv>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace cellguard::io::internal {

// The shortest decimal text that reads back to exactly the same double (std::to_chars),
// so timestamps and joint values survive a write/read round trip bit for bit.
std::string exact(double value);

// A double-quoted YAML scalar (escapes backslash, quote and control characters).
std::string yaml_quote(std::string_view text);

// A CSV file split into rows of trimmed fields. Blank lines and lines starting with '#'
// are skipped; every row remembers its 1-based line number for error messages. Fields
// may not contain commas or quotes (the recording format forbids them).
struct CsvRow {
  int line = 0;
  std::vector<std::string> fields;
};
struct CsvFile {
  std::filesystem::path path;
  std::string display;        // the name used in messages (relative to the recording)
  std::vector<CsvRow> rows;   // rows[0] is the header
};
CsvFile read_csv(const std::filesystem::path& path, std::string display);

// "<display>:<line>: <column>: expected <what>, got '<field>'" as a ConfigError.
[[noreturn]] void csv_fail(const CsvFile& f, const CsvRow& row, std::string_view column, std::string_view message);
double csv_number(const CsvFile& f, const CsvRow& row, size_t col, std::string_view column);
int64_t csv_integer(const CsvFile& f, const CsvRow& row, size_t col, std::string_view column, int64_t lo);
// Checks the header row equals `expected` exactly (names and order).
void csv_expect_header(const CsvFile& f, const std::vector<std::string>& expected);

// A file or folder name made of [A-Za-z0-9_.-] only (ids become folder names).
std::string safe_name(std::string_view id);

}  // namespace cellguard::io::internal
