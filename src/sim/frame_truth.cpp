#include "sim/frame_truth.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace cellguard::sim {

void render_truth(const Scene& scene, const Pose3d& T, const CameraRays& rays, double max_distance_m,
                  FrameTruth& out) {
  const int w = rays.width(), h = rays.height();
  if (out.label.width() != w || out.label.height() != h) {
    out.label = Image<Label>(w, h);
    out.depth_m = Image<float>(w, h);
  }
  const Mat3d R = T.linear();
  const Vec3d org = T.translation();
  tbb::parallel_for(tbb::blocked_range<int>(0, h), [&](const tbb::blocked_range<int>& rows) {
    for (int v = rows.begin(); v < rows.end(); ++v)
      for (int u = 0; u < w; ++u) {
        const int px = v * w + u;
        const Vec3d d_cam = rays.centre(px).cast<double>();
        float dist = 0;
        Label label = kNoLabel;
        if (scene.intersect_distance(org, R * d_cam, 0.0, max_distance_m, 0.5f, dist, label)) {
          out.label[px] = label;
          out.depth_m[px] = float(dist * d_cam.z());
        } else {
          out.label[px] = kNoLabel;
          out.depth_m[px] = 0.0f;
        }
      }
  });
}

}  // namespace cellguard::sim
