#pragma once
// The scenes of `cellguard eval detection`: a scenario's cell in two layouts and the random
// trial drawn for a seed (stop point around the robot base, start beyond the entry face,
// speed, material / clothing / action, robot phase), with paths kept clear of the static
// objects. People come in only through the workcell's first side access face, as the
// fences of a real cell would have them.
#include <string>

#include "eval/detection_eval.hpp"
#include "sim/scenario.hpp"

namespace cellguard::eval {

// The side face people come in through: the first declared side access face (x_max when
// only the roof is open).
AccessFace entry_face(const WorkcellConfig& cfg);

// The scenario without its people. open: its scene as it is; occluded: plus a tall cabinet
// (0.4 x 0.8 x 1.8 m) just inside the entry face, against one end of it, added to the
// workcell's declared fixtures. The workcell is re-read from its YAML text with the fixture
// added, so changes made to the config in memory only (set_voxel_size, ...) are lost: apply
// them to the layout's workcell afterwards.
sim::Scenario layout_scenario(const sim::Scenario& scenario, bool occluded);

TrialSpec sample_trial(const sim::Scenario& layout, TestObject object, int speed_class, bool occluded,
                       double design_speed_m_s, int index, uint64_t seed);

// The layout with the trial's test object (a tracked cylinder or a scripted person) and the
// robot program shifted to the trial's phase.
sim::Scenario trial_scenario(const sim::Scenario& layout, const TrialSpec& spec);

std::string describe(const TrialSpec& spec);

}  // namespace cellguard::eval
