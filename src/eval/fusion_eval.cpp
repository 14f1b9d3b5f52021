#include "eval/fusion_eval.hpp"

#include <fmt/format.h>

#include <cmath>

#include "eval/output.hpp"
#include "eval/sim_frames.hpp"
#include "fusion/fuse.hpp"
#include "sim/simulator.hpp"

namespace cellguard::eval {

namespace {

const Vec3d kBoxSize_m(0.5, 0.4, 0.45);
const Vec3d kCartSize_m(0.6, 0.5, 0.25);
constexpr double kTrackStartX_m = -1.55;
constexpr double kTrackY_m = 0.0;
constexpr int kRegionMarginVox = 3;
constexpr double kStartStill_s = 0.5;  // the moving cart starts after this

// Index range [lo, hi] of the voxels whose centres lie in [a, b] along one axis.
void centre_range(double a, double b, double origin, double s, int& lo, int& hi) {
  lo = int(std::ceil((a - origin) / s - 0.5 - 1e-9));
  hi = int(std::floor((b - origin) / s - 0.5 + 1e-9));
}

// The ideal box (bottom-centre at p) and the region of interest around it.
struct BoxVoxels {
  Vec3i lo = Vec3i::Zero(), hi = Vec3i::Zero();  // solid voxel box
  Vec3i region_lo = Vec3i::Zero(), region_hi = Vec3i::Zero();
  std::vector<Vec3i> shell;
};

BoxVoxels box_voxels(const GridGeometry& g, const Vec3d& p) {
  BoxVoxels b;
  const double s = g.voxel_size_m();
  const Vec3d lo_m(p.x() - 0.5 * kBoxSize_m.x(), p.y() - 0.5 * kBoxSize_m.y(), p.z());
  const Vec3d hi_m = lo_m + kBoxSize_m;
  for (int i = 0; i < 3; ++i) centre_range(lo_m[i], hi_m[i], g.origin_m()[i], s, b.lo[i], b.hi[i]);
  // Region: the box grown by the margin, but only above the cart top (+ half a voxel).
  b.region_lo = b.lo - Vec3i::Constant(kRegionMarginVox);
  b.region_hi = b.hi + Vec3i::Constant(kRegionMarginVox);
  b.region_lo.z() = int(std::floor((p.z() + 0.5 * s - g.origin_m().z()) / s - 0.5)) + 1;
  b.region_lo = b.region_lo.cwiseMax(Vec3i::Zero());
  b.region_hi = b.region_hi.cwiseMin(g.dims() - Vec3i::Ones());
  for (int z = std::max(b.lo.z(), b.region_lo.z()); z <= b.hi.z(); ++z)
    for (int y = b.lo.y(); y <= b.hi.y(); ++y)
      for (int x = b.lo.x(); x <= b.hi.x(); ++x) {
        const bool side = x == b.lo.x() || x == b.hi.x() || y == b.lo.y() || y == b.hi.y() || z == b.hi.z();
        if (side && g.contains(x, y, z)) b.shell.emplace_back(x, y, z);
      }
  return b;
}

sim::SceneObject cart_object(const std::string& id, const Vec3d& size, double z, const std::string& material) {
  sim::SceneObject o;
  o.id = id;
  o.shape = sim::ObjectShape::box;
  o.size_m = size;
  o.material = material;
  o.T_world_object = Pose3d::Identity();
  o.T_world_object.translation() = Vec3d(kTrackStartX_m, kTrackY_m, z);
  return o;
}

// One cycle: render, fuse, classify, compare.
class Comparer {
 public:
  Comparer(const WorkcellConfig& wc, bool compare_raycast)
      : compare_raycast_(compare_raycast),
        model_(wc), buffers_(model_), fused_(model_), occupied_(model_.grid()), free_(model_.grid()),
        unknown_(model_.grid()) {}

  FusionSample measure(sim::Simulator& simulator, double t_s, int box_object) {
    render_cycle_frames(simulator, t_s, frames_, present_);
    ptrs_.assign(frames_.size(), nullptr);
    for (size_t i = 0; i < frames_.size(); ++i)
      if (present_[i]) ptrs_[i] = &frames_[i];
    const Vec3d p = simulator.world().object_pose(box_object, t_s).translation();
    const BoxVoxels box = box_voxels(model_.grid(), p);
    FusionSample s;
    s.time_s = t_s;
    s.x_m = p.x() - kTrackStartX_m;
    if (compare_raycast_) {
      fusion::fuse(model_, ptrs_, buffers_, fused_, Integrator::raycast);
      s.raycast_rates = compare(box);
    }
    fusion::fuse(model_, ptrs_, buffers_, fused_);
    s.rates = compare(box);
    const std::vector<double> d2 = nearest_dist2(sensor_, box.shell);
    for (double d : d2) ++s.sensor_by_dist2[size_t(std::min(4.0, d))];
    int64_t seen = 0;
    for (const Vec3i& v : box.shell) seen += fused_.observed_count.at(v) > 0;
    s.visible_share = box.shell.empty() ? 0.0 : double(seen) / double(box.shell.size());
    return s;
  }

 private:
  FpFn compare(const BoxVoxels& box) {
    fusion::classify(fused_, model_.config(), occupied_, free_, unknown_);
    sensor_.clear();
    for (int z = box.region_lo.z(); z <= box.region_hi.z(); ++z)
      for (int y = box.region_lo.y(); y <= box.region_hi.y(); ++y)
        for (int x = box.region_lo.x(); x <= box.region_hi.x(); ++x)
          if (occupied_.test(x, y, z)) sensor_.emplace_back(x, y, z);
    return paper_fp_fn(sensor_, box.shell);
  }

