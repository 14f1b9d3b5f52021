// The fast sweep's kernels against their reference twins and against the geometry they
// must cover: the arc sampler and its step, the interior shortcut, and the whole zone.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "robot/danger_zone.hpp"
#include "robot/internal/arc_sweep.hpp"
#include "robot/occupancy.hpp"
#include "robot_test_util.hpp"

namespace cellguard::robot_internal {
namespace {

constexpr double kCell = 0.025;

GridGeometry test_geometry() { return GridGeometry(Vec3d::Constant(-1.0), Vec3d::Constant(1.0), kCell); }

SweepMotion random_motion(std::mt19937& rng, bool prismatic) {
  std::uniform_real_distribution<double> u(-1, 1);
  SweepMotion m;
  m.prismatic = prismatic;
  m.u = Vec3d(u(rng), u(rng), u(rng)).normalized();
  if (u(rng) > 0.5) m.u = Vec3d::UnitZ();  // grid-aligned axes too
  m.a = 0.2 * Vec3d(u(rng), u(rng), u(rng));
  m.width = prismatic ? 0.05 + 0.2 * (u(rng) + 1) : 0.05 + 0.8 * (u(rng) + 1);
  m.d0 = -m.width * 0.5 * (u(rng) + 1);
  return m;
}

// The recurrence sampler marks the cells of the reference's samples (each from its own
// rotation matrix); single-precision positions may flip a cell at a boundary, so the two
// must agree on all but a tiny share, and each differing cell touches a common one.
TEST(ArcSweep, FastSamplerMatchesReferenceTwin) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  const GridGeometry g = test_geometry();
  int64_t cells = 0, differing = 0;
  for (int trial = 0; trial < 300; ++trial) {
    SweepMotion m = random_motion(rng, trial % 10 == 0);
    m.step_m = 0.25 * kCell + 0.7 * kCell * (u(rng) + 1) * 0.5;
    const Vec3d p = 0.5 * Vec3d(u(rng), u(rng), u(rng));
    const ArcFrame f = arc_frame(m, g, p);
    const int n = arc_steps(m, f, m.width);
    const double step = n ? m.width / n : 0.0;
    BitGrid fast(g), ref(g);
    SampleMarker mf(fast), mr(ref);
    sample_arc(m, f, std::cos(m.d0), std::sin(m.d0), std::cos(step), std::sin(step), m.d0, step, n, mf);
    reference_sample_arc(m, g, p, m.d0, m.d0 + m.width, n, mr);
    ASSERT_EQ(mf.samples(), mr.samples());
    EXPECT_EQ(mf.outside(), 0);
    cells += ref.count();
    const int64_t d = fast.count() + ref.count() - 2 * fast.count_and(ref);
    differing += d;
    if (d) {
      BitGrid tmp(g), near(g);
      Box b = empty_box();
      fast.for_each_set([&](int x, int y, int z) { grow(b, x, y, z); });
      dilate26_or(fast, b, tmp, near);
      EXPECT_EQ(near.count_and(ref), ref.count()) << trial;
    }
  }
  std::printf("arc sampler: %lld reference cells, %lld differing\n", (long long)cells, (long long)differing);
  EXPECT_LE(differing, cells / 1000);
}

// For an axis along the grid's z the per-column kernel sets exactly the cells of the
// per-cell kernel run on each cell of the column.
TEST(ArcSweep, ColumnKernelMatchesPerCellKernel) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(-1, 1);
  const GridGeometry g = test_geometry();
  const Vec3d o = g.origin_m() + Vec3d::Constant(0.5 * kCell);
  int64_t cells = 0;
  for (int trial = 0; trial < 100; ++trial) {
    SweepMotion m = random_motion(rng, false);
    m.u = Vec3d(0.0, 0.0, trial % 2 ? 1.0 : -1.0);
    const int x = 20 + int(rng() % 40), y = 20 + int(rng() % 40);
    std::vector<int> zs;
    for (int z = 10; z < 70; ++z)
      if (rng() % 4 == 0) zs.push_back(z);
    if (zs.empty()) zs.push_back(33);
    BitGrid column(g), per_cell(g);
    SampleMarker mc(column), mp(per_cell);
    m.step_m = 0.25 * kCell;
    for (size_t k = 0; k < zs.size(); ++k) {
      const ArcFrame f = arc_frame(m, g, o + kCell * Vec3d(x, y, zs[k]));
      const int n = arc_steps(m, f, m.width);
      const double step = n ? m.width / n : 0.0;
      sample_arc(m, f, std::cos(m.d0), std::sin(m.d0), std::cos(step), std::sin(step), m.d0, step, n, mp);
      if (k == 0)
        mc.mark_rotation_column(f, std::cos(m.d0), std::sin(m.d0), std::cos(step), std::sin(step), n, zs.data(),
                                int(zs.size()));
    }
    EXPECT_TRUE(column == per_cell) << trial;
    EXPECT_EQ(mc.box(), mp.box()) << trial;
    cells += column.count();
  }
  EXPECT_GT(cells, 1000);
}

