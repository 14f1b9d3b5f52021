#pragma once
// Surface materials as the two sensor modalities see them: a diffuse near-infrared
// reflectance and a specular fraction for the range camera (its own modulated IR light), a
// visible reflectance with a real spatial pattern for stereo. The pattern is a solid texture
// evaluated at the hit point in the object's own frame, so it moves with the object, and it
// is band-limited to the pixel footprint: detail finer than a pixel averages out instead of
// aliasing into fake texture. Stereo's texture test then measures the local contrast of the
// rendered image over its correlation window, as a real matcher would.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "core/geometry.hpp"

namespace cellguard::sim {

enum class Pattern : uint8_t {
  uniform,     // no visible structure
  noise,       // fractal value noise (fabric folds, concrete speckle, wood grain)
  camouflage,  // blobs quantised into four tones (woodland camouflage)
  stripes,     // a periodic pattern along local x: the repeated texture that fools stereo
};
std::string_view to_string(Pattern p);

struct Material {
  std::string name;
  double albedo = 0.5;            // mean visible reflectance, 0..1
  double texture_contrast = 0.0;  // pattern amplitude in reflectance units (peak deviation)
  double texture_scale_m = 0.05;  // feature size (stripes: period)
  Pattern pattern = Pattern::uniform;
  double ir_reflectivity = 0.5;   // diffuse near-IR reflectance, 0..1
  double specular = 0.0;          // 0..1: mirror-like share (saturates at near-normal incidence)
};

// Visible reflectance of the material at p_local_m (object frame, metres), with pattern
// detail finer than footprint_m (the pixel's size on the surface) filtered out. In [0, 1].
double material_albedo(const Material& m, const Vec3d& p_local_m, double footprint_m);

// The built-in materials (see docs/simulator.md for their parameters):
// camouflage, khaki, black_fabric, skin, hair, shoe, metal, matte_grey, concrete, cardboard,
// ir_absorbing, white_paint, robot_paint, plastic_blue, striped, wood, safety_yellow.
const std::vector<Material>& material_presets();

// A set of materials addressed by index, starting with the presets; scenarios may add more.
class MaterialLibrary {
 public:
  MaterialLibrary();  // the presets
  int add(Material m);                       // replaces a material of the same name; returns index
  int find(std::string_view name) const;     // -1 if absent
  int index_of(std::string_view name) const; // throws std::out_of_range with the known names
  const Material& operator[](int i) const { return materials_[size_t(i)]; }
  int size() const { return int(materials_.size()); }
  std::vector<std::string> names() const;

 private:
  std::vector<Material> materials_;
};

// What a person wears: materials for the body regions (names in a MaterialLibrary).
struct Clothing {
  std::string name;
  std::string top = "khaki";          // torso, upper and lower arms
  std::string pants = "black_fabric"; // pelvis, upper and lower legs
  std::string skin = "skin";          // head, hands
  std::string shoes = "shoe";         // feet
};

// The paper's three outfits (§IV-A) and a few more: camouflage, navy_uniform (khaki top and
// black pants), all_black, plus casual (grey top, blue jeans-like noise) and hi_vis.
const std::vector<Clothing>& clothing_presets();
// Throws std::out_of_range naming the known outfits.
const Clothing& clothing_preset(std::string_view name);

}  // namespace cellguard::sim
