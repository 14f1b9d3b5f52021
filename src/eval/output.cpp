#include "eval/output.hpp"

#include <fmt/format.h>

#include "core/config_error.hpp"

namespace cellguard::eval {

void RunningStats::merge(const RunningStats& o) {
  if (o.n_ == 0) return;
  if (n_ == 0) {
    *this = o;
    return;
  }
  const int64_t n = n_ + o.n_;
  const double d = o.mean_ - mean_;
  mean_ += d * double(o.n_) / double(n);
  m2_ += o.m2_ + d * d * double(n_) * double(o.n_) / double(n);
  min_ = std::min(min_, o.min_);
  max_ = std::max(max_, o.max_);
  n_ = n;
}

void make_output_dir(const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw ConfigError(fmt::format("{}: cannot create output folder: {}", dir.string(), ec.message()));
}

CsvFile::CsvFile(const std::filesystem::path& file, std::string_view header) : out_(file) {
  if (!out_) throw ConfigError(fmt::format("{}: cannot open for writing", file.string()));
  out_ << header << '\n';
}

void CsvFile::row(std::string_view line) { out_ << line << '\n'; }

void write_text_file(const std::filesystem::path& file, std::string_view text) {
  std::ofstream out(file);
  if (!out) throw ConfigError(fmt::format("{}: cannot open for writing", file.string()));
  out << text;
}

std::string fixed(double value, int decimals) {
  if (std::isnan(value)) return "n/a";
  return fmt::format("{:.{}f}", value, decimals);
}

std::string percent(double share, int decimals) { return fixed(100.0 * share, decimals); }

}  // namespace cellguard::eval
