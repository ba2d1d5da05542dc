// graspd/server/geometry/seeded_random.h: the one random generator geometry uses.
//
// What. A 64-bit Mersenne twister seeded explicitly, with uniform doubles made from its raw
// bits. std::mt19937_64's output sequence is fixed by the C++ standard, but the standard
// distributions are not (they differ between library vendors), so the doubles are built here:
// the top 53 bits scaled by 2^-53, giving a value in [0, 1). The same seed therefore gives the
// same samples on every platform. There is no global generator and no clock.
#pragma once

#include <cstdint>
#include <random>

namespace graspd::geometry {

class SeededRandom {
 public:
  explicit SeededRandom(std::uint64_t seed) : engine_(seed) {}

  // Uniform in [0, 1).
  double Uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  // Uniform in [lo, hi).
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }

 private:
  std::mt19937_64 engine_;
};

}  // namespace graspd::geometry
