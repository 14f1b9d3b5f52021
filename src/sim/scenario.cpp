#include "sim/scenario.hpp"

#include <fmt/format.h>

#include <cmath>
#include <set>

#include "core/embedded_files.hpp"
#include "core/yaml_reader.hpp"
#include "sim/human.hpp"

namespace cellguard::sim {

std::string_view to_string(ObjectShape s) {
  switch (s) {
    case ObjectShape::box: return "box";
    case ObjectShape::bin: return "bin";
    case ObjectShape::cylinder: return "cylinder";
    case ObjectShape::table: return "table";
    case ObjectShape::mesh: return "mesh";
  }
  return "?";
}

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

// A floor position (people's paths and facing targets), within the same bound as poses.
Vec2d vec2(const YamlValue& v) {
  const auto n = v.numbers(2);
  if (std::max(std::abs(n[0]), std::abs(n[1])) > kMaxCoordinate_m)
    v.fail(fmt::format("expected two coordinates within +-{} m, got [{}, {}]", kMaxCoordinate_m, n[0], n[1]));
  return {n[0], n[1]};
}

void read_artifacts(const YamlValue& v, Artifacts& a) {
  MapReader m(v);
  if (auto x = m.optional("noise")) a.noise = x->boolean();
  if (auto x = m.optional("mixed_pixels")) a.mixed_pixels = x->boolean();
  if (auto x = m.optional("motion_blur")) a.motion_blur = x->boolean();
  if (auto x = m.optional("ir_dropouts")) a.ir_dropouts = x->boolean();
  if (auto x = m.optional("motion_confidence")) a.motion_confidence = x->boolean();
  if (auto x = m.optional("motion_confidence_max")) a.motion_confidence_max = x->positive();
  if (auto x = m.optional("phase_wrap")) a.phase_wrap = x->boolean();
  if (auto x = m.optional("interference")) a.interference = x->boolean();
  if (auto x = m.optional("interference_gain")) a.interference_gain = x->non_negative();
  if (auto x = m.optional("stereo_texture")) a.stereo_texture = x->boolean();
  if (auto x = m.optional("stereo_occlusion")) a.stereo_occlusion = x->boolean();
  if (auto x = m.optional("wrong_matches")) a.wrong_matches = x->boolean();
  if (auto x = m.optional("wrong_match_rate")) a.wrong_match_rate = x->number_in(0.0, 1.0);
  if (auto x = m.optional("range_footprint_samples")) {
    a.range_footprint_samples = x->integer_at_least(1);
    const int side = int(std::lround(std::sqrt(double(a.range_footprint_samples))));
    if (side * side != a.range_footprint_samples) x->fail_expected("a square number (1, 4, 9, 16)");
  }
  if (auto x = m.optional("stereo_window_px")) {
    a.stereo_window_px = x->integer_at_least(1);
    if (a.stereo_window_px % 2 == 0) x->fail_expected("an odd number of pixels");
  }
  if (auto x = m.optional("image_noise")) a.image_noise = x->non_negative();
  m.finish();
}

Material read_material(const YamlValue& v) {
  MapReader m(v);
  Material mat;
  mat.name = m.required("name").string();
  if (auto x = m.optional("albedo")) mat.albedo = x->number_in(0.0, 1.0);
  if (auto x = m.optional("texture_contrast")) mat.texture_contrast = x->number_in(0.0, 1.0);
  if (auto x = m.optional("texture_scale_m")) mat.texture_scale_m = x->positive();
  if (auto x = m.optional("pattern")) {
    const std::string p = x->one_of({"uniform", "noise", "camouflage", "stripes"});
    mat.pattern = p == "uniform" ? Pattern::uniform : p == "noise" ? Pattern::noise
                : p == "camouflage" ? Pattern::camouflage : Pattern::stripes;
  }
  if (auto x = m.optional("ir_reflectivity")) mat.ir_reflectivity = x->number_in(0.0, 1.0);
  if (auto x = m.optional("specular")) mat.specular = x->number_in(0.0, 1.0);
  m.finish();
  return mat;
}

// A material name must be a preset or defined in the scenario's materials.
std::string material_name(const YamlValue& v, const MaterialLibrary& lib) {
  const std::string name = v.string();
  if (lib.find(name) < 0) {
    std::string known;
    for (const auto& n : lib.names()) known += (known.empty() ? "" : ", ") + n;
    v.fail(fmt::format("expected a material ({}), got {}", known, name));
  }
  return name;
}

SceneObject read_object(const YamlValue& v, const MaterialLibrary& lib, const std::filesystem::path& base) {
  MapReader m(v);
  SceneObject o;
  o.id = m.required("id").string();
  const std::string shape = m.required("shape").one_of({"box", "bin", "cylinder", "table", "mesh"});
  o.shape = shape == "box" ? ObjectShape::box : shape == "bin" ? ObjectShape::bin
          : shape == "cylinder" ? ObjectShape::cylinder : shape == "table" ? ObjectShape::table : ObjectShape::mesh;
  if (o.shape == ObjectShape::cylinder) {
    o.radius_m = m.required("radius_m").positive();
    o.height_m = m.required("height_m").positive();
  } else if (o.shape == ObjectShape::mesh) {
    auto mesh = m.required("mesh");
    o.mesh = mesh.path_value(base);
    if (!std::filesystem::exists(o.mesh)) mesh.fail(fmt::format("file not found: {}", o.mesh.string()));
    if (auto x = m.optional("mesh_scale")) o.mesh_scale = x->positive();
  } else {
    auto size = m.required("size_m");
    o.size_m = size.vec3();
    if (!(o.size_m.array() > 0).all()) size.fail_expected("three sizes > 0");
  }
  if (o.shape == ObjectShape::bin || o.shape == ObjectShape::table) {
    if (auto x = m.optional("wall_m")) {
      o.wall_m = x->positive();
      if (2 * o.wall_m >= o.size_m.head<2>().minCoeff() || o.wall_m >= o.size_m.z())
        x->fail(fmt::format("expected walls thinner than half the object, got {}", o.wall_m));
    }
  }
  auto at = m.optional("at_m");
  auto pose = m.optional("pose");
  if (at && pose) pose->fail("give either at_m (with yaw_deg) or pose, not both");
  if (pose) o.T_world_object = pose->pose();
  if (at) {
    o.T_world_object.translation() = at->position();
    if (auto y = m.optional("yaw_deg"))
      o.T_world_object.linear() = Eigen::AngleAxisd(y->number() * kDeg, Vec3d::UnitZ()).toRotationMatrix();
  }
  if (auto x = m.optional("material")) o.material = material_name(*x, lib);
  if (auto tr = m.optional("track")) {
    MapReader t(*tr);
    Track track;
    auto path = t.required("path_m");
    for (const auto& p : path.items()) track.path_m.push_back(p.position());
    if (track.path_m.size() < 2) path.fail_expected("at least two points");
    if (auto x = t.optional("speed_m_s")) track.speed_m_s = x->positive();
    if (auto x = t.optional("start_s")) track.start_s = x->number();
    t.finish();
    o.track = track;
  }
  m.finish();
  return o;
}

RobotProgram read_program(const YamlValue& v, const WorkcellConfig& wc) {
  MapReader m(v);
  RobotProgram p;
  auto robot = m.required("robot");
  p.robot = robot.string();
  if (wc.robot_index(p.robot) < 0) {
    std::string known;
    for (const auto& r : wc.robots) known += (known.empty() ? "" : ", ") + r.id;
    robot.fail(fmt::format("expected a robot of the workcell ({}), got {}", known.empty() ? "none" : known, p.robot));
  }
  auto rad = m.optional("waypoints_rad");
  auto deg = m.optional("waypoints_deg");
  if (rad && deg) deg->fail("give either waypoints_rad or waypoints_deg, not both");
  if (!rad && !deg) m.fail_missing_one_of({"waypoints_rad", "waypoints_deg"});
  const YamlValue& w = rad ? *rad : *deg;
  for (const auto& item : w.items()) {
    auto q = item.numbers();
    if (deg)
      for (auto& x : q) x *= kDeg;
    if (!p.waypoints_rad.empty() && q.size() != p.waypoints_rad.front().size())
      item.fail(fmt::format("expected {} joint values like the first waypoint, got {}", p.waypoints_rad.front().size(), q.size()));
    p.waypoints_rad.push_back(std::move(q));
  }
  if (p.waypoints_rad.empty()) w.fail_expected("at least one waypoint");
  auto home_rad = m.optional("home_rad");
  auto home_deg = m.optional("home_deg");
  if (home_rad && home_deg) home_deg->fail("give either home_rad or home_deg, not both");
  if (home_rad || home_deg) {
    const YamlValue& h = home_rad ? *home_rad : *home_deg;
    p.home_rad = h.numbers();
    if (home_deg)
      for (auto& x : p.home_rad) x *= kDeg;
    if (p.home_rad.size() != p.waypoints_rad.front().size())
      h.fail(fmt::format("expected {} joint values like the waypoints, got {}", p.waypoints_rad.front().size(),
                         p.home_rad.size()));
  }
  if (auto x = m.optional("speed_fraction")) {
    p.speed_fraction = x->number_in(0.0, 1.0);
    if (p.speed_fraction <= 0) x->fail_expected("a fraction in (0, 1]");
  }
  if (auto x = m.optional("accel_fraction")) {
    p.accel_fraction = x->number_in(0.0, 1.0);
    if (p.accel_fraction <= 0) x->fail_expected("a fraction in (0, 1]");
  }
  if (auto x = m.optional("dwell_s")) p.dwell_s = x->non_negative();
  if (auto x = m.optional("start_s")) p.start_s = x->number();
  if (auto x = m.optional("cycle")) p.cycle = x->boolean();
  m.finish();
  return p;
}

Clothing read_clothing(const YamlValue& v, const MaterialLibrary& lib) {
  if (v.is_scalar()) {
    std::vector<std::string> names;
    for (const auto& c : clothing_presets()) names.push_back(c.name);
    return clothing_preset(v.one_of(names));
  }
  MapReader m(v);
  Clothing c;
  c.name = "custom";
  if (auto x = m.optional("top")) c.top = material_name(*x, lib);
  if (auto x = m.optional("pants")) c.pants = material_name(*x, lib);
  if (auto x = m.optional("skin")) c.skin = material_name(*x, lib);
  if (auto x = m.optional("shoes")) c.shoes = material_name(*x, lib);
  m.finish();
  return c;
}

ScriptSegment read_segment(const YamlValue& v) {
  MapReader m(v);
  ScriptSegment s;
  auto action = m.required("action");
  if (!parse_action(action.string(), s.action)) {
    std::vector<std::string> names(kActionNames.begin(), kActionNames.end());
    action.one_of(names);  // fails with the choices
  }
  auto path = m.optional("path_m");
  auto dur = m.optional("duration_s");
  if (path && dur) dur->fail("give either path_m (with speed_m_s) or duration_s, not both");
  if (!path && !dur) m.fail_missing_one_of({"path_m", "duration_s"});
  if (path) {
    for (const auto& p : path->items()) s.path_m.push_back(vec2(p));
    if (s.path_m.empty()) path->fail_expected("at least one point");
    if (auto x = m.optional("speed_m_s")) s.speed_m_s = x->positive();
  } else {
    s.duration_s = dur->positive();
  }
  if (auto f = m.optional("facing")) {
    if (f->is_scalar()) {
      s.facing = f->one_of({"path", "reverse"}) == "path" ? FacingMode::path : FacingMode::reverse;
    } else {
      MapReader fm(*f);
      auto yaw = fm.optional("yaw_deg");
      auto toward = fm.optional("toward_m");
      if (yaw && toward) toward->fail("give either yaw_deg or toward_m, not both");
      if (!yaw && !toward) f->fail("expected path, reverse, {yaw_deg: ...} or {toward_m: [x, y]}");
      if (yaw) {
        s.facing = FacingMode::fixed;
        s.facing_yaw_rad = yaw->number() * kDeg;
      } else {
        s.facing = FacingMode::toward;
        s.toward_m = vec2(*toward);
      }
      fm.finish();
    }
  }
  m.finish();
  return s;
}

PersonScript read_person(const YamlValue& v, const MaterialLibrary& lib) {
  MapReader m(v);
  PersonScript p;
  p.id = m.required("id").string();
  if (auto x = m.optional("clothing")) p.clothing = read_clothing(*x, lib);
  if (auto x = m.optional("height_m")) {
    p.height_m = x->number_in(0.5, 2.5);
  }
  if (auto x = m.optional("start_s")) p.start_s = x->number();
  if (auto x = m.optional("end_s")) {
    p.end_s = x->number();
    if (p.end_s <= p.start_s) x->fail(fmt::format("expected a time after start_s ({}), got {}", p.start_s, p.end_s));
  }
  p.start_m = vec2(m.required("start_m"));
  if (auto x = m.optional("start_yaw_deg")) p.start_yaw_rad = x->number() * kDeg;
  auto script = m.required("script");
  for (const auto& s : script.items()) p.segments.push_back(read_segment(s));
  if (p.segments.empty()) script.fail_expected("at least one segment");
  m.finish();
  return p;
}

void read_environment(const YamlValue& v, Environment& e, const MaterialLibrary& lib) {
  MapReader m(v);
  if (auto x = m.optional("floor")) e.floor = x->boolean();
  if (auto x = m.optional("frame")) e.frame = x->boolean();
  if (auto x = m.optional("floor_material")) e.floor_material = material_name(*x, lib);
  if (auto x = m.optional("frame_material")) e.frame_material = material_name(*x, lib);
  m.finish();
}

}  // namespace

