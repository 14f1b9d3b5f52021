// events.jsonl and the console lines of faults: one event per fault and source at onset and
// when cleared; the console groups a cycle's onsets by kind and reason.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "runtime/sinks.hpp"

using namespace cellguard;
using namespace cellguard::runtime;

namespace {

// The fault lines only (the first cycle also reports each robot's first state).
std::vector<std::string> fault_lines(const std::vector<std::string>& lines) {
  std::vector<std::string> out;
  for (const auto& l : lines)
    if (l.find("FAULT") != std::string::npos || l.find("fault cleared") != std::string::npos) out.push_back(l);
  return out;
}

}  // namespace

TEST(EventLog, FaultsAreOneEventEachAndGroupedOnTheConsole) {
  const WorkcellConfig cfg = testbed_workcell();
  const auto file = std::filesystem::temp_directory_path() / ("cg_event_log_" + std::to_string(::getpid()) + ".jsonl");
  std::vector<std::string> lines0, lines1, lines2;
  {
    EventLog log(cfg, file);
    CycleReport r;
    r.robots.resize(cfg.robots.size());
    r.faults = {{FaultKind::missing_frame, "a", "no frame delivered"},
                {FaultKind::missing_frame, "b", "no frame delivered"},
                {FaultKind::stale_frame, "c", "old"}};
    lines0 = fault_lines(log.add(r));
    r.cycle = 1, r.time_s = 0.05;  // the same faults: nothing new
    lines1 = fault_lines(log.add(r));
    r.cycle = 2, r.time_s = 0.10;
    r.faults.clear();
    lines2 = fault_lines(log.add(r));
    EXPECT_EQ(log.fault_events(), 3);
  }
  ASSERT_EQ(lines0.size(), 2u);
  EXPECT_NE(lines0[0].find("FAULT missing_frame (2: a, b): no frame delivered"), std::string::npos) << lines0[0];
  EXPECT_NE(lines0[1].find("FAULT stale_frame c: old"), std::string::npos) << lines0[1];
  EXPECT_TRUE(lines1.empty());
  ASSERT_EQ(lines2.size(), 2u);
  EXPECT_NE(lines2[0].find("fault cleared: missing_frame (2: a, b)"), std::string::npos) << lines2[0];
  EXPECT_NE(lines2[1].find("fault cleared: stale_frame c"), std::string::npos) << lines2[1];
  std::ifstream in(file);
  int faults = 0, cleared = 0;
  for (std::string line; std::getline(in, line);) {
    const auto e = nlohmann::json::parse(line);
    faults += e["type"] == "fault";
    cleared += e["type"] == "fault_cleared";
  }
  EXPECT_EQ(faults, 3);
  EXPECT_EQ(cleared, 3);
  std::filesystem::remove(file);
}
