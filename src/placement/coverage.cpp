#include "placement/coverage.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "background/accessibility.hpp"
#include "background/support.hpp"
#include "safety/safety_zone.hpp"
#include "safety/voxel_set_index.hpp"

namespace cellguard::placement {

void count_at_least(std::span<const BitGrid* const> observed, std::span<BitGrid> ge) {
  for (BitGrid& g : ge) g.clear();
  if (ge.empty()) return;
  const int64_t words = ge[0].word_count();
  const int planes = int(ge.size());
  for (const BitGrid* o : observed) {
    if (o->geometry() != ge[0].geometry()) throw std::invalid_argument("count_at_least: grid geometries differ");
    const uint64_t* src = o->words();
    // Highest plane first so that each sensor adds at most one to a voxel's count.
    for (int k = planes - 1; k >= 1; --k) {
      uint64_t* dst = ge[size_t(k)].words();
      const uint64_t* below = ge[size_t(k - 1)].words();
      for (int64_t i = 0; i < words; ++i) dst[i] |= below[i] & src[i];
    }
    uint64_t* first = ge[0].words();
    for (int64_t i = 0; i < words; ++i) first[i] |= src[i];
  }
}

namespace {

// The runtime's HALT predicate for an empty cell: does `possible` come within the safety
// radius of `danger` (cube gap, as safety::CollisionChecker decides)? Updates the halt
// fields of st with sample k. Overlap first: the gap query sees boundaries only.
class HaltCheck {
 public:
  HaltCheck(const GridGeometry& g, double radius_m) : radius_(radius_m, g.voxel_size_m()), a_(g), b_(g) {}
  void apply(const BitGrid& possible, const BitGrid& danger, int k, HaltStats& st) {
    const GridGeometry& g = possible.geometry();
    if (danger.count() == 0 || possible.count() == 0) return;
    int64_t gap2 = 0;
    Vec3i pv = Vec3i::Zero(), dv = Vec3i::Zero();
    a_.copy_from(possible);
    a_ &= danger;
    if (a_.count() > 0) {
      a_.for_each_set([&](int x, int y, int z) { pv = dv = Vec3i(x, y, z); });
    } else {
      safety::boundary_of(possible, a_);
      safety::boundary_of(danger, b_);
      ia_.build_from_grid(a_);
      ib_.build_from_grid(b_);
      const safety::GapQueryResult r = safety::min_cube_gap(ia_, ib_, scratch_);
      gap2 = r.gap2, pv = r.a, dv = r.b;
    }
    if (radius_.covers(gap2)) ++st.samples;
    const double sep = std::sqrt(double(gap2)) * g.voxel_size_m();
    if (st.sample < 0 || sep < st.separation_m) {
      st.separation_m = sep, st.sample = k;
      st.person_m = g.center_of(pv), st.danger_m = g.center_of(dv);
    }
  }

