// graspd/server/vision/stereo_calibration.cpp: the camera model and calibration.yaml.
#include "server/vision/stereo_calibration.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include "server/common/strings.h"
#include "server/vision/detail/yaml_fields.h"
#include "server/vision/image.h"

namespace graspd::vision {
namespace {

constexpr int kUndistortIterations = 20;

absl::Status CheckRotation(const Eigen::Matrix3d& R, std::string_view field) {
  const double orthogonality =
      (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  const double det = R.determinant();
  if (!std::isfinite(orthogonality) || orthogonality > kRotationTolerance ||
      std::abs(det - 1.0) > kRotationTolerance) {
    return absl::InvalidArgumentError(
        Cat("calibration ", field, ": rotation must be orthonormal ", "with det +1 within ",
            kRotationTolerance, " (max |R^T R - I| = ", orthogonality, ", det = ", det, ")"));
  }
  return absl::OkStatus();
}

absl::Status CheckCamera(const CameraIntrinsics& camera, std::string_view side) {
  const auto bad = [&](std::string_view what, double value, std::string_view rule) {
    return absl::InvalidArgumentError(
        Cat("calibration K_", side, " ", what, " = ", value, ": ", rule));
  };
  if (camera.width < 1 || camera.width > kMaxImageSide) {
    return bad("image_width", camera.width, Cat("must be in [1, ", kMaxImageSide, "]"));
  }
  if (camera.height < 1 || camera.height > kMaxImageSide) {
    return bad("image_height", camera.height, Cat("must be in [1, ", kMaxImageSide, "]"));
  }
  if (std::int64_t{camera.width} * camera.height > kMaxImagePixels) {
    return absl::InvalidArgumentError(Cat("calibration K_", side, " image ", camera.width, " x ",
                                          camera.height, " px: at most ", kMaxImagePixels,
                                          " pixels (4096 x 4096)"));
  }
  if (!camera.K.allFinite()) return bad("entry", camera.K.maxCoeff(), "every entry must be finite");
  if (!(camera.fx() > 0.0)) return bad("fx", camera.fx(), "must be a positive finite number");
  if (!(camera.fy() > 0.0)) return bad("fy", camera.fy(), "must be a positive finite number");
  if (camera.K(1, 0) != 0.0 || camera.K(2, 0) != 0.0 || camera.K(2, 1) != 0.0 ||
      camera.K(2, 2) != 1.0) {
    return absl::InvalidArgumentError(
        Cat("calibration K_", side, ": must be upper triangular with K(2,2) = 1"));
  }
  for (std::size_t i = 0; i < camera.distortion.size(); ++i) {
    if (!std::isfinite(camera.distortion[i])) {
      return absl::InvalidArgumentError(
          Cat("calibration D_", side, "(", i, ") = ", camera.distortion[i], ": must be finite"));
    }
  }
  return absl::OkStatus();
}

}  // namespace

bool CameraIntrinsics::has_distortion() const {
  for (double d : distortion) {
    if (d != 0.0) return true;
  }
  return false;
}

Eigen::Vector2d CameraIntrinsics::DistortNormalised(const Eigen::Vector2d& xy) const {
  const double x = xy.x();
  const double y = xy.y();
  const auto& [k1, k2, p1, p2, k3] = distortion;
  const double r2 = x * x + y * y;
  const double radial = 1.0 + r2 * (k1 + r2 * (k2 + r2 * k3));
  const double xd = x * radial + 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x);
  const double yd = y * radial + p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y;
  return {K(0, 0) * xd + K(0, 1) * yd + K(0, 2), K(1, 1) * yd + K(1, 2)};
}

std::optional<Eigen::Vector2d> CameraIntrinsics::Project(const Eigen::Vector3d& p_C) const {
  if (!(p_C.z() > 0.0)) return std::nullopt;
  return DistortNormalised(p_C.head<2>() / p_C.z());
}

Eigen::Vector2d CameraIntrinsics::UndistortPixel(const Eigen::Vector2d& pixel) const {
  // Distorted normalised coordinates, then fixed-point on the inverse of the distortion.
  const double yd = (pixel.y() - K(1, 2)) / K(1, 1);
  const double xd = (pixel.x() - K(0, 2) - K(0, 1) * yd) / K(0, 0);
  if (!has_distortion()) return {xd, yd};
  const auto& [k1, k2, p1, p2, k3] = distortion;
  double x = xd;
  double y = yd;
  for (int i = 0; i < kUndistortIterations; ++i) {
    const double r2 = x * x + y * y;
    const double radial = 1.0 + r2 * (k1 + r2 * (k2 + r2 * k3));
    const double dx = 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x);
    const double dy = p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y;
    x = (xd - dx) / radial;
    y = (yd - dy) / radial;
  }
  return {x, y};
}

