// Tests of server/vision/stereo_calibration.h: the camera model and calibration.yaml.
#include "server/vision/stereo_calibration.h"

#include <gtest/gtest.h>

#include <string>

#include "tests/vision/synthetic_sequence.h"

namespace graspd::vision {
namespace {

constexpr double kPixelTolerance_px = 1e-9;  // round-off of the distortion polynomial

StereoCalibration DistortedRig() {
  StereoCalibration rig = test_scenes::TestRig();
  rig.left.distortion = {-0.21, 0.05, 0.001, -0.0007, 0.01};
  rig.right.distortion = {-0.19, 0.04, -0.0005, 0.0003, 0.0};
  rig.right.K(0, 2) += 3.25;
  rig.X_Cr_Cl.linear() =
      Eigen::AngleAxisd(0.02, Eigen::Vector3d(0.1, 1.0, 0.05).normalized()).toRotationMatrix();
  return rig;
}

void ExpectSameRig(const StereoCalibration& a, const StereoCalibration& b) {
  EXPECT_EQ(a.left.K, b.left.K);
  EXPECT_EQ(a.right.K, b.right.K);
  EXPECT_EQ(a.left.distortion, b.left.distortion);
  EXPECT_EQ(a.right.distortion, b.right.distortion);
  EXPECT_EQ(a.X_Cr_Cl.matrix(), b.X_Cr_Cl.matrix());
  EXPECT_EQ(a.X_W_Cl.matrix(), b.X_W_Cl.matrix());
  EXPECT_EQ(a.image_width(), b.image_width());
  EXPECT_EQ(a.image_height(), b.image_height());
}

// Writing then parsing gives back every number exactly.
TEST(StereoCalibrationTest, YamlRoundTripIsExact) {
  const StereoCalibration rig = DistortedRig();
  const absl::StatusOr<std::string> text = FormatStereoCalibrationYaml(rig);
  ASSERT_TRUE(text.ok()) << text.status();
  EXPECT_EQ(text->rfind("%YAML:1.0", 0), 0u);
  const absl::StatusOr<StereoCalibration> parsed = ParseStereoCalibrationYaml(*text);
  ASSERT_TRUE(parsed.ok()) << parsed.status();
  ExpectSameRig(rig, *parsed);
}

// A file written by hand in the documented layout parses, with R, T meaning right from left.
TEST(StereoCalibrationTest, ParsesTheDocumentedLayout) {
  const std::string text = R"(%YAML:1.0
---
image_width: 640
image_height: 480
K_left: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 600., 0., 319.5, 0., 600., 239.5, 0., 0., 1. ]
K_right: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 600., 0., 319.5, 0., 600., 239.5, 0., 0., 1. ]
D_left: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ 0., 0., 0., 0., 0. ]
D_right: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ 0., 0., 0., 0., 0. ]
R: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 1., 0., 0., 0., 1., 0., 0., 0., 1. ]
T: !!opencv-matrix
   rows: 3
   cols: 1
   dt: d
   data: [ -0.12, 0., 0. ]
X_W_Cl: !!opencv-matrix
   rows: 4
   cols: 4
   dt: d
   data: [ 1., 0., 0., 0., 0., 1., 0., 0., 0., 0., 1., 0., 0., 0., 0., 1. ]
)";
  const absl::StatusOr<StereoCalibration> rig = ParseStereoCalibrationYaml(text);
  ASSERT_TRUE(rig.ok()) << rig.status();
  EXPECT_DOUBLE_EQ(rig->baseline_m(), 0.12);
  // The right camera sits 0.12 m along +x of the left one.
  EXPECT_NEAR(rig->X_W_Cr().translation().x(), 0.12, 1e-15);
}

