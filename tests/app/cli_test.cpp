// The CLI's contract: exit 0 on success, 2 on bad input with the message on stderr.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "app/commands.hpp"
#include "core/workcell_config.hpp"

namespace {

int run(std::vector<std::string> args) {
  args.insert(args.begin(), "cellguard");
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  return cellguard::app::run_cli(int(argv.size()), argv.data());
}

std::string write_config(const std::string& name, const std::string& text) {
  // A per-process folder: two suites running at once must not share files.
  const auto dir = std::filesystem::temp_directory_path() / ("cg_cli_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto path = dir / name;
  std::ofstream(path) << text;
  return path.string();
}

}  // namespace

TEST(Cli, ValidateDefaultWorkcellExitsZero) {
  const std::string path = write_config("cg_default.yaml", std::string(cellguard::testbed_workcell_yaml()));
  EXPECT_EQ(run({"validate", path}), 0);
}

TEST(Cli, ValidateBadConfigsExitTwo) {
  const std::string good(cellguard::testbed_workcell_yaml());
  auto variant = [&](const std::string& from, const std::string& to) {
    std::string s = good;
    const auto pos = s.find(from);
    EXPECT_NE(pos, std::string::npos);
    s.replace(pos, from.size(), to);
    return s;
  };
  const std::vector<std::string> bad = {
      variant("voxel_size_m: 0.05", "voxel_size_m: -1"),
      variant("voxel_size_m: 0.05", "voxel_size_m: 0"),
      variant("max: [2.0, 2.0, 2.0]", "max: [-3.0, 2.0, 2.0]"),
      variant("voxel_size_m: 0.05", "voxel_size: 0.05"),
      variant("fx: 220.0", "fx: abc"),
      variant("  - id: range_sw", "  - id: range_ne"),
      variant("urdf: ${shared}/data/robots/ur10e/robot.urdf", "urdf: /no/such/robot.urdf"),
      variant("{position_m: [1.95, 1.95, 1.98], look_at_m: [0.0, 0.0, 0.5]}",
              "{matrix: [[1, 1, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]}"),
      variant("max_speed_m_s: 1.6", "max_speed_m_s: fast"),
      variant("version: 1", "version: 7"),
      variant("    modality: range\n", ""),
      variant("integrator: projective", "integrator: magic"),
      // Robot errors only loading the model finds (validate loads it as run does).
      variant("urdf: ${shared}/data/robots/ur10e/robot.urdf", "urdf: ${shared}/data/robots/ur10e"),
      variant("max_accel_rad_s2: [4.0, 4.0, 6.0, 8.0, 8.0, 8.0]", "max_accel_rad_s2: [4.0, 4.0, 6.0]"),
      variant("tools: []", "tools: [{id: gripper, link: no_such_link, box_size_m: [0.1, 0.1, 0.2]}]"),
  };
  for (size_t i = 0; i < bad.size(); ++i)
    EXPECT_EQ(run({"validate", write_config("cg_bad_" + std::to_string(i) + ".yaml", bad[i])}), 2) << i;
  EXPECT_EQ(run({"validate", "/nonexistent/workcell.yaml"}), 2);
}

TEST(Cli, UnknownSubcommandIsBadInput) { EXPECT_EQ(run({"frobnicate"}), 2); }

// Numeric options refuse what they cannot mean before anything runs (session 7's fuzzing:
// a negative or nan duration ran the whole scenario, a tiny voxel threw an internal error,
// negative counts were silently taken as "the default").
TEST(Cli, BadNumericOptionsExitTwo) {
  const std::string urdf = std::string(CELLGUARD_SHARED_DIR) + "/data/robots/ur5e/robot.urdf";
  const std::vector<std::vector<std::string>> bad = {
      {"run", "--duration", "-5"},
      {"run", "--duration", "nan"},
      {"run", "--voxel-size", "inf"},
      {"run", "--voxel-size", "0.0001"},  // 32 trillion voxels
      {"record", "default", "/tmp/cg_never", "--duration", "0"},
      {"robot", urdf, "--voxel-size", "0"},
      {"robot", urdf, "--q", "0", "0", "0", "0", "0", "nan"},
      {"robot", urdf, "--q", "1e9", "0", "0", "0", "0", "0"},  // beyond the joint limits
      {"robot", urdf, "--voxel-size", "1e-4"},                 // it segfaulted (QA, session 11)
      {"robot", urdf, "--max-accel", "-1"},
      {"robot", urdf, "--property-cases", "-5"},
      {"eval", "sensors", "--repetitions", "-2"},
      {"eval", "detection", "--voxel-size", "-0.05"},
      {"eval", "detection", "--trials", "-1"},
      {"eval", "zones", "--profiles-per-state", "0"},
  };
  for (const auto& args : bad) {
    std::string line;
    for (const auto& a : args) line += a + " ";
    EXPECT_EQ(run(args), 2) << line;
  }
}

TEST(Cli, ConfigDumpAndVersionExitZero) {
  EXPECT_EQ(run({"config", "dump"}), 0);
  EXPECT_EQ(run({"--version"}), 0);
}

// The whole-cycle benchmark runs end to end on a few coarse cycles and reports every stage.
TEST(Cli, BenchCyclePrintsEveryStage) {
  testing::internal::CaptureStdout();
  EXPECT_EQ(run({"bench", "cycle", "--voxel-size", "0.1", "--cycles", "3", "--json"}), 0);
  const std::string out = testing::internal::GetCapturedStdout();
  for (const char* key : {"\"stage\": \"cycle\"", "\"cycles\": 3", "\"fusion\"", "\"robots\"", "\"total\"", "p99_ms"})
    EXPECT_NE(out.find(key), std::string::npos) << key << " in " << out;
  EXPECT_EQ(run({"bench", "cycle", "--cycles", "0"}), 2);  // out of range
}

// `cellguard bench` alone: the cycle per stage on the default scenario and fusion against
// OctoMap (its ratio) at the same voxel sizes, as one JSON object with --json.
TEST(Cli, BenchAloneRunsTheCycleAndTheFusionRatio) {
  testing::internal::CaptureStdout();
  EXPECT_EQ(run({"bench", "--json", "--voxel-size", "0.1", "--cycles", "2", "--reps", "1", "--octomap-reps", "1",
                 "--no-raycast"}),
            0);
  const std::string out = testing::internal::GetCapturedStdout();
  for (const char* key : {"{\"cycle\": {\"stage\": \"cycle\", \"scenario\": \"default\"", "\"cycles\": 2", "\"total\"",
                          "p99_ms", "\"fusion\": {\"stage\": \"fusion\"", "\"ratio\"", "\"octomap_ms\""})
    EXPECT_NE(out.find(key), std::string::npos) << key << " in " << out;
  EXPECT_EQ(run({"bench", "--cycles", "0"}), 2);  // out of range
}

// The embedded scenarios by name ("default", "testbed"), --no-people, and a scenario file that
// is not there (bad input, not a crash).
TEST(Cli, RunTakesTheEmbeddedScenariosByName) {
  const auto out = std::filesystem::temp_directory_path() / ("cg_cli_run_" + std::to_string(::getpid()));
  EXPECT_EQ(run({"run", "testbed", "--no-people", "--duration", "0.1", "--quiet", "--no-pictures", "--out",
                 out.string()}),
            0);
  std::ifstream summary(out / "summary.json");
  std::string text((std::istreambuf_iterator<char>(summary)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("\"scenario\": \"testbed\""), std::string::npos) << text.substr(0, 200);
  EXPECT_EQ(run({"run", "/nonexistent/scenario.yaml", "--quiet", "--out", out.string()}), 2);
  std::filesystem::remove_all(out);
}

// The detection campaign's --scenario is bad input when it names no readable scenario, and
// the error comes before any trial runs.
TEST(Cli, EvalDetectionRejectsAScenarioItCannotRead) {
  const auto out = std::filesystem::temp_directory_path() / ("cg_cli_eval_" + std::to_string(::getpid()));
  EXPECT_EQ(run({"eval", "detection", "--quick", "--scenario", "/nonexistent/scenario.yaml", "--out", out.string()}),
            2);
  EXPECT_FALSE(std::filesystem::exists(out / "summary.md"));
  std::filesystem::remove_all(out);
}
