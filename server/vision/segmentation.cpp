// graspd/server/vision/segmentation.cpp: the two-colour coverage model and client masks.
#include "server/vision/segmentation.h"

#include <algorithm>
#include <cmath>

#include "server/common/strings.h"
#include "server/vision/detail/coverage.h"

namespace graspd::vision {
namespace {

constexpr double kMinColourSeparation = 10.0;  // grey levels between object and background

}  // namespace

namespace detail {

PixelRect ClipRect(const PixelRect& rect, int image_width, int image_height) {
  const int x0 = std::clamp(rect.x0, 0, image_width);
  const int y0 = std::clamp(rect.y0, 0, image_height);
  const int x1 = std::clamp(rect.x0 + rect.width, 0, image_width);
  const int y1 = std::clamp(rect.y0 + rect.height, 0, image_height);
  return {x0, y0, std::max(0, x1 - x0), std::max(0, y1 - y0)};
}

float CoverageMap::Sample(double u, double v) const {
  const double fu = std::floor(u);
  const double fv = std::floor(v);
  const int x = static_cast<int>(fu);
  const int y = static_cast<int>(fv);
  if (x < rect.x0 || y < rect.y0 || x + 1 >= rect.x0 + rect.width ||
      y + 1 >= rect.y0 + rect.height) {
    return -1.0f;
  }
  const float a = static_cast<float>(u - fu);
  const float b = static_cast<float>(v - fv);
  const int i = x - rect.x0;
  const float* row =
      values.data() + static_cast<std::size_t>(y - rect.y0) * static_cast<std::size_t>(rect.width);
  const float* next = row + rect.width;
  return (1.0f - b) * ((1.0f - a) * row[i] + a * row[i + 1]) +
         b * ((1.0f - a) * next[i] + a * next[i + 1]);
}

void ComputeCoverage(const Image& image, const SegmentationOptions& options, const PixelRect& rect,
                     CoverageMap& out) {
  out.width = image.width;
  out.height = image.height;
  out.rect = ClipRect(rect, image.width, image.height);
  const PixelRect& r = out.rect;
  // Every stored value is written below: resize, not assign (no clearing pass).
  out.values.resize(static_cast<std::size_t>(r.width) * static_cast<std::size_t>(r.height));
  if (options.mode == SegmentationMode::kMask || image.channels == 1) {
    // A grey image in colour mode is scored on the grey levels of the two colours.
    const bool mask = options.mode == SegmentationMode::kMask;
    const auto grey = [](const Eigen::Vector3d& bgr) {
      return 0.114 * bgr[0] + 0.587 * bgr[1] + 0.299 * bgr[2];
    };
    const float b = mask ? 0.0f : static_cast<float>(grey(options.background_bgr));
    const float o = mask ? 255.0f : static_cast<float>(grey(options.object_bgr));
    const float scale = 1.0f / (o - b);
    for (int y = r.y0; y < r.y0 + r.height; ++y) {
      const std::uint8_t* in = image.data.data() + image.index(0, y);
      float* dst = out.values.data() +
                   static_cast<std::size_t>(y - r.y0) * static_cast<std::size_t>(r.width);
      for (int x = r.x0; x < r.x0 + r.width; ++x) {
        dst[x - r.x0] = std::clamp((static_cast<float>(in[x]) - b) * scale, 0.0f, 1.0f);
      }
    }
    return;
  }
  const Eigen::Vector3f b = options.background_bgr.cast<float>();
  const Eigen::Vector3f d = (options.object_bgr - options.background_bgr).cast<float>();
  const float inv_d2 = 1.0f / d.squaredNorm();
  const float max_off2 =
      static_cast<float>(options.max_colour_distance * options.max_colour_distance);
  for (int y = r.y0; y < r.y0 + r.height; ++y) {
    const std::uint8_t* in = image.data.data() + image.index(0, y);
    float* dst =
        out.values.data() + static_cast<std::size_t>(y - r.y0) * static_cast<std::size_t>(r.width);
    for (int x = r.x0; x < r.x0 + r.width; ++x) {
      const std::uint8_t* p = in + 3 * x;
      const float q0 = static_cast<float>(p[0]) - b[0];
      const float q1 = static_cast<float>(p[1]) - b[1];
      const float q2 = static_cast<float>(p[2]) - b[2];
      const float t = std::clamp((q0 * d[0] + q1 * d[1] + q2 * d[2]) * inv_d2, 0.0f, 1.0f);
      const float e0 = q0 - t * d[0];
      const float e1 = q1 - t * d[1];
      const float e2 = q2 - t * d[2];
      // Off the background-object segment: something else (the hand), not the object.
      dst[x - r.x0] = e0 * e0 + e1 * e1 + e2 * e2 > max_off2 ? 0.0f : t;
    }
  }
}

}  // namespace detail

absl::Status ValidateSegmentationOptions(const SegmentationOptions& options) {
  for (const auto& [colour, name] : {std::pair{&options.object_bgr, "object_bgr"},
                                     std::pair{&options.background_bgr, "background_bgr"}}) {
    for (int i = 0; i < 3; ++i) {
      const double c = (*colour)[i];
      if (!std::isfinite(c) || c < 0.0 || c > 255.0) {
        return absl::InvalidArgumentError(
            Cat("segmentation ", name, "(", i, ") = ", c, ": must be in [0, 255]"));
      }
    }
  }
  const double separation = (options.object_bgr - options.background_bgr).norm();
  if (options.mode == SegmentationMode::kColour && !(separation >= kMinColourSeparation)) {
    return absl::InvalidArgumentError(Cat("segmentation object_bgr and background_bgr are ",
                                          separation, " grey levels apart: must be at least ",
                                          kMinColourSeparation));
  }
  if (!std::isfinite(options.max_colour_distance) || !(options.max_colour_distance > 0.0)) {
    return absl::InvalidArgumentError(
        Cat("segmentation max_colour_distance = ", options.max_colour_distance,
            ": must be a positive finite number"));
  }
  return absl::OkStatus();
}

absl::StatusOr<Image> Segment(const Image& image, const SegmentationOptions& options) {
  if (absl::Status s = ValidateImage(image); !s.ok()) return s;
  if (absl::Status s = ValidateSegmentationOptions(options); !s.ok()) return s;
  if (options.mode == SegmentationMode::kMask && image.channels != 1) {
    return absl::InvalidArgumentError(
        Cat("mask channels = ", image.channels, ": a mask must have 1 channel"));
  }
  detail::CoverageMap coverage;
  detail::ComputeCoverage(image, options, {0, 0, image.width, image.height}, coverage);
  Image mask = MakeImage(image.width, image.height, 1);
  // The rectangle is the whole image: the stored values are its pixels in order.
  for (std::size_t i = 0; i < mask.data.size(); ++i) {
    mask.data[i] = static_cast<std::uint8_t>(coverage.values[i] * 255.0f + 0.5f);  // in [0, 255]
  }
  return mask;
}

}  // namespace graspd::vision
