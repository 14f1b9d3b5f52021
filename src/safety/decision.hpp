#pragma once
// RUN / SLOW / HALT per robot, with hysteresis and recorded causes (paper §III-G).
//
// Each cycle a robot's *request* is HALT when a safety zone meets its danger zone or a
// fault concerns it, SLOW when a safety zone meets its warning zone, else RUN. The
// *command* follows the request at once towards safety; it relaxes (HALT → SLOW/RUN,
// SLOW → RUN) only once that level's cause has been clear for safety.resume_hold_s,
// counted from the first clear cycle. Faults are HALT-level causes and recover through
// the same hold: data right after a fault (a sensor back online, a robot state restored)
// is the least trustworthy, and holding keeps a flickering fault from toggling motion.
// A robot starts in HALT (cause `startup`) and needs the same hold of clear cycles
// before its first RUN. Robots are independent: only a robot's own zones and its own
// faults (or faults that concern every robot) decide its command.
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/fault.hpp"
#include "core/workcell_config.hpp"
#include "safety/collision_check.hpp"

namespace cellguard::safety {

enum class RobotCommand : uint8_t { run = 0, slow = 1, halt = 2 };
std::string_view to_string(RobotCommand command);

enum class CauseKind : uint8_t { none, startup, warning_zone, danger_zone, fault };
std::string_view to_string(CauseKind kind);

// Whether a fault stops this robot: a robot_state fault only the robot named in
// fault.source; every other fault (sensors, stages, overruns) stops all robots.
bool fault_affects_robot(const Fault& fault, std::string_view robot_id);

// Why a level was requested, as last seen.
struct Cause {
  CauseKind kind = CauseKind::none;
  double time_s = 0.0;                // last cycle the cause was present
  std::vector<ZoneContact> contacts;  // zone causes: the components behind it, nearest first
  // fault causes: the first fault concerning the robot, and how many there were.
  FaultKind fault_kind = FaultKind::stage_exception;
  std::string fault_source;
  std::string fault_reason;
  int fault_count = 0;

  void assign(const Cause& o);  // copy into existing capacity
};

struct Decision {
  std::string robot_id;                    // copied once at construction
  RobotCommand command = RobotCommand::halt;
  double speed_factor = 0.0;               // 1 run, safety.slow_speed_factor slow, 0 halt
  RobotCommand requested = RobotCommand::halt;  // this cycle's level before hysteresis
  bool changed = false;                    // command differs from the previous cycle's
  bool holding = false;                    // command stricter than requested: waiting out the hold
  double hold_remaining_s = 0.0;           // until the command may relax one step
  Cause cause;                             // cause of `command` (current, or last while holding)
  double min_danger_separation_m = kNoSeparation;  // this cycle, nearest person
  ProtectiveSeparation iso;                // this cycle's S_p terms
};

class DecisionMaker {
 public:
  explicit DecisionMaker(const WorkcellConfig& config);
  DecisionMaker(std::vector<std::string> robot_ids, const SafetyConfig& safety);

  // One cycle: checks[i] belongs to robot i (size must equal the robot count: a missing
  // check is a caller bug, std::invalid_argument); faults are this cycle's. Returns one
  // decision per robot; the reference stays valid until the next update.
  const std::vector<Decision>& update(double time_s, std::span<const RobotCheck> checks,
                                      std::span<const Fault> faults);
  const std::vector<Decision>& decisions() const { return decisions_; }
  size_t robot_count() const { return robots_.size(); }

 private:
  struct RobotState {
    std::string id;
    RobotCommand command = RobotCommand::halt;
    bool halt_active = true;        // a HALT-level cause is present
    bool slow_active = true;        // a SLOW-or-higher cause is present
    double halt_clear_since_s = 0;  // first clear cycle (valid when !halt_active)
    double slow_clear_since_s = 0;
    bool started = false;
    Cause halt_cause;               // latest HALT-level cause
    Cause slow_cause;               // latest SLOW-level cause
  };

  void update_robot(double time_s, const RobotCheck& check, std::span<const Fault> faults, RobotState& st,
                    Decision& d);

  SafetyConfig safety_;
  std::vector<RobotState> robots_;
  std::vector<Decision> decisions_;
  Cause scratch_;
};

}  // namespace cellguard::safety
