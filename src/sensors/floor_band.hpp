#pragma once
// The floor's hit band: how high above the floor the occupied evidence of floor hits
// reaches, from the sensors' own noise models (sensors/noise_model.hpp, the same ones fusion
// sizes its bands with). A floor point at z-depth d is measured up to about 2 sigma(d) off
// along its ray, and fusion marks a band of band_sigmas * sigma(d) around the measured point,
// so its top lies up to (2 + band_sigmas) * sigma(d) * |r_z| above the floor, where r is the
// ray per metre of depth in the world frame. Where several sensors see a floor point, the
// widest band decides (fusion adds their evidence: one wide band mixes the layers up to its
// top). The layers below people.floor_clearance_m are the floor (background/support.hpp):
// the clearance must lie above this band, or unknown floor layers count as possible feet.
#include <string>

#include "core/workcell_config.hpp"

namespace cellguard {

struct FloorBand {
  int columns = 0;        // floor columns of the grid
  int columns_seen = 0;   // columns some sensor sees (field of view and range; occlusion ignored)
  double p50_m = 0.0;     // median band top over the seen columns
  double max_m = 0.0;     // highest band top
  Vec2d worst_xy_m = Vec2d::Zero();
  std::string worst_sensor;
};

// Geometry only (no scene, no occlusion): a property of the sensor layout and noise models.
FloorBand floor_hit_band(const WorkcellConfig& cfg, double band_sigmas = 2.0);

}  // namespace cellguard
