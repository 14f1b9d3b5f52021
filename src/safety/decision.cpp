#include "safety/decision.hpp"

#include <algorithm>
#include <stdexcept>

namespace cellguard::safety {
namespace {

double speed_factor_of(RobotCommand c, const SafetyConfig& safety) {
  switch (c) {
    case RobotCommand::run: return 1.0;
    case RobotCommand::slow: return safety.slow_speed_factor;
    case RobotCommand::halt: return 0.0;
  }
  return 0.0;
}

// contacts of `check` at or above `level`, nearest first.
void collect_contacts(const RobotCheck& check, ZoneLevel level, std::vector<ZoneContact>& out) {
  out.clear();
  for (const ZoneContact& c : check.contacts)
    if (c.level() >= level) out.push_back(c);
  std::sort(out.begin(), out.end(), [](const ZoneContact& a, const ZoneContact& b) {
    if (a.danger_separation_m != b.danger_separation_m) return a.danger_separation_m < b.danger_separation_m;
    return a.component_id < b.component_id;
  });
}

}  // namespace

std::string_view to_string(RobotCommand command) {
  switch (command) {
    case RobotCommand::run: return "RUN";
    case RobotCommand::slow: return "SLOW";
    case RobotCommand::halt: return "HALT";
  }
  return "unknown";
}

std::string_view to_string(CauseKind kind) {
  switch (kind) {
    case CauseKind::none: return "none";
    case CauseKind::startup: return "startup";
    case CauseKind::warning_zone: return "warning_zone";
    case CauseKind::danger_zone: return "danger_zone";
    case CauseKind::fault: return "fault";
  }
  return "unknown";
}

bool fault_affects_robot(const Fault& fault, std::string_view robot_id) {
  return fault.kind != FaultKind::robot_state || fault.source == robot_id;
}

void Cause::assign(const Cause& o) {
  kind = o.kind;
  time_s = o.time_s;
  contacts.assign(o.contacts.begin(), o.contacts.end());
  fault_kind = o.fault_kind;
  fault_source.assign(o.fault_source);
  fault_reason.assign(o.fault_reason);
  fault_count = o.fault_count;
}

DecisionMaker::DecisionMaker(const WorkcellConfig& config)
    : DecisionMaker(
          [&] {
            std::vector<std::string> ids;
            for (const RobotConfig& r : config.robots) ids.push_back(r.id);
            return ids;
          }(),
          config.safety) {}

DecisionMaker::DecisionMaker(std::vector<std::string> robot_ids, const SafetyConfig& safety) : safety_(safety) {
  robots_.resize(robot_ids.size());
  decisions_.resize(robot_ids.size());
  for (size_t i = 0; i < robot_ids.size(); ++i) robots_[i].id = std::move(robot_ids[i]);
  for (size_t i = 0; i < robots_.size(); ++i) decisions_[i].robot_id = robots_[i].id;
}

const std::vector<Decision>& DecisionMaker::update(double time_s, std::span<const RobotCheck> checks,
                                                   std::span<const Fault> faults) {
  if (checks.size() != robots_.size())
    throw std::invalid_argument("DecisionMaker::update: need one RobotCheck per robot");
  for (size_t i = 0; i < robots_.size(); ++i) update_robot(time_s, checks[i], faults, robots_[i], decisions_[i]);
  return decisions_;
}

void DecisionMaker::update_robot(double time_s, const RobotCheck& check, std::span<const Fault> faults,
                                 RobotState& st, Decision& d) {
  const Fault* first_fault = nullptr;
  int fault_count = 0;
  for (const Fault& f : faults)
    if (fault_affects_robot(f, st.id)) {
      if (!first_fault) first_fault = &f;
      ++fault_count;
    }
  const bool halt_now = fault_count > 0 || check.level == ZoneLevel::danger;
  const bool slow_now = halt_now || check.level == ZoneLevel::warning;

  if (!st.started) {  // the first cycle counts as the startup cause's last appearance
    st.started = true;
    st.halt_cause.kind = CauseKind::startup;
    st.halt_cause.time_s = time_s;
    st.halt_clear_since_s = st.slow_clear_since_s = time_s;
  }
  if (halt_now) {
    Cause& c = st.halt_cause;
    c.kind = first_fault ? CauseKind::fault : CauseKind::danger_zone;
    c.time_s = time_s;
    collect_contacts(check, ZoneLevel::danger, c.contacts);
    c.fault_count = fault_count;
    c.fault_kind = first_fault ? first_fault->kind : FaultKind::stage_exception;
    c.fault_source.assign(first_fault ? first_fault->source : std::string_view{});
    c.fault_reason.assign(first_fault ? first_fault->reason : std::string_view{});
  } else if (st.halt_active) {
    st.halt_clear_since_s = time_s;
  }
  if (check.level == ZoneLevel::warning) {
    Cause& c = st.slow_cause;
    c.kind = CauseKind::warning_zone;
    c.time_s = time_s;
    collect_contacts(check, ZoneLevel::warning, c.contacts);
    c.fault_count = 0;
  }
  if (!slow_now && st.slow_active) st.slow_clear_since_s = time_s;
  st.halt_active = halt_now;
  st.slow_active = slow_now;

  const double hold = safety_.resume_hold_s;
  const double halt_left = halt_now ? hold : hold - (time_s - st.halt_clear_since_s);
  const double slow_left = slow_now ? hold : hold - (time_s - st.slow_clear_since_s);
  RobotCommand cmd = RobotCommand::run;
  if (halt_now || halt_left > 0.0) cmd = RobotCommand::halt;
  else if (slow_now || slow_left > 0.0) cmd = RobotCommand::slow;

  d.requested = halt_now ? RobotCommand::halt : slow_now ? RobotCommand::slow : RobotCommand::run;
  d.changed = cmd != st.command;
  st.command = cmd;
  d.command = cmd;
  d.speed_factor = speed_factor_of(cmd, safety_);
  d.holding = cmd > d.requested;
  d.hold_remaining_s = !d.holding ? 0.0 : cmd == RobotCommand::halt ? halt_left : slow_left;
  if (cmd == RobotCommand::halt) {
    d.cause.assign(st.halt_cause);
  } else if (cmd == RobotCommand::slow) {
    // A SLOW reached only by the HALT hold expiring has the halt cause behind it.
    d.cause.assign(st.slow_cause.kind == CauseKind::none ? st.halt_cause : st.slow_cause);
  } else {
    d.cause.kind = CauseKind::none;
    d.cause.contacts.clear();
    d.cause.fault_count = 0;
    d.cause.fault_source.clear();
    d.cause.fault_reason.clear();
  }
  d.min_danger_separation_m = check.min_danger_separation_m;
  d.iso = check.iso;
}

}  // namespace cellguard::safety
