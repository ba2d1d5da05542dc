// graspd/bench/metrics/metrics_bench.cpp: eps1, epsinf and the GWS volume per grasp, each
// beside a naive baseline timed in the same run (ratios survive a noisy machine):
//   *_QhullDefault       plain qhull, default options ("qhull": C-0 Qx merging), a fresh qhT
//                        per call, as a straightforward implementation would call it;
//   *_QhullTuned         the library's ConvexHull6 ("Q0" + verification, reused qhT);
//   *_QhullNearest/Whole eps1 from the nearest facet only (ComputeInscribedBall, what kQhull
//                        and kAuto use) / from the whole "Q0" hull (Compute);
//   *_Enumeration / Auto the library's facet enumeration (epsilon.h) / its automatic choice.
// Every benchmark includes building the primitive wrenches from the contacts.
// Grasps: three contacts 120 degrees apart on the equator of a 40 mm sphere (the BH8's three
// fingertips), four at a regular tetrahedron's vertices, and seven around a 35 mm cylinder (a
// power grasp's links and palm); mu = 0.5, 8 cone edges.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <vector>

#include "server/metrics/epsilon.h"
#include "server/metrics/grasp_quality.h"
#include "server/metrics/gws_volume.h"

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wold-style-cast"
#pragma GCC diagnostic ignored "-Wpedantic"
#include <libqhull_r/qhull_ra.h>
#pragma GCC diagnostic pop