bool CameraIntrinsics::Contains(const Eigen::Vector2d& pixel) const {
  return pixel.x() >= -0.5 && pixel.x() < width - 0.5 && pixel.y() >= -0.5 &&
         pixel.y() < height - 0.5;
}

absl::Status ValidateStereoCalibration(const StereoCalibration& calibration) {
  if (absl::Status s = CheckCamera(calibration.left, "left"); !s.ok()) return s;
  if (absl::Status s = CheckCamera(calibration.right, "right"); !s.ok()) return s;
  if (calibration.left.width != calibration.right.width ||
      calibration.left.height != calibration.right.height) {
    return absl::InvalidArgumentError(
        Cat("calibration image size: left ", calibration.left.width, "x", calibration.left.height,
            " and right ", calibration.right.width, "x", calibration.right.height,
            " must be equal (calibration.yaml has one image_width, image_height)"));
  }
  if (!calibration.X_Cr_Cl.matrix().allFinite()) {
    return absl::InvalidArgumentError("calibration R, T: every entry must be finite");
  }
  if (absl::Status s = CheckRotation(calibration.X_Cr_Cl.linear(), "R"); !s.ok()) return s;
  if (!(calibration.X_Cr_Cl.translation().norm() > 0.0)) {
    return absl::InvalidArgumentError(
        "calibration T = (0, 0, 0): a stereo rig needs a non-zero baseline");
  }
  if (!calibration.X_W_Cl.matrix().allFinite()) {
    return absl::InvalidArgumentError("calibration X_W_Cl: every entry must be finite");
  }
  if (absl::Status s = CheckRotation(calibration.X_W_Cl.linear(), "X_W_Cl"); !s.ok()) return s;
  const Eigen::RowVector4d last_row = calibration.X_W_Cl.matrix().row(3);
  if (last_row != Eigen::RowVector4d(0, 0, 0, 1)) {
    return absl::InvalidArgumentError("calibration X_W_Cl: last row must be (0 0 0 1)");
  }
  return absl::OkStatus();
}