// The table kernels (angles precomputed once per step count, four samples per group) set
// exactly the cells of the recurrence kernels, with the same box and counts; points near
// the grid's edge take the per-sample path for groups that leave the grid.
TEST(ArcSweep, AngleTableKernelsMatchRecurrenceKernels) {
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> u(-1, 1);
  const GridGeometry g = test_geometry();
  const Vec3d o = g.origin_m() + Vec3d::Constant(0.5 * kCell);
  int64_t cells = 0, outside = 0;
  std::vector<float> tc, ts;
  for (int trial = 0; trial < 400; ++trial) {
    SweepMotion m = random_motion(rng, false);
    m.step_m = 0.25 * kCell;
    const bool column = trial % 2 == 1;
    if (column) m.u = Vec3d(0.0, 0.0, trial % 4 == 1 ? 1.0 : -1.0);
    // Every 5th point far out, so that part of its arc leaves the grid.
    const Vec3d p = (trial % 5 == 0 ? 1.6 : 0.6) * Vec3d(u(rng), u(rng), u(rng));
    const ArcFrame f = arc_frame(m, g, p);
    const int n = arc_steps(m, f, m.width);
    const double step = n ? m.width / n : 0.0;
    const double cl = std::cos(m.d0), sl = std::sin(m.d0), cs = std::cos(step), ss = std::sin(step);
    tc.assign(size_t(arc_angles_size(n)), 0.f), ts.assign(tc.size(), 0.f);
    fill_arc_angles(cl, sl, cs, ss, n, tc.data(), ts.data());
    const ArcAngles a{tc.data(), ts.data(), n};
    BitGrid fast(g), rec(g);
    SampleMarker mf(fast), mr(rec);
    // Earlier marks in the state, so that the box merge is checked too.
    mf.mark(40.5, 41.5, 42.5), mr.mark(40.5, 41.5, 42.5);
    if (column) {
      std::vector<int> zs;
      const int layers = 1 + int(rng() % 7);  // both the branch-free (<= 4) and the deduplicating path
      for (int k = 0; k < layers; ++k) zs.push_back(5 + 9 * k + int(rng() % 8));
      const Vec3i v = g.voxel_of(p);
      const ArcFrame fc = arc_frame(m, g, o + kCell * Vec3d(std::clamp(v.x(), 0, g.nx() - 1), std::clamp(v.y(), 0, g.ny() - 1), zs[0]));
      const int nc = arc_steps(m, fc, m.width);
      const double stc = nc ? m.width / nc : 0.0;
      tc.assign(size_t(arc_angles_size(nc)), 0.f), ts.assign(tc.size(), 0.f);
      fill_arc_angles(cl, sl, std::cos(stc), std::sin(stc), nc, tc.data(), ts.data());
      mf.mark_rotation_column(fc, ArcAngles{tc.data(), ts.data(), nc}, zs.data(), int(zs.size()));
      mr.mark_rotation_column(fc, cl, sl, std::cos(stc), std::sin(stc), nc, zs.data(), int(zs.size()));
    } else if (trial % 4 == 2) {
      // Two samples (a shortcut cell): mark_two on the table's first two angles.
      tc.assign(4, 0.f), ts.assign(4, 0.f);
      fill_arc_angles(cl, sl, cs, ss, 1, tc.data(), ts.data());
      mf.mark_two(f, tc.data(), ts.data());
      mr.mark_rotation(f, cl, sl, cs, ss, 1);
    } else {
      mf.mark_rotation(f, a);
      mr.mark_rotation(f, cl, sl, cs, ss, n);
    }
    EXPECT_TRUE(fast == rec) << trial;
    EXPECT_EQ(mf.box(), mr.box()) << trial;
    EXPECT_EQ(mf.samples(), mr.samples()) << trial;
    EXPECT_EQ(mf.outside(), mr.outside()) << trial;
    cells += rec.count(), outside += mr.outside();
  }
  EXPECT_GT(cells, 10000);
  EXPECT_GT(outside, 0);  // the edge path ran
}