 private:
  safety::ZoneRadius radius_;
  BitGrid a_, b_;
  safety::VoxelSetIndex ia_, ib_;
  safety::GapQueryScratch scratch_;
};

// The empty-start steady state (CoverageStats::empty_start): P over the samples in program
// order, each sample's P = what (previous P ∪ access-face layers) reaches through its
// unobserved space, repeated over the cycle until a whole pass changes nothing. The sets only
// grow from pass to pass and are bounded, so this ends.
void empty_start_check(const LayoutObservations& obs, const std::vector<BitGrid>& unobserved,
                       background::SupportFilter& support, HaltCheck& halt, CoverageStats& st) {
  const GridGeometry& g = obs.grid();
  BitGrid faces(g), seeds(g), p(g), any(g);
  background::mark_face_layers(obs.access_faces, faces);
  std::vector<BitGrid> last(unobserved.size(), BitGrid(g));
  for (bool changed = true; changed;) {
    changed = false;
    for (size_t s = 0; s < unobserved.size(); ++s) {
      seeds.copy_from(p);
      seeds |= faces;
      background::connected_26(seeds, unobserved[s], p);
      changed |= !(p == last[s]);
      last[s].copy_from(p);
    }
  }
  st.empty_start.samples = 0;
  for (size_t s = 0; s < last.size(); ++s) {
    support.apply(last[s], last[s]);
    any |= last[s];
    if (obs.poses[s].danger.word_count() > 0) halt.apply(last[s], obs.poses[s].danger, int(s), st.empty_start);
  }
  st.empty_start_person_m3 = double(any.count()) * st.voxel_m3;
}

// Distance from the voxel boxes of `danger` to the access faces' planes (the faces of the grid
// box): per face, the gap to the danger voxel nearest to it.
void face_separation(const BitGrid& danger, std::span<const AccessFace> faces, int sample, CoverageStats& st) {
  const GridGeometry& g = danger.geometry();
  int lo[3] = {g.nx(), g.ny(), g.nz()}, hi[3] = {-1, -1, -1};
  danger.for_each_set([&](int x, int y, int z) {
    const int v[3] = {x, y, z};
    for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], v[a]), hi[a] = std::max(hi[a], v[a]);
  });
  if (hi[0] < 0) return;
  const double s = g.voxel_size_m();
  for (AccessFace f : faces) {
    double gap = 0.0;
    switch (f) {
      case AccessFace::x_min: gap = lo[0] * s; break;
      case AccessFace::x_max: gap = (g.nx() - 1 - hi[0]) * s; break;
      case AccessFace::y_min: gap = lo[1] * s; break;
      case AccessFace::y_max: gap = (g.ny() - 1 - hi[1]) * s; break;
      case AccessFace::z_max: gap = (g.nz() - 1 - hi[2]) * s; break;
    }
    if (st.face_sample < 0 || gap < st.face_separation_m) {
      st.face_separation_m = gap;
      st.face_nearest = f;
      st.face_sample = sample;
    }
  }
}

std::vector<const BitGrid*> enabled_grids(const PoseSample& p, std::span<const char> enabled) {
  std::vector<const BitGrid*> out;
  for (size_t s = 0; s < p.observed.size(); ++s)
    if (enabled.empty() || enabled[s]) out.push_back(&p.observed[s]);
  return out;
}

}  // namespace

