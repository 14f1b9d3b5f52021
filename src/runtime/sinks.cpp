#include "runtime/sinks.hpp"

#include <algorithm>
#include <map>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "core/config_error.hpp"

namespace cellguard::runtime {

std::string_view to_string(Command c) {
  switch (c) {
    case Command::run: return "RUN";
    case Command::slow: return "SLOW";
    case Command::halt: return "HALT";
  }
  return "?";
}

std::string format_command(Command c) { return std::string(to_string(c)); }

namespace {

std::ofstream open_or_throw(const std::filesystem::path& file) {
  std::ofstream out(file);
  if (!out) throw ConfigError(fmt::format("{}: cannot open for writing", file.string()));
  return out;
}

}  // namespace

EventLog::EventLog(const WorkcellConfig& cfg, const std::filesystem::path& file)
    : cfg_(cfg), out_(open_or_throw(file)), last_(cfg.robots.size(), Command::run), seen_(cfg.robots.size(), false) {}

namespace {

nlohmann::json explain_json(const HidingPath& h) {
  if (!h.found) return {{"found", false}};
  nlohmann::json w = nlohmann::json::array();
  for (const Vec3d& p : h.waypoints_m) w.push_back({p.x(), p.y(), p.z()});
  return {{"found", true},
          {"face", to_string(h.face)},
          {"entry_m", {h.entry_m.x(), h.entry_m.y(), h.entry_m.z()}},
          {"length_m", h.length_m},
          {"voxels", h.voxels},
          {"waypoints_m", w}};
}

std::string explain_line(const HidingPath& h) {
  if (!h.found)
    return "why hidden space holds it: no path through this cycle's foreground joins it to an access face yet "
           "(it grew from observed foreground nearby, or its way in has been seen free since)";
  // Up to four waypoints spread evenly between the face and the contact.
  std::string via;
  const size_t n = h.waypoints_m.size();
  const size_t shown = n > 2 ? std::min<size_t>(4, n - 2) : 0;
  for (size_t j = 1; j <= shown; ++j) {
    const Vec3d& p = h.waypoints_m[j * (n - 1) / (shown + 1)];
    via += fmt::format("{}({:.2f}, {:.2f}, {:.2f})", via.empty() ? "" : ", ", p.x(), p.y(), p.z());
  }
  return fmt::format("why hidden space holds it: joined to access face {} at ({:.2f}, {:.2f}, {:.2f}) by {:.2f} m of "
                     "space not seen free{}{}",
                     to_string(h.face), h.entry_m.x(), h.entry_m.y(), h.entry_m.z(), h.length_m,
                     via.empty() ? "" : ", via ", via);
}

// "a", or "(3: a, b, c)"; at most six names.
std::string source_list(const std::vector<std::string>& sources) {
  if (sources.size() == 1) return sources[0];
  std::string names;
  for (size_t i = 0; i < sources.size() && i < 6; ++i) names += (i ? ", " : "") + sources[i];
  if (sources.size() > 6) names += ", ...";
  return fmt::format("({}: {})", sources.size(), names);
}

}  // namespace

std::vector<std::string> EventLog::add(const CycleReport& r, std::span<const std::optional<HidingPath>> explain) {
  std::vector<std::string> lines;
  for (size_t i = 0; i < r.robots.size() && i < cfg_.robots.size(); ++i) {
    const RobotReport& rr = r.robots[i];
    if (seen_[i] && rr.command == last_[i]) continue;
    nlohmann::json e = {{"type", "state"},
                        {"time_s", r.time_s},
                        {"cycle", r.cycle},
                        {"robot", cfg_.robots[i].id},
                        {"from", seen_[i] ? format_command(last_[i]) : "START"},
                        {"to", format_command(rr.command)},
                        {"cause", rr.cause},
                        {"tracks", rr.tracks},
                        {"unobserved", rr.unobserved},
                        {"fault", rr.fault}};
    if (rr.min_separation_m >= 0) e["separation_m"] = rr.min_separation_m;
    if (rr.has_where) e["where_m"] = {rr.where_m.x(), rr.where_m.y(), rr.where_m.z()};
    out_ << e.dump() << "\n";
    lines.push_back(fmt::format("{:8.2f} s  {:<10} {:>4} -> {:<4}  {}", r.time_s, cfg_.robots[i].id,
                                seen_[i] ? format_command(last_[i]) : "", format_command(rr.command),
                                rr.cause.empty() ? "clear" : rr.cause));
    last_[i] = rr.command;
    seen_[i] = true;
  }
  for (size_t i = 0; i < explain.size() && i < cfg_.robots.size(); ++i) {
    if (!explain[i]) continue;
    nlohmann::json e = explain_json(*explain[i]);
    e["type"] = "explain";
    e["time_s"] = r.time_s;
    e["cycle"] = r.cycle;
    e["robot"] = cfg_.robots[i].id;
    out_ << e.dump() << "\n";
    lines.push_back(fmt::format("{:8.2f} s  {:<10} {}", r.time_s, cfg_.robots[i].id, explain_line(*explain[i])));
  }
  // Faults: an event at onset and one when cleared, not one per cycle. The console groups a
  // cycle's onsets by kind and reason, and its clearings by kind (at start-up every sensor
  // whose first frame is still to come is one missing_frame fault).
  std::map<std::string, double> now;
  std::map<std::pair<std::string, std::string>, std::vector<std::string>> onsets;  // (kind, reason) -> sources
  std::map<std::string, std::vector<std::string>> cleared;                         // kind -> sources
  for (const Fault& f : r.faults) {
    const std::string key = fmt::format("{}/{}", to_string(f.kind), f.source);
    now[key] = r.time_s;
    if (active_faults_.count(key)) continue;
    ++fault_events_;
    ++by_kind_[std::string(to_string(f.kind))];
    out_ << nlohmann::json({{"type", "fault"}, {"time_s", r.time_s}, {"cycle", r.cycle},
                            {"kind", to_string(f.kind)}, {"source", f.source}, {"reason", f.reason}})
                .dump()
         << "\n";
    onsets[{std::string(to_string(f.kind)), f.reason}].push_back(f.source);
    active_faults_[key] = r.time_s;
  }
  for (auto it = active_faults_.begin(); it != active_faults_.end();) {
    if (now.count(it->first)) {
      ++it;
      continue;
    }
    out_ << nlohmann::json({{"type", "fault_cleared"}, {"time_s", r.time_s}, {"cycle", r.cycle}, {"fault", it->first},
                            {"duration_s", r.time_s - it->second}})
                .dump()
         << "\n";
    const size_t slash = it->first.find('/');
    cleared[it->first.substr(0, slash)].push_back(it->first.substr(slash + 1));
    it = active_faults_.erase(it);
  }
  for (const auto& [what, sources] : onsets)
    lines.push_back(fmt::format("{:8.2f} s  FAULT {} {}: {}", r.time_s, what.first, source_list(sources), what.second));
  for (const auto& [kind, sources] : cleared)
    lines.push_back(fmt::format("{:8.2f} s  fault cleared: {} {}", r.time_s, kind, source_list(sources)));
  out_.flush();
  return lines;
}

CycleCsv::CycleCsv(const WorkcellConfig& cfg, const std::filesystem::path& file) : out_(open_or_throw(file)) {
  out_ << "cycle,time_s,learning,components,sensors_used,faults";
  for (const auto& r : cfg.robots) out_ << "," << r.id << "_state," << r.id << "_separation_m";
  for (int s = 0; s < kStageCount; ++s) out_ << "," << to_string(Stage(s)) << "_ms";
  out_ << ",free_share,unknown_share,possibly_person_voxels\n";
}

void CycleCsv::add(const CycleReport& r) {
  out_ << fmt::format("{},{:.4f},{},{},{},{}", r.cycle, r.time_s, r.learning ? 1 : 0, r.components, r.sensors_used,
                      r.faults.size());
  for (const auto& rr : r.robots)
    out_ << "," << to_string(rr.command) << ","
         << (rr.min_separation_m >= 0 ? fmt::format("{:.3f}", rr.min_separation_m) : std::string());
  for (double ms : r.latency_ms) out_ << fmt::format(",{:.3f}", ms);
  out_ << fmt::format(",{:.4f},{:.4f},{}\n", r.free_share, r.unknown_share, r.possibly_person_voxels);
}

Console::Console(const WorkcellConfig& cfg, bool quiet) : cfg_(cfg), quiet_(quiet), tty_(isatty(STDOUT_FILENO)) {}

void Console::progress(const CycleReport& r) {
  if (quiet_) return;
  // Without a terminal, print a progress line once per simulated second instead.
  if (!tty_ && r.cycle - last_printed_cycle_ < int(1.0 / cfg_.timing.sensor_period_s + 0.5)) return;
  std::string states;
  for (size_t i = 0; i < r.robots.size(); ++i)
    states += fmt::format(" {}={}", cfg_.robots[i].id, to_string(r.robots[i].command));
  const std::string text =
      fmt::format("t={:6.2f} s cycle {:5d}{} people={} latency {:.1f} ms{}", r.time_s, r.cycle, states, r.components,
                  r.latency_ms[size_t(Stage::total)], r.learning ? " (learning background)" : "");
  if (tty_) {
    fmt::print("\r\033[K{}", text);
    dirty_ = true;
  } else {
    fmt::print("{}\n", text);
  }
  std::fflush(stdout);
  last_printed_cycle_ = r.cycle;
}

void Console::line(const std::string& text) {
  if (quiet_) return;
  if (dirty_) fmt::print("\r\033[K");
  dirty_ = false;
  fmt::print("{}\n", text);
  std::fflush(stdout);
}

void Console::finish() {
  if (dirty_) fmt::print("\n");
  dirty_ = false;
}

}  // namespace cellguard::runtime
