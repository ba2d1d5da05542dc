// graspd/server/sim/servo_pose_source.h: what the servo's controller sees of the object - a
// pose source - and the simulated one: the true pose with noise.
//
// A pose source answers, for a control step, the estimated X_WO with a status; the Servo RPC
// has a second kind behind the same interface, the stereo estimator on rendered frames
// (server/service/servo_vision_source.h). TruthPlusNoise perturbs the true pose by a
// translation uniform in the cube of half-width position_m and a turn about a uniform random
// axis by an angle uniform in [-rotation_rad, rotation_rad], drawn from the seed: the same seed
// and truths give the same estimates (no clock, no global random generator).
//
// Frames: W world, O object. Units: metres, radians.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <string>

#include "server/geometry/seeded_random.h"
#include "server/sim/servo_world.h"

namespace graspd::sim {

struct PoseReading {
  bool ok = false;
  std::string status = "ok";  // "ok" or why not ("out of view", ...)
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  double residual = 0.0;  // the source's own measure (pixels for the stereo estimator)
};

class PoseSource {
 public:
  virtual ~PoseSource() = default;
  // The estimate for the scene as `truth` shows it (a real camera would see exactly that).
  virtual PoseReading Estimate(const ServoObservation& truth) = 0;
};

class TruthPlusNoise final : public PoseSource {
 public:
  // @throws std::invalid_argument for a negative or non-finite noise.
  TruthPlusNoise(double position_m, double rotation_rad, std::uint64_t seed);
  PoseReading Estimate(const ServoObservation& truth) override;

 private:
  double position_m_, rotation_rad_;
  geometry::SeededRandom random_;
};

}  // namespace graspd::sim
