#pragma once
// Output sinks of a run: events.jsonl (state changes and faults as they happen), cycles.csv
// (one row per cycle) and the console (live progress line, state changes, summary table).
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/workcell_config.hpp"
#include "runtime/explain.hpp"
#include "runtime/report.hpp"

namespace cellguard::runtime {

// Tracks per-robot command changes and fault onsets/clears; writes events.jsonl.
class EventLog {
 public:
  EventLog(const WorkcellConfig& cfg, const std::filesystem::path& file);
  // Returns human-readable lines for what changed this cycle (for the console). explain (empty,
  // or one per robot): hiding paths to log as "explain" events (--explain).
  std::vector<std::string> add(const CycleReport& r, std::span<const std::optional<HidingPath>> explain = {});
  int fault_events() const { return fault_events_; }
  const std::map<std::string, int>& faults_by_kind() const { return by_kind_; }

 private:
  const WorkcellConfig& cfg_;
  std::ofstream out_;
  std::vector<Command> last_;
  std::vector<bool> seen_;
  std::map<std::string, double> active_faults_;  // "kind/source" -> onset time
  std::map<std::string, int> by_kind_;
  int fault_events_ = 0;
};

class CycleCsv {
 public:
  CycleCsv(const WorkcellConfig& cfg, const std::filesystem::path& file);
  void add(const CycleReport& r);

 private:
  std::ofstream out_;
};

// The live console: a progress line rewritten in place when stdout is a terminal, and
// state-change lines printed as they happen.
class Console {
 public:
  Console(const WorkcellConfig& cfg, bool quiet);
  void progress(const CycleReport& r);
  void line(const std::string& text);
  void finish();

 private:
  const WorkcellConfig& cfg_;
  bool quiet_ = false;
  bool tty_ = false;
  bool dirty_ = false;
  int last_printed_cycle_ = -1000;
};

std::string format_command(Command c);

}  // namespace cellguard::runtime
