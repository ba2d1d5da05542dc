// graspd/server/vision/detail/coverage.h: the soft object mask (coverage 0..1) over a region
// of an image, the part of segmentation.h the pose estimator calls on just the pixels it needs.
#pragma once

#include <vector>

#include "server/vision/image.h"
#include "server/vision/segmentation.h"

namespace graspd::vision::detail {

// A rectangle of pixels [x0, x0 + width) x [y0, y0 + height), clipped to the image.
struct PixelRect {
  int x0 = 0;
  int y0 = 0;
  int width = 0;
  int height = 0;
  bool empty() const { return width <= 0 || height <= 0; }
};
PixelRect ClipRect(const PixelRect& rect, int image_width, int image_height);

// Coverage in [0, 1] of an image's pixels, computed inside `rect` only (0 elsewhere) and stored
// for that rectangle alone: a tracked frame fills a few hundred pixels square, not a whole
// image's worth of memory. The image and options are valid (callers checked); kMask reads
// grey / 255.
struct CoverageMap {
  int width = 0;  // of the image
  int height = 0;
  PixelRect rect;
  std::vector<float> values;  // rect.width * rect.height, row-major from (rect.x0, rect.y0)

  float at(int x, int y) const {
    if (x < rect.x0 || y < rect.y0 || x >= rect.x0 + rect.width || y >= rect.y0 + rect.height)
      return 0.0f;
    return values[static_cast<std::size_t>(y - rect.y0) * static_cast<std::size_t>(rect.width) +
                  static_cast<std::size_t>(x - rect.x0)];
  }
  // Bilinear between pixel centres; -1 (unknown) unless all four pixels lie inside `rect`
  // (outside it nothing was computed, so a search must not read an edge there).
  float Sample(double u, double v) const;
};

void ComputeCoverage(const Image& image, const SegmentationOptions& options, const PixelRect& rect,
                     CoverageMap& out);

}  // namespace graspd::vision::detail
