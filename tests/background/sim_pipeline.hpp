#pragma once
// The stages before the background, run on the simulator for the simulated-scene tests:
// simulator frames -> fusion -> classify; robot states -> posed occupancy. A stand-in
// for the runtime, kept minimal (tests only).
#include <memory>
#include <vector>

#include "background/background_model.hpp"
#include "background/robot_occupancy.hpp"
#include "fusion/fuse.hpp"
#include "robot/occupancy.hpp"
#include "sim/simulator.hpp"

namespace cellguard::background::testing {

struct SimPipeline {
  explicit SimPipeline(sim::Scenario scenario, sim::SimulatorOptions options = {false, false})
      : cfg(scenario.workcell),
        simulator(std::make_unique<sim::Simulator>(std::move(scenario), options)),
        fusion_model(cfg),
        fusion_buffers(fusion_model),
        fused(fusion_model),
        occupied(cfg.grid()),
        free(cfg.grid()),
        unknown(cfg.grid()),
        robots_posed(cfg.grid()),
        robots_moving(cfg.grid()),
        robots_fixed(cfg.grid()) {
    for (const RobotConfig& rc : cfg.robots) robots.push_back(RobotModel::load(rc, cfg.grid()));
    for (const RobotModel& m : robots) robot_data.emplace_back(m);
    frames.assign(cfg.sensors.size(), nullptr);
  }

  // One cycle; false at the end of the scenario.
  bool step() {
    if (!simulator->next(input)) return false;
    for (size_t i = 0; i < frames.size(); ++i)
      frames[i] = input.sensors[i].present ? &input.sensors[i].frame : nullptr;
    fusion::fuse(fusion_model, frames, fusion_buffers, fused);
    fusion::classify(fused, cfg.fusion, occupied, free, unknown);
    robots_posed.clear();
    for (size_t r = 0; r < robots.size(); ++r) {
      if (!input.robots[r].present) continue;
      add_posed_occupancy_at(r);
    }
    return true;
  }

  // Learns the background over the next `frames` cycles (nobody may be inside).
  BackgroundModel learn(int n_frames) {
    BackgroundLearner learner(cfg);
    robots_moving.clear();
    robots_fixed.clear();
    for (int i = 0; i < n_frames && step(); ++i) {
      learner.add_frame(occupied, free);
      for (size_t r = 0; r < robots.size(); ++r)
        if (input.robots[r].present)
          add_fixed_and_moving_occupancy(robots[r], input.robots[r].q, robot_data[r], robots_fixed, robots_moving);
    }
    return learner.finish(robots_moving, robots_fixed);
  }

  double time_s() const { return input.time_s; }

  WorkcellConfig cfg;
  std::unique_ptr<sim::Simulator> simulator;
  fusion::FusionModel fusion_model;
  fusion::FusionBuffers fusion_buffers;
  fusion::FusedGrid fused;
  std::vector<RobotModel> robots;
  std::vector<RobotData> robot_data;
  CycleInput input;
  std::vector<const DepthFrame*> frames;
  BitGrid occupied, free, unknown, robots_posed, robots_moving, robots_fixed;

 private:
  void add_posed_occupancy_at(size_t r) {
    forward_kinematics(robots[r], input.robots[r].q, robot_data[r]);
    add_posed_occupancy(robots[r], robot_data[r], robots_posed);
  }
};

}  // namespace cellguard::background::testing
