// graspd/server/vision/detail/cv_image.h: views between Image and cv::Mat (private to
// server/vision: OpenCV never reaches a public header).
#pragma once

#include <opencv2/core.hpp>

#include "server/vision/image.h"

namespace graspd::vision::detail {

// A cv::Mat header over the image's bytes (no copy); valid while the image lives unchanged.
inline cv::Mat AsMat(const Image& image) {
  return cv::Mat(image.height, image.width, CV_8UC(image.channels),
                 const_cast<std::uint8_t*>(image.data.data()));
}

// A copy of an 8-bit 1- or 3-channel Mat.
inline Image FromMat(const cv::Mat& mat) {
  Image image;
  image.width = mat.cols;
  image.height = mat.rows;
  image.channels = mat.channels();
  image.data.resize(static_cast<std::size_t>(mat.cols) * static_cast<std::size_t>(mat.rows) *
                    static_cast<std::size_t>(mat.channels()));
  const cv::Mat continuous = mat.isContinuous() ? mat : mat.clone();
  std::copy(continuous.data, continuous.data + image.data.size(), image.data.begin());
  return image;
}

}  // namespace graspd::vision::detail