Scenario empty_scenario(const WorkcellConfig& workcell, uint64_t seed) {
  Scenario s;
  s.name = "empty";
  s.source_name = "(programmatic)";
  s.workcell = workcell;
  s.seed = seed;
  s.clocks.assign(workcell.sensors.size(), SensorClock{});
  return s;
}

Scenario load_scenario_text(std::string_view text, std::string_view source_name, const std::filesystem::path& base) {
  const YamlValue root = parse_yaml(text, source_name);
  MapReader m(root);
  Scenario s;
  s.source_name = std::string(source_name);
  auto version = m.required("version");
  if (version.integer() != 1) version.fail_expected("1 (the only supported version)");
  if (auto x = m.optional("name")) s.name = x->string();
  {
    auto wc = m.required("workcell");
    const std::string w = wc.string();
    try {
      s.workcell = w == "default"   ? default_workcell()
                   : w == "testbed" ? testbed_workcell()
                                    : load_workcell_file(wc.path_value(base));
    } catch (const ConfigError& e) {
      // A name that is no file is most likely a misspelt embedded workcell.
      std::error_code ec;
      const bool no_file = !std::filesystem::exists(wc.path_value(base), ec);
      wc.fail(fmt::format("cannot load the workcell: {}{}", e.what(),
                          no_file ? "; the embedded workcells are 'default' and 'testbed'" : ""));
    }
  }
  s.clocks.assign(s.workcell.sensors.size(), SensorClock{});
  if (auto x = m.optional("duration_s")) s.duration_s = x->positive();
  if (auto x = m.optional("seed")) {
    const int seed = x->integer_at_least(0);
    s.seed = uint64_t(seed);
  }
  if (auto x = m.optional("artifacts")) read_artifacts(*x, s.artifacts);
  if (auto x = m.optional("sensor_clocks")) {
    MapReader c(*x);
    for (const auto& sensor : s.workcell.sensors) {
      auto entry = c.optional(sensor.id);
      if (!entry) continue;
      MapReader e(*entry);
      SensorClock& clk = s.clocks[size_t(s.workcell.sensor_index(sensor.id))];
      if (auto y = e.optional("clock_offset_s")) clk.clock_offset_s = y->number();
      if (auto y = e.optional("jitter_s")) clk.jitter_s = y->non_negative();
      e.finish();
    }
    c.finish();
  }
  MaterialLibrary lib;
  if (auto x = m.optional("materials"))
    for (const auto& item : x->items()) {
      s.materials.push_back(read_material(item));
      lib.add(s.materials.back());
    }
  if (auto x = m.optional("environment")) read_environment(*x, s.environment, lib);
  if (auto x = m.optional("objects")) {
    std::set<std::string> ids;
    for (const auto& item : x->items()) {
      s.objects.push_back(read_object(item, lib, base));
      if (!ids.insert(s.objects.back().id).second) item.fail(fmt::format("duplicate object id '{}'", s.objects.back().id));
    }
  }
  if (auto x = m.optional("robots")) {
    std::set<std::string> ids;
    for (const auto& item : x->items()) {
      s.programs.push_back(read_program(item, s.workcell));
      s.program_origins.push_back(fmt::format("{}: {}", s.source_name, item.path()));
      if (!ids.insert(s.programs.back().robot).second)
        item.fail(fmt::format("duplicate program for robot '{}'", s.programs.back().robot));
    }
  }
  if (auto x = m.optional("people")) {
    std::set<std::string> ids;
    for (const auto& item : x->items()) {
      s.people.push_back(read_person(item, lib));
      if (!ids.insert(s.people.back().id).second) item.fail(fmt::format("duplicate person id '{}'", s.people.back().id));
    }
  }
  m.finish();
  return s;
}

Scenario load_scenario_file(const std::filesystem::path& file) {
  return load_scenario_text(read_config_file(file), file.filename().string(), std::filesystem::absolute(file).parent_path());
}

namespace {

Scenario load_embedded_scenario(std::string_view file) {
  return load_scenario_text(embedded_file(file), fmt::format("{} (embedded)", file), std::filesystem::current_path());
}

}  // namespace

std::string_view default_scenario_yaml() { return embedded_file("default_scenario.yaml"); }
Scenario default_scenario() { return load_embedded_scenario("default_scenario.yaml"); }
std::string_view testbed_scenario_yaml() { return embedded_file("testbed_scenario.yaml"); }
Scenario testbed_scenario() { return load_embedded_scenario("testbed_scenario.yaml"); }

Scenario scenario_by_name(const std::string& name_or_file) {
  if (name_or_file.empty() || name_or_file == "default") return default_scenario();
  if (name_or_file == "testbed") return testbed_scenario();
  return load_scenario_file(name_or_file);
}

}  // namespace cellguard::sim