absl::StatusOr<StereoCalibration> ParseStereoCalibrationYaml(std::string_view yaml_text) {
  constexpr std::string_view kSource = "calibration.yaml";
  absl::StatusOr<cv::FileStorage> fs = detail::OpenYamlText(yaml_text, kSource);
  if (!fs.ok()) return fs.status();
  StereoCalibration calibration;
  absl::StatusOr<int> width = detail::ReadInt(*fs, "image_width", kSource);
  if (!width.ok()) return width.status();
  absl::StatusOr<int> height = detail::ReadInt(*fs, "image_height", kSource);
  if (!height.ok()) return height.status();
  for (auto [camera, side] :
       {std::pair{&calibration.left, "left"}, {&calibration.right, "right"}}) {
    camera->width = *width;
    camera->height = *height;
    absl::StatusOr<Eigen::MatrixXd> K = detail::ReadMatrix(*fs, Cat("K_", side), 3, 3, kSource);
    if (!K.ok()) return K.status();
    camera->K = *K;
    absl::StatusOr<Eigen::MatrixXd> D = detail::ReadMatrix(*fs, Cat("D_", side), 1, 5, kSource);
    if (!D.ok()) return D.status();
    for (int i = 0; i < 5; ++i)
      camera->distortion[static_cast<std::size_t>(i)] = (*D)(0, i);
  }
  absl::StatusOr<Eigen::MatrixXd> R = detail::ReadMatrix(*fs, "R", 3, 3, kSource);
  if (!R.ok()) return R.status();
  absl::StatusOr<Eigen::MatrixXd> T = detail::ReadMatrix(*fs, "T", 3, 1, kSource);
  if (!T.ok()) return T.status();
  absl::StatusOr<Eigen::MatrixXd> X = detail::ReadMatrix(*fs, "X_W_Cl", 4, 4, kSource);
  if (!X.ok()) return X.status();
  calibration.X_Cr_Cl.linear() = *R;
  calibration.X_Cr_Cl.translation() = *T;
  calibration.X_W_Cl.matrix() = *X;
  if (absl::Status s = ValidateStereoCalibration(calibration); !s.ok()) return s;
  return calibration;
}

absl::StatusOr<std::string> FormatStereoCalibrationYaml(const StereoCalibration& calibration) {
  if (absl::Status s = ValidateStereoCalibration(calibration); !s.ok()) return s;
  cv::FileStorage fs(
      ".yaml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY | cv::FileStorage::FORMAT_YAML);
  fs << "image_width" << calibration.image_width();
  fs << "image_height" << calibration.image_height();
  for (auto [camera, side] :
       {std::pair{&calibration.left, "left"}, {&calibration.right, "right"}}) {
    fs << Cat("K_", side) << detail::ToCvMat(camera->K);
    Eigen::MatrixXd D(1, 5);
    for (int i = 0; i < 5; ++i)
      D(0, i) = camera->distortion[static_cast<std::size_t>(i)];
    fs << Cat("D_", side) << detail::ToCvMat(D);
  }
  fs << "R" << detail::ToCvMat(calibration.X_Cr_Cl.linear());
  fs << "T" << detail::ToCvMat(calibration.X_Cr_Cl.translation());
  fs << "X_W_Cl" << detail::ToCvMat(calibration.X_W_Cl.matrix());
  return fs.releaseAndGetString();
}

absl::StatusOr<StereoCalibration> ReadStereoCalibrationFile(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) return absl::NotFoundError(Cat(path.string(), ": cannot open"));
  std::stringstream text;
  text << in.rdbuf();
  absl::StatusOr<StereoCalibration> calibration = ParseStereoCalibrationYaml(text.str());
  if (!calibration.ok()) {
    return absl::Status(calibration.status().code(),
                        Cat(path.string(), ": ", calibration.status().message()));
  }
  return calibration;
}

absl::Status WriteStereoCalibrationFile(const std::filesystem::path& path,
                                        const StereoCalibration& calibration) {
  absl::StatusOr<std::string> text = FormatStereoCalibrationYaml(calibration);
  if (!text.ok()) return text.status();
  std::ofstream out(path);
  out << *text;
  if (!out) return absl::InternalError(Cat(path.string(), ": cannot write"));
  return absl::OkStatus();
}

StereoCalibration MakeParallelStereoRig(int width, int height, double focal_px, double baseline_m,
                                        const Eigen::Isometry3d& X_W_Cl) {
  StereoCalibration calibration;
  CameraIntrinsics camera;
  camera.width = width;
  camera.height = height;
  camera.K << focal_px, 0.0, (width - 1) / 2.0, 0.0, focal_px, (height - 1) / 2.0, 0.0, 0.0, 1.0;
  calibration.left = camera;
  calibration.right = camera;
  calibration.X_Cr_Cl.translation() = Eigen::Vector3d(-baseline_m, 0.0, 0.0);
  calibration.X_W_Cl = X_W_Cl;
  return calibration;
}

}  // namespace graspd::vision