namespace graspd::metrics {
namespace {

constexpr FrictionCone kCone{0.5, 8};

std::vector<Contact> OnSphere(const std::vector<Eigen::Vector3d>& directions, double r) {
  std::vector<Contact> contacts;
  for (const Eigen::Vector3d& d : directions)
    contacts.push_back({r * d.normalized(), -d.normalized()});
  return contacts;
}

std::vector<Contact> Triple() {
  std::vector<Eigen::Vector3d> d;
  for (int i = 0; i < 3; ++i) {
    const double a = 2.0 * std::numbers::pi * i / 3.0;
    d.emplace_back(std::cos(a), std::sin(a), 0.0);
  }
  return OnSphere(d, 0.04);
}

std::vector<Contact> Quad() {
  return OnSphere({{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}}, 0.04);
}

// A power grasp of a 35 mm cylinder (the sim's benchmark object): proximal and distal links of
// three fingers and the palm, 7 contacts around it at two heights (56 wrenches).
std::vector<Contact> Wrap() {
  std::vector<Contact> contacts;
  const double r = 0.035;
  const double angles[] = {0.0, 0.9, 2.2, 3.14159, 4.1, 5.3, 5.9};
  const double heights[] = {0.0, 0.02, -0.015, 0.01, 0.02, -0.02, 0.015};
  for (int i = 0; i < 7; ++i) {
    const Eigen::Vector3d d(std::cos(angles[i]), std::sin(angles[i]), 0.0);
    contacts.push_back({r * d + Eigen::Vector3d(0.0, 0.0, heights[i]), -d});
  }
  return contacts;
}

// The naive baseline: plain qhull with default options and a fresh qhT, min over facets of
// -offset (and the volume with "FA").
struct Baseline {
  double min_offset = 0.0;
  double volume = 0.0;
};
Baseline PlainQhull(const Eigen::Matrix<double, 6, Eigen::Dynamic>& points, bool volume) {
  std::vector<double> coords(points.data(), points.data() + points.size());
  static FILE* const devnull = std::fopen("/dev/null", "w");
  qhT qh_storage;
  qhT* qh = &qh_storage;
  qh_zero(qh, devnull);
  char plain[] = "qhull";
  char with_area[] = "qhull FA";
  Baseline b;
  if (qh_new_qhull(qh, 6, static_cast<int>(points.cols()), coords.data(), False,
                   volume ? with_area : plain, nullptr, devnull) == 0) {
    b.min_offset = std::numeric_limits<double>::infinity();
    for (facetT* f = qh->facet_list; f != nullptr && f->next != nullptr; f = f->next) {
      b.min_offset = std::min(b.min_offset, -f->offset);
    }
    b.volume = qh->totvol;
  }
  int curlong = 0, totlong = 0;
  qh_freeqhull(qh, !qh_ALL);
  qh_memfreeshort(qh, &curlong, &totlong);
  return b;
}

Eigen::Matrix<double, 6, Eigen::Dynamic> MinkowskiSum(const WrenchSpace& ws) {
  Eigen::Matrix<double, 6, Eigen::Dynamic> sum =
      Eigen::Matrix<double, 6, Eigen::Dynamic>::Zero(6, 1);
  for (int i = 0; i < ws.num_contacts(); ++i) {
    const int m = ws.points_of(i);
    Eigen::Matrix<double, 6, Eigen::Dynamic> next(6, sum.cols() * (m + 1));
    for (Eigen::Index s = 0; s < sum.cols(); ++s) {
      next.col(s * (m + 1)) = sum.col(s);
      for (int j = 0; j < m; ++j)
        next.col(s * (m + 1) + 1 + j) = sum.col(s) + ws.wrench(ws.first_of(i) + j);
    }
    sum = next;
  }
  return sum;
}

EpsilonOptions Method(HullMethod method) {
  EpsilonOptions o;
  o.method = method;
  return o;
}

void EpsilonL1With(benchmark::State& state, const std::vector<Contact>& contacts,
                   HullMethod method) {
  WrenchSpace ws;
  ConvexHull6 hull;
  const EpsilonOptions options = Method(method);
  for (auto _ : state) {
    ws.Assign(contacts, kCone, {});
    benchmark::DoNotOptimize(EpsilonL1(ws, hull, options));
  }
}

void EpsilonL1QhullDefault(benchmark::State& state, const std::vector<Contact>& contacts) {
  WrenchSpace ws;
  for (auto _ : state) {
    ws.Assign(contacts, kCone, {});
    benchmark::DoNotOptimize(PlainQhull(ws.wrenches(), false).min_offset);
  }
}

void BM_EpsilonL1_3Contacts_Auto(benchmark::State& s) {
  EpsilonL1With(s, Triple(), HullMethod::kAuto);
}
void BM_EpsilonL1_3Contacts_QhullTuned(benchmark::State& s) {
  EpsilonL1With(s, Triple(), HullMethod::kQhull);
}
void BM_EpsilonL1_3Contacts_QhullDefault(benchmark::State& s) {
  EpsilonL1QhullDefault(s, Triple());
}
void BM_EpsilonL1_4Contacts_Auto(benchmark::State& s) {
  EpsilonL1With(s, Quad(), HullMethod::kAuto);
}
void BM_EpsilonL1_4Contacts_Enumeration(benchmark::State& s) {
  EpsilonL1With(s, Quad(), HullMethod::kFacetEnumeration);
}
void BM_EpsilonL1_4Contacts_QhullDefault(benchmark::State& s) {
  EpsilonL1QhullDefault(s, Quad());
}
// Seven contacts: the nearest-facet hull (what kAuto and kQhull use) against the whole hull.
void BM_EpsilonL1_7Contacts_QhullNearest(benchmark::State& s) {
  EpsilonL1With(s, Wrap(), HullMethod::kQhull);
}
void BM_EpsilonL1_7Contacts_QhullWhole(benchmark::State& s) {
  WrenchSpace ws;
  ConvexHull6 hull;
  for (auto _ : s) {
    ws.Assign(Wrap(), kCone, {});
    benchmark::DoNotOptimize(hull.Compute(ws.wrenches(), false).min_offset);
  }
}
void BM_EpsilonL1_7Contacts_QhullDefault(benchmark::State& s) {
  EpsilonL1QhullDefault(s, Wrap());
}
void BM_EpsilonL1_4Contacts_QhullNearest(benchmark::State& s) {
  EpsilonL1With(s, Quad(), HullMethod::kQhull);
}
BENCHMARK(BM_EpsilonL1_3Contacts_Auto)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_EpsilonL1_3Contacts_QhullTuned)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_EpsilonL1_3Contacts_QhullDefault)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_EpsilonL1_4Contacts_Auto)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_EpsilonL1_4Contacts_Enumeration)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_EpsilonL1_4Contacts_QhullDefault)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_EpsilonL1_4Contacts_QhullNearest)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_EpsilonL1_7Contacts_QhullNearest)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_EpsilonL1_7Contacts_QhullWhole)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_EpsilonL1_7Contacts_QhullDefault)->Unit(benchmark::kMicrosecond);

