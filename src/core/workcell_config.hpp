#pragma once
// The workcell configuration: the single description of a workcell that every stage
// reads. Plain structs with their defaults next to the fields; load_workcell() maps YAML
// onto them and validates everything once (see config/default_workcell.yaml).
#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/geometry.hpp"
#include "core/grid_geometry.hpp"

namespace cellguard {

enum class Modality { range, stereo };
std::string_view to_string(Modality m);

struct Intrinsics {
  double fx = 0, fy = 0, cx = 0, cy = 0;
  // Brown-Conrady k1 k2 p1 p2 k3 (OpenCV order); all zero = none.
  std::array<double, 5> distortion{0, 0, 0, 0, 0};
  bool has_distortion() const {
    for (double d : distortion) if (d != 0.0) return true;
    return false;
  }
};

// Time-of-flight range camera (SwissRanger SR4000-like defaults).
struct RangeParams {
  double noise_sigma_at_1m_m = 0.005;   // range sigma at 1 m and full IR return
  double noise_growth_per_m = 1.0;      // sigma = noise_sigma_at_1m_m * (1 + growth*(r-1))/sqrt(ir)
  double exposure_s = 0.02;             // long exposure: motion blur
  double min_ir_return = 0.05;          // below this reflectivity: no return
};

// Stereo camera (Tyzx G3-like defaults). sigma_z = z^2 * disparity_sigma_px / (fx * baseline).
struct StereoParams {
  double baseline_m = 0.22;
  double disparity_sigma_px = 0.15;
  double exposure_s = 0.002;
  double min_texture = 0.08;            // below this local contrast: no match
  // Active stereo: an infrared dot projector beside the lenses adds its own texture. Its
  // contrast falls with the square of the distance. An albedo-0.5 surface facing the sensor
  // at this distance gets exactly min_texture; nearer or brighter surfaces get more. 0: passive.
  double projector_range_m = 0.0;
};

struct SensorConfig {
  std::string id;
  Modality modality = Modality::range;
  int width_px = 0;
  int height_px = 0;
  Intrinsics intrinsics;
  Pose3d T_world_sensor = Pose3d::Identity();
  double frame_rate_hz = 30.0;
  double phase_s = 0.0;          // first capture time offset
  double min_range_m = 0.1;
  double max_range_m = 5.0;
  RangeParams range;             // used when modality == range
  StereoParams stereo;           // used when modality == stereo
};

// A tool or payload rigidly attached to a robot link (mesh file or box).
struct ToolConfig {
  std::string id;
  std::string link;
  std::filesystem::path mesh;                 // empty when box
  std::optional<Vec3d> box_size_m;            // a box centred on the tool frame
  double mesh_scale = 1.0;
  Pose3d T_link_tool = Pose3d::Identity();
};

enum class GeometrySource { collision, visual };

struct RobotConfig {
  std::string id;
  std::filesystem::path urdf;                  // resolved, absolute
  Pose3d T_world_base = Pose3d::Identity();
  // Per actuated joint (in the model's joint order), or one value for all.
  std::vector<double> max_accel_rad_s2;        // rad/s^2 (m/s^2 for prismatic)
  GeometrySource geometry = GeometrySource::collision;
  std::vector<ToolConfig> tools;
};

struct TimingConfig {
  double sensor_period_s = 0.05;       // cycle period
  double processing_latency_s = 0.10;  // sensing + fusion + decision latency
  double robot_stop_time_s = 0.25;     // time for the robot to come to rest after HALT
  double sync_window_s = 0.035;        // frames older than this at cycle time are not fused
  double cycle_deadline_s = 0.10;      // a cycle slower than this is an overrun fault
  double warning_extra_s = 0.40;       // warning horizon = danger horizon + this
  // Δt of the paper: how far ahead the danger zone and safety zone must reach.
  double danger_horizon_s() const { return sensor_period_s + processing_latency_s + robot_stop_time_s; }
  double warning_horizon_s() const { return danger_horizon_s() + warning_extra_s; }
};

struct PeopleConfig {
  double max_speed_m_s = 1.6;            // ISO 13855 walking approach speed
  int min_blob_voxels = 10;              // N_p of the paper
  int connectivity = 26;                 // 6, 18 or 26
  // C term of ISO 13855 (intrusion / reach allowance). Limbs swing faster than the body moves:
  // the articulated human model running at max_speed_m_s puts a hand or foot up to 0.37 m
  // beyond max_speed_m_s * Δt (cellguard eval zones, seeds 1-4), so the default covers that.
  double intrusion_allowance_m = 0.4;
  double measurement_uncertainty_m = 0.05;  // Z_d term of ISO/TS 15066
  double track_gate_m = 0.8;             // max centroid jump for the same track id
  // People stand on the floor (the volume's bottom face): some part of a person is below
  // foot_height_m, and no part is farther than max_reach_m horizontally from it. Unobserved
  // space with observed-free floor all around it cannot hold a person (background/support.hpp).
  double foot_height_m = 0.3;
  // Feet are looked for above this height: below it lies the floor's own hit band.
  double floor_clearance_m = 0.1;
  double max_reach_m = 1.2;              // arm reach while leaning (ISO 13855 reach-over is <= 0.85 m + body)
  // Longest path through a body from the foot layer to any of its points (foot to the
  // fingertip of a raised arm of a tall person): unobserved space is possibly a person only
  // where such a path through possibly-occupied space joins it to a possible foot.
  double max_body_path_m = 2.5;
  // Every leg or shoe below foot_height_m contains a disc of at least this diameter (an
  // adult's ankle is about 7 cm across, a shoe 9-10 cm). Used when >= sqrt(2) voxels.
  double min_leg_diameter_m = 0.08;
};

struct SafetyConfig {
  double slow_speed_factor = 0.3;  // speed scaling commanded in SLOW
  double resume_hold_s = 0.5;      // cause must be clear this long before resuming
  double robot_margin_m = 0.06;    // robot occupancy dilation removed from the foreground
};

enum class Integrator { projective, raycast };

struct FusionConfig {
  double log_odds_occupied = 0.85;   // evidence added inside the hit band
  double log_odds_free = -0.4;       // evidence added in front of the hit band
  double clamp_min = -2.0;
  double clamp_max = 3.5;
  double occupied_threshold = 0.5;   // fused log-odds >= this: occupied
  double free_threshold = -0.3;      // fused log-odds <= this: free (between: unknown)
  double band_min_m = 0.0;           // hit band half-width never below max(this, voxel/2)
  Integrator integrator = Integrator::projective;
  // Projective rule: a voxel is free only if every pixel of its footprint that has a return
  // sees past it, and at least this share of the footprint's pixels (and at least one) has a
  // return. 1 = every pixel must have a return (no-return pixels veto freeing); lower values
  // let sparse sensors (stereo holes on texture-less surfaces) free space the way ray
  // casting does, while a footprint without any return, such as the inside of an all-black
  // person, is never freed.
  double free_min_return_share = 1.0;
  bool mixed_pixel_filter = true;
};

struct BackgroundConfig {
  int learn_frames = 10;
  double occupied_fraction = 0.1;     // share of learning frames a static voxel is occupied in
  double robot_exclusion_margin_m = 0.1;
  bool allow_absorb = false;          // optional moving background (off: paper's behaviour)
  double absorb_after_s = 60.0;
};

// Closed, solid static structure the integrator declares (a robot's pedestal, a machine
// body, a closed stand): nobody can be inside it. Its inside is background from start-up on,
// even where no sensor sees one of its faces (the accessibility analysis alone cannot seal
// a box with an unseen face), and every cycle the runtime checks that no space deep inside
// it is seen free (else the fixture is not where declared: fault, HALT).
struct FixtureConfig {
  std::string id;
  Vec3d size_m = Vec3d::Zero();  // x, y, z extents
  Vec3d at_m = Vec3d::Zero();    // centre of the bottom face
  double yaw_rad = 0.0;          // about +z
};

// Faces of the monitored box through which people can enter.
enum class AccessFace { x_min, x_max, y_min, y_max, z_max };
std::string_view to_string(AccessFace f);

struct WorkcellConfig {
  int version = 1;
  std::string name;
  Vec3d bounds_min_m = Vec3d::Zero();
  Vec3d bounds_max_m = Vec3d::Zero();
  double voxel_size_m = 0.05;
  TimingConfig timing;
  PeopleConfig people;
  SafetyConfig safety;
  FusionConfig fusion;
  BackgroundConfig background;
  std::vector<AccessFace> access_faces{AccessFace::x_min, AccessFace::x_max, AccessFace::y_min, AccessFace::y_max};
  std::vector<SensorConfig> sensors;
  std::vector<RobotConfig> robots;
  std::vector<FixtureConfig> fixtures;

