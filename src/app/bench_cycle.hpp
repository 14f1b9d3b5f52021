#pragma once
// `cellguard bench cycle` (cmd_bench_cycle.cpp), registered by cmd_bench.cpp.
#include <string>
#include <vector>

namespace cellguard::app {

struct CycleBenchArgs {
  std::string scenario;                      // empty: the embedded default scenario
  std::vector<double> voxel_sizes_m{0.05, 0.02};
  int cycles = 100;                          // timed (armed) cycles per voxel size
  bool json = false;
};

int run_cycle_bench(const CycleBenchArgs& args);
// The same run: returns its JSON object, and prints the text table when print_text.
std::string cycle_bench(const CycleBenchArgs& args, bool print_text);

}  // namespace cellguard::app
