// graspd/server/vision/synthetic_renderer.cpp: supersampled flat-shaded stereo views.
#include "server/vision/synthetic_renderer.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "server/common/check.h"
#include "server/common/strings.h"
#include "server/geometry/primitive_object.h"
#include "server/hand/kinematics.h"
#include "server/vision/detail/rasterizer.h"

namespace graspd::vision {
namespace {

constexpr int kMaxSupersampling = 16;
constexpr double kLinkRadius_m = 0.012;  // the BH8 fingers are about 25 mm wide
constexpr double kPalmHeight_m = 0.08;   // the palm cylinder below the palm face z = 0
constexpr std::uint8_t kObjectLabel = 1;
constexpr std::uint8_t kHandLabel = 2;

void CheckColour(const Eigen::Vector3d& colour, std::string_view name) {
  for (int i = 0; i < 3; ++i) {
    GRASPD_CHECK_ARG(
        std::isfinite(colour[i]) && colour[i] >= 0.0 && colour[i] <= 255.0,
        Cat("RenderOptions ", name, "(", i, ") = ", colour[i], ": must be in [0, 255]"));
  }
}

geometry::TriangleMesh UnitCylinderMesh(double radius_m, int cells) {
  const auto cylinder = geometry::PrimitiveObject::Create(
      geometry::Cylinder{.radius_m = radius_m, .length_m = 1.0},
      geometry::PrimitiveObjectOptions{.tessellation_cells = cells, .planning_cells = 8});
  return cylinder->surface_mesh();
}

// Vertices of `mesh` in C for the pose X_C_M, with z scaled by `length` (a unit cylinder
// stretched along its axis).
std::vector<Eigen::Vector3d> Transform(const geometry::TriangleMesh& mesh,
                                       const Eigen::Isometry3d& X_C_M, double z_scale = 1.0) {
  std::vector<Eigen::Vector3d> out(mesh.vertices.size());
  for (std::size_t i = 0; i < out.size(); ++i) {
    Eigen::Vector3d p = mesh.vertices[i];
    p.z() *= z_scale;
    out[i] = X_C_M * p;
  }
  return out;
}

// The pose of a segment a -> b as a frame with +z along it, origin at the midpoint.
Eigen::Isometry3d SegmentFrame(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d d = (b - a).normalized();
  X.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), d).toRotationMatrix();
  X.translation() = 0.5 * (a + b);
  return X;
}

}  // namespace

SyntheticStereoRenderer::SyntheticStereoRenderer(const StereoCalibration& calibration,
                                                 const RenderOptions& options)
    : calibration_(calibration), options_(options) {
  const absl::Status status = ValidateStereoCalibration(calibration);
  GRASPD_CHECK_ARG(status.ok(), std::string(status.message()));
  GRASPD_CHECK_ARG(options.supersampling >= 1 && options.supersampling <= kMaxSupersampling,
                   Cat("RenderOptions supersampling = ", options.supersampling, ": must be in [1, ",
                       kMaxSupersampling, "]"));
  GRASPD_CHECK_ARG(
      std::isfinite(options.noise_stddev) && options.noise_stddev >= 0.0,
      Cat("RenderOptions noise_stddev = ", options.noise_stddev, ": must be finite and >= 0"));
  GRASPD_CHECK_ARG(options.channels == 1 || options.channels == 3,
                   Cat("RenderOptions channels = ", options.channels, ": must be 1 or 3"));
  CheckColour(options.background_bgr, "background_bgr");
  CheckColour(options.object_bgr, "object_bgr");
  CheckColour(options.hand_bgr, "hand_bgr");
  link_mesh_ = UnitCylinderMesh(kLinkRadius_m, 16);
  palm_mesh_ = UnitCylinderMesh(1.0, 32);  // scaled per hand model below
}

StereoImages SyntheticStereoRenderer::Render(const Scene& scene, std::uint64_t seed) const {
  return {RenderView(calibration_.left, calibration_.X_W_Cl, scene, seed),
          RenderView(calibration_.right, calibration_.X_W_Cr(), scene, seed + 1)};
}