  std::string source_name;      // file name used in messages
  std::string source_text;      // the YAML it was loaded from (recordings store it)
  std::filesystem::path base_dir;  // where its relative paths resolve
  uint64_t content_hash = 0;    // FNV-1a of the config text (plus overrides)

  GridGeometry grid() const { return GridGeometry(bounds_min_m, bounds_max_m, voxel_size_m); }
  int sensor_index(std::string_view id) const;  // -1 if absent
  int robot_index(std::string_view id) const;   // -1 if absent
};

// Loads and validates; throws ConfigError (core/config_error.hpp) naming file, key path,
// what was expected and what was found. Relative paths resolve against the file's folder;
// "${shared}" expands to the shared data folder (shared_dir()).
WorkcellConfig load_workcell_file(const std::filesystem::path& file);
WorkcellConfig load_workcell_text(std::string_view yaml_text, std::string_view source_name,
                                  const std::filesystem::path& base_dir);
// The embedded default workcell (config/default_workcell.yaml): a fenced 3 m cell with a UR5e
// and 18 sensors, laid out so that the robot runs with nobody inside.
WorkcellConfig default_workcell();
std::string_view default_workcell_yaml();
// The embedded paper testbed (config/testbed_workcell.yaml): four corner sensors, a UR10e; the
// section IV experiments run on it.
WorkcellConfig testbed_workcell();
std::string_view testbed_workcell_yaml();

// Overrides the voxel size after loading (CLI --voxel-size), re-validating it.
void set_voxel_size(WorkcellConfig& cfg, double voxel_size_m);

// The folder holding data/robots and data/depth: $CELLGUARD_SHARED_DIR, else the one
// found beside the source tree at build time.
std::filesystem::path shared_dir();

uint64_t fnv1a64(std::string_view text, uint64_t seed = 1469598103934665603ull);

}  // namespace cellguard
