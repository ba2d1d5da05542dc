// graspd/server/vision/segmentation.h: which pixels show the object, as a soft mask.
//
// Output: a 1-channel Image (image.h) of object coverage, 0 background ... 255 object. Grey
// levels are kept on purpose: at an anti-aliased edge the level is the fraction of the
// pixel the object covers, and the pose estimator finds the sub-pixel edge where the
// bilinearly interpolated coverage crosses 1/2 (128).
//
// Modes:
//   kColour  two-colour model: a pixel I (BGR, or grey replicated) is scored by its position
//            along the segment from the background colour b to the object colour o,
//              alpha = clamp(((I - b) . (o - b)) / |o - b|^2, 0, 1),
//            and pixels farther than max_colour_distance from that segment (another object,
//            the hand) count as background. Linear in I, so mixed edge pixels give their
//            coverage exactly when the scene has the two colours.
//   kMask    the image already is a mask the client sent (1 channel, as above); it is only
//            validated.
// Units: colours and distances in grey levels (0..255).
#pragma once

#include <Eigen/Core>

#include "absl/status/statusor.h"
#include "server/vision/image.h"

namespace graspd::vision {

enum class SegmentationMode { kColour, kMask };

struct SegmentationOptions {
  SegmentationMode mode = SegmentationMode::kColour;
  Eigen::Vector3d object_bgr{40.0, 60.0, 200.0};        // the renderer's default object colour
  Eigen::Vector3d background_bgr{200.0, 200.0, 200.0};  // and background
  double max_colour_distance = 60.0;                    // grey levels off the b-o segment
};

// OK iff the colours are finite in [0, 255], distinct by at least 10 grey levels, and
// max_colour_distance is positive.
absl::Status ValidateSegmentationOptions(const SegmentationOptions& options);

// The soft mask of `image` (same size). InvalidArgument if the image is invalid, or in kMask
// mode not 1-channel, or the options are invalid.
absl::StatusOr<Image> Segment(const Image& image, const SegmentationOptions& options);

}  // namespace graspd::vision
