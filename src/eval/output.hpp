#pragma once
// Small helpers shared by the evaluations: running mean / standard deviation, CSV files,
// output folders and the markdown summary.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

namespace cellguard::eval {

// Welford's running mean and (sample) standard deviation.
class RunningStats {
 public:
  void add(double x) {
    ++n_;
    const double d = x - mean_;
    mean_ += d / double(n_);
    m2_ += d * (x - mean_);
    min_ = n_ == 1 ? x : std::min(min_, x);
    max_ = n_ == 1 ? x : std::max(max_, x);
  }
  void merge(const RunningStats& o);
  int64_t count() const { return n_; }
  double mean() const { return n_ ? mean_ : std::nan(""); }
  double stddev() const { return n_ > 1 ? std::sqrt(m2_ / double(n_ - 1)) : 0.0; }
  double min() const { return n_ ? min_ : std::nan(""); }
  double max() const { return n_ ? max_ : std::nan(""); }

 private:
  int64_t n_ = 0;
  double mean_ = 0, m2_ = 0, min_ = 0, max_ = 0;
};

// Creates the folder (and parents); ConfigError naming it when that fails.
void make_output_dir(const std::filesystem::path& dir);

// A CSV file written row by row; ConfigError when it cannot be opened.
class CsvFile {
 public:
  CsvFile(const std::filesystem::path& file, std::string_view header);
  void row(std::string_view line);  // without the newline

 private:
  std::ofstream out_;
};

// Writes text to a file; ConfigError naming it when that fails.
void write_text_file(const std::filesystem::path& file, std::string_view text);

// "12.3" with the given decimals, "n/a" for NaN.
std::string fixed(double value, int decimals = 1);
// 100 * share as "12.3".
std::string percent(double share, int decimals = 1);

}  // namespace cellguard::eval