namespace {

// The supersampled label grid of one view.
void RasterizeScene(const CameraIntrinsics& camera, const Eigen::Isometry3d& X_W_C,
                    const Scene& scene, int n, bool with_hand,
                    const geometry::TriangleMesh& link_mesh,
                    const geometry::TriangleMesh& palm_mesh, detail::LabelGrid& grid) {
  grid.Reset(camera.width * n, camera.height * n);
  const detail::GridMapping mapping{static_cast<double>(n),
                                    Eigen::Vector2d::Constant(0.5 * n - 0.5)};
  const Eigen::Isometry3d X_C_W = X_W_C.inverse();
  if (scene.object != nullptr) {
    const geometry::TriangleMesh& mesh = scene.object->surface_mesh();
    detail::RasterizeMesh(mesh, Transform(mesh, X_C_W * scene.X_W_O), camera, mapping, kObjectLabel,
                          grid);
  }
  if (with_hand && scene.hand && scene.hand->model != nullptr) {
    const HandPose& hand = *scene.hand;
    const Eigen::Isometry3d X_C_H = X_C_W * hand.X_W_H;
    // The palm: a cylinder of the model's radius below the palm face (z <= 0 in H).
    geometry::TriangleMesh palm = palm_mesh;
    const double r = hand.model->bodies().palm_radius;
    for (Eigen::Vector3d& v : palm.vertices) {
      v = Eigen::Vector3d(v.x() * r, v.y() * r, v.z() * kPalmHeight_m - 0.5 * kPalmHeight_m);
    }
    detail::RasterizeMesh(palm, Transform(palm, X_C_H), camera, mapping, kHandLabel, grid);
    hand::HandKinematics kinematics;
    hand::ComputeHandKinematics(*hand.model, hand.state, kinematics);
    for (const hand::FingerKinematics& finger : kinematics.fingers) {
      const Eigen::Vector3d p1 = finger.proximal_joint.Euclidean();
      const Eigen::Vector3d p2 = finger.distal_joint.Euclidean();
      const Eigen::Vector3d p3 = finger.distal_link_end.Euclidean();
      const Eigen::Vector3d p0(p1.x(), p1.y(), 0.0);
      for (const auto& [a, b] : {std::pair{p0, p1}, {p1, p2}, {p2, p3}}) {
        const double length = (b - a).norm();
        if (length < 1e-6) continue;
        detail::RasterizeMesh(link_mesh, Transform(link_mesh, X_C_H * SegmentFrame(a, b), length),
                              camera, mapping, kHandLabel, grid);
      }
    }
  }
}

}  // namespace

Image SyntheticStereoRenderer::RenderView(const CameraIntrinsics& camera,
                                          const Eigen::Isometry3d& X_W_C, const Scene& scene,
                                          std::uint64_t seed) const {
  const int n = options_.supersampling;
  detail::LabelGrid grid;
  RasterizeScene(camera, X_W_C, scene, n, /*with_hand=*/true, link_mesh_, palm_mesh_, grid);
  Image image = MakeImage(camera.width, camera.height, options_.channels);
  const std::array<Eigen::Vector3d, 3> colours{options_.background_bgr, options_.object_bgr,
                                               options_.hand_bgr};
  const auto grey = [](const Eigen::Vector3d& bgr) {
    return 0.114 * bgr[0] + 0.587 * bgr[1] + 0.299 * bgr[2];
  };
  std::mt19937_64 random(seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  const double inv_samples = 1.0 / (n * n);
  for (int y = 0; y < camera.height; ++y) {
    for (int x = 0; x < camera.width; ++x) {
      std::array<int, 3> count{};
      for (int j = 0; j < n; ++j) {
        const std::size_t row =
            static_cast<std::size_t>(y * n + j) * static_cast<std::size_t>(grid.width);
        for (int i = 0; i < n; ++i)
          ++count[grid.label[row + static_cast<std::size_t>(x * n + i)]];
      }
      Eigen::Vector3d bgr = Eigen::Vector3d::Zero();
      for (std::size_t k = 0; k < 3; ++k)
        bgr += count[k] * inv_samples * colours[k];
      for (int c = 0; c < options_.channels; ++c) {
        double value = options_.channels == 1 ? grey(bgr) : bgr[c];
        if (options_.noise_stddev > 0.0) value += options_.noise_stddev * noise(random);
        image.at(x, y, c) = static_cast<std::uint8_t>(std::clamp(std::lround(value), 0L, 255L));
      }
    }
  }
  return image;
}

Image SyntheticStereoRenderer::RenderObjectMask(const CameraIntrinsics& camera,
                                                const Eigen::Isometry3d& X_W_C,
                                                const Scene& scene) const {
  const int n = options_.supersampling;
  detail::LabelGrid grid;
  RasterizeScene(camera, X_W_C, scene, n, /*with_hand=*/false, link_mesh_, palm_mesh_, grid);
  Image mask = MakeImage(camera.width, camera.height, 1);
  for (int y = 0; y < camera.height; ++y) {
    for (int x = 0; x < camera.width; ++x) {
      int count = 0;
      for (int j = 0; j < n; ++j) {
        const std::size_t row =
            static_cast<std::size_t>(y * n + j) * static_cast<std::size_t>(grid.width);
        for (int i = 0; i < n; ++i)
          count += grid.label[row + static_cast<std::size_t>(x * n + i)] != 0;
      }
      mask.at(x, y) = static_cast<std::uint8_t>(std::lround(255.0 * count / (n * n)));
    }
  }
  return mask;
}

}  // namespace graspd::vision
