#pragma once
// Views of Image<T> as cv::Mat without copying. Internal to io (keeps OpenCV out of the
// public headers).
#include <opencv2/core.hpp>

#include "core/image.hpp"

namespace cellguard::io::internal {

inline cv::Mat as_mat(Image<Rgb8>& image) {
  static_assert(sizeof(Rgb8) == 3, "Rgb8 must be tightly packed");
  return cv::Mat(image.height(), image.width(), CV_8UC3, image.data());
}

inline cv::Scalar scalar(Rgb8 c) { return cv::Scalar(c.r, c.g, c.b); }

}  // namespace cellguard::io::internal
