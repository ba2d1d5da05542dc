// graspd/server/metrics/detail/facet_enumeration.h: the candidate-normal searches behind
// epsilon.h's kFacetEnumeration (the math is in epsilon.h).
#pragma once

#include "server/metrics/wrench_space.h"

namespace graspd::metrics::detail {

// min over candidate unit normals u of min(h(u), h(-u)) for W1, h(u) = max_k u.w_k;
// +infinity if no candidate exists (affine rank below 6).
double MinSupportOverUnionFacets(const WrenchSpace& wrenches);

// The same for Winf with h(u) = sum_i max(0, max_j u.w_ij).
double MinSupportOverMinkowskiFacets(const WrenchSpace& wrenches);

// Coefficients of x^6 in prod_i (1 + m x + m x^2 + x^3) and of x^5 in
// prod_i (1 + 2m x + (m+1) x^2 + x^3) (m = m_i; 1 + x when m_i = 1): the leaves visited.
double UnionCandidateCount(const WrenchSpace& wrenches);
double MinkowskiCandidateCount(const WrenchSpace& wrenches);

}  // namespace graspd::metrics::detail