// mark_two_list (a chunk's shortcut cells, the marker's state in registers) sets exactly
// the cells of mark_two called on each entry in turn, with the same box and counts; some
// points lie far out, so that samples leave the grid.
TEST(ArcSweep, MarkTwoListMatchesMarkTwo) {
  std::mt19937 rng(37);
  std::uniform_real_distribution<double> u(-1, 1);
  const GridGeometry g = test_geometry();
  int64_t cells = 0, outside = 0;
  for (int trial = 0; trial < 100; ++trial) {
    SweepMotion m = random_motion(rng, false);
    m.step_m = 0.25 * kCell;
    const int count = int(rng() % 129);
    std::vector<ArcFrame> frames;
    std::vector<std::array<float, 4>> tc(static_cast<size_t>(count)), ts(static_cast<size_t>(count));
    for (int i = 0; i < count; ++i) {
      frames.push_back(arc_frame(m, g, (i % 7 == 0 ? 1.6 : 0.8) * Vec3d(u(rng), u(rng), u(rng))));
      const double lo = m.d0 + m.width * 0.5 * (u(rng) + 1), delta = 0.05 * (u(rng) + 1.1);
      fill_arc_angles(std::cos(lo), std::sin(lo), std::cos(delta), std::sin(delta), 1, tc[size_t(i)].data(),
                      ts[size_t(i)].data());
    }
    std::vector<SampleMarker::TwoSamples> list;
    for (int i = 0; i < count; ++i) list.push_back({&frames[size_t(i)], tc[size_t(i)].data(), ts[size_t(i)].data()});
    BitGrid gl(g), gs(g);
    SampleMarker ml(gl), ms(gs);
    if (trial % 2) ml.mark(40.5, 41.5, 42.5), ms.mark(40.5, 41.5, 42.5);  // earlier marks
    ml.mark_two_list(list.data(), count);
    for (int i = 0; i < count; ++i) ms.mark_two(frames[size_t(i)], tc[size_t(i)].data(), ts[size_t(i)].data());
    EXPECT_TRUE(gl == gs) << trial;
    EXPECT_EQ(ml.box(), ms.box()) << trial;
    EXPECT_EQ(ml.samples(), ms.samples()) << trial;
    EXPECT_EQ(ml.outside(), ms.outside()) << trial;
    cells += gs.count(), outside += ms.outside();
  }
  EXPECT_GT(cells, 5000);
  EXPECT_GT(outside, 0);  // the outside path ran
}

