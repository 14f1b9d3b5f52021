#pragma once
// The simulated world built from a Scenario: robot models and their programs, people and
// their timelines, scene objects (static or on tracks), and the Embree scene holding them.
// State at any time is closed-form (programs, timelines, tracks), so a capture can set the
// scene to the start and end of its exposure and every ray samples its own instant.
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "robot/kinematics.hpp"
#include "robot/robot_model.hpp"
#include "sim/human.hpp"
#include "sim/person_script.hpp"
#include "sim/robot_program.hpp"
#include "sim/scenario.hpp"
#include "sim/scene.hpp"
#include "sim/time_warp.hpp"

namespace cellguard::sim {

class World {
 public:
  // Loads the robot models (ConfigError for bad URDFs/meshes, or waypoints outside the
  // joint limits naming the scenario key) and builds the scene.
  explicit World(Scenario scenario);

  const Scenario& scenario() const { return scenario_; }
  const WorkcellConfig& workcell() const { return scenario_.workcell; }
  const MaterialLibrary& materials() const { return materials_; }
  const std::vector<RobotModel>& robots() const { return robots_; }
  const Scene& scene() const { return scene_; }

  // Names of the static-object labels: scenario objects, then "floor" and "frame".
  const std::vector<std::string>& object_names() const { return object_names_; }

  // Robot r's program (an empty trajectory when it has none; dof() == 0).
  const JointTrajectory& trajectory(int robot) const { return trajectories_[size_t(robot)]; }
  // True joint state of robot r at time t (q, qd: dof entries). Allocation-free.
  void robot_state(int robot, double t_s, std::span<double> q, std::span<double> qd) const;
  // Closed loop: from t_s on, robot r's program advances at `speed_factor` (1 run, 0 halt),
  // reached at a bounded rate so the robot stops within timing.robot_stop_time_s
  // (sim/time_warp.hpp). Times before the latest command keep their states.
  void command_robot(int robot, double t_s, double speed_factor);
  PersonState person_state(int person, double t_s) const { return timelines_[size_t(person)].at(t_s); }
  HumanDims person_dims(int person) const { return HumanDims(scenario_.people[size_t(person)].height_m); }
  // World pose of scene object o at time t (static objects: constant).
  Pose3d object_pose(int object, double t_s) const;
  // Conservative voxelization of object o at time t (its oriented bounding box, inflated
  // by half a voxel diagonal); does not clear `out`.
  void voxelize_object(int object, double t_s, BitGrid& out) const;

  // Sets every dynamic body to its pose at t0 (exposure time 0) and t1 (time 1) and commits.
  void prepare(double t0_s, double t1_s);

 private:
  void build_static();
  void build_dynamic();

  Scenario scenario_;
  MaterialLibrary materials_;
  std::vector<RobotModel> robots_;
  std::vector<JointTrajectory> trajectories_;    // per robot (empty trajectory: at rest)
  std::vector<TimeWarp> warps_;                  // per robot: commanded program speed
  std::vector<std::vector<double>> rest_q_;      // per robot, when there is no program
  std::vector<PersonTimeline> timelines_;
  std::vector<std::string> object_names_;
  std::vector<Aabb> object_box_;                 // per scene object, object frame
  Scene scene_;
  // Scene handles.
  std::vector<std::vector<int>> link_handles_;   // per robot, per link (-1: no mesh)
  std::vector<std::vector<std::pair<int, int>>> tool_handles_;  // per robot: (tool, handle)
  std::vector<std::pair<int, int>> moving_handles_;  // (object, handle)
  std::vector<int> person_handles_;
  // Scratch reused by prepare().
  std::vector<RobotData> robot_data_;
  std::vector<double> q0_, qd0_;
  std::vector<Pose3d> link_T0_;
  BodyPose pose0_, pose1_;
};

}  // namespace cellguard::sim
