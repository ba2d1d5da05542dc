// graspd/tests/metrics/epsilon_test.cpp: Ferrari-Canny epsilon (L1 and Linf) against
// computations that share no code with the library.
#include "server/metrics/epsilon.h"

#include <gtest/gtest.h>

#include <random>

#include "tests/metrics/reference.h"

namespace graspd::metrics {
namespace {

using testing::BruteForceEpsilon;
using testing::EquatorTriple;
using testing::MinkowskiSum;
using testing::OnSphere;
using testing::Points6;
using testing::QhullDefault;
using testing::ReferenceWrenches;
using testing::Tetrahedron;

// Both sides compute facet offsets from the same points in double precision with O(1)
// condition numbers (rounding ~1e-14); 1e-9 leaves a wide margin.
constexpr double kExactTolerance = 1e-9;

WrenchSpace Space(const std::vector<Contact>& contacts, double mu, int edges = kDefaultConeEdges,
                  TorqueReference torque = {}) {
  WrenchSpace ws;
  ws.Assign(contacts, {mu, edges}, torque);
  return ws;
}

EpsilonOptions Method(HullMethod method) {
  EpsilonOptions options;
  options.method = method;
  return options;
}

// min over unit u of h(u) = max_k u.w_k by sampling 20000 fixed-seed directions and refining
// the 16 best with a shrinking random pattern search: an independent upper bound on eps1.
double SampledSupportMinimum(const Points6& w) {
  std::mt19937_64 rng(20240611);
  std::normal_distribution<double> gauss;
  auto random_unit = [&] {
    Eigen::Matrix<double, 6, 1> u;
    for (int a = 0; a < 6; ++a)
      u[a] = gauss(rng);
    return Eigen::Matrix<double, 6, 1>(u.normalized());
  };
  auto h = [&](const Eigen::Matrix<double, 6, 1>& u) { return (w.transpose() * u).maxCoeff(); };
  std::vector<std::pair<double, Eigen::Matrix<double, 6, 1>>> starts;
  for (int s = 0; s < 20000; ++s) {
    const auto u = random_unit();
    starts.emplace_back(h(u), u);
  }
  std::partial_sort(starts.begin(), starts.begin() + 16, starts.end(),
                    [](const auto& a, const auto& b) { return a.first < b.first; });
  double best = starts.front().first;
  for (int s = 0; s < 16; ++s) {
    auto [value, u] = starts[s];
    for (double step = 0.1; step > 1e-9; step *= 0.7) {
      for (int tries = 0; tries < 200; ++tries) {
        const Eigen::Matrix<double, 6, 1> v = (u + step * random_unit()).normalized();
        const double hv = h(v);
        if (hv < value) {
          value = hv;
          u = v;
        }
      }
    }
    best = std::min(best, value);
  }
  return best;
}

// The closed check: three contacts 120 degrees apart on a unit sphere's equator at
// mu = 0.5 (8 edges) against brute-force facet enumeration over all C(24, 6) subsets.
TEST(EpsilonL1, EquatorTripleMatchesBruteForceFacets) {
  const auto contacts = EquatorTriple();
  const double expected = BruteForceEpsilon(ReferenceWrenches(contacts, 0.5, 8, 1.0));
  const WrenchSpace ws = Space(contacts, 0.5);
  EXPECT_GT(expected, 0.1);
  EXPECT_NEAR(EpsilonL1(ws, Method(HullMethod::kFacetEnumeration)), expected, kExactTolerance);
  EXPECT_NEAR(EpsilonL1(ws, Method(HullMethod::kQhull)), expected, kExactTolerance);
  EXPECT_NEAR(EpsilonL1(ws), expected, kExactTolerance);
}

// The same value against the support function minimised over the sphere by sampling. Every
// direction bounds eps1 from above, so the library may never exceed the sample. The search
// refines down to steps of 1e-9 rad and h rises at most |w| ~ 1.2 per radian away from the
// minimising facet normal; the gap seen is 2e-9, and 1e-6 leaves room for other rounding.
TEST(EpsilonL1, EquatorTripleMatchesSampledSupportFunction) {
  const auto contacts = EquatorTriple();
  const double sampled = SampledSupportMinimum(ReferenceWrenches(contacts, 0.5, 8, 1.0));
  const double eps = EpsilonL1(Space(contacts, 0.5));
  EXPECT_LE(eps, sampled + 1e-12);
  EXPECT_GT(eps, sampled - 1e-6);
}

// The library's wrenches are the documented ones (so the references above test the same set).
TEST(EpsilonL1, WrenchSpaceHoldsTheDocumentedWrenches) {
  const auto contacts = EquatorTriple();
  const WrenchSpace ws = Space(contacts, 0.5);
  EXPECT_TRUE(ws.wrenches().isApprox(ReferenceWrenches(contacts, 0.5, 8, 1.0), 1e-14));
}

// Random grasps (fixed seed): enumeration, library qhull and brute force agree.
TEST(EpsilonL1, RandomGraspsAgreeAcrossMethods) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> gauss;
  std::uniform_real_distribution<double> mu_dist(0.2, 1.0);
  int force_closure = 0;
  for (int trial = 0; trial < 12; ++trial) {
    const int k = trial % 3 == 2 ? 4 : 3;
    const int edges = k == 4 ? 4 : (trial % 2 == 0 ? 6 : 5);
    std::vector<Eigen::Vector3d> d;
    for (int i = 0; i < k; ++i)
      d.emplace_back(gauss(rng), gauss(rng), gauss(rng));
    const auto contacts = OnSphere(d, 0.05);
    const double mu = mu_dist(rng);
    const WrenchSpace ws = Space(contacts, mu, edges);
    const double expected =
        BruteForceEpsilon(ReferenceWrenches(contacts, mu, edges, ws.torque_length_m()));
    EXPECT_NEAR(EpsilonL1(ws, Method(HullMethod::kFacetEnumeration)), expected, kExactTolerance)
        << "trial " << trial;
    EXPECT_NEAR(EpsilonL1(ws, Method(HullMethod::kQhull)), expected, kExactTolerance)
        << "trial " << trial;
    force_closure += expected > 0.0;
  }
  EXPECT_GT(force_closure, 3);  // the sample exercises both outcomes
  EXPECT_LT(force_closure, 12);
}

// Degenerate but full-rank layouts (axis-aligned box-face normals, coplanar contacts, nearly
// coincident contacts, frictionless ones) against brute force, which assumes nothing.
TEST(EpsilonL1, DegenerateLayoutsMatchBruteForce) {
  const std::vector<std::vector<Contact>> layouts = {
      {{{1, 0.2, 0}, {-1, 0, 0}},
       {{-1, -0.1, 0.3}, {1, 0, 0}},
       {{0.1, 1, 0}, {0, -1, 0}},
       {{0, -0.2, -1}, {0, 0, 1}}},
      OnSphere({{1, 0, 0}, {0, 1, 0}, {-1, 0, 0}, {0, -1, 0}}),
      OnSphere({{1, 0, 1}, {-1, 0.001, -1}, {-1, -0.001, -1.002}}),
  };
  for (std::size_t l = 0; l < layouts.size(); ++l) {
    for (const double mu : {0.0, 0.3, 0.9}) {
      const WrenchSpace ws = Space(layouts[l], mu, 4);
      const double expected =
          BruteForceEpsilon(ReferenceWrenches(layouts[l], mu, 4, ws.torque_length_m()));
      EXPECT_NEAR(EpsilonL1(ws, Method(HullMethod::kFacetEnumeration)), expected, kExactTolerance)
          << "layout " << l << " mu " << mu;
      EXPECT_NEAR(EpsilonL1(ws, Method(HullMethod::kQhull)), expected, kExactTolerance)
          << "layout " << l << " mu " << mu;
    }
  }
}

// kAuto enumerates 3 contacts with 8 edges and switches 4 contacts with 8 edges (30k
// candidates) to qhull; both paths agree.
TEST(EpsilonL1, AutoSwitchesToQhullForLargeGraspsAndAgrees) {
  EXPECT_EQ(ResolveL1Method(Space(EquatorTriple(), 0.5)), HullMethod::kFacetEnumeration);
  const WrenchSpace ws = Space(Tetrahedron(), 0.5);
  EXPECT_EQ(CountUnionFacetCandidates(ws), 30214.0);
  EXPECT_EQ(ResolveL1Method(ws), HullMethod::kQhull);
  const double enumerated = EpsilonL1(ws, Method(HullMethod::kFacetEnumeration));
  EXPECT_NEAR(EpsilonL1(ws), enumerated, kExactTolerance);
  EXPECT_NEAR(QhullDefault(ws.wrenches()).min_offset, enumerated, kExactTolerance);
}

// More cone edges include the fewer ones (8 of the 16 are the 8), so epsilon cannot drop.
TEST(EpsilonL1, FinerConesNeverLowerEpsilon) {
  const auto contacts = EquatorTriple();
  EXPECT_GE(EpsilonL1(Space(contacts, 0.5, 16)) + 1e-12, EpsilonL1(Space(contacts, 0.5, 8)));
}

// Linf for the equator triple against qhull of the explicit Minkowski sum (9^3 points).
TEST(EpsilonLInf, EquatorTripleMatchesQhullOfMinkowskiSum) {
  const auto contacts = EquatorTriple();
  const auto reference = QhullDefault(MinkowskiSum(ReferenceWrenches(contacts, 0.5, 8, 1.0), 8));
  ASSERT_TRUE(reference.ok);
  const WrenchSpace ws = Space(contacts, 0.5);
  EXPECT_NEAR(EpsilonLInf(ws), reference.min_offset, kExactTolerance);
  EXPECT_NEAR(EpsilonLInf(ws, Method(HullMethod::kQhull)), reference.min_offset, kExactTolerance);
}

// Beyond three contacts without the Minkowski sum: 4 random contacts against qhull of it.
TEST(EpsilonLInf, FourContactsMatchQhullOfMinkowskiSum) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> gauss;
  for (int trial = 0; trial < 3; ++trial) {
    std::vector<Eigen::Vector3d> d;
    for (int i = 0; i < 4; ++i)
      d.emplace_back(gauss(rng), gauss(rng), gauss(rng));
    const auto contacts = trial == 0 ? Tetrahedron() : OnSphere(d);
    const WrenchSpace ws = Space(contacts, 0.6, 4);
    const auto reference =
        QhullDefault(MinkowskiSum(ReferenceWrenches(contacts, 0.6, 4, ws.torque_length_m()), 4));
    ASSERT_TRUE(reference.ok);
    EXPECT_NEAR(EpsilonLInf(ws), std::max(0.0, reference.min_offset), kExactTolerance)
        << "trial " << trial;
  }
}