// The 8-lane AVX2 paths of the table kernels (whole circle inside the grid) set exactly
// the cells of the 4-lane paths, with the same box and counts: per cell (3D) and through
// the plane, odd and even group counts, earlier marks in the state. Skipped without AVX2.
TEST(ArcSweep, Avx2TableKernelsMatchFourLaneKernels) {
  BitGrid probe(test_geometry());
  if (!SampleMarker(probe).avx2()) GTEST_SKIP() << "no AVX2 on this CPU";
  std::mt19937 rng(29);
  std::uniform_real_distribution<double> u(-1, 1);
  const GridGeometry g = test_geometry();
  const int64_t plane_words = int64_t(probe.words_per_row()) * g.ny();
  std::vector<uint64_t> plane8(size_t(plane_words), 0), plane4(size_t(plane_words), 0);
  int64_t cells = 0;
  std::vector<float> tc, ts;
  for (int trial = 0; trial < 400; ++trial) {
    SweepMotion m = random_motion(rng, false);
    m.step_m = (0.25 + 0.5 * (u(rng) + 1)) * kCell;  // short tables too (odd and even group counts)
    const bool plane = trial % 3 == 0;
    if (plane) m.u = Vec3d(0.0, 0.0, trial % 2 ? 1.0 : -1.0);
    const Vec3d p = 0.5 * Vec3d(u(rng), u(rng), u(rng));
    const ArcFrame f = arc_frame(m, g, p);
    const int n = arc_steps(m, f, m.width);
    const double step = n ? m.width / n : 0.0;
    tc.assign(size_t(arc_angles_size(n)), 0.f), ts.assign(tc.size(), 0.f);
    fill_arc_angles(std::cos(m.d0), std::sin(m.d0), std::cos(step), std::sin(step), n, tc.data(), ts.data());
    const ArcAngles a{tc.data(), ts.data(), n};
    BitGrid g8(g), g4(g);
    SampleMarker m8(g8), m4(g4);
    m4.set_avx2(false);
    ASSERT_TRUE(m8.avx2());
    ASSERT_FALSE(m4.avx2());
    if (trial % 2) m8.mark(40.5, 41.5, 42.5), m4.mark(40.5, 41.5, 42.5);  // earlier marks
    if (plane) {
      const int zs[2] = {10 + int(rng() % 20), 45 + int(rng() % 20)};
      SampleMarker::PlaneBox b8 = SampleMarker::empty_plane_box(), b4 = b8;
      m8.mark_plane(f, a, 2, plane8.data(), b8);
      m4.mark_plane(f, a, 2, plane4.data(), b4);
      EXPECT_EQ(b8, b4) << trial;
      EXPECT_TRUE(plane8 == plane4) << trial;
      m8.flush_plane(plane8.data(), b8, zs, 2);
      m4.flush_plane(plane4.data(), b4, zs, 2);
    } else {
      m8.mark_rotation(f, a);
      m4.mark_rotation(f, a);
    }
    EXPECT_TRUE(g8 == g4) << trial;
    EXPECT_EQ(m8.box(), m4.box()) << trial;
    EXPECT_EQ(m8.samples(), m4.samples()) << trial;
    EXPECT_EQ(m8.outside(), m4.outside()) << trial;
    cells += g4.count();
  }
  EXPECT_GT(cells, 5000);
}

// The plane route of the column kernel (each column's xy cells set once in a plane, the
// plane ORed into every listed layer, columns with the same list sharing one flush) sets
// exactly the cells of the table column kernel run on each column, with the same box and
// counts; some columns lie near the grid's edge, so that samples fall outside.
TEST(ArcSweep, PlaneColumnKernelMatchesColumnKernel) {
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> u(-1, 1);
  const GridGeometry g = test_geometry();
  const Vec3d o = g.origin_m() + Vec3d::Constant(0.5 * kCell);
  std::vector<uint64_t> plane(size_t(BitGrid(g).words_per_row()) * size_t(g.ny()), 0);
  int64_t cells = 0, outside = 0;
  std::vector<float> tc, ts;
  for (int trial = 0; trial < 200; ++trial) {
    SweepMotion m = random_motion(rng, false);
    m.step_m = 0.25 * kCell;
    m.u = Vec3d(0.0, 0.0, trial % 2 ? 1.0 : -1.0);
    BitGrid via_plane(g), per_column(g);
    SampleMarker mp(via_plane), mc(per_column);
    if (trial % 3 == 0) mp.mark(40.5, 41.5, 42.5), mc.mark(40.5, 41.5, 42.5);  // earlier marks
    SampleMarker::PlaneBox pb = SampleMarker::empty_plane_box();
    std::vector<int> zs;
    const int groups = 1 + int(rng() % 3);
    for (int gi = 0; gi < groups; ++gi) {
      zs.clear();
      const int layers = 1 + int(rng() % 6);
      for (int k = 0; k < layers; ++k) zs.push_back(3 + 12 * k + int(rng() % 10));
      const int columns = 1 + int(rng() % 5);
      for (int ci = 0; ci < columns; ++ci) {
        const bool edge = rng() % 5 == 0;
        const int x = edge ? int(rng() % 6) : 20 + int(rng() % 40), y = edge ? g.ny() - 1 - int(rng() % 6) : 20 + int(rng() % 40);
        const ArcFrame f = arc_frame(m, g, o + kCell * Vec3d(x, y, zs[0]));
        const int n = arc_steps(m, f, m.width);
        const double st = n ? m.width / n : 0.0;
        tc.assign(size_t(arc_angles_size(n)), 0.f), ts.assign(tc.size(), 0.f);
        fill_arc_angles(std::cos(m.d0), std::sin(m.d0), std::cos(st), std::sin(st), n, tc.data(), ts.data());
        const ArcAngles a{tc.data(), ts.data(), n};
        mp.mark_plane(f, a, int(zs.size()), plane.data(), pb);
        mc.mark_rotation_column(f, a, zs.data(), int(zs.size()));
      }
      mp.flush_plane(plane.data(), pb, zs.data(), int(zs.size()));
    }
    EXPECT_TRUE(std::all_of(plane.begin(), plane.end(), [](uint64_t w) { return w == 0; })) << trial;
    EXPECT_TRUE(via_plane == per_column) << trial;
    EXPECT_EQ(mp.box(), mc.box()) << trial;
    EXPECT_EQ(mp.samples(), mc.samples()) << trial;
    EXPECT_EQ(mp.outside(), mc.outside()) << trial;
    cells += per_column.count(), outside += mc.outside();
  }
  EXPECT_GT(cells, 10000);
  EXPECT_GT(outside, 0);  // the edge path ran
}