  bool compare_raycast_ = true;
  fusion::FusionModel model_;
  fusion::FusionBuffers buffers_;
  fusion::FusedGrid fused_;
  BitGrid occupied_, free_, unknown_;
  std::vector<DepthFrame> frames_;
  std::vector<char> present_;
  std::vector<const DepthFrame*> ptrs_;
  std::vector<Vec3i> sensor_;
};

}  // namespace

WorkcellConfig fusion_testbed(double voxel_size_m) {
  WorkcellConfig wc = testbed_workcell();
  wc.robots.clear();
  wc.name = "fusion-testbed";
  if (voxel_size_m > 0) set_voxel_size(wc, voxel_size_m);
  return wc;
}

std::vector<FusionEvalResult::PositionStats> FusionEvalResult::static_positions() const {
  std::vector<PositionStats> out(position_x_m.size());
  std::vector<RunningStats> fp(out.size()), fn(out.size()), vis(out.size()), rfp(out.size()), rfn(out.size());
  for (const auto& s : samples) {
    if (s.moving || s.position < 0 || s.position >= int(out.size())) continue;
    const size_t i = size_t(s.position);
    fp[i].add(s.rates.false_positive);
    fn[i].add(s.rates.false_negative);
    rfp[i].add(s.raycast_rates.false_positive);
    rfn[i].add(s.raycast_rates.false_negative);
    vis[i].add(s.visible_share);
    for (size_t b = 0; b < s.sensor_by_dist2.size(); ++b) out[i].sensor_by_dist2[b] += s.sensor_by_dist2[b];
  }
  for (size_t i = 0; i < out.size(); ++i) {
    PositionStats& p = out[i];
    p.x_m = position_x_m[i];
    p.fp_mean = fp[i].mean(), p.fp_std = fp[i].stddev();
    p.fn_mean = fn[i].mean(), p.fn_std = fn[i].stddev();
    p.visible = vis[i].mean();
    p.samples = int(fp[i].count());
    p.raycast_fp_mean = rfp[i].mean(), p.raycast_fn_mean = rfn[i].mean();
  }
  return out;
}

FusionEvalResult run_fusion_eval(const FusionEvalOptions& o) {
  FusionEvalResult r;
  const WorkcellConfig wc = fusion_testbed(o.voxel_size_m);
  r.voxel_size_m = wc.voxel_size_m;
  r.box_size_m = kBoxSize_m;
  Comparer comparer(wc, o.compare_raycast);
  const double period = wc.timing.sensor_period_s;
  const double hold_s = o.static_s > 0 ? o.static_s : o.quick ? 0.3 : 10.0;
  const int hold_cycles = std::max(1, int(std::lround(hold_s / period)));
  const int samples = std::min(hold_cycles, o.static_samples > 0 ? o.static_samples : o.quick ? 2 : 10);
  const auto scenario = [&](bool moving, double x_m) {
    sim::Scenario sc = sim::empty_scenario(wc, o.seed);
    sc.name = moving ? "fusion-moving" : "fusion-static";
    sim::SceneObject cart = cart_object("cart", kCartSize_m, 0.0, "matte_grey");
    sim::SceneObject box = cart_object("box", kBoxSize_m, kCartSize_m.z(), "cardboard");
    const double end_x = kTrackStartX_m + o.spacing_m * (o.positions - 1);
    for (sim::SceneObject* obj : {&cart, &box}) {
      const double z = obj->T_world_object.translation().z();
      obj->T_world_object.translation() = Vec3d(kTrackStartX_m + x_m, kTrackY_m, z);
      if (moving) {
        sim::Track tr;
        tr.path_m = {Vec3d(kTrackStartX_m, kTrackY_m, z), Vec3d(end_x, kTrackY_m, z)};
        tr.speed_m_s = o.speed_m_s;
        tr.start_s = kStartStill_s;
        obj->track = tr;
      }
    }
    sc.objects = {cart, box};
    sc.duration_s = moving ? kStartStill_s + (end_x - kTrackStartX_m) / o.speed_m_s : hold_s + 1.0;
    sim::SimulatorOptions so;
    so.ground_truth = false;
    so.truth_images = false;
    return std::make_unique<sim::Simulator>(std::move(sc), so);
  };
  constexpr int kBoxObject = 1;
  for (int k = 0; k < o.positions; ++k) {
    const double x = o.spacing_m * k;
    r.position_x_m.push_back(x);
    if (k < o.first_position) continue;
    auto simulator = scenario(false, x);
    for (int k2 = 0; k2 < samples; ++k2) {
      // From once every sensor has delivered (its phase), evenly spread over the hold.
      const int c = int(int64_t(k2) * hold_cycles / samples);
      FusionSample s = comparer.measure(*simulator, 0.1 + c * period, kBoxObject);
      s.position = k;
      r.samples.push_back(s);
    }
  }
  if (o.moving) {
    auto simulator = scenario(true, 0.0);
    const double end_s = simulator->scenario().duration_s;
    // Quick mode samples every 15th cycle (22.5 cm apart); full mode every cycle.
    const int step = o.moving_step > 0 ? o.moving_step : o.quick ? 15 : 1;
    for (int c = 0;; c += step) {
      const double t = kStartStill_s + c * period;
      if (t > end_s + 1e-9) break;
      FusionSample s = comparer.measure(*simulator, t, kBoxObject);
      s.moving = true;
      r.samples.push_back(s);
    }
  }
  return r;
}

}  // namespace cellguard::eval