// Each broken invariant is refused with a message naming the field and the rule.
TEST(StereoCalibrationTest, ValidationNamesTheBrokenField) {
  StereoCalibration rig = test_scenes::TestRig();
  rig.left.K(0, 0) = -3.0;
  EXPECT_NE(ValidateStereoCalibration(rig).message().find("K_left fx = -3"),
            std::string_view::npos);

  rig = test_scenes::TestRig();
  rig.X_Cr_Cl.linear()(0, 1) = 0.1;
  EXPECT_NE(ValidateStereoCalibration(rig).message().find("R: rotation must be orthonormal"),
            std::string_view::npos);

  rig = test_scenes::TestRig();
  rig.right.width = 320;
  EXPECT_NE(ValidateStereoCalibration(rig).message().find("must be equal"), std::string_view::npos);

  rig = test_scenes::TestRig();
  rig.left.distortion[2] = std::nan("");
  EXPECT_NE(ValidateStereoCalibration(rig).message().find("D_left(2)"), std::string_view::npos);

  // 16384 px sides are allowed, but not both at once: 805 MB per decoded image.
  rig = test_scenes::TestRig();
  rig.left.width = rig.right.width = 16384;
  rig.left.height = rig.right.height = 1024;
  EXPECT_TRUE(ValidateStereoCalibration(rig).ok()) << ValidateStereoCalibration(rig);
  rig.left.height = rig.right.height = 16384;
  EXPECT_NE(ValidateStereoCalibration(rig).message().find("K_left image 16384 x 16384 px"),
            std::string_view::npos)
      << ValidateStereoCalibration(rig);

  rig = test_scenes::TestRig();
  rig.X_Cr_Cl.translation().setZero();
  EXPECT_NE(ValidateStereoCalibration(rig).message().find("baseline"), std::string_view::npos);
  EXPECT_FALSE(FormatStereoCalibrationYaml(rig).ok());
}

// A key of the wrong shape or a missing key is refused by the parser.
TEST(StereoCalibrationTest, ParserRejectsWrongShapesAndMissingKeys) {
  const std::string text = *FormatStereoCalibrationYaml(test_scenes::TestRig());
  const std::size_t at = text.find("D_left");
  std::string bad = text;
  bad.replace(bad.find("cols: 5", at), 7, "cols: 4");
  const std::size_t data = bad.find("data: [ ", at) + 8;
  bad.erase(data, bad.find(',', data) + 2 - data);  // drop one of the five values
  const absl::StatusOr<StereoCalibration> wrong = ParseStereoCalibrationYaml(bad);
  ASSERT_FALSE(wrong.ok());
  EXPECT_NE(wrong.status().message().find("D_left: expected a 1x5 matrix, got 1x4"),
            std::string_view::npos)
      << wrong.status();

  std::string missing = text;
  missing.replace(missing.find("X_W_Cl"), 6, "X_W_Cx");
  const absl::StatusOr<StereoCalibration> no_key = ParseStereoCalibrationYaml(missing);
  ASSERT_FALSE(no_key.ok());
  EXPECT_NE(no_key.status().message().find("missing key X_W_Cl"), std::string_view::npos);

  EXPECT_FALSE(ParseStereoCalibrationYaml("image_width: [").ok());
  EXPECT_FALSE(ParseStereoCalibrationYaml("%YAML:1.0\n---\nimage_width: [\n").ok());
}

// UndistortPixel inverts the distortion of Project.
TEST(StereoCalibrationTest, UndistortInvertsProject) {
  const StereoCalibration rig = DistortedRig();
  for (const Eigen::Vector3d& p :
       {Eigen::Vector3d(0.1, -0.05, 0.6), Eigen::Vector3d(-0.2, 0.15, 0.5),
        Eigen::Vector3d(0.0, 0.0, 1.0)}) {
    const Eigen::Vector2d u = *rig.left.Project(p);
    const Eigen::Vector2d xy = rig.left.UndistortPixel(u);
    EXPECT_NEAR((rig.left.DistortNormalised(xy) - u).norm(), 0.0, kPixelTolerance_px);
    EXPECT_NEAR((xy - p.head<2>() / p.z()).norm(), 0.0, 1e-9);
  }
  EXPECT_FALSE(rig.left.Project(Eigen::Vector3d(0.0, 0.0, -1.0)).has_value());
}

}  // namespace
}  // namespace graspd::vision
