// graspd/server/vision/stereo_calibration.h: pinhole cameras with OpenCV distortion, a stereo
// rig, and calibration.yaml (formats/stereo-stream.md) parsing, writing and validation.
//
// Camera model (OpenCV's, the one calibration tools write). A point p_C = (X, Y, Z) in the
// camera frame C (+z forward along the optical axis, +x right in the image, +y down), Z > 0:
//   x = X / Z, y = Y / Z, r^2 = x^2 + y^2
//   x' = x (1 + k1 r^2 + k2 r^4 + k3 r^6) + 2 p1 x y + p2 (r^2 + 2 x^2)
//   y' = y (1 + k1 r^2 + k2 r^4 + k3 r^6) + p1 (r^2 + 2 y^2) + 2 p2 x y
//   u = fx x' + s y' + cx,  v = fy y' + cy        (K = [fx s cx; 0 fy cy; 0 0 1])
// Pixel coordinates: (0, 0) is the centre of the top-left pixel; u grows right, v down.
//
// Rig. Frames Cl (left) and Cr (right). X_Cr_Cl is the yaml's (R, T): a point p in Cl is
// R p + T in Cr, T in metres. X_W_Cl places the left camera in the world W; the right one is
// X_W_Cr = X_W_Cl * X_Cr_Cl^-1.
//
// Invariants checked by ValidateStereoCalibration (what Parse and Write enforce):
//   image sizes in [1, kMaxImageSide], at most kMaxImagePixels in all, and equal for both
//   cameras (the yaml has one size);
//   every number finite; fx, fy > 0; K's bottom row (0 0 1) and K(1,0) = 0;
//   R and the rotation of X_W_Cl orthonormal with det +1 (within kRotationTolerance);
//   T not zero (a stereo rig needs a baseline).
// Units: pixels for K, metres for T and the poses, radians nowhere (rotations are matrices).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "absl/status/status.h"
#include "absl/status/statusor.h"

namespace graspd::vision {

// |R^T R - I| max entry and |det R - 1| allowed in a rotation read from a file.
inline constexpr double kRotationTolerance = 1e-6;

struct CameraIntrinsics {
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();  // pixels
  std::array<double, 5> distortion{};               // k1 k2 p1 p2 k3 (OpenCV order)
  int width = 0;                                    // pixels
  int height = 0;

  double fx() const { return K(0, 0); }
  double fy() const { return K(1, 1); }
  double cx() const { return K(0, 2); }
  double cy() const { return K(1, 2); }
  bool has_distortion() const;

  // Pixel of p_C by the model above; nullopt unless Z > 0 (metres, strictly in front).
  std::optional<Eigen::Vector2d> Project(const Eigen::Vector3d& p_C) const;
  // Distorted pixel of a normalised point (x, y) = (X/Z, Y/Z).
  Eigen::Vector2d DistortNormalised(const Eigen::Vector2d& xy) const;
  // Inverse of DistortNormalised by fixed-point iteration (OpenCV's undistortPoints scheme):
  // the normalised (x, y) whose ray passes through `pixel`; the ray is (x, y, 1) in C.
  Eigen::Vector2d UndistortPixel(const Eigen::Vector2d& pixel) const;
  // Whether a pixel lies on the image: -0.5 <= u < width - 0.5, same for v.
  bool Contains(const Eigen::Vector2d& pixel) const;
};

struct StereoCalibration {
  CameraIntrinsics left;
  CameraIntrinsics right;
  Eigen::Isometry3d X_Cr_Cl = Eigen::Isometry3d::Identity();  // the yaml's R, T
  Eigen::Isometry3d X_W_Cl = Eigen::Isometry3d::Identity();

  Eigen::Isometry3d X_W_Cr() const { return X_W_Cl * X_Cr_Cl.inverse(); }
  int image_width() const { return left.width; }
  int image_height() const { return left.height; }
  double baseline_m() const { return X_Cr_Cl.translation().norm(); }
};

// The invariants above; InvalidArgument naming the first field that breaks one, its value
// and the rule (e.g. "calibration K_left fx = -3: must be a positive finite number").
absl::Status ValidateStereoCalibration(const StereoCalibration& calibration);

// calibration.yaml text (OpenCV FileStorage YAML with the %YAML:1.0 header) to a validated rig.
// InvalidArgument if the text is not FileStorage YAML, a key is missing or has the wrong
// shape (e.g. "D_left: expected a 1x5 matrix, got 1x4"), or validation fails.
absl::StatusOr<StereoCalibration> ParseStereoCalibrationYaml(std::string_view yaml_text);
// The yaml text of a valid rig (all keys of formats/stereo-stream.md, 17 significant digits
// so that parse(write(c)) == c exactly); InvalidArgument if it does not validate.
absl::StatusOr<std::string> FormatStereoCalibrationYaml(const StereoCalibration& calibration);

absl::StatusOr<StereoCalibration> ReadStereoCalibrationFile(const std::filesystem::path& path);
absl::Status WriteStereoCalibrationFile(const std::filesystem::path& path,
                                        const StereoCalibration& calibration);

// An ideal rectified rig: both cameras width x height, fx = fy = focal_px, principal point
// at the image centre ((w - 1) / 2, (h - 1) / 2), no distortion, the right camera baseline_m
// along +x of Cl (X_Cr_Cl translation (-baseline_m, 0, 0)). For tests and the renderer.
StereoCalibration MakeParallelStereoRig(int width, int height, double focal_px, double baseline_m,
                                        const Eigen::Isometry3d& X_W_Cl);

}  // namespace graspd::vision
