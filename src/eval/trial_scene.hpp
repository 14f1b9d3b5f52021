#pragma once
// The scenes of `cellguard eval detection`: the default scenario's cell in two layouts and
// the random trial drawn for a seed (approach direction, lateral offset, stop point, speed,
// material / clothing / action, robot phase), with paths kept clear of the static objects.
#include <string>

#include "eval/detection_eval.hpp"
#include "sim/scenario.hpp"

namespace cellguard::eval {

// The default scenario without its worker. open: pedestal, stands and bins only (the
// default crate and screen removed); occluded: the default crate and screen plus a tall
// shelf beside the cell's +x side.
sim::Scenario layout_scenario(const sim::Scenario& default_scenario, bool occluded);

TrialSpec sample_trial(const sim::Scenario& layout, TestObject object, int speed_class, bool occluded,
                       double design_speed_m_s, int index, uint64_t seed);

// The layout with the trial's test object (a tracked cylinder or a scripted person) and the
// robot program shifted to the trial's phase.
sim::Scenario trial_scenario(const sim::Scenario& layout, const TrialSpec& spec);

std::string describe(const TrialSpec& spec);

}  // namespace cellguard::eval
