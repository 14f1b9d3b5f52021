#pragma once
// The first stage of every cycle: decide which sensor frames and robot states may be used.
// A frame is fused only if it is present, well-formed, fresh (inside the synchronisation
// window of the cycle time, paper §III-B) and not a frozen repeat; anything else is a fault
// whose sensor then contributes nothing, so its space stays unknown and the conservative
// logic (unknown accessible space is possibly a person) takes over.
#include <cstdint>
#include <optional>
#include <vector>

#include "core/fault.hpp"
#include "core/workcell_config.hpp"
#include "robot/robot_model.hpp"
#include "sensors/frame_source.hpp"

namespace cellguard::runtime {

// One pass over a depth image's pixels: its content fingerprint (depth_fingerprint) and
// whether any value is corrupt (NaN, inf, negative; 0 is "no return" and fine).
struct DepthScan {
  uint64_t fingerprint = 0;
  bool corrupt = false;
  bool any_return = false;  // some pixel has a depth (> 0)
};
DepthScan scan_depth(const Image<float>& depth);
// The same scan pixel by pixel, the CRC bit by bit (its twin; test FrameCheck.ScanMatchesItsReference).
DepthScan scan_depth_reference(const Image<float>& depth);

// Remembers what each sensor delivered last cycle, to catch frozen (repeated) frames.
class FrameChecker {
 public:
  explicit FrameChecker(const WorkcellConfig& cfg);

  // usable[i] is true when sensor i's frame may be fused this cycle. Faults are appended.
  void check(const CycleInput& in, std::vector<char>& usable, std::vector<Fault>& faults);

 private:
  struct Last {
    bool seen = false;
    uint64_t sequence = 0;
    double timestamp_s = 0.0;
    uint64_t content_hash = 0;
    int repeats = 0;
  };
  const WorkcellConfig& cfg_;
  std::vector<Last> last_;
  std::vector<DepthScan> scans_;  // this cycle's pixel scan per sensor
};

// Checks one robot's joint state: present, finite, right size, fresh, and physically
// possible: every bounded joint within its limits (kJointLimitSlack) and no joint faster
// than its URDF velocity limit (kJointSpeedSlack). A state the arm cannot be in is a broken
// encoder or corrupt data: the robot would be removed from the grid and its danger zone
// grown at the wrong place. Returns the fault, or nothing when the state is usable.
constexpr double kJointLimitSlack = 0.02;  // rad or m beyond a limit (encoder noise, rounding)
constexpr double kJointSpeedSlack = 1.1;   // factor on the velocity limit (controller overshoot)
std::optional<Fault> check_robot_state(const RobotConfig& robot, const RobotModel& model, const RobotSample& s,
                                       double cycle_time_s, double max_age_s);

// A content fingerprint of a depth image (every pixel), to detect frozen drivers that keep
// re-sending the same image with fresh timestamps.
uint64_t depth_fingerprint(const Image<float>& depth);

}  // namespace cellguard::runtime
