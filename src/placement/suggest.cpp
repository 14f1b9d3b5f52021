#include "placement/suggest.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <stdexcept>

namespace cellguard::placement {

std::vector<SensorConfig> sensor_models(std::span<const SensorConfig> sensors, std::vector<int>& model_of_sensor) {
  std::vector<SensorConfig> models;
  model_of_sensor.clear();
  for (const SensorConfig& s : sensors) {
    int found = -1;
    for (size_t m = 0; m < models.size() && found < 0; ++m) {
      const SensorConfig& o = models[m];
      if (o.modality == s.modality && o.width_px == s.width_px && o.height_px == s.height_px &&
          o.intrinsics.fx == s.intrinsics.fx && o.intrinsics.fy == s.intrinsics.fy && o.intrinsics.cx == s.intrinsics.cx &&
          o.intrinsics.cy == s.intrinsics.cy && o.intrinsics.distortion == s.intrinsics.distortion &&
          o.min_range_m == s.min_range_m && o.max_range_m == s.max_range_m)
        found = int(m);
    }
    if (found < 0) {
      found = int(models.size());
      models.push_back(s);
    }
    model_of_sensor.push_back(found);
  }
  return models;
}

Vec3d workspace_centre(std::span<const RobotSample> samples, const GridGeometry& grid) {
  Vec3d sum = Vec3d::Zero();
  int64_t n = 0;
  for (const RobotSample& s : samples) {
    if (s.warning.word_count() == 0) continue;
    s.warning.for_each_set([&](int x, int y, int z) {
      sum += grid.center_of({x, y, z});
      ++n;
    });
  }
  if (n == 0) {
    const Aabb b = grid.bounds();
    return 0.5 * (b.min_m + b.max_m);
  }
  return sum / double(n);
}

namespace {

// Points along a segment, both ends included, at most spacing_m apart.
std::vector<Vec3d> along(const Vec3d& a, const Vec3d& b, double spacing_m) {
  const int n = std::max(1, int(std::ceil((b - a).norm() / spacing_m - 1e-9)));
  std::vector<Vec3d> out;
  for (int i = 0; i <= n; ++i) out.push_back(a + (b - a) * (double(i) / n));
  return out;
}

}  // namespace

std::vector<Candidate> candidate_mounts(const WorkcellConfig& workcell, std::span<const SensorConfig> models,
                                        const Vec3d& centre_m, const SuggestOptions& options) {
  const Vec3d lo = workcell.bounds_min_m, hi = workcell.bounds_max_m;
  double z = hi.z() - options.below_top_m;
  if (options.mount_height_m > 0.0) {
    z = options.mount_height_m;
  } else if (!workcell.sensors.empty()) {
    z = -1e300;
    for (const SensorConfig& s : workcell.sensors) z = std::max(z, s.T_world_sensor.translation().z());
  }
  const double x0 = lo.x() + options.inset_m, x1 = hi.x() - options.inset_m;
  const double y0 = lo.y() + options.inset_m, y1 = hi.y() - options.inset_m;
  const Vec3d corner[4] = {{x0, y0, z}, {x1, y0, z}, {x1, y1, z}, {x0, y1, z}};
  std::vector<Vec3d> mounts;
  for (int e = 0; e < 4; ++e) {
    std::vector<Vec3d> pts = along(corner[e], corner[(e + 1) % 4], options.spacing_m);
    pts.pop_back();  // the next edge starts with it
    mounts.insert(mounts.end(), pts.begin(), pts.end());
  }
  std::vector<Candidate> out;
  for (const Vec3d& eye : mounts) {
    Vec3d horiz(centre_m.x() - eye.x(), centre_m.y() - eye.y(), 0.0);
    if (horiz.norm() < 1e-6) horiz = Vec3d::UnitX();
    const Vec3d perp = Vec3d(-horiz.y(), horiz.x(), 0.0).normalized();
    const Vec3d targets[4] = {{centre_m.x(), centre_m.y(), 0.5},
                              {centre_m.x(), centre_m.y(), 0.0},
                              Vec3d(centre_m.x(), centre_m.y(), 0.3) + 0.75 * perp,
                              Vec3d(centre_m.x(), centre_m.y(), 0.3) - 0.75 * perp};
    for (const Vec3d& target : targets)
      for (size_t m = 0; m < models.size(); ++m) {
        Candidate c;
        c.sensor = models[m];
        c.model = int(m);
        c.eye_m = eye;
        c.target_m = target;
        c.sensor.T_world_sensor = look_at(eye, target);
        out.push_back(c);
      }
  }
  return out;
}

namespace {

using Words = std::vector<uint64_t>;

// The search state: per candidate, per sample, its observed bits over that sample's zone
// voxels (compact), and its free volume seen at every sample (a full grid).
struct SearchTables {
  std::vector<std::vector<Words>> zone_bits;  // [candidate][sample]
  std::vector<BitGrid> free_seen;             // [candidate]
  std::vector<int64_t> zone_voxels;           // [sample]
  int64_t free_total = 0;
};

SearchTables build_tables(const SceneAtSample& scene_at, const StaticAnalysis& statics,
                          std::span<const RobotSample> samples, std::span<const Candidate> candidates,
                          const SuggestOptions& options) {
  const GridGeometry& g = statics.static_occupied.geometry();
  BitGrid robot_always(g);
  robot_always.fill_all();
  for (const RobotSample& s : samples)
    if (s.robots.word_count()) robot_always &= s.robots;
    else robot_always.clear();
  BitGrid domain(g);
  domain.fill_all();
  domain.and_not(statics.static_occupied);
  domain.and_not(robot_always);
  SearchTables t;
  t.free_total = domain.count();
  t.zone_bits.assign(candidates.size(), std::vector<Words>(samples.size()));
  t.free_seen.assign(candidates.size(), domain);
  std::vector<SensorView> views;
  for (const Candidate& c : candidates) views.push_back(sensor_view(c.sensor));
  SampledDepth depth;
  BitGrid obs(g);
  for (size_t p = 0; p < samples.size(); ++p) {
    BitGrid zone = samples[p].warning.word_count() ? samples[p].warning : BitGrid(g);
    zone.and_not(statics.static_occupied);
    if (samples[p].robots.word_count()) zone.and_not(samples[p].robots);
    std::vector<int64_t> voxels;
    zone.for_each_set([&](int x, int y, int z) { voxels.push_back(g.index(x, y, z)); });
    t.zone_voxels.push_back(int64_t(voxels.size()));
    const RayScene& scene = scene_at(int(p));
    for (size_t c = 0; c < candidates.size(); ++c) {
      const int stride = stride_for_spacing(views[c], g, options.search_ray_spacing_voxels * g.voxel_size_m());
      render_depth(scene, views[c], stride, depth);
      observe_projective(views[c], depth, obs);
      Words& bits = t.zone_bits[c][p];
      bits.assign((voxels.size() + 63) / 64, 0);
      for (size_t i = 0; i < voxels.size(); ++i)
        if (obs.test(g.coords(voxels[i]))) bits[i >> 6] |= 1ull << (i & 63);
      if (samples[p].robots.word_count()) obs |= samples[p].robots;
      t.free_seen[c] &= obs;
    }
  }
  return t;
}

LayoutScore score_of(const SearchTables& t, std::span<const int> layout, int& evaluations) {
  ++evaluations;
  LayoutScore s;
  s.free_total = t.free_total;
  for (size_t p = 0; p < t.zone_voxels.size(); ++p) {
    s.warning_total += t.zone_voxels[p];
    if (layout.empty()) continue;
    const size_t words = t.zone_bits[size_t(layout[0])][p].size();
    for (size_t w = 0; w < words; ++w) {
      uint64_t ge1 = 0, ge2 = 0;
      for (int c : layout) {
        const uint64_t b = t.zone_bits[size_t(c)][p][w];
        ge2 |= ge1 & b;
        ge1 |= b;
      }
      s.warning_ge2 += std::popcount(ge2);
      s.warning_ge1 += std::popcount(ge1);
    }
  }
  if (!layout.empty()) {
    const BitGrid& first = t.free_seen[size_t(layout[0])];
    for (int64_t w = 0; w < first.word_count(); ++w) {
      uint64_t any = 0;
      for (int c : layout) any |= t.free_seen[size_t(c)].words()[w];
      s.free_ge1 += std::popcount(any);
    }
  }
  return s;
}

// One sensor per mount: two candidates closer than this share a mount (a second sensor on
// the same bracket adds no viewpoint and fails with it).
constexpr double kSameMount_m = 0.1;

bool mount_taken(std::span<const Candidate> cands, std::span<const int> layout, int c, int except_slot = -1) {
  for (size_t i = 0; i < layout.size(); ++i)
    if (int(i) != except_slot &&
        (cands[size_t(layout[i])].eye_m - cands[size_t(c)].eye_m).norm() < kSameMount_m)
      return true;
  return false;
}

// Swap one slot at a time for the best candidate of its model while the score rises.
LayoutScore improve(const SearchTables& t, std::span<const Candidate> cands, std::vector<int>& layout,
                    int max_passes, int& evaluations) {
  LayoutScore best = score_of(t, layout, evaluations);
  for (int pass = 0; pass < max_passes; ++pass) {
    bool improved = false;
    for (size_t i = 0; i < layout.size(); ++i) {
      const int keep = layout[i];
      int best_c = keep;
      for (int c = 0; c < int(cands.size()); ++c) {
        if (cands[size_t(c)].model != cands[size_t(keep)].model) continue;
        if (mount_taken(cands, layout, c, int(i))) continue;
        layout[i] = c;
        const LayoutScore s = score_of(t, layout, evaluations);
        if (best < s) {
          best = s;
          best_c = c;
        }
      }
      layout[i] = best_c;
      improved |= best_c != keep;
    }
    if (!improved) break;
  }
  return best;
}

}  // namespace

SuggestResult suggest_layout(const SceneAtSample& scene_at, const StaticAnalysis& statics,
                             std::span<const RobotSample> samples, std::vector<Candidate> candidates,
                             std::span<const int> slot_models, std::span<const Candidate> current,
                             const SuggestOptions& options) {
  if (samples.empty()) throw std::invalid_argument("suggest_layout: at least one pose sample");
  const size_t first_current = candidates.size();
  candidates.insert(candidates.end(), current.begin(), current.end());
  SuggestResult r;
  r.candidates = int(candidates.size());
  const SearchTables t = build_tables(scene_at, statics, samples, candidates, options);

  // Greedy: the candidate (of a model with a free slot) that raises the score most.
  std::vector<int> remaining(slot_models.begin(), slot_models.end());
  std::vector<int> greedy;
  while (!remaining.empty()) {
    int best_c = -1;
    LayoutScore best;
    for (int c = 0; c < int(candidates.size()); ++c) {
      if (std::find(remaining.begin(), remaining.end(), candidates[size_t(c)].model) == remaining.end()) continue;
      if (mount_taken(candidates, greedy, c)) continue;
      greedy.push_back(c);
      const LayoutScore s = score_of(t, greedy, r.evaluations);
      greedy.pop_back();
      if (best_c < 0 || best < s) {
        best = s;
        best_c = c;
      }
    }
    if (best_c < 0) throw std::invalid_argument("suggest_layout: no candidate for a sensor model");
    greedy.push_back(best_c);
    remaining.erase(std::find(remaining.begin(), remaining.end(), candidates[size_t(best_c)].model));
  }
  r.greedy_score = score_of(t, greedy, r.evaluations);
  std::vector<int> layout = greedy;
  r.score = improve(t, candidates, layout, options.max_passes, r.evaluations);

  // The current layout as a second seed (when it has the slots' models).
  if (!current.empty()) {
    std::vector<int> seed;
    for (size_t i = 0; i < current.size(); ++i) seed.push_back(int(first_current + i));
    r.current_score = score_of(t, seed, r.evaluations);
    std::vector<int> a(slot_models.begin(), slot_models.end()), b;
    for (int c : seed) b.push_back(candidates[size_t(c)].model);
    std::sort(a.begin(), a.end());
    std::sort(b.begin(), b.end());
    if (a == b) {
      const LayoutScore s = improve(t, candidates, seed, options.max_passes, r.evaluations);
      if (r.score < s) {
        r.score = s;
        layout = seed;
        r.from_current = true;
      }
    }
  }
  for (int c : layout) r.layout.push_back(candidates[size_t(c)]);
  return r;
}

std::string layout_yaml(std::span<const Candidate> layout) {
  std::string out = "sensors:\n";
  std::vector<int> per_modality(2, 0);
  for (const Candidate& c : layout) {
    const SensorConfig& s = c.sensor;
    const bool range = s.modality == Modality::range;
    const int k = ++per_modality[range ? 0 : 1];
    out += fmt::format("  - id: {}_{}\n", to_string(s.modality), k);
    out += fmt::format("    modality: {}\n", to_string(s.modality));
    out += fmt::format("    resolution: {{width_px: {}, height_px: {}}}\n", s.width_px, s.height_px);
    out += fmt::format("    intrinsics: {{fx: {}, fy: {}, cx: {}, cy: {}", s.intrinsics.fx, s.intrinsics.fy,
                       s.intrinsics.cx, s.intrinsics.cy);
    if (s.intrinsics.has_distortion())
      out += fmt::format(", distortion: [{}, {}, {}, {}, {}]", s.intrinsics.distortion[0], s.intrinsics.distortion[1],
                         s.intrinsics.distortion[2], s.intrinsics.distortion[3], s.intrinsics.distortion[4]);
    out += "}\n";
    out += fmt::format("    T_world_sensor: {{position_m: [{:.3f}, {:.3f}, {:.3f}], look_at_m: [{:.3f}, {:.3f}, {:.3f}]}}\n",
                       c.eye_m.x(), c.eye_m.y(), c.eye_m.z(), c.target_m.x(), c.target_m.y(), c.target_m.z());
    out += fmt::format("    frame_rate_hz: {}\n    phase_s: {}\n", s.frame_rate_hz, s.phase_s);
    out += fmt::format("    range_m: {{min: {}, max: {}}}\n", s.min_range_m, s.max_range_m);
    if (range)
      out += fmt::format("    range: {{noise_sigma_at_1m_m: {}, noise_growth_per_m: {}, exposure_s: {}, min_ir_return: {}}}\n",
                         s.range.noise_sigma_at_1m_m, s.range.noise_growth_per_m, s.range.exposure_s, s.range.min_ir_return);
    else
      out += fmt::format("    stereo: {{baseline_m: {}, disparity_sigma_px: {}, exposure_s: {}, min_texture: {}, "
                         "projector_range_m: {}}}\n",
                         s.stereo.baseline_m, s.stereo.disparity_sigma_px, s.stereo.exposure_s, s.stereo.min_texture,
                         s.stereo.projector_range_m);
  }
  return out;
}

}  // namespace cellguard::placement
