// graspd/server/cga/detail/product_kernel.cpp: unrolled, vectorised bilinear products of G(4,1).
//
// Why the signs factor. Split each blade mask i into a low part il (e1, e2: the lane inside a
// group of four) and a high part ih (e3, e4, e5: which group). For output blade k = i ^ j the
// sign of e_i e_j is
//   sign(il, jl) * (-1)^(popcount(ih) * popcount(jl)) * sign(ih, jh),
// because a transposition is counted once per pair (factor of i, factor of j) with i's factor
// higher, and every factor of ih is higher than every factor of jl; the metric sign lives only
// in the high part (e5). With row i fixed and the output register m fixed, jh = m ^ ih is
// fixed and only jl varies across lanes, so each row scales a[i] by one lane-sign vector and
// then adds +-(that vector * a lane-permuted group of b) into each of the eight accumulators:
// 256 vector multiply-adds for the full product. The product kinds other than the geometric
// one keep a pair by a bitwise rule that factors the same way, so they share the kernel with
// a 0 in the lane vector or a skipped accumulator.
#include "server/cga/detail/product_kernel.h"

#include <array>
#include <bit>
#include <cstring>
#include <utility>

// The 256-bit vector type only lives inside this file (the anonymous namespace), so the
// "ABI changes without AVX" note about passing it by value does not concern any caller.
#pragma GCC diagnostic ignored "-Wpsabi"

namespace graspd::cga::detail {
namespace {

using Lanes = double __attribute__((vector_size(32)));
using LaneIndex = long long __attribute__((vector_size(32)));

constexpr int kKinds = 5;

struct LaneFactorTable {
  // [kind][il][parity of popcount(ih)][lane]
  alignas(32) double value[kKinds][4][2][4];
};

constexpr LaneFactorTable MakeLaneFactors() {
  LaneFactorTable table{};
  for (int kind = 0; kind < kKinds; ++kind) {
    for (unsigned il = 0; il < 4; ++il) {
      for (int parity = 0; parity < 2; ++parity) {
        for (unsigned lane = 0; lane < 4; ++lane) {
          const unsigned jl = lane ^ il;
          double factor = 0.0;
          if (KeepsPair(static_cast<ProductKind>(kind), il, jl)) {
            factor = ProductSign(il, jl);
            if (parity && (std::popcount(jl) & 1)) factor = -factor;
          }
          table.value[kind][il][parity][lane] = factor;
        }
      }
    }
  }
  return table;
}

constexpr LaneFactorTable kLaneFactors = MakeLaneFactors();

inline Lanes Load(const double* p) {
  Lanes v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

inline void Store(double* p, const Lanes& v) {
  std::memcpy(p, &v, sizeof v);
}

// Group `group` of b with its lanes permuted so that lane l holds b[4*group + (l ^ il)].
struct PermutedB {
  Lanes by_low[4][8];
};

inline void Permute(const double* b, PermutedB& pb) {
  for (int group = 0; group < 8; ++group) {
    const Lanes v = Load(b + 4 * group);
    pb.by_low[0][group] = v;
    pb.by_low[1][group] = __builtin_shuffle(v, LaneIndex{1, 0, 3, 2});
    pb.by_low[2][group] = __builtin_shuffle(v, LaneIndex{2, 3, 0, 1});
    pb.by_low[3][group] = __builtin_shuffle(v, LaneIndex{3, 2, 1, 0});
  }
}

template <ProductKind K, int I, int M>
inline void AccumulateGroup(const Lanes& scaled_a, const PermutedB& pb, Lanes (&acc)[8]) {
  constexpr unsigned ih = static_cast<unsigned>(I) >> 2;
  constexpr unsigned il = static_cast<unsigned>(I) & 3u;
  constexpr unsigned jh = static_cast<unsigned>(M) ^ ih;
  if constexpr (KeepsPair(K, ih << 2, jh << 2)) {
    if constexpr (ProductSign(ih << 2, jh << 2) > 0) {
      acc[M] += scaled_a * pb.by_low[il][jh];
    } else {
      acc[M] -= scaled_a * pb.by_low[il][jh];
    }
  }
}

template <ProductKind K, int I>
inline void AccumulateRow(double a_i, const PermutedB& pb, Lanes (&acc)[8]) {
  constexpr unsigned ih = static_cast<unsigned>(I) >> 2;
  constexpr unsigned il = static_cast<unsigned>(I) & 3u;
  constexpr int parity = std::popcount(ih) & 1;
  const Lanes scaled_a = a_i * Load(kLaneFactors.value[static_cast<int>(K)][il][parity]);
  [&]<int... M>(std::integer_sequence<int, M...>) {
    (AccumulateGroup<K, I, M>(scaled_a, pb, acc), ...);
  }
  (std::make_integer_sequence<int, 8>{});
}

template <ProductKind K>
inline void UnrolledProduct(const double* a, const double* b, double* out) {
  PermutedB pb;
  Permute(b, pb);
  Lanes acc[8] = {};
  [&]<int... I>(std::integer_sequence<int, I...>) {
    (AccumulateRow<K, I>(a[I], pb, acc), ...);
  }
  (std::make_integer_sequence<int, kBladeCount>{});
  for (int group = 0; group < 8; ++group)
    Store(out + 4 * group, acc[group]);
}

// Each product is compiled twice: for AVX2 + FMA and for baseline x86-64. `flatten` pulls the
// templates into each copy so that the AVX2 copy really is AVX2 code throughout. The copy is
// picked once, by CPU feature (not by CPU model, which is what target_clones("arch=...")
// dispatches on and which sends AMD processors to the baseline copy).
using KernelFn = void (*)(const double*, const double*, double*);

#define GRASPD_DEFINE_KERNEL(name, kind)                                                         \
  __attribute__((target("avx2,fma"), flatten)) void name##Avx2(const double* a, const double* b, \
                                                               double* out) {                    \
    UnrolledProduct<kind>(a, b, out);                                                            \
  }                                                                                              \
  __attribute__((flatten)) void name##Baseline(const double* a, const double* b, double* out) {  \
    UnrolledProduct<kind>(a, b, out);                                                            \
  }

GRASPD_DEFINE_KERNEL(Geometric, ProductKind::kGeometric)
GRASPD_DEFINE_KERNEL(Outer, ProductKind::kOuter)
GRASPD_DEFINE_KERNEL(LeftContraction, ProductKind::kLeftContraction)
GRASPD_DEFINE_KERNEL(RightContraction, ProductKind::kRightContraction)
#undef GRASPD_DEFINE_KERNEL

struct KernelTable {
  KernelFn geometric, outer, left_contraction, right_contraction;
};

KernelTable ChooseKernels() {
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) {
    return {GeometricAvx2, OuterAvx2, LeftContractionAvx2, RightContractionAvx2};
  }
  return {GeometricBaseline, OuterBaseline, LeftContractionBaseline, RightContractionBaseline};
}