// A nearly degenerate grasp (two almost coincident contacts opposite a third) found by
// fuzzing, on which qhull's default merging reports the origin on Winf's boundary although
// eps1 > 0 proves force closure. The enumeration agrees with the sampled support function,
// and the library's qhull path (falling back to joggling) agrees with it to the joggle.
TEST(EpsilonLInf, NearlyDegenerateGraspMatchesSampledSupportFunction) {
  const std::vector<Contact> contacts = {
      {{0.6999679804261667, 0.0073950258788792189, -0.71413593941935471},
       {-0.6999679804261667, -0.0073950258788792189, 0.71413593941935471}},
      {{-0.69932974926185731, -0.0072777730169222496, 0.7147621533190337},
       {0.69932974926185731, 0.0072777730169222496, -0.7147621533190337}},
      {{-0.70100541436923602, -0.0064986315137822992, 0.71312634000818098},
       {0.70100541436923602, 0.0064986315137822992, -0.71312634000818098}}};
  const WrenchSpace ws = Space(contacts, 0.67667685303771496, 4);
  const double e1 = EpsilonL1(ws), einf = EpsilonLInf(ws);
  EXPECT_GT(e1, 1e-4);
  EXPECT_LE(e1, einf + 1e-12);
  EXPECT_LE(einf, 3.0 * e1 + 1e-12);
  // h_inf(u) >= epsinf for every unit u: a fine search bounds it from above, closely.
  const Points6 w = ws.wrenches();
  auto h_inf = [&](const Eigen::Matrix<double, 6, 1>& u) {
    double sum = 0.0;
    for (int i = 0; i < 3; ++i)
      sum += std::max(0.0, (w.middleCols(4 * i, 4).transpose() * u).maxCoeff());
    return sum;
  };
  std::mt19937_64 rng(5);
  std::normal_distribution<double> gauss;
  double best = std::numeric_limits<double>::infinity();
  Eigen::Matrix<double, 6, 1> best_u;
  for (int s = 0; s < 100000; ++s) {
    Eigen::Matrix<double, 6, 1> u;
    for (int a = 0; a < 6; ++a)
      u[a] = gauss(rng);
    u.normalize();
    if (const double h = h_inf(u); h < best) {
      best = h;
      best_u = u;
    }
  }
  for (double step = 0.1; step > 1e-10; step *= 0.8) {
    for (int tries = 0; tries < 300; ++tries) {
      Eigen::Matrix<double, 6, 1> u = best_u;
      for (int a = 0; a < 6; ++a)
        u[a] += step * gauss(rng);
      u.normalize();
      if (const double h = h_inf(u); h < best) {
        best = h;
        best_u = u;
      }
    }
  }
  EXPECT_LE(einf, best + 1e-12);
  EXPECT_GT(einf, best - 1e-5);
  EXPECT_NEAR(EpsilonLInf(ws, Method(HullMethod::kQhull)), einf, 1e-8);
}

