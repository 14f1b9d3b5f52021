// `cellguard bench [<stage>]`: head-to-head timings of pipeline stages; alone, the cycle per
// stage on the default scenario and the fusion ratio against OctoMap. `bench fusion` runs
// evidence-grid fusion against OctoMap on identical frames of the paper testbed (testbed_workcell.yaml) at
// several voxel sizes in one run (docs/fusion.md). `ratio` compares CPU time (all threads),
// which a loaded machine does not distort; wall times are printed beside it. Other stages
// register beside it.
#include <fmt/format.h>

#include <iostream>

#include "../../bench/fusion_harness.hpp"
#include "app/bench_cycle.hpp"
#include "app/commands.hpp"

namespace cellguard::app {
namespace {

struct FusionBenchArgs {
  std::vector<double> voxel_sizes_m{0.05, 0.02};
  bool json = false;
  int threads = 2;
  int reps = 30;
  int octomap_reps = 2;
  bool raycast = true;
};

std::string json_result(const fusion_bench::Result& r) {
  const auto& a = r.agreement;
  return fmt::format(
      R"({{"voxel_size_m": {}, "points_per_frame": {}, "octomap_ms": {:.3f}, "cellguard_ms": {:.3f}, )"
      R"("raycast_ms": {:.3f}, "ratio": {:.1f}, "octomap_cpu_ms": {:.3f}, "cellguard_cpu_ms": {:.3f}, )"
      R"("raycast_cpu_ms": {:.3f}, "wall_ratio": {:.1f}, "octomap_bytes": {}, "cellguard_bytes": {}, )"
      R"("agreement": {{"both_observed": {}, "same_state": {}, "cellguard_occupied": {}, "octomap_occupied": {}, )"
      R"("occupied_both": {}, "cellguard_free": {}, "octomap_free": {}, "free_both": {}}}}})",
      r.voxel_size_m, r.points_per_frame, r.octomap_ms, r.cellguard_ms, r.raycast_ms, r.ratio, r.octomap_cpu_ms,
      r.cellguard_cpu_ms, r.raycast_cpu_ms, r.wall_ratio, r.octomap_bytes, r.cellguard_bytes, a.both_observed, a.same, a.cg_occupied, a.om_occupied, a.occupied_both, a.cg_free,
      a.om_free, a.free_both);
}

void print_text_line(const fusion_bench::Result& r) {
  const auto& a = r.agreement;
  std::cout << fmt::format(
      "voxel {:.3f} m: {} points/frame | wall: OctoMap {:.1f} ms, cellguard projective {:.2f} ms (ray-cast {:.1f} ms), "
      "ratio {:.0f}x | CPU: OctoMap {:.1f} ms, cellguard {:.2f} ms (ray-cast {:.1f} ms), ratio {:.0f}x\n  memory: OctoMap {:.1f} MiB, cellguard {:.1f} MiB | agreement where both observe: {:.1f}% "
      "of {} voxels; occupied cg {} / om {} / both {}; free cg {} / om {} / both {}\n",
      r.voxel_size_m, r.points_per_frame, r.octomap_ms, r.cellguard_ms, r.raycast_ms, r.wall_ratio, r.octomap_cpu_ms,
      r.cellguard_cpu_ms, r.raycast_cpu_ms, r.ratio, double(r.octomap_bytes) / 1048576.0, double(r.cellguard_bytes) / 1048576.0,
      a.both_observed ? 100.0 * double(a.same) / double(a.both_observed) : 0.0, a.both_observed, a.cg_occupied,
      a.om_occupied, a.occupied_both, a.cg_free, a.om_free, a.free_both);
}

// The fusion head-to-head: returns its JSON object, and prints the text lines when print_text.
std::string fusion_bench_json(const FusionBenchArgs& args, bool print_text) {
  const WorkcellConfig cfg = testbed_workcell();
  const fusion_bench::FrameSet frames = fusion_bench::synthetic_frames(cfg);
  fusion_bench::Options opt;
  opt.threads = args.threads;
  opt.cellguard_reps = args.reps;
  opt.octomap_reps = args.octomap_reps;
  opt.with_raycast = args.raycast;
  std::string out = fmt::format(R"({{"stage": "fusion", "frames": "{}", "threads": {}, "resolutions": [)",
                                frames.source, args.threads);
  for (size_t i = 0; i < args.voxel_sizes_m.size(); ++i) {
    const fusion_bench::Result r = fusion_bench::run_resolution(cfg, args.voxel_sizes_m[i], frames, opt);
    if (print_text) print_text_line(r);
    out += (i ? ", " : "") + json_result(r);
  }
  return out + "]}";
}

int run_fusion_bench(const FusionBenchArgs& args) {
  const std::string json = fusion_bench_json(args, !args.json);
  if (args.json) std::cout << json << "\n";
  return exit_ok;
}

// `cellguard bench` alone: the whole cycle per stage on the default scenario, then the
// fusion head-to-head with OctoMap (its ratio), at the same voxel sizes; --json prints
// {"cycle": ..., "fusion": ...} as one object.
struct OverviewArgs {
  CycleBenchArgs cycle;
  FusionBenchArgs fusion;
  bool json = false;
};

int run_overview_bench(OverviewArgs a) {
  a.fusion.voxel_sizes_m = a.cycle.voxel_sizes_m;
  if (!a.json) std::cout << "The safety cycle per stage (default scenario, pre-rendered frames):\n";
  const std::string cycle = cycle_bench(a.cycle, !a.json);
  if (!a.json) std::cout << "Fusion against OctoMap on identical frames (testbed):\n";
  const std::string fusion = fusion_bench_json(a.fusion, !a.json);
  if (a.json) std::cout << fmt::format(R"({{"cycle": {}, "fusion": {}}})", cycle, fusion) << "\n";
  return exit_ok;
}

}  // namespace

void register_bench(CLI::App& app, CommandResult& result) {
  auto* cmd = app.add_subcommand(
      "bench", "Benchmarks: alone, the whole cycle per stage on the default scenario and fusion against OctoMap");
  cmd->require_subcommand(0, 1);
  auto overview = std::make_shared<OverviewArgs>();
  cmd->add_flag("--json", overview->json, "print one JSON object (cycle and fusion)");
  cmd->add_option("--voxel-size", overview->cycle.voxel_sizes_m, "voxel sizes in metres (default 0.05 0.02)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--cycles", overview->cycle.cycles, "timed cycles per voxel size")->check(CLI::Range(1, 10000));
  cmd->add_option("--reps", overview->fusion.reps, "timed fusion cycles (median)")->check(CLI::Range(1, 100000));
  cmd->add_option("--octomap-reps", overview->fusion.octomap_reps, "timed OctoMap cycles (median)")
      ->check(CLI::Range(1, 1000));
  cmd->add_flag("!--no-raycast", overview->fusion.raycast, "skip timing the ray-cast reference integrator");
  cmd->callback([&result, overview, cmd] {
    if (cmd->get_subcommands().empty()) result.action = [overview] { return run_overview_bench(*overview); };
  });
  auto args = std::make_shared<FusionBenchArgs>();
  auto* fusion = cmd->add_subcommand("fusion", "Evidence-grid fusion vs OctoMap insertPointCloud on identical frames");
  fusion->add_flag("--json", args->json, "print one JSON object");
  fusion->add_option("--voxel-size", args->voxel_sizes_m, "voxel sizes in metres (default 0.05 0.02)")
      ->check(CLI::PositiveNumber);
  fusion->add_option("--threads", args->threads, "TBB threads for cellguard (OctoMap is serial)")
      ->check(CLI::Range(1, 256));
  fusion->add_option("--reps", args->reps, "timed cellguard cycles (median)")->check(CLI::Range(1, 100000));
  fusion->add_option("--octomap-reps", args->octomap_reps, "timed OctoMap cycles (median)")->check(CLI::Range(1, 1000));
  fusion->add_flag("!--no-raycast", args->raycast, "skip timing the ray-cast reference integrator");
  fusion->callback([&result, args] { result.action = [args] { return run_fusion_bench(*args); }; });

  auto cargs = std::make_shared<CycleBenchArgs>();
  auto* cycle = cmd->add_subcommand(
      "cycle", "The whole safety cycle per stage (p50 / p99 / max) on pre-rendered simulator frames");
  cycle->add_option("scenario", cargs->scenario, "scenario YAML, or 'default' (the default) / 'testbed'");
  cycle->add_option("--voxel-size", cargs->voxel_sizes_m, "voxel sizes in metres (default 0.05 0.02)")
      ->check(CLI::PositiveNumber);
  cycle->add_option("--cycles", cargs->cycles, "timed cycles after background learning")->check(CLI::Range(1, 10000));
  cycle->add_flag("--json", cargs->json, "print one JSON object");
  cycle->callback([&result, cargs] { result.action = [cargs] { return run_cycle_bench(*cargs); }; });
}

}  // namespace cellguard::app
