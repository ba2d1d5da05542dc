// Tests of mass_properties.h: closed forms of the primitives against textbook inertia
// formulas, mesh integrals on hand-built and tessellated solids, and the principal axes.
#include "server/geometry/mass_properties.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "server/geometry/parametric_object.h"
#include "server/geometry/primitives.h"
#include "server/geometry/revolution_surface.h"
#include "server/geometry/surface_library.h"
#include "tests/geometry/test_meshes.h"

namespace graspd::geometry {
namespace {

constexpr double kPi = std::numbers::pi;
// Closed forms agree to round-off (a few ulps of the values involved).
constexpr double kRoundoff = 1e-12;
constexpr double kDensity = 1000.0;  // kg/m^3, water

void ExpectMatrixNear(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b, double relative) {
  EXPECT_LE((a - b).norm(), relative * b.norm()) << "got\n" << a << "\nwant\n" << b;
}

// Inertia tensors as the textbooks write them (mass m about the centre of mass).
Eigen::Matrix3d Diagonal(double xx, double yy, double zz) {
  return Eigen::Vector3d(xx, yy, zz).asDiagonal();
}

// Sphere: I = 2/5 m r^2 about every axis.
TEST(PrimitiveMass, SphereMatchesTextbook) {
  const double r = 0.05;
  const MassProperties m = MassFromDensity(PrimitiveVolumeIntegrals(Sphere{r}), kDensity);
  const double mass = kDensity * 4.0 / 3.0 * kPi * r * r * r;
  EXPECT_NEAR(m.mass_kg, mass, kRoundoff * mass);
  ExpectMatrixNear(m.I_Cm_O, Diagonal(0.4 * mass * r * r, 0.4 * mass * r * r, 0.4 * mass * r * r),
                   kRoundoff);
  EXPECT_LT(m.p_OCm.norm(), kRoundoff);
}

// Box a x b x c: I_xx = m (b^2 + c^2) / 12, and cyclically.
TEST(PrimitiveMass, BoxMatchesTextbook) {
  const Eigen::Vector3d e(0.06, 0.08, 0.1);
  const MassProperties m = MassFromDensity(PrimitiveVolumeIntegrals(Box{e}), kDensity);
  const double mass = kDensity * e.prod();
  EXPECT_NEAR(m.mass_kg, mass, kRoundoff * mass);
  ExpectMatrixNear(m.I_Cm_O,
                   Diagonal(mass * (e.y() * e.y() + e.z() * e.z()) / 12.0,
                            mass * (e.z() * e.z() + e.x() * e.x()) / 12.0,
                            mass * (e.x() * e.x() + e.y() * e.y()) / 12.0),
                   kRoundoff);
}

// Solid cylinder about z: I_zz = m r^2 / 2, I_xx = I_yy = m (3 r^2 + L^2) / 12.
TEST(PrimitiveMass, CylinderMatchesTextbook) {
  const double r = 0.03, l = 0.12;
  const MassProperties m = MassFromDensity(PrimitiveVolumeIntegrals(Cylinder{r, l}), kDensity);
  const double mass = kDensity * kPi * r * r * l;
  EXPECT_NEAR(m.mass_kg, mass, kRoundoff * mass);
  const double xx = mass * (3.0 * r * r + l * l) / 12.0;
  ExpectMatrixNear(m.I_Cm_O, Diagonal(xx, xx, 0.5 * mass * r * r), kRoundoff);
}

// Capsule: cylinder m_c and two hemispheres m_h; the standard result is
//   I_zz = m_c r^2/2 + 2 m_h (2 r^2 / 5),
//   I_xx = m_c (L^2/12 + r^2/4) + 2 m_h (2 r^2/5 + L^2/4 + 3 L r / 8).
TEST(PrimitiveMass, CapsuleMatchesTextbook) {
  const double r = 0.02, l = 0.08;
  const MassProperties m = MassFromDensity(PrimitiveVolumeIntegrals(Capsule{r, l}), kDensity);
  const double m_c = kDensity * kPi * r * r * l, m_h = kDensity * 2.0 / 3.0 * kPi * r * r * r;
  EXPECT_NEAR(m.mass_kg, m_c + 2.0 * m_h, kRoundoff * m.mass_kg);
  const double zz = m_c * r * r / 2.0 + 2.0 * m_h * 0.4 * r * r;
  const double xx = m_c * (l * l / 12.0 + r * r / 4.0) +
                    2.0 * m_h * (0.4 * r * r + l * l / 4.0 + 3.0 * l * r / 8.0);
  ExpectMatrixNear(m.I_Cm_O, Diagonal(xx, xx, zz), kRoundoff);
}

// A given total mass scales the density; the centre and the inertia's shape stay.
TEST(MassFromTotalMass, ScalesTheDensity) {
  const MomentIntegrals box = PrimitiveVolumeIntegrals(Box{{0.1, 0.2, 0.3}});
  const MassProperties by_mass = MassFromTotalMass(box, 1.5);
  const MassProperties by_density = MassFromDensity(box, 1.5 / box.measure);
  EXPECT_DOUBLE_EQ(by_mass.mass_kg, 1.5);
  ExpectMatrixNear(by_mass.I_Cm_O, by_density.I_Cm_O, kRoundoff);
}

// Bad densities and masses, and solids without volume, are refused with the value named.
TEST(MassFromDensity, RejectsBadInput) {
  const MomentIntegrals box = PrimitiveVolumeIntegrals(Box{{0.1, 0.2, 0.3}});
  try {
    MassFromDensity(box, -2.0);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("density_kg_m3 = -2"), std::string::npos) << e.what();
  }
  EXPECT_THROW(MassFromTotalMass(box, std::nan("")), std::invalid_argument);
  try {
    MassFromDensity(MomentIntegrals{}, 1000.0);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no positive volume"), std::string::npos) << e.what();
  }
}

// Translating a solid moves its centroid and leaves the central inertia unchanged.
TEST(MomentIntegrals, TranslationIsTheParallelAxisTheorem) {
  const MomentIntegrals box = PrimitiveVolumeIntegrals(Box{{0.1, 0.2, 0.3}});
  const Eigen::Vector3d d(1.0, -2.0, 0.5);
  const MomentIntegrals moved = box.Translated(d);
  EXPECT_LT((moved.centroid() - d).norm(), kRoundoff);
  ExpectMatrixNear(CentralInertiaPerDensity(moved), CentralInertiaPerDensity(box), 1e-10);
}

// The hand-built unit cube: V = 1, centroid (1/2, 1/2, 1/2), central inertia 1/6 per axis.
TEST(MeshVolumeIntegrals, UnitCubeIsExact) {
  const MomentIntegrals cube = MeshVolumeIntegrals(testing::UnitCube());
  EXPECT_NEAR(cube.measure, 1.0, kRoundoff);
  EXPECT_LT((cube.centroid() - Eigen::Vector3d::Constant(0.5)).norm(), kRoundoff);
  ExpectMatrixNear(CentralInertiaPerDensity(cube), Diagonal(1.0, 1.0, 1.0) / 6.0, kRoundoff);
}

// A cube 100 m from O keeps its digits: the sums run about the bounding-box centre.
TEST(MeshVolumeIntegrals, FarFromTheOriginKeepsPrecision) {
  const Eigen::Vector3d far(100.0, -100.0, 100.0);
  const TriangleMesh cube = testing::BoxMesh(far, far + Eigen::Vector3d(0.01, 0.02, 0.03));
  const MomentIntegrals m = MeshVolumeIntegrals(cube);
  EXPECT_NEAR(m.measure, 6e-6, 1e-15);
  const Eigen::Matrix3d expected =
      Diagonal(0.02 * 0.02 + 0.03 * 0.03, 0.03 * 0.03 + 0.01 * 0.01, 0.01 * 0.01 + 0.02 * 0.02) *
      6e-6 / 12.0;
  ExpectMatrixNear(CentralInertiaPerDensity(m), expected, 1e-6);
}

// Tessellated solids converge to the closed forms at second order: the volume error of a
// tessellated sphere falls about 4x per halving of the grid, and is below 1e-3 at 128 cells.
TEST(MeshVolumeIntegrals, SphereTessellationConverges) {
  const double r = 0.05;
  const MomentIntegrals exact = PrimitiveVolumeIntegrals(Sphere{r});
  const auto surface = MakeSphereSurface({r});
  double previous = 0.0;
  for (const int cells : {32, 64, 128}) {
    const MomentIntegrals mesh = MeshVolumeIntegrals(TessellateAndWeld(*surface, cells, cells));
    const double error = std::abs(mesh.measure - exact.measure) / exact.measure;
    const double inertia_error =
        (CentralInertiaPerDensity(mesh) - CentralInertiaPerDensity(exact)).norm() /
        CentralInertiaPerDensity(exact).norm();
    if (previous > 0.0) {
      EXPECT_NEAR(previous / error, 4.0, 0.5) << cells << " cells";
    }
    if (cells == 128) {
      EXPECT_LT(error, 1e-3);
      EXPECT_LT(inertia_error, 2e-3);
    }
    previous = error;
  }
}

// An independent UV sphere (built in the test) converges the same way.
TEST(MeshVolumeIntegrals, HandBuiltUvSphereConverges) {
  const double r = 0.04;
  const MomentIntegrals exact = PrimitiveVolumeIntegrals(Sphere{r});
  const MomentIntegrals mesh = MeshVolumeIntegrals(testing::UvSphere(r, 128, 256));
  EXPECT_LT(std::abs(mesh.measure - exact.measure) / exact.measure, 1e-3);
  EXPECT_LT((CentralInertiaPerDensity(mesh) - CentralInertiaPerDensity(exact)).norm() /
                CentralInertiaPerDensity(exact).norm(),
            2e-3);
}

// A box tessellation is exact (its faces are flat); a cylinder's converges below 1e-3 at 128.
TEST(MeshVolumeIntegrals, BoxExactCylinderConverges) {
  const Eigen::Vector3d e(0.06, 0.08, 0.1);
  const MomentIntegrals box = MeshVolumeIntegrals(TessellateAndWeld(*MakeBoxSurface({e}), 8, 8));
  const MomentIntegrals box_exact = PrimitiveVolumeIntegrals(Box{e});
  EXPECT_NEAR(box.measure, box_exact.measure, 1e-12 * box_exact.measure);
  ExpectMatrixNear(CentralInertiaPerDensity(box), CentralInertiaPerDensity(box_exact), 1e-10);

  const MomentIntegrals cyl =
      MeshVolumeIntegrals(TessellateAndWeld(*MakeCylinderSurface({0.03, 0.1}), 128, 128));
  const MomentIntegrals cyl_exact = PrimitiveVolumeIntegrals(Cylinder{0.03, 0.1});
  EXPECT_LT(std::abs(cyl.measure - cyl_exact.measure) / cyl_exact.measure, 1e-3);
  ExpectMatrixNear(CentralInertiaPerDensity(cyl), CentralInertiaPerDensity(cyl_exact), 2e-3);
}

// Principal axes: ascending moments, a right-handed rotation, and the box's axes recovered
// after rotating it.
TEST(PrincipalAxes, RecoversARotatedBox) {
  const MomentIntegrals box = PrimitiveVolumeIntegrals(Box{{0.3, 0.1, 0.2}});
  const Eigen::Matrix3d rotation =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::Matrix3d inertia = rotation * CentralInertiaPerDensity(box) * rotation.transpose();
  const PrincipalAxes axes = ComputePrincipalAxes(inertia, Eigen::Vector3d::Zero());
  EXPECT_LT(axes.moments[0], axes.moments[1]);
  EXPECT_LT(axes.moments[1], axes.moments[2]);
  EXPECT_NEAR(axes.R_OP.determinant(), 1.0, 1e-12);
  // Smallest moment = the long side (x of the box, 0.3 m), now rotation * e_x.
  EXPECT_NEAR(std::abs(axes.R_OP.col(0).dot(rotation.col(0))), 1.0, 1e-12);
  EXPECT_NEAR(std::abs(axes.R_OP.col(2).dot(rotation.col(1))), 1.0, 1e-12);
}

}  // namespace
}  // namespace graspd::geometry