// The inline neighbourhood test (one word per row, or two across a word boundary) against
// a cell-by-cell one, on random grids, at every x of a few rows (the boundary x = 63, 64
// included) and at the grid's faces (the general path).
TEST(ArcSweep, EmptyNeighboursMatchCellTests) {
  std::mt19937 rng(37);
  const GridGeometry g(Vec3d::Zero(), Vec3d(3.3, 0.3, 0.3), kCell);  // 132 x 12 x 12 cells
  for (int trial = 0; trial < 20; ++trial) {
    BitGrid grid(g);
    for (int z = 0; z < g.nz(); ++z)
      for (int y = 0; y < g.ny(); ++y)
        for (int x = 0; x < g.nx(); ++x)
          if (rng() % 3) grid.set(x, y, z);
    for (int z = 0; z < g.nz(); ++z)
      for (int y = 0; y < g.ny(); ++y)
        for (int x = 0; x < g.nx(); ++x) {
          uint32_t expect = 0;
          for (int o = 0; o < 27; ++o) {
            const int X = x + o % 3 - 1, Y = y + (o / 3) % 3 - 1, Z = z + o / 9 - 1;
            if (!g.contains(X, Y, Z) || !grid.test(X, Y, Z)) expect |= 1u << o;
          }
          ASSERT_EQ(empty_neighbours(grid, x, y, z), expect) << x << " " << y << " " << z;
          ASSERT_EQ(empty_neighbours_slow(grid, x, y, z), expect) << x << " " << y << " " << z;
        }
  }
}

// For an axis along the grid's z, a z-free shortcut step (column_masks_z_free) gives every
// cell of a column the same masks, which lets the base joint's classification compute them
// once per column; small steps are z-free, a tilted axis is not.
TEST(ArcSweep, ColumnMasksDoNotDependOnZ) {
  std::mt19937 rng(41);
  std::uniform_real_distribution<double> u(-1, 1);
  int z_free = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    SweepMotion m = random_motion(rng, false);
    m.u = Vec3d(0.0, 0.0, trial % 2 ? 1.0 : -1.0);
    const ShortcutStep s = make_shortcut_step(m, std::ldexp(m.width, -1 - int(rng() % 12)));
    if (!column_masks_z_free(m, s)) continue;
    ++z_free;
    const double wx = 40 * u(rng), wy = 40 * u(rng);
    const ShortcutMasks k0 = shortcut_masks(m, s, kCell, Vec3d(wx, wy, 40 * u(rng)));
    for (int r = 0; r < 8; ++r) {
      const ShortcutMasks k = shortcut_masks(m, s, kCell, Vec3d(wx, wy, 60 * u(rng)));
      ASSERT_EQ(k.forward, k0.forward) << trial;
      ASSERT_EQ(k.backward, k0.backward) << trial;
    }
  }
  EXPECT_GT(z_free, 1500);
  SweepMotion tilted;
  tilted.u = Vec3d(1e-3, 0.0, 1.0).normalized();
  EXPECT_FALSE(column_masks_z_free(tilted, make_shortcut_step(tilted, 0.01)));
}