void EpsilonLInfWith(benchmark::State& state, const std::vector<Contact>& contacts,
                     HullMethod method) {
  WrenchSpace ws;
  ConvexHull6 hull;
  const EpsilonOptions options = Method(method);
  for (auto _ : state) {
    ws.Assign(contacts, kCone, {});
    benchmark::DoNotOptimize(EpsilonLInf(ws, hull, options));
  }
}

void BM_EpsilonLInf_3Contacts_Enumeration(benchmark::State& s) {
  EpsilonLInfWith(s, Triple(), HullMethod::kAuto);
}
void BM_EpsilonLInf_3Contacts_QhullTunedMinkowski(benchmark::State& s) {
  EpsilonLInfWith(s, Triple(), HullMethod::kQhull);
}
void BM_EpsilonLInf_3Contacts_QhullDefaultMinkowski(benchmark::State& s) {
  WrenchSpace ws;
  for (auto _ : s) {
    ws.Assign(Triple(), kCone, {});
    benchmark::DoNotOptimize(PlainQhull(MinkowskiSum(ws), false).min_offset);
  }
}
void BM_EpsilonLInf_4Contacts_Enumeration(benchmark::State& s) {
  EpsilonLInfWith(s, Quad(), HullMethod::kAuto);
}
BENCHMARK(BM_EpsilonLInf_3Contacts_Enumeration)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_EpsilonLInf_3Contacts_QhullTunedMinkowski)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_EpsilonLInf_3Contacts_QhullDefaultMinkowski)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_EpsilonLInf_4Contacts_Enumeration)->Unit(benchmark::kMicrosecond);

void BM_GwsVolume_3Contacts_QhullTuned(benchmark::State& s) {
  WrenchSpace ws;
  ConvexHull6 hull;
  for (auto _ : s) {
    ws.Assign(Triple(), kCone, {});
    benchmark::DoNotOptimize(GraspWrenchSpaceVolume(ws, hull));
  }
}
void BM_GwsVolume_3Contacts_QhullDefault(benchmark::State& s) {
  WrenchSpace ws;
  for (auto _ : s) {
    ws.Assign(Triple(), kCone, {});
    benchmark::DoNotOptimize(PlainQhull(ws.wrenches(), true).volume);
  }
}
BENCHMARK(BM_GwsVolume_3Contacts_QhullTuned)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_GwsVolume_3Contacts_QhullDefault)->Unit(benchmark::kMicrosecond);

// Everything a plugin asks for, with and without the volume (which needs a hull).
void BM_GraspQuality_3Contacts(benchmark::State& s) {
  GraspQualityWorkspace workspace;
  GraspQualityOptions options;
  options.compute_volume = s.range(0) != 0;
  const auto contacts = Triple();
  for (auto _ : s)
    benchmark::DoNotOptimize(EvaluateGraspQuality(contacts, options, workspace));
}
BENCHMARK(BM_GraspQuality_3Contacts)
    ->Arg(0)
    ->Arg(1)
    ->ArgName("volume")
    ->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace graspd::metrics

BENCHMARK_MAIN();
