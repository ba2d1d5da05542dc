// Tests of parametric_surface.h: the sign of eq. 42 (checked in the CGA core), the paper's
// Table 1 objects and their centres Cm (eq. 45) against hand integration, the quadrature and
// topology helpers, and the winding of tessellations.
#include "server/geometry/parametric_surface.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "server/cga/multivector.h"
#include "server/geometry/surface_library.h"

namespace graspd::geometry {
namespace {

constexpr double kRoundoff = 1e-12;

// Eq. 42's (a ^ b) I_e, computed with the CGA core, equals b x a for every pair of vectors.
TEST(EquationFortyTwo, IsTheReversedCrossProduct) {
  std::mt19937_64 engine(42);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Vector3d a(u(engine), u(engine), u(engine)), b(u(engine), u(engine), u(engine));
    const cga::Multivector ma =
        a.x() * cga::basis::kE1 + a.y() * cga::basis::kE2 + a.z() * cga::basis::kE3;
    const cga::Multivector mb =
        b.x() * cga::basis::kE1 + b.y() * cga::basis::kE2 + b.z() * cga::basis::kE3;
    const cga::Multivector n = (ma ^ mb) * cga::basis::kIe;
    const Eigen::Vector3d expected = b.cross(a);
    const cga::Multivector me = expected.x() * cga::basis::kE1 + expected.y() * cga::basis::kE2 +
                                expected.z() * cga::basis::kE3;
    EXPECT_TRUE(n.IsNearlyEqualTo(me, kRoundoff));
  }
}

// Eq. 45 by hand: int int (3, 4, 5) ds dt = (3, 4, 5).
TEST(TableOne, ParticleCentreAndNoNormal) {
  const auto particle = MakeTableOneParticle();
  EXPECT_EQ(particle->closure(), SurfaceClosure::kPoint);
  const SurfaceIntegrals integrals = ComputeSurfaceIntegrals(*particle);
  EXPECT_LT((integrals.paper_centre - Eigen::Vector3d(3, 4, 5)).norm(), kRoundoff);
  EXPECT_EQ(integrals.surface.measure, 0.0);
  EXPECT_EQ(particle->Normal(0.3, 0.6), Eigen::Vector3d::Zero());
}

// As printed, t is an angle in radians in [0, 1]: int cos t dt = sin 1, int sin t dt = 1 - cos 1,
// int s ds = 1/2; the area is the arc length 1 times the height 1.
TEST(TableOne, PaperCylinderCentreByHand) {
  const auto cylinder = MakeTableOneCylinder(TableOneMapping::kPaperTable1);
  const SurfaceIntegrals integrals = ComputeSurfaceIntegrals(*cylinder);
  EXPECT_LT(
      (integrals.paper_centre - Eigen::Vector3d(std::sin(1.0), 1.0 - std::cos(1.0), 0.5)).norm(),
      kRoundoff);
  EXPECT_NEAR(integrals.surface.measure, 1.0, kRoundoff);
  EXPECT_EQ(cylinder->closure(), SurfaceClosure::kOpen);
  EXPECT_FALSE(cylinder->traits().periodic_t);
}

// The full mapping covers the whole tube: Cm = (0, 0, 1/2), area 2 pi.
TEST(TableOne, FullCylinderCentreByHand) {
  const auto cylinder = MakeTableOneCylinder(TableOneMapping::kFullSurface);
  const SurfaceIntegrals integrals = ComputeSurfaceIntegrals(*cylinder);
  EXPECT_LT((integrals.paper_centre - Eigen::Vector3d(0.0, 0.0, 0.5)).norm(), kRoundoff);
  EXPECT_NEAR(integrals.surface.measure, 2.0 * std::numbers::pi, kRoundoff);
  EXPECT_TRUE(cylinder->traits().periodic_t);
}

// int int (t, s, 3s + 4t + 2) = (1/2, 1/2, 3/2 + 2 + 2); the area is |Hs x Ht| = sqrt(26).
TEST(TableOne, PlaneCentreByHand) {
  const auto plane = MakeTableOnePlane();
  const SurfaceIntegrals integrals = ComputeSurfaceIntegrals(*plane);
  EXPECT_LT((integrals.paper_centre - Eigen::Vector3d(0.5, 0.5, 5.5)).norm(), kRoundoff);
  EXPECT_NEAR(integrals.surface.measure, std::sqrt(26.0), kRoundoff);
}

// Eq. 42 on Table 1 as printed: the cylinder's N = (cos t, sin t, 0) (radial, outward) and the
// plane's N = Ht x Hs = (1, 0, 4) x (0, 1, 3) = (-4, -3, 1).
TEST(TableOne, PaperNormalsAsPrinted) {
  const auto cylinder = MakeTableOneCylinder(TableOneMapping::kPaperTable1);
  for (const double t : {0.0, 0.4, 1.0}) {
    EXPECT_LT((cylinder->PaperNormal(0.5, t) - Eigen::Vector3d(std::cos(t), std::sin(t), 0)).norm(),
              kRoundoff);
    EXPECT_LT((cylinder->Normal(0.5, t) - Eigen::Vector3d(std::cos(t), std::sin(t), 0)).norm(),
              kRoundoff);
  }
  const auto plane = MakeTableOnePlane();
  EXPECT_LT((plane->PaperNormal(0.2, 0.7) - Eigen::Vector3d(-4, -3, 1)).norm(), kRoundoff);
  EXPECT_LT((plane->Normal(0.2, 0.7) - Eigen::Vector3d(-4, -3, 1) / std::sqrt(26.0)).norm(),
            kRoundoff);
}

// The Gauss-Legendre rule integrates polynomials of degree 2n - 1 exactly on [0, 1].
TEST(GaussLegendre, ExactForPolynomialsOfDegreeTwoNMinusOne) {
  for (int order = 1; order <= 12; ++order) {
    std::vector<double> x, w;
    GaussLegendreRule(order, &x, &w);
    const int degree = 2 * order - 1;
    double sum = 0.0;
    for (std::size_t i = 0; i < x.size(); ++i)
      sum += w[i] * std::pow(x[i], degree);
    EXPECT_NEAR(sum, 1.0 / (degree + 1), 1e-14) << "order " << order;
  }
  std::vector<double> x, w;
  EXPECT_THROW(GaussLegendreRule(13, &x, &w), std::invalid_argument);
}

// Finite differences of the plane are exact; near the square's edges they stay inside it.
TEST(FiniteDifferenceFrame, ExactOnAPlaneAtTheEdges) {
  const auto plane = MakeTableOnePlane();
  for (const double s : {0.0, 0.5, 1.0}) {
    const SurfaceFrame f = FiniteDifferenceFrame(*plane, s, 1.0);
    EXPECT_LT((f.dH_ds - Eigen::Vector3d(0, 1, 3)).norm(), 1e-9);
    EXPECT_LT((f.dH_dt - Eigen::Vector3d(1, 0, 4)).norm(), 1e-9);
  }
}

// DetectTopology finds what each library surface declares.
TEST(DetectTopology, AgreesWithTheDeclaredTraits) {
  const std::vector<std::shared_ptr<const ParametricSurface>> surfaces{
      MakeTableOneParticle(),
      MakeTableOneCylinder(TableOneMapping::kPaperTable1),
      MakeTableOneCylinder(TableOneMapping::kFullSurface),
      MakeTableOnePlane(),
      MakeSphereSurface({}),
      MakeEllipsoidSurface({}),
      MakeBoxSurface({}),
      MakeTorusSurface({}),
      MakeSuperquadricSurface({}),
      MakeCylinderSurface({}),
      MakeConeSurface({}),
      MakeCapsuleSurface({}),
      MakeCupSurface(),
      MakeGlassSurface(),
      MakeBottleSurface()};
  for (const auto& surface : surfaces) {
    const DetectedTopology found = DetectTopology(*surface);
    EXPECT_EQ(found.closure, surface->closure()) << surface->name();
    if (surface->closure() == SurfaceClosure::kPoint) continue;
    EXPECT_EQ(found.periodic_t, surface->traits().periodic_t) << surface->name();
    EXPECT_EQ(found.periodic_s, surface->traits().periodic_s) << surface->name();
  }
}

// Grid lines include every break, and tessellation triangles wind with eq. 42 (outward).
TEST(TessellateSurface, GridHasTheBreaksAndWindsOutward) {
  const auto box = MakeBoxSurface({{0.06, 0.08, 0.1}});
  const std::vector<double> grid = GridWithBreaks(8, box->traits().t_breaks);
  for (const double b : box->traits().t_breaks) {
    EXPECT_NE(std::find(grid.begin(), grid.end(), b), grid.end()) << b;
  }
  const SurfaceTessellation tess = TessellateSurface(*box, 8, 8);
  for (std::size_t i = 0; i < tess.mesh.triangles.size(); ++i) {
    const Eigen::Vector3d n = TriangleAreaVector(tess.mesh, i);
    if (n.norm() < 1e-12) continue;  // collapsed at the poles
    const Eigen::Vector3d c =
        (tess.mesh.corner(i, 0) + tess.mesh.corner(i, 1) + tess.mesh.corner(i, 2)) / 3.0;
    EXPECT_GT(n.dot(c), 0.0) << "triangle " << i;  // convex, centred on O
  }
  EXPECT_THROW(TessellateSurface(*box, 0, 8), std::invalid_argument);
}

}  // namespace
}  // namespace graspd::geometry