CoverageStats coverage_stats(const LayoutObservations& obs, std::span<const char> enabled) {
  if (obs.poses.empty()) throw std::invalid_argument("coverage_stats: no pose samples");
  if (!enabled.empty() && int(enabled.size()) != obs.sensor_count())
    throw std::invalid_argument("coverage_stats: enabled has the wrong size");
  const GridGeometry& g = obs.grid();
  CoverageStats st;
  st.voxel_m3 = g.voxel_size_m() * g.voxel_size_m() * g.voxel_size_m();
  st.monitored_m3 = double(g.voxel_count()) * st.voxel_m3;

  // Domain: not static, and free of robots at one sample at least.
  BitGrid robot_always(g);
  robot_always.fill_all();
  for (const PoseSample& p : obs.poses) robot_always &= p.robots;
  BitGrid domain(g);
  domain.fill_all();
  domain.and_not(obs.static_occupied);
  domain.and_not(robot_always);

  std::vector<BitGrid> min_ge(kMaxRedundancy, domain);  // AND over samples of (ge | robots)
  std::vector<BitGrid> ge(kMaxRedundancy, BitGrid(g));
  BitGrid tmp(g);
  double warning_m3_sum = 0.0, wua_sum = 0.0, wpp_sum = 0.0;
  std::optional<background::SupportFilter> support;
  BitGrid possible(g), person_any(g);
  if (obs.people) support.emplace(g, *obs.people, obs.access_faces), st.warning_person_possible_m3_max = 0.0;
  std::optional<HaltCheck> halt;
  if (obs.people && obs.safety_radius_m >= 0.0) halt.emplace(g, obs.safety_radius_m), st.halt.samples = 0;
  int sample = 0;
  std::vector<BitGrid> unobserved_at;  // per sample, for the empty-start check
  int64_t warning_ge[kMaxRedundancy + 1] = {0, 0, 0, 0};
  for (const PoseSample& p : obs.poses) {
    const std::vector<const BitGrid*> grids = enabled_grids(p, enabled);
    count_at_least(grids, ge);
    for (int k = 0; k < kMaxRedundancy; ++k) {
      tmp.copy_from(ge[size_t(k)]);
      tmp |= p.robots;
      min_ge[size_t(k)] &= tmp;
    }
    // This sample's warning zone where a person could be.
    BitGrid zone = p.warning;
    zone.and_not(obs.static_occupied);
    zone.and_not(p.robots);
    const int64_t zone_voxels = zone.count();
    st.warning_voxels += zone_voxels;
    warning_m3_sum += double(zone_voxels) * st.voxel_m3;
    for (int k = 0; k < kMaxRedundancy; ++k) warning_ge[k + 1] += zone.count_and(ge[size_t(k)]);
    zone.and_not(ge[0]);
    const double wua = double(zone.count_and(obs.accessible)) * st.voxel_m3;
    wua_sum += wua;
    st.warning_unobserved_accessible_m3_max = std::max(st.warning_unobserved_accessible_m3_max, wua);
    if (support) {
      // This sample's unobserved accessible space (not the robot) that a grounded person
      // could reach: the runtime's possibly-a-person set for an empty cell.
      possible.copy_from(domain);
      possible.and_not(ge[0]);
      possible.and_not(p.robots);
      possible &= obs.accessible;
      if (halt) unobserved_at.push_back(possible);
      support->apply(possible, possible);
      person_any |= possible;
      const double wpp = double(zone.count_and(possible)) * st.voxel_m3;
      wpp_sum += wpp;
      st.warning_person_possible_m3_max = std::max(st.warning_person_possible_m3_max, wpp);
      if (halt && p.danger.word_count() > 0) {
        halt->apply(possible, p.danger, sample, st.halt);
        face_separation(p.danger, obs.access_faces, sample, st);
      }
    }
    ++sample;
  }
  const int64_t domain_voxels = domain.count();
  st.domain_m3 = double(domain_voxels) * st.voxel_m3;
  for (int k = 1; k <= kMaxRedundancy; ++k)
    st.share_ge[k] = domain_voxels ? double(min_ge[size_t(k - 1)].count()) / double(domain_voxels) : 0.0;
  tmp.copy_from(domain);
  tmp.and_not(min_ge[0]);
  st.unobserved_m3 = double(tmp.count()) * st.voxel_m3;
  st.unobserved_accessible_m3 = double(tmp.count_and(obs.accessible)) * st.voxel_m3;
  const double n = double(obs.poses.size());
  st.warning_m3_mean = warning_m3_sum / n;
  st.warning_unobserved_accessible_m3_mean = wua_sum / n;
  if (support && halt) empty_start_check(obs, unobserved_at, *support, *halt, st);
  if (support) {
    st.person_possible_m3 = double(person_any.count()) * st.voxel_m3;
    st.warning_person_possible_m3_mean = wpp_sum / n;
  }
  for (int k = 1; k <= kMaxRedundancy; ++k)
    st.warning_share_ge[k] = st.warning_voxels ? double(warning_ge[k]) / double(st.warning_voxels) : 0.0;
  st.warning_ge2_voxels = warning_ge[2];
  return st;
}

std::vector<SensorContribution> single_fault_view(const LayoutObservations& obs, const CoverageStats& all) {
  std::vector<SensorContribution> out;
  const int n = obs.sensor_count();
  std::vector<char> enabled(size_t(n), 1);
  for (int s = 0; s < n; ++s) {
    enabled[size_t(s)] = 0;
    SensorContribution c;
    c.sensor = s;
    c.without = coverage_stats(obs, enabled);
    c.exclusive_m3 = (all.share_ge[1] - c.without.share_ge[1]) * all.domain_m3;
    c.warning_ge2_lost = all.warning_share_ge[2] - c.without.warning_share_ge[2];
    out.push_back(c);
    enabled[size_t(s)] = 1;
  }
  return out;
}

void min_count_grid(const LayoutObservations& obs, Grid<uint8_t>& out, std::span<const char> enabled) {
  const GridGeometry& g = obs.grid();
  if (out.geometry() != g) out = Grid<uint8_t>(g);
  out.fill(kNotInDomain);
  std::vector<uint8_t> count(size_t(g.voxel_count()));
  for (const PoseSample& p : obs.poses) {
    std::fill(count.begin(), count.end(), uint8_t(0));
    for (const BitGrid* o : enabled_grids(p, enabled))
      o->for_each_set([&](int x, int y, int z) { ++count[size_t(g.index(x, y, z))]; });
    p.robots.for_each_set([&](int x, int y, int z) { count[size_t(g.index(x, y, z))] = kNotInDomain; });
    for (int64_t i = 0; i < g.voxel_count(); ++i) out[i] = std::min(out[i], count[size_t(i)]);
  }
}

}  // namespace cellguard::placement
