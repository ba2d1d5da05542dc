// graspd/tests/metrics/allocation_test.cpp: the enumeration paths do not allocate once their
// buffers exist. Counts global operator new (std containers and strings); the library uses
// only fixed-size Eigen types on these paths, so Eigen's own malloc calls are not in play.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <vector>

#include "server/metrics/epsilon.h"
#include "server/metrics/equilibrium_residuals.h"
#include "server/metrics/grasp_matrix.h"
#include "tests/metrics/reference.h"

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
}  // namespace

// GCC sees the replaced pair inlined into gtest's code and wrongly reports new/free mismatch.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t size) {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}

namespace graspd::metrics {
namespace {

// The counter itself works (a negative control for the test below).
TEST(Allocation, CounterSeesAllocations) {
  g_allocations = 0;
  g_counting = true;
  std::vector<double> v(100, 1.0);
  volatile double sink = v[50];
  g_counting = false;
  (void)sink;
  EXPECT_GE(g_allocations.load(), 1);
}

// Re-filling a WrenchSpace of the same size and computing eps1, epsinf (enumeration), the
// residuals and the grasp-matrix measures allocates nothing.
TEST(Allocation, EnumerationPathsDoNotAllocateAfterWarmUp) {
  const auto contacts = testing::EquatorTriple(0.04);
  WrenchSpace ws;
  ws.Assign(contacts, {0.5, 8}, {});  // warm-up: sizes the buffers
  EpsilonOptions options;
  options.method = HullMethod::kFacetEnumeration;
  g_allocations = 0;
  g_counting = true;
  ws.Assign(contacts, {0.6, 8}, {});
  const double e1 = EpsilonL1(ws, options);
  const double einf = EpsilonLInf(ws, options);
  const auto residuals = EqualForceResiduals(contacts);
  const auto sigma = GraspMatrixSingularValues(contacts);
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0);
  EXPECT_GT(e1, 0.0);
  EXPECT_GT(einf, e1);
  EXPECT_GE(residuals.force, 0.0);
  EXPECT_GT(sigma.sigma_min, 0.0);
}

}  // namespace
}  // namespace graspd::metrics
