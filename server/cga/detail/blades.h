// graspd/server/cga/detail/blades.h: compile-time facts about the 32 basis blades of G(4,1).
//
// A blade is named by a bit mask: bit k-1 set <=> e_k is a factor, factors in ascending order.
// So index 0 is the scalar, 1 = e1, 2 = e2, 3 = e12, 4 = e3, ..., 31 = e12345. e1..e4 square
// to +1 and e5 to -1 (the paper's G(4,1), section 3).
#pragma once

#include <bit>
#include <cstdint>

namespace graspd::cga::detail {

inline constexpr int kBladeCount = 32;
inline constexpr unsigned kNegativeSquareMask = 0b10000;  // e5 squares to -1

constexpr int Grade(unsigned blade) {
  return std::popcount(blade);
}

// Number of transpositions needed to bring the factors of a*b into ascending order.
constexpr int ReorderSwaps(unsigned a, unsigned b) {
  int swaps = 0;
  for (a >>= 1; a != 0; a >>= 1)
    swaps += std::popcount(a & b);
  return swaps;
}

// Sign of the geometric product of basis blades a and b: e_a e_b = sign * e_(a xor b).
constexpr int ProductSign(unsigned a, unsigned b) {
  const int swaps = ReorderSwaps(a, b);
  const int negatives = std::popcount(a & b & kNegativeSquareMask);
  return ((swaps + negatives) & 1) ? -1 : 1;
}

// Signs of the unary involutions on a blade of the given grade.
constexpr int ReverseSign(int grade) {
  return ((grade * (grade - 1) / 2) & 1) ? -1 : 1;
}
constexpr int InvolutionSign(int grade) {
  return (grade & 1) ? -1 : 1;
}

// Which blade pairs a product keeps. The geometric product keeps all; the others keep a pair
// by a bitwise rule on the two masks, which is what lets the SIMD kernel split each rule into
// a per-lane part and a per-register part.
enum class ProductKind { kGeometric, kOuter, kLeftContraction, kRightContraction, kScalar };

constexpr bool KeepsPair(ProductKind kind, unsigned a, unsigned b) {
  switch (kind) {
    case ProductKind::kGeometric:
      return true;
    case ProductKind::kOuter:
      return (a & b) == 0;
    case ProductKind::kLeftContraction:  // a _| b: a's factors all in b, grade |b|-|a|
      return (a & ~b) == 0;
    case ProductKind::kRightContraction:  // a |_ b: b's factors all in a
      return (b & ~a) == 0;
    case ProductKind::kScalar:
      return a == b;
  }
  return false;
}

}  // namespace graspd::cga::detail
