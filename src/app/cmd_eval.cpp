// `cellguard eval sensors|fusion|detection|zones`: the paper's experiments (§IV) and the
// detection-capability campaign, each writing CSV, PNG plots and summary.md into --out.
#include <iostream>
#include <memory>

#include "app/commands.hpp"
#include "eval/detection_eval.hpp"
#include "eval/fusion_eval.hpp"
#include "eval/sensor_eval.hpp"
#include "eval/zones_eval.hpp"

namespace cellguard::app {

namespace {

struct EvalArgs {
  std::string out;
  bool quick = false;
  uint64_t seed = 1;
};

CLI::App* add_eval(CLI::App* eval, const std::string& name, const std::string& help, std::shared_ptr<EvalArgs> a) {
  auto* cmd = eval->add_subcommand(name, help);
  a->out = "cellguard-out/eval-" + name;
  cmd->add_option("--out", a->out, "output folder")->capture_default_str();
  cmd->add_flag("--quick", a->quick, "a small, fast version (tests)");
  cmd->add_option("--seed", a->seed, "random seed")->capture_default_str();
  return cmd;
}

void print_done(const std::string& summary, const std::string& out) {
  std::cout << summary << "\nwrote " << out << "\n";
}

}  // namespace

void register_eval(CLI::App& app, CommandResult& result) {
  auto* eval = app.add_subcommand("eval", "Evaluations: the paper's experiments and a detection campaign");
  eval->require_subcommand(1);

  auto sa = std::make_shared<EvalArgs>();
  auto so = std::make_shared<eval::SensorEvalOptions>();
  auto* sensors = add_eval(eval, "sensors", "Missed pixels by sensor, clothing and action (paper Fig. 8)", sa);
  sensors->add_option("--repetitions", so->repetitions, "frames per case (0: mode default)")->check(finite_non_negative());
  sensors->callback([&result, sa, so] {
    result.action = [sa, so] {
      so->quick = sa->quick;
      so->seed = sa->seed;
      const auto r = eval::run_sensor_eval(*so);
      print_done(eval::write_sensor_eval(r, *so, sa->out), sa->out);
      return int(exit_ok);
    };
  });

  auto fa = std::make_shared<EvalArgs>();
  auto fo = std::make_shared<eval::FusionEvalOptions>();
  auto* fusion = add_eval(eval, "fusion", "Fused-grid accuracy on a box pulled along a track (paper Fig. 11)", fa);
  fusion->add_option("--voxel-size", fo->voxel_size_m, "voxel size in metres (0: the workcell's)")->check(finite_non_negative());
  fusion->add_option("--static-s", fo->static_s, "seconds per static position (0: mode default)")->check(finite_non_negative());
  fusion->add_option("--static-samples", fo->static_samples, "cycles evaluated per static position (0: mode default)")->check(finite_non_negative());
  fusion->add_option("--moving-step", fo->moving_step, "evaluate every n-th moving cycle (0: mode default)")->check(finite_non_negative());
  fusion->callback([&result, fa, fo] {
    result.action = [fa, fo] {
      fo->quick = fa->quick;
      fo->seed = fa->seed;
      const auto r = eval::run_fusion_eval(*fo);
      print_done(eval::write_fusion_eval(r, *fo, fa->out), fa->out);
      return int(exit_ok);
    };
  });

  auto da = std::make_shared<EvalArgs>();
  auto dop = std::make_shared<eval::DetectionEvalOptions>();
  auto* detection = add_eval(eval, "detection", "Randomized approach trials against a working robot", da);
  detection->add_option("--trials", dop->trials_per_group, "trials per group (0: mode default)")->check(finite_non_negative());
  detection->add_option("--voxel-size", dop->voxel_size_m, "voxel size in metres (0: the workcell's)")->check(finite_non_negative());
  auto objects = std::make_shared<std::vector<std::string>>();
  detection->add_option("--objects", *objects, "test objects: body, arm, human (default: all)")
      ->check(CLI::IsMember({"body", "arm", "human"}))
      ->delimiter(',');
  detection->add_option("--speed-classes", dop->speed_classes,
                        "0: up to the design speed, 1: above it (default: both)")
      ->check(CLI::Range(0, 1))
      ->delimiter(',');
  detection->add_option("--layouts", dop->occluder_layouts, "0: open, 1: occluded (default: both)")
      ->check(CLI::Range(0, 1))
      ->delimiter(',');
  detection->add_option("--scenario", dop->scenario,
                        "the cell: default, testbed or a scenario file (its first side access face is the way in)");
  detection->add_flag("--verbose", dop->verbose, "print every state change with its cause");
  detection->callback([&result, da, dop, objects] {
    result.action = [da, dop, objects] {
      for (const auto& name : *objects)
        dop->objects.push_back(name == "body" ? eval::TestObject::body
                               : name == "arm" ? eval::TestObject::arm
                                               : eval::TestObject::human);
      dop->quick = da->quick;
      dop->seed = da->seed;
      dop->out_dir = da->out;
      const auto r = eval::run_detection_eval(*dop);
      print_done(eval::write_detection_eval(r, *dop, da->out), da->out);
      return int(exit_ok);
    };
  });

  auto za = std::make_shared<EvalArgs>();
  auto zo = std::make_shared<eval::ZonesEvalOptions>();
  auto* zones = add_eval(eval, "zones", "Danger- and safety-zone containment properties, long run", za);
  zones->add_option("--danger-cases", zo->danger_cases, "cases per robot (0: mode default)")->check(finite_non_negative());
  zones->add_option("--profiles-per-state", zo->profiles_per_state, "acceleration profiles per random state")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000000));
  zones->add_option("--point-cases", zo->safety_point_cases, "safety-zone point cases (0: mode default)")->check(finite_non_negative());
  zones->add_option("--human-cases", zo->safety_human_cases, "safety-zone human-model cases (0: mode default)")->check(finite_non_negative());
  zones->add_option("--time-samples", zo->time_samples, "posed-occupancy checks per case")->capture_default_str()->check(CLI::Range(1, 1000000));
  zones->add_option("--robots", zo->robots, "robots of data/robots (default: all)")->delimiter(',');
  zones->callback([&result, za, zo] {
    result.action = [za, zo] {
      zo->quick = za->quick;
      zo->seed = za->seed;
      const auto r = eval::run_zones_eval(*zo);
      print_done(eval::write_zones_eval(r, *zo, za->out), za->out);
      return int(exit_ok);
    };
  });
}

}  // namespace cellguard::app
