// graspd/tests/vision/synthetic_sequence.h: the rig, objects and seeded pose sequences the
// vision tests and benchmarks share.
//
// Rig: 640 x 480, fx = fy = 600 px (a 56-degree horizontal field), baseline 0.12 m, the left
// camera above a table looking down and forward (X_W_Cl not the identity, so frame mistakes
// show). Sequences: the object 0.4-0.8 m in front of the left camera, moving smoothly (about
// 5 mm and 1.5 degrees per frame), its axis kept 25-70 degrees away from the line of sight so
// a disk is never seen edge-on or face-on (face-on, its tilt is second order in the image).
#pragma once

#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <random>
#include <vector>

#include "server/geometry/mesh_object.h"
#include "server/geometry/primitive_object.h"
#include "server/vision/stereo_calibration.h"
#include "tests/support/oracle.h"

namespace graspd::vision::test_scenes {

inline constexpr int kWidth = 640;
inline constexpr int kHeight = 480;
inline constexpr double kFocal_px = 600.0;
inline constexpr double kBaseline_m = 0.12;

inline Eigen::Isometry3d RigPose() {
  Eigen::Isometry3d X_W_Cl = Eigen::Isometry3d::Identity();
  // Optical axis tilted 120 degrees from world +z (looking down at 30 degrees below level).
  X_W_Cl.linear() = (Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()) *
                     Eigen::AngleAxisd(-2.0 * M_PI / 3.0, Eigen::Vector3d::UnitX()))
                        .toRotationMatrix();
  X_W_Cl.translation() = Eigen::Vector3d(0.1, -0.6, 0.5);
  return X_W_Cl;
}

inline StereoCalibration TestRig() {
  return MakeParallelStereoRig(kWidth, kHeight, kFocal_px, kBaseline_m, RigPose());
}

// The paper's objects: a disk (Fig. 8) and a recipient-sized cylinder (Fig. 9).
inline std::shared_ptr<const geometry::ObjectModel> Disk() {
  return geometry::PrimitiveObject::Create(geometry::Cylinder{.radius_m = 0.06, .length_m = 0.012});
}
inline std::shared_ptr<const geometry::ObjectModel> Cylinder() {
  return geometry::PrimitiveObject::Create(geometry::Cylinder{.radius_m = 0.035, .length_m = 0.12});
}
// The YCB mustard bottle (no symmetry), about 65k triangles; the estimator tracks its
// planning mesh.
inline std::shared_ptr<const geometry::ObjectModel> MustardBottle() {
  return geometry::LoadMeshObjectFromFile(::graspd::testing::DatasetsDir() / "ycb" /
                                          "mustard_bottle" / "nontextured.stl");
}

// A pose sequence of `frames` frames, seeded. X_W_O with O's origin 0.4-0.8 m ahead of Cl.
inline std::vector<Eigen::Isometry3d> PoseSequence(int frames, std::uint64_t seed,
                                                   double min_depth_m = 0.45,
                                                   double max_depth_m = 0.75) {
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double phase = 2.0 * M_PI * unit(random);
  const double tilt0 = 0.45 + 0.6 * unit(random);  // rad between the axis and the line of sight
  const double spin0 = 2.0 * M_PI * unit(random);
  const Eigen::Isometry3d X_W_Cl = RigPose();
  std::vector<Eigen::Isometry3d> poses;
  for (int k = 0; k < frames; ++k) {
    const double t = static_cast<double>(k) / std::max(1, frames - 1);
    const double z =
        min_depth_m + (max_depth_m - min_depth_m) * (0.5 + 0.5 * std::sin(phase + 3.0 * t));
    const Eigen::Vector3d p_Cl(0.06 * std::sin(phase + 4.0 * t), 0.04 * std::cos(phase + 5.0 * t),
                               z);
    // The axis: tilted from the line of sight (towards -z of Cl) about a turning direction.
    const double tilt = tilt0 + 0.15 * std::sin(2.0 * M_PI * t);
    const double heading = spin0 + 0.8 * t;
    const Eigen::Vector3d sight = -p_Cl.normalized();
    const Eigen::Vector3d side = sight.cross(Eigen::Vector3d::UnitY()).normalized();
    const Eigen::Vector3d bend = Eigen::AngleAxisd(heading, sight) * side;
    const Eigen::Vector3d axis_Cl = Eigen::AngleAxisd(tilt, bend) * sight;
    Eigen::Isometry3d X_Cl_O = Eigen::Isometry3d::Identity();
    X_Cl_O.linear() = (Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis_Cl) *
                       Eigen::AngleAxisd(0.5 * t + spin0, Eigen::Vector3d::UnitZ()))
                          .toRotationMatrix();
    X_Cl_O.translation() = p_Cl;
    poses.push_back(X_W_Cl * X_Cl_O);
  }
  return poses;
}

// X moved by `distance_m` along a seeded direction and turned by `angle_rad` about another.
inline Eigen::Isometry3d Perturb(const Eigen::Isometry3d& X, double distance_m, double angle_rad,
                                 std::uint64_t seed) {
  std::mt19937_64 random(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  const Eigen::Vector3d d =
      Eigen::Vector3d(normal(random), normal(random), normal(random)).normalized();
  const Eigen::Vector3d a =
      Eigen::Vector3d(normal(random), normal(random), normal(random)).normalized();
  Eigen::Isometry3d out = X;
  out.translation() += distance_m * d;
  out.linear() = Eigen::AngleAxisd(angle_rad, a).toRotationMatrix() * X.linear();
  return out;
}

}  // namespace graspd::vision::test_scenes