// The shortcut level from the double's bits equals the frexp form it replaces.
TEST(ArcSweep, ShortcutLevelMatchesFrexp) {
  std::mt19937 rng(29);
  std::uniform_real_distribution<double> u(0, 40);
  auto frexp_level = [](double ratio) {
    int e = 0;
    const double mant = std::frexp(ratio, &e);
    return std::max(1, mant > 0.5 ? e : e - 1);
  };
  for (int i = 0; i < 100000; ++i) {
    const double r = 1.0 + std::exp2(u(rng)) * (i % 3 == 0 ? 1.0 : std::uniform_real_distribution<double>(0, 1)(rng));
    ASSERT_EQ(shortcut_level(r), frexp_level(r)) << r;
  }
  for (int k = 0; k < 60; ++k) {  // powers of two and their neighbours
    const double p = std::ldexp(1.0, k);
    for (double r : {p, std::nextafter(p, 0.0), std::nextafter(p, 1e300)}) {
      if (r > 1.0) {
        ASSERT_EQ(shortcut_level(r), frexp_level(r)) << r;
      }
    }
  }
}

// The property the quarter-cell step is chosen for: the samples' cells dilated by 26
// neighbours hold the axis-aligned box of half-width c sqrt(3)/2 + 20 um (what posed
// occupancy marks around a cloud point) around every point of the path. Checked on 5^3
// points of the box at 600 angles; a step 2.5 times as large must fail somewhere.
int64_t missed_box_points(const SweepMotion& m, const Vec3d& centre, double step_m) {
  const GridGeometry g = test_geometry();
  SweepMotion ms = m;
  ms.step_m = step_m;
  const ArcFrame f = arc_frame(ms, g, centre);
  const int n = arc_steps(ms, f, ms.width);
  const double step = n ? ms.width / n : 0.0;
  BitGrid hits(g), tmp(g), covered(g);
  SampleMarker mk(hits);
  sample_arc(ms, f, std::cos(ms.d0), std::sin(ms.d0), std::cos(step), std::sin(step), ms.d0, step, n, mk);
  dilate26_or(hits, mk.box(), tmp, covered);
  const double half = 0.8660254037844386 * kCell + 2e-5;
  int64_t missed = 0;
  constexpr int kA = 600, kP = 5;
  for (int i = 0; i <= kA; ++i) {
    const double th = ms.d0 + ms.width * i / kA;
    const Vec3d x = ms.prismatic ? Vec3d(centre + ms.u * th) : Vec3d(ms.a + Eigen::AngleAxisd(th, ms.u) * (centre - ms.a));
    for (int k = 0; k < kP * kP * kP; ++k) {
      const Vec3d t = Vec3d(k % kP, (k / kP) % kP, k / (kP * kP)) * (2.0 / (kP - 1)) - Vec3d::Ones();
      const Vec3i v = g.voxel_of(x + half * t);
      missed += !(g.contains(v) && covered.test(v.x(), v.y(), v.z()));
    }
  }
  return missed;
}

TEST(ArcSweep, QuarterCellStepCoversTheBoxAlongThePath) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  int64_t missed = 0, missed_coarse = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const SweepMotion m = random_motion(rng, trial % 8 == 0);
    const Vec3d centre = 0.4 * Vec3d(u(rng), u(rng), u(rng));
    missed += missed_box_points(m, centre, 0.25 * kCell);
    missed_coarse += missed_box_points(m, centre, 2.5 * 0.25 * kCell);
  }
  EXPECT_EQ(missed, 0);
  EXPECT_GT(missed_coarse, 0);  // the check can fail
}