const KernelTable& Kernels() {
  static const KernelTable table = ChooseKernels();
  return table;
}

struct NaiveTable {
  signed char sign[kKinds][kBladeCount][kBladeCount];
};

constexpr NaiveTable MakeNaiveTable() {
  NaiveTable table{};
  for (int kind = 0; kind < kKinds; ++kind)
    for (unsigned i = 0; i < kBladeCount; ++i)
      for (unsigned j = 0; j < kBladeCount; ++j)
        table.sign[kind][i][j] = static_cast<signed char>(
            KeepsPair(static_cast<ProductKind>(kind), i, j) ? ProductSign(i, j) : 0);
  return table;
}

constexpr NaiveTable kNaiveTable = MakeNaiveTable();

}  // namespace

void Product(ProductKind kind, const double* a, const double* b, double* out) {
  switch (kind) {
    case ProductKind::kGeometric:
      Kernels().geometric(a, b, out);
      return;
    case ProductKind::kOuter:
      Kernels().outer(a, b, out);
      return;
    case ProductKind::kLeftContraction:
      Kernels().left_contraction(a, b, out);
      return;
    case ProductKind::kRightContraction:
      Kernels().right_contraction(a, b, out);
      return;
    case ProductKind::kScalar: {
      double sum = 0.0;
      for (unsigned i = 0; i < kBladeCount; ++i)
        sum += ProductSign(i, i) * a[i] * b[i];
      std::memset(out, 0, kBladeCount * sizeof(double));
      out[0] = sum;
      return;
    }
  }
}

void PortableProduct(ProductKind kind, const double* a, const double* b, double* out) {
  switch (kind) {
    case ProductKind::kGeometric:
      GeometricBaseline(a, b, out);
      return;
    case ProductKind::kOuter:
      OuterBaseline(a, b, out);
      return;
    case ProductKind::kLeftContraction:
      LeftContractionBaseline(a, b, out);
      return;
    case ProductKind::kRightContraction:
      RightContractionBaseline(a, b, out);
      return;
    case ProductKind::kScalar:
      Product(kind, a, b, out);
      return;
  }
}

void NaiveProduct(ProductKind kind, const double* a, const double* b, double* out) {
  const auto& sign = kNaiveTable.sign[static_cast<int>(kind)];
  double result[kBladeCount] = {};
  for (unsigned i = 0; i < kBladeCount; ++i) {
    for (unsigned j = 0; j < kBladeCount; ++j) {
      if (sign[i][j] != 0) result[i ^ j] += sign[i][j] * a[i] * b[j];
    }
  }
  std::memcpy(out, result, sizeof result);
}

}  // namespace graspd::cga::detail
