#pragma once
// What one cycle produced, in the terms the sinks (console, events, CSV, summary) need.
#include <cstdint>
#include <string>
#include <vector>

#include "core/fault.hpp"
#include "core/geometry.hpp"
#include "runtime/latency.hpp"

namespace cellguard::runtime {

enum class Command { run, slow, halt };
std::string_view to_string(Command c);

struct RobotReport {
  Command command = Command::halt;
  double min_separation_m = -1.0;    // person zone to danger zone; < 0: no person
  double protective_distance_m = 0;  // ISO/TS 15066 S_p for the current state
  std::string cause;                 // why this command (empty for RUN without cause)
  std::vector<int> tracks;           // track ids of the people involved
  bool unobserved = false;           // the cause involves unobserved (hidden) space
  bool fault = false;                // the cause is a fault
  Vec3d where_m = Vec3d::Zero();     // an intersection point of the zones, when any
  bool has_where = false;
};

struct CycleReport {
  int cycle = 0;
  double time_s = 0.0;
  std::vector<RobotReport> robots;
  std::vector<Fault> faults;
  int components = 0;                // potential people this cycle
  int sensors_used = 0;
  StageTimes latency_ms{};
  bool learning = false;             // background still being learned (robots held)
  // How much of the monitored volume the fused grid calls free / unknown, and how many
  // voxels of unobserved space a person could occupy (after accessibility and the
  // grounded-person rule): what keeps robots held when nobody is there.
  double free_share = 0.0;
  double unknown_share = 0.0;
  int64_t possibly_person_voxels = 0;
};

}  // namespace cellguard::runtime
