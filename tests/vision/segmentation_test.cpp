// Tests of server/vision/segmentation.h: the two-colour coverage model and client masks.
#include "server/vision/segmentation.h"

#include <gtest/gtest.h>

namespace graspd::vision {
namespace {

constexpr int kLevelTolerance = 1;  // grey levels, from rounding

Image Solid(const Eigen::Vector3d& bgr) {
  Image image = MakeImage(4, 2, 3);
  for (int y = 0; y < 2; ++y) {
    for (int x = 0; x < 4; ++x) {
      for (int c = 0; c < 3; ++c)
        image.at(x, y, c) = static_cast<std::uint8_t>(bgr[c]);
    }
  }
  return image;
}

// A pixel mixing a quarter of object colour with background scores a quarter of coverage.
TEST(SegmentationTest, MixedPixelScoresItsCoverage) {
  const SegmentationOptions options;
  const Eigen::Vector3d mix = 0.25 * options.object_bgr + 0.75 * options.background_bgr;
  const absl::StatusOr<Image> mask = Segment(Solid(mix), options);
  ASSERT_TRUE(mask.ok()) << mask.status();
  EXPECT_EQ(mask->channels, 1);
  EXPECT_NEAR(mask->at(2, 1), 0.25 * 255, kLevelTolerance);
  EXPECT_EQ(Segment(Solid(options.object_bgr), options)->at(0, 0), 255);
  EXPECT_EQ(Segment(Solid(options.background_bgr), options)->at(0, 0), 0);
}

// A colour far off the background-object segment (the hand) is not object.
TEST(SegmentationTest, OtherColoursAreBackground) {
  const SegmentationOptions options;
  EXPECT_EQ(Segment(Solid({20.0, 220.0, 20.0}), options)->at(1, 1), 0);
}

// In mask mode a 3-channel image is refused; a 1-channel mask passes through.
TEST(SegmentationTest, MaskModeNeedsOneChannel) {
  SegmentationOptions options;
  options.mode = SegmentationMode::kMask;
  EXPECT_FALSE(Segment(Solid({1.0, 2.0, 3.0}), options).ok());
  Image mask = MakeImage(3, 3, 1, 77);
  EXPECT_EQ(Segment(mask, options)->at(1, 1), 77);
}

// Options with equal colours or out-of-range values are refused by name.
TEST(SegmentationTest, ValidatesOptions) {
  SegmentationOptions options;
  options.object_bgr = options.background_bgr;
  EXPECT_NE(ValidateSegmentationOptions(options).message().find("at least 10"),
            std::string_view::npos);
  options = {};
  options.background_bgr[1] = 300.0;
  EXPECT_NE(ValidateSegmentationOptions(options).message().find("background_bgr(1) = 300"),
            std::string_view::npos);
}

}  // namespace
}  // namespace graspd::vision
