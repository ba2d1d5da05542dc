// graspd/tests/cga/random_entities.h: seeded random inputs for the CGA tests.
#pragma once

#include <Eigen/Geometry>
#include <random>

#include "server/cga/motor.h"
#include "server/cga/multivector.h"

namespace graspd::cga::testing {

class RandomEntities {
 public:
  explicit RandomEntities(std::uint64_t seed) : rng_(seed) {}

  double Uniform(double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng_);
  }

  Eigen::Vector3d Vector(double half_width = 1.0) {
    return {Uniform(-half_width, half_width), Uniform(-half_width, half_width),
            Uniform(-half_width, half_width)};
  }

  Eigen::Vector3d UnitVector() {
    Eigen::Vector3d v;
    do {
      v = Vector();
    } while (v.norm() < 0.1 || v.norm() > 1.0);
    return v.normalized();
  }

  Multivector General(double half_width = 2.0) {
    Multivector m;
    for (unsigned i = 0; i < Multivector::kSize; ++i)
      m[i] = Uniform(-half_width, half_width);
    return m;
  }

  Eigen::Quaterniond Rotation() {
    return Eigen::Quaterniond(Eigen::AngleAxisd(Uniform(-3.1, 3.1), UnitVector()));
  }

  Motor RigidMotor(double translation_half_width = 1.0) {
    return Motor::FromRotationTranslation(Rotation().toRotationMatrix(),
                                          Vector(translation_half_width));
  }

  Point RandomPoint(double half_width = 1.0) { return Point::FromEuclidean(Vector(half_width)); }

  // A screw generator b + m e_inf with |b| < pi (so Log inverts Exp).
  Line Generator() {
    const Eigen::Vector3d b = UnitVector() * Uniform(0.05, 3.0);
    const Eigen::Vector3d m = Vector();
    return Line::FromCoefficients(b.z(), -b.y(), b.x(), m.x(), m.y(), m.z());
  }

 private:
  std::mt19937_64 rng_;
};

}  // namespace graspd::cga::testing
