// Plausibility checks on the safety-critical parts of a workcell (QA report F2, F6): lens
// distortion that would give NaN or crossing pixel rays, and timing / people values that
// would shrink the danger horizon or the safety radius. Each bound rejects just outside its
// edge and accepts at it; every config shipped with cellguard passes them.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "config_test_util.hpp"
#include "core/config_error.hpp"
#include "core/workcell_config.hpp"

using namespace cellguard;

namespace {

// The testbed's range camera (176 x 144 px), the sensor QA gave its distortions to.
const char* const kCell = config_test::kMinimalWorkcell;

std::string with_lens(const std::string& distortion) {
  std::string s = kCell;
  const std::string from = "cy: 71.5}";
  s.replace(s.find(from), from.size(), "cy: 71.5, distortion: " + distortion + "}");
  return s;
}

std::string error_of(const std::string& yaml) { return config_test::workcell_error(yaml); }

std::string timing(const std::string& values) { return std::string(kCell) + "timing: {" + values + "}\n"; }
std::string speed(const std::string& v) { return std::string(kCell) + "people: {max_speed_m_s: " + v + "}\n"; }

const std::string kLensPrefix =
    "workcell.yaml: sensors[0].intrinsics.distortion: expected a distortion [k1, k2, p1, p2, k3] that maps the 176 x "
    "144 px image one-to-one onto rays, got ";

}  // namespace

// QA F2: these passed validate and then aborted `run` and `placement` inside Embree.
TEST(LensPlausibility, QaCrashingDistortionsAreConfigErrors) {
  EXPECT_EQ(error_of(with_lens("[-1.0, 0, 0, 0, 0]")),
            kLensPrefix + "[-1, 0, 0, 0, 0] (the lens model does not converge at pixel (-0.5, -0.5))");
  EXPECT_EQ(error_of(with_lens("[0, 0, 0.5, 0.5, 0]")),
            kLensPrefix + "[0, 0, 0.5, 0.5, 0] (the lens model does not converge at pixel (-0.5, -0.5))");
  EXPECT_EQ(error_of(with_lens("[1e6, -1e6, 1e6, 1e6, 1e6]")),
            kLensPrefix + "[1000000, -1000000, 1000000, 1000000, 1000000] (the lens model does not converge at "
                          "pixel (-0.5, -0.5))");
}

// The same inputs in the file QA used: the embedded testbed with sensors[0]'s lens changed.
TEST(LensPlausibility, QaInputOnTheTestbedNamesTheSensor) {
  std::string yaml(testbed_workcell_yaml());
  const std::string from = "intrinsics: {fx: 220.0, fy: 231.0, cx: 87.5, cy: 71.5}";
  ASSERT_NE(yaml.find(from), std::string::npos);
  yaml.replace(yaml.find(from), from.size(),
               "intrinsics: {fx: 220.0, fy: 231.0, cx: 87.5, cy: 71.5, distortion: [-1.0, 0, 0, 0, 0]}");
  try {
    load_workcell_text(yaml, "w_distort_k1_minus1_CRASH.yaml", CELLGUARD_SOURCE_DIR "/config");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("w_distort_k1_minus1_CRASH.yaml: sensors[0].intrinsics.distortion: ", 0), 0u)
        << e.what();
  }
}

TEST(LensPlausibility, RealLensesAndNoDistortionPass) {
  std::string kinect = with_lens("[0.2, -0.5, 0.001, 0.001, 0.3]");
  kinect.replace(kinect.find("{width_px: 176, height_px: 144}"), 31, "{width_px: 640, height_px: 480}");
  kinect.replace(kinect.find("fx: 220, fy: 231, cx: 87.5, cy: 71.5"), 36, "fx: 525, fy: 525, cx: 319.5, cy: 239.5");
  EXPECT_EQ(error_of(kinect), "(no error)");
  EXPECT_EQ(error_of(with_lens("[0, 0, 0, 0, 0]")), "(no error)");
  EXPECT_EQ(error_of(with_lens("[-0.12, 0.03, 0.001, -0.0008, -0.002]")), "(no error)");
}

TEST(LensPlausibility, ALensThatFoldsInsideTheImageIsRejected) {
  // 200 x 200 px at fx 100 (90 degrees): the border lies at a distorted radius >= 1. The
  // radial slope 1 - 2.7 r^2 + 1.5 r^4 is negative for r in (0.72, 1.13): every pixel has a
  // ray (all border pixels on the branch beyond the band, rows and columns stay monotonic),
  // but the rays in the band project onto pixels that already have another ray. Only the
  // spokes from the optical axis see it.
  std::string yaml = with_lens("[-0.9, 0.3, 0, 0, 0]");
  yaml.replace(yaml.find("{width_px: 176, height_px: 144}"), 31, "{width_px: 200, height_px: 200}");
  yaml.replace(yaml.find("fx: 220, fy: 231, cx: 87.5, cy: 71.5"), 36, "fx: 100, fy: 100, cx: 99.5, cy: 99.5");
  EXPECT_EQ(error_of(yaml),
            "workcell.yaml: sensors[0].intrinsics.distortion: expected a distortion [k1, k2, p1, p2, k3] that maps the "
            "200 x 200 px image one-to-one onto rays, got [-0.9, 0.3, 0, 0, 0] (the lens model folds back at pixel "
            "(68.2449, 68.2449))");
}

struct BoundCase {
  const char* name;
  std::string yaml;
  std::string message;  // "(no error)" for a value at the edge that must pass
};

class TimingBound : public ::testing::TestWithParam<BoundCase> {};

TEST_P(TimingBound, ExactMessage) { EXPECT_EQ(error_of(GetParam().yaml), GetParam().message); }

