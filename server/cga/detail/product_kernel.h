// graspd/server/cga/detail/product_kernel.h: the bilinear products of two general multivectors
// of G(4,1), 32 coefficients each (blade order of blades.h).
//
// The kernel is unrolled at compile time and vectorised over groups of four blades, and it is
// compiled twice (AVX2+FMA and baseline x86-64); the best one for the running CPU is chosen
// once at load time. See product_kernel.cpp for how the signs factor.
#pragma once

#include "server/cga/detail/blades.h"

namespace graspd::cga::detail {

// out = a (kind) b. `out` must not alias `a` or `b`. All three point to 32 doubles.
void Product(ProductKind kind, const double* a, const double* b, double* out);

// The same products computed by the portable (non-AVX2) copy of the kernel, whichever copy
// Product() uses on this CPU: lets tests check the copy that older CPUs run.
void PortableProduct(ProductKind kind, const double* a, const double* b, double* out);

// The same products by a plain loop over all 32 x 32 blade pairs with a sign table: the
// in-run baseline for benchmarks and an independent check in tests.
void NaiveProduct(ProductKind kind, const double* a, const double* b, double* out);

}  // namespace graspd::cga::detail