// Every cell the fast classifier lets stop early passes the brute-force twin (9^3 points
// of the cube moved by the exact rotation lie inside the set), on random solid blobs.
TEST(ArcSweep, ShortcutClassifierImpliesReference) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  const GridGeometry g(Vec3d::Constant(-0.5), Vec3d::Constant(0.5), kCell);
  int64_t checked = 0, shortcuts = 0;
  for (int trial = 0; trial < 12; ++trial) {
    BitGrid solid(g), scratch(g);
    for (int b = 0; b < 4; ++b) {  // union of random boxes and balls
      const Vec3d c = 0.15 * Vec3d(u(rng), u(rng), u(rng));
      const Vec3d h = Vec3d(0.03 + 0.1 * (u(rng) + 1), 0.03 + 0.1 * (u(rng) + 1), 0.03 + 0.1 * (u(rng) + 1));
      const bool ball = b % 2;
      for (int z = 0; z < g.nz(); ++z)
        for (int y = 0; y < g.ny(); ++y)
          for (int x = 0; x < g.nx(); ++x) {
            const Vec3d d = (g.center_of({x, y, z}) - c).cwiseQuotient(h);
            if (ball ? d.norm() <= 1 : d.cwiseAbs().maxCoeff() <= 1) solid.set(x, y, z);
          }
    }
    Box box = {1, 1, 1, g.nx() - 2, g.ny() - 2, g.nz() - 2};
    fill_cavities(solid, box, scratch);
    SweepMotion m = random_motion(rng, trial % 4 == 0);
    m.step_m = 0.25 * kCell;
    for_each_boundary(solid, box, [&](int x, int y, int z) {
      const Vec3d p = g.center_of({x, y, z});
      const ArcFrame f = arc_frame(m, g, p);
      const double ratio = (m.prismatic ? m.width : m.width * f.r_m) / m.step_m;
      if (ratio <= 1.0) return;
      const int j = std::max(1, int(std::ceil(std::log2(ratio))));
      const double delta = std::ldexp(m.width, -j);
      const ShortcutStep s = make_shortcut_step(m, delta);
      const Shortcut sc = classify_shortcut(m, s, kCell, (p - m.a) / kCell, empty_neighbours(solid, x, y, z));
      ++checked;
      if (sc == Shortcut::none) return;
      ++shortcuts;
      EXPECT_TRUE(reference_shortcut_holds(m, delta, g, solid, x, y, z, sc)) << trial << " " << x << " " << y << " " << z;
    });
  }
  std::printf("shortcut: %lld boundary cells, %lld stop early\n", (long long)checked, (long long)shortcuts);
  EXPECT_GT(shortcuts, checked / 5);
}

}  // namespace
}  // namespace cellguard::robot_internal

namespace cellguard {
namespace {

// The whole zone on the six robots: every configuration in the box of joint intervals
// (its corners and random inner points) is posed inside the fast zone; the fast zone is
// compared with its reference twin (the previous sweep) and the counts reported.
TEST(DangerZone, FastZoneHoldsTheIntervalBoxAndMatchesReferenceTwin) {
  std::mt19937 rng(77);
  for (const auto& name : test::robot_names()) {
    const RobotModel& m = test::cached_model(name);
    RobotData d(m);
    BitGrid fast(m.fused_grid()), ref(m.fused_grid()), posed(m.fused_grid());
    int64_t escaped = 0, fast_voxels = 0, ref_voxels = 0, only_fast = 0, only_ref = 0;
    for (int state = 0; state < 3; ++state) {
      std::vector<double> q = test::random_q(m, rng), qd(size_t(m.dof()));
      std::vector<JointInterval> box(size_t(m.dof()));
      for (int k = 0; k < m.dof(); ++k) {
        const Joint& j = m.joints()[size_t(m.dof_joints()[size_t(k)])];
        qd[size_t(k)] = state == 0 ? j.max_velocity : std::uniform_real_distribution<double>(-1, 1)(rng) * j.max_velocity;
        box[size_t(k)] = reachable_interval(q[size_t(k)], qd[size_t(k)], j.max_velocity, j.max_accel, j.lower, j.upper, 0.4);
      }
      swept_zone(m, q, qd, 0.4, d, fast);
      EXPECT_EQ(d.sweep_outside, 0);
      reference_swept_zone(m, q, qd, 0.4, d, ref);
      fast_voxels += fast.count(), ref_voxels += ref.count();
      only_fast += fast.count() - fast.count_and(ref), only_ref += ref.count() - fast.count_and(ref);
      const int corners = 1 << m.dof();
      for (int c = 0; c < corners + 40; ++c) {
        std::vector<double> qc(size_t(m.dof()));
        for (int k = 0; k < m.dof(); ++k) {
          const JointInterval& iv = box[size_t(k)];
          qc[size_t(k)] = c < corners ? ((c >> k) & 1 ? iv.hi : iv.lo)
                                      : std::uniform_real_distribution<double>(iv.lo, iv.hi)(rng);
        }
        posed_occupancy(m, qc, d, posed);
        escaped += posed.count() - posed.count_and(fast);
      }
    }
    EXPECT_EQ(escaped, 0) << name;
    // Both over-approximate the same set; the fast one must not be noticeably larger.
    EXPECT_LE(fast_voxels, ref_voxels + ref_voxels / 100) << name;
    std::printf("%s: fast %lld voxels, reference %lld, only in fast %lld, only in reference %lld\n", name.c_str(),
                (long long)fast_voxels, (long long)ref_voxels, (long long)only_fast, (long long)only_ref);
  }
}

}  // namespace
}  // namespace cellguard