const std::string kOk = "(no error)";
const std::string kStop =
    "workcell.yaml: timing.robot_stop_time_s: expected a stopping time > 0 s (the robot's measured time from HALT to "
    "standstill; no robot stops instantly, and 0 drops the stopping term from the danger zone), got ";
const std::string kSpeed =
    "workcell.yaml: people.max_speed_m_s: expected 1 to 5 m/s (a human approach speed; ISO 13855 uses 1.6 m/s "
    "walking and 2.0 m/s reaching, other values are a units slip), got ";
const std::string kPeriod =
    "workcell.yaml: timing.sensor_period_s: expected 0.001 to 1 s (the safety cycle: no faster than the fastest "
    "sensor (1 kHz), and in a cycle of more than 1 s a person walks 1.6 m unobserved, so larger values are a units "
    "slip), got ";
const std::string kDeadline =
    "workcell.yaml: timing.cycle_deadline_s: expected at most 1 s (a cycle may take this long before it is an overrun "
    "fault; seconds are a typo), got ";
std::string sync_message(const std::string& key, const std::string& sync, const std::string& period) {
  return "workcell.yaml: timing." + key + ": expected sync_window_s (" + sync + ") <= sensor_period_s (" + period +
         "): the danger horizon counts one sensor period as the age of the data a cycle acts on, so frames older "
         "than that must not be fused";
}
std::string deadline_message(const std::string& key, const std::string& deadline, const std::string& latency) {
  return "workcell.yaml: timing." + key + ": expected cycle_deadline_s (" + deadline + ") <= processing_latency_s (" +
         latency + "): the danger horizon counts processing_latency_s as the longest a cycle may take, and a cycle is "
         "only a fault once it passes the deadline";
}

INSTANTIATE_TEST_SUITE_P(
    Workcell, TimingBound,
    ::testing::Values(
        // QA F6's inputs
        BoundCase{"qa_stop_zero", timing("processing_latency_s: 0, robot_stop_time_s: 0"), kStop + "0"},
        BoundCase{"qa_speed_tiny", speed("0.0001"), kSpeed + "0.0001"},
        BoundCase{"qa_sync_and_deadline_huge", timing("sync_window_s: 5.0, cycle_deadline_s: 1000"),
                  kDeadline + "1000"},
        BoundCase{"qa_sync_huge", timing("sync_window_s: 5.0"), sync_message("sync_window_s", "5", "0.05")},
        BoundCase{"qa_period_big", timing("sensor_period_s: 50"), kPeriod + "50"},
        // robot_stop_time_s > 0
        BoundCase{"stop_negative", timing("robot_stop_time_s: -0.1"), kStop + "-0.1"},
        BoundCase{"stop_small_positive", timing("robot_stop_time_s: 0.001"), kOk},
        // max_speed_m_s in [1, 5]
        BoundCase{"speed_below_1", speed("0.999"), kSpeed + "0.999"},
        BoundCase{"speed_1", speed("1.0"), kOk},
        BoundCase{"speed_5", speed("5.0"), kOk},
        BoundCase{"speed_km_h", speed("5.76"), kSpeed + "5.76"},
        // sensor_period_s in [0.001, 1]
        BoundCase{"period_1", timing("sensor_period_s: 1.0"), kOk},
        BoundCase{"period_above_1", timing("sensor_period_s: 1.001"), kPeriod + "1.001"},
        BoundCase{"period_1ms", timing("sensor_period_s: 0.001, sync_window_s: 0.001"), kOk},
        BoundCase{"period_below_1ms", timing("sensor_period_s: 0.0009, sync_window_s: 0.0009"), kPeriod + "0.0009"},
        // sync_window_s <= sensor_period_s; blamed on the key that was written
        BoundCase{"sync_equals_period", timing("sensor_period_s: 0.05, sync_window_s: 0.05"), kOk},
        BoundCase{"sync_above_period", timing("sensor_period_s: 0.05, sync_window_s: 0.051"),
                  sync_message("sync_window_s", "0.051", "0.05")},
        BoundCase{"period_below_default_sync", timing("sensor_period_s: 0.02"),
                  sync_message("sensor_period_s", "0.035", "0.02")},
        // cycle_deadline_s <= processing_latency_s, and <= 1 s
        BoundCase{"deadline_equals_latency", timing("processing_latency_s: 0.2, cycle_deadline_s: 0.2"), kOk},
        BoundCase{"deadline_above_latency", timing("processing_latency_s: 0.1, cycle_deadline_s: 0.11"),
                  deadline_message("cycle_deadline_s", "0.11", "0.1")},
        BoundCase{"latency_below_default_deadline", timing("processing_latency_s: 0.05"),
                  deadline_message("processing_latency_s", "0.1", "0.05")},
        BoundCase{"deadline_1", timing("processing_latency_s: 1.0, cycle_deadline_s: 1.0"), kOk},
        BoundCase{"deadline_above_1", timing("processing_latency_s: 2.0, cycle_deadline_s: 1.01"), kDeadline + "1.01"}),
    [](const ::testing::TestParamInfo<BoundCase>& info) { return std::string(info.param.name); });

// Every workcell shipped with cellguard passes the bounds (a bound that rejected one of them
// would be wrong, or the config would be).
TEST(Plausibility, ShippedWorkcellsLoad) {
  int loaded = 0;
  const std::filesystem::path source(CELLGUARD_SOURCE_DIR);
  for (const char* dir : {"config", "examples"})
    for (const auto& e : std::filesystem::recursive_directory_iterator(source / dir)) {
      const std::string name = e.path().filename().string();
      if (e.path().extension() != ".yaml" || name.find("workcell") == std::string::npos) continue;
      EXPECT_NO_THROW(load_workcell_file(e.path())) << e.path();
      ++loaded;
    }
  EXPECT_GE(loaded, 8);
}