// W1 is inside Winf, which is inside k W1: eps1 <= epsinf <= k eps1.
TEST(EpsilonLInf, BoundedByL1Epsilon) {
  for (const auto& contacts : {EquatorTriple(), Tetrahedron()}) {
    const WrenchSpace ws = Space(contacts, 0.5, 6);
    const double e1 = EpsilonL1(ws), einf = EpsilonLInf(ws);
    const double k = static_cast<double>(contacts.size());
    EXPECT_GT(e1, 0.0);
    EXPECT_LE(e1, einf + 1e-12);
    EXPECT_LE(einf, k * e1 + 1e-12);
  }
}

// The Linf enumeration refuses work beyond its limit with a message naming the option.
TEST(EpsilonLInf, RefusesGraspsBeyondTheCandidateLimit) {
  EpsilonOptions options;
  options.max_linf_candidates = 10.0;
  try {
    EpsilonLInf(Space(EquatorTriple(), 0.5), options);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("max_linf_candidates"), std::string::npos) << e.what();
  }
}

// The torque length is a stated parameter: the default for contacts on a sphere about its
// centre is the radius, and passing it explicitly gives the same epsilon.
TEST(EpsilonL1, DefaultTorqueLengthIsTheContactRadius) {
  const auto contacts = EquatorTriple(0.04);
  const WrenchSpace defaulted = Space(contacts, 0.5);
  EXPECT_NEAR(defaulted.torque_length_m(), 0.04, 1e-15);
  const WrenchSpace given = Space(contacts, 0.5, 8, {Eigen::Vector3d::Zero(), 0.04});
  EXPECT_NEAR(EpsilonL1(defaulted), EpsilonL1(given), 1e-15);
  // And the value is that of the unit sphere: the scaled wrenches do not depend on size.
  EXPECT_NEAR(EpsilonL1(defaulted), EpsilonL1(Space(EquatorTriple(), 0.5)), 1e-12);
}

}  // namespace
}  // namespace graspd::metrics
