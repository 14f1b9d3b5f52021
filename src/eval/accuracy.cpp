#include "eval/accuracy.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cellguard::eval {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// 1D squared distance transform of f (n samples) into d (lower envelope of parabolas).
// v, z: scratch of n and n + 1 entries.
void edt_1d(const double* f, int n, double* d, int* v, double* z) {
  int k = 0;
  int first = 0;
  while (first < n && f[first] == kInf) ++first;
  if (first == n) {
    std::fill(d, d + n, kInf);
    return;
  }
  v[0] = first;
  z[0] = -kInf;
  z[1] = kInf;
  for (int q = first + 1; q < n; ++q) {
    if (f[q] == kInf) continue;
    double s;
    while (true) {
      const int p = v[k];
      s = ((f[q] + double(q) * q) - (f[p] + double(p) * p)) / (2.0 * (q - p));
      if (s > z[k]) break;
      --k;  // z[0] = -inf, so k never drops below 0 here
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = kInf;
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) ++k;
    const double dq = q - v[k];
    d[q] = dq * dq + f[v[k]];
  }
}

}  // namespace

double paper_score(double dist_vox) {
  if (!std::isfinite(dist_vox)) return 0.0;
  const double d2 = dist_vox * dist_vox;
  return std::exp(std::log(0.95) * d2 * d2);
}

std::vector<double> nearest_dist2(std::span<const Vec3i> from, std::span<const Vec3i> to) {
  std::vector<double> out(from.size(), kInf);
  if (from.empty() || to.empty()) return out;
  Vec3i lo = to[0], hi = to[0];
  for (auto s : {from, to})
    for (const Vec3i& v : s) {
      lo = lo.cwiseMin(v);
      hi = hi.cwiseMax(v);
    }
  const Vec3i n = hi - lo + Vec3i::Ones();
  const int64_t nx = n.x(), ny = n.y(), nz = n.z();
  std::vector<double> f(size_t(nx * ny * nz), kInf);
  const auto idx = [&](int64_t x, int64_t y, int64_t z) { return size_t(x + nx * (y + ny * z)); };
  for (const Vec3i& v : to) f[idx(v.x() - lo.x(), v.y() - lo.y(), v.z() - lo.z())] = 0.0;

  const int64_t longest = std::max({nx, ny, nz});
  const size_t len_max = static_cast<size_t>(longest);
  std::vector<double> line(len_max), res(len_max), zs(len_max + 1);
  std::vector<int> vs(len_max);
  // Pass along each axis in turn; each pass reads a line, transforms it, writes it back.
  const auto pass = [&](int64_t len, int64_t count_a, int64_t count_b, auto&& at) {
    for (int64_t b = 0; b < count_b; ++b)
      for (int64_t a = 0; a < count_a; ++a) {
        for (int64_t i = 0; i < len; ++i) line[size_t(i)] = f[at(i, a, b)];
        edt_1d(line.data(), int(len), res.data(), vs.data(), zs.data());
        for (int64_t i = 0; i < len; ++i) f[at(i, a, b)] = res[size_t(i)];
      }
  };
  pass(nx, ny, nz, [&](int64_t i, int64_t a, int64_t b) { return idx(i, a, b); });
  pass(ny, nx, nz, [&](int64_t i, int64_t a, int64_t b) { return idx(a, i, b); });
  pass(nz, nx, ny, [&](int64_t i, int64_t a, int64_t b) { return idx(a, b, i); });
  for (size_t i = 0; i < from.size(); ++i) {
    const Vec3i& v = from[i];
    out[i] = f[idx(v.x() - lo.x(), v.y() - lo.y(), v.z() - lo.z())];
  }
  return out;
}

std::vector<double> nearest_dist2_reference(std::span<const Vec3i> from, std::span<const Vec3i> to) {
  std::vector<double> out(from.size(), kInf);
  for (size_t i = 0; i < from.size(); ++i)
    for (const Vec3i& w : to) out[i] = std::min(out[i], double((from[i] - w).squaredNorm()));
  return out;
}

namespace {
double accuracy_from(const std::vector<double>& d2, size_t from_size) {
  if (from_size == 0) return 1.0;
  double sum = 0.0;
  for (double x : d2) sum += paper_score(std::sqrt(x));
  return sum / double(from_size);
}
}  // namespace

double accuracy(std::span<const Vec3i> from, std::span<const Vec3i> to) {
  return accuracy_from(nearest_dist2(from, to), from.size());
}

double accuracy_reference(std::span<const Vec3i> from, std::span<const Vec3i> to) {
  return accuracy_from(nearest_dist2_reference(from, to), from.size());
}

FpFn paper_fp_fn(std::span<const Vec3i> sensor, std::span<const Vec3i> model) {
  FpFn r;
  r.sensor_voxels = int64_t(sensor.size());
  r.model_voxels = int64_t(model.size());
  r.false_positive = 1.0 - accuracy(sensor, model);
  r.false_negative = 1.0 - accuracy(model, sensor);
  return r;
}

std::vector<Vec3i> voxels_of(const BitGrid& grid) {
  std::vector<Vec3i> out;
  out.reserve(size_t(grid.count()));
  grid.for_each_set([&](int x, int y, int z) { out.emplace_back(x, y, z); });
  return out;
}

}  // namespace cellguard::eval
