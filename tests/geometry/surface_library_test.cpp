// Tests of surface_library.h and revolution_surface.h: normals are unit, outward and match
// finite differences; quadrature reproduces closed-form volumes, centres, inertias and areas;
// tessellations weld into closed manifolds needing no flips; sizes are validated.
#include "server/geometry/surface_library.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "server/geometry/mesh_validation.h"
#include "server/geometry/parametric_object.h"
#include "server/geometry/primitives.h"

namespace graspd::geometry {
namespace {

constexpr double kPi = std::numbers::pi;
// Spectral quadrature on smooth cells: 1e-10 relative is far below any modelling error.
constexpr double kQuadrature = 1e-10;
// Finite-difference normals (h = 1e-6 central) against exact ones: 1e-7 rad leaves room for
// the O(h^2) truncation and the O(eps / h) round-off.
constexpr double kFiniteDifferenceAngle = 1e-7;

struct Named {
  std::string label;
  std::shared_ptr<const ParametricSurface> surface;
  bool convex;  // (H - centre) . N > 0 everywhere
  Eigen::Vector3d centre;
};

std::vector<Named> ClosedSurfaces() {
  return {
      {"sphere", MakeSphereSurface({0.04}), true, Eigen::Vector3d::Zero()},
      {"ellipsoid", MakeEllipsoidSurface({{0.05, 0.04, 0.03}}), true, Eigen::Vector3d::Zero()},
      {"box", MakeBoxSurface({{0.06, 0.08, 0.1}}), true, Eigen::Vector3d::Zero()},
      {"torus", MakeTorusSurface({0.05, 0.015}), false, Eigen::Vector3d::Zero()},
      {"superquadric", MakeSuperquadricSurface({{0.04, 0.03, 0.05}, 0.6, 0.8}), true,
       Eigen::Vector3d::Zero()},
      {"cylinder", MakeCylinderSurface({0.03, 0.1}), true, Eigen::Vector3d::Zero()},
      {"cone", MakeConeSurface({0.04, 0.08}), true, Eigen::Vector3d(0, 0, 0.02)},
      {"capsule", MakeCapsuleSurface({0.02, 0.08}), true, Eigen::Vector3d::Zero()},
      {"cup", MakeCupSurface(), false, Eigen::Vector3d::Zero()},
      {"glass", MakeGlassSurface(), false, Eigen::Vector3d::Zero()},
      {"bottle", MakeBottleSurface(), false, Eigen::Vector3d::Zero()},
  };
}

// A finite-difference normal, computed here from positions only.
Eigen::Vector3d FiniteDifferenceNormal(const ParametricSurface& h, double s, double t) {
  const double e = 1e-6;
  const Eigen::Vector3d hs = (h.Position(s + e, t) - h.Position(s - e, t)) / (2 * e);
  const Eigen::Vector3d ht = (h.Position(s, t + e) - h.Position(s, t - e)) / (2 * e);
  return h.orientation() * ht.cross(hs).normalized();
}

bool NearBreak(double x, const std::vector<double>& breaks) {
  for (const double b : breaks) {
    if (std::abs(x - b) < 1e-3) return true;
  }
  return false;
}

// Unit normals everywhere on a grid; outward for convex shapes; equal to finite differences
// away from creases and poles; every library surface has orientation +1.
TEST(LibrarySurfaces, NormalsAreUnitOutwardAndMatchFiniteDifferences) {
  for (const Named& item : ClosedSurfaces()) {
    SCOPED_TRACE(item.label);
    const ParametricSurface& h = *item.surface;
    EXPECT_EQ(h.orientation(), 1);
    EXPECT_EQ(h.closure(), SurfaceClosure::kClosed);
    for (int i = 0; i <= 20; ++i) {
      for (int j = 0; j <= 20; ++j) {
        const double s = i / 20.0, t = j / 20.0;
        const Eigen::Vector3d n = h.Normal(s, t);
        ASSERT_NEAR(n.norm(), 1.0, 1e-12) << "s " << s << " t " << t;
        if (item.convex) {
          EXPECT_GT((h.Position(s, t) - item.centre).dot(n), 0.0) << "s " << s << " t " << t;
        }
        const bool interior = s > 0.01 && s < 0.99 && t > 0.01 && t < 0.99;
        if (interior && !NearBreak(s, h.traits().s_breaks) && !NearBreak(t, h.traits().t_breaks)) {
          const double angle =
              std::acos(std::clamp(n.dot(FiniteDifferenceNormal(h, s, t)), -1.0, 1.0));
          EXPECT_LT(angle, kFiniteDifferenceAngle) << "s " << s << " t " << t;
        }
      }
    }
  }
}

// Analytic derivatives match finite differences of positions.
TEST(LibrarySurfaces, FramesMatchFiniteDifferences) {
  for (const Named& item : ClosedSurfaces()) {
    SCOPED_TRACE(item.label);
    const ParametricSurface& h = *item.surface;
    for (const auto& [s, t] :
         {std::pair{0.23, 0.41}, std::pair{0.61, 0.87}, std::pair{0.37, 0.13}}) {
      if (NearBreak(s, h.traits().s_breaks) || NearBreak(t, h.traits().t_breaks)) continue;
      const SurfaceFrame exact = h.Frame(s, t);
      const SurfaceFrame fd = FiniteDifferenceFrame(h, s, t, 1e-6);
      const double scale = exact.dH_ds.norm() + exact.dH_dt.norm();
      EXPECT_LT((exact.p_OS - h.Position(s, t)).norm(), 1e-15);
      EXPECT_LT((exact.dH_ds - fd.dH_ds).norm(), 1e-7 * scale);
      EXPECT_LT((exact.dH_dt - fd.dH_dt).norm(), 1e-7 * scale);
    }
  }
}

// Volumes, centroids and inertias by quadrature against closed forms.
TEST(LibrarySurfaces, QuadratureMatchesClosedForms) {
  struct Case {
    std::shared_ptr<const ParametricSurface> surface;
    double volume;
    Eigen::Vector3d centroid;
    Eigen::Vector3d inertia_per_mass;  // principal, about the centroid, along x, y, z
  };
  const double a = 0.05, b = 0.04, c = 0.03, big_r = 0.05, small_r = 0.015, cr = 0.04, ch = 0.08;
  const std::vector<Case> cases{
      {MakeEllipsoidSurface({{a, b, c}}), 4.0 / 3.0 * kPi * a * b * c, Eigen::Vector3d::Zero(),
       Eigen::Vector3d(b * b + c * c, c * c + a * a, a * a + b * b) / 5.0},
      // Torus: V = 2 pi^2 R r^2; I_zz = m (R^2 + 3/4 r^2), I_xx = m (R^2/2 + 5/8 r^2).
      {MakeTorusSurface({big_r, small_r}), 2.0 * kPi * kPi * big_r * small_r * small_r,
       Eigen::Vector3d::Zero(),
       Eigen::Vector3d(big_r * big_r / 2 + 5.0 / 8.0 * small_r * small_r,
                       big_r * big_r / 2 + 5.0 / 8.0 * small_r * small_r,
                       big_r * big_r + 0.75 * small_r * small_r)},
      // Cone on z = 0: V = pi r^2 h / 3, centroid h/4; I_zz = 3/10 m r^2,
      // I_xx = m (3/20 r^2 + 3/80 h^2) about the centroid.
      {MakeConeSurface({cr, ch}), kPi * cr * cr * ch / 3.0, Eigen::Vector3d(0, 0, ch / 4.0),
       Eigen::Vector3d(0.15 * cr * cr + 3.0 / 80.0 * ch * ch, 0.15 * cr * cr + 3.0 / 80.0 * ch * ch,
                       0.3 * cr * cr)},
  };
  for (const Case& item : cases) {
    SCOPED_TRACE(item.surface->name());
    const SurfaceIntegrals integrals = ComputeSurfaceIntegrals(*item.surface, {48, 6});
    EXPECT_NEAR(integrals.solid.measure, item.volume, kQuadrature * item.volume);
    EXPECT_LT((integrals.solid.centroid() - item.centroid).norm(), 1e-12);
    const Eigen::Matrix3d inertia = CentralInertiaPerDensity(integrals.solid) / item.volume;
    EXPECT_LT((inertia.diagonal() - item.inertia_per_mass).norm(),
              kQuadrature * item.inertia_per_mass.norm());
    EXPECT_LT((inertia - Eigen::Matrix3d(inertia.diagonal().asDiagonal())).norm(),
              kQuadrature * item.inertia_per_mass.norm());
  }
}

// The parametric sphere, box, cylinder and capsule reproduce the primitives' closed forms.
TEST(LibrarySurfaces, PrimitiveEquivalentsMatchClosedForms) {
  for (const Primitive& p : std::vector<Primitive>{Sphere{0.04}, Box{{0.06, 0.08, 0.1}},
                                                   Cylinder{0.03, 0.1}, Capsule{0.02, 0.08}}) {
    SCOPED_TRACE(PrimitiveName(p));
    const SurfaceIntegrals integrals = ComputeSurfaceIntegrals(*PrimitiveAsParametric(p), {48, 6});
    const MomentIntegrals exact = PrimitiveVolumeIntegrals(p);
    EXPECT_NEAR(integrals.solid.measure, exact.measure, kQuadrature * exact.measure);
    EXPECT_LT((integrals.solid.second_O - exact.second_O).norm(),
              kQuadrature * exact.second_O.norm());
    EXPECT_NEAR(integrals.surface.measure, PrimitiveSurfaceArea(p),
                kQuadrature * PrimitiveSurfaceArea(p));
    EXPECT_LT(integrals.paper_centre.norm(), 1e-12);  // symmetric: Cm = 0
  }
}

// Barr's superquadric: V = 2 a b c e1 e2 B(e1/2 + 1, e1) B(e2/2, e2/2). The crowded angle
// mapping keeps the integrand smooth at the creases, so quadrature stays spectral.
TEST(LibrarySurfaces, SuperquadricVolumeMatchesBetaFunctions) {
  const Eigen::Vector3d axes(0.04, 0.03, 0.05);
  for (const auto& [e1, e2] : {std::pair{1.0, 1.0}, std::pair{0.6, 0.8}, std::pair{1.5, 0.4}}) {
    const auto surface = MakeSuperquadricSurface({axes, e1, e2});
    const double volume =
        2.0 * axes.prod() * e1 * e2 * std::beta(e1 / 2.0 + 1.0, e1) * std::beta(e2 / 2.0, e2 / 2.0);
    const SurfaceIntegrals integrals = ComputeSurfaceIntegrals(*surface, {64, 8});
    EXPECT_NEAR(integrals.solid.measure, volume, kQuadrature * volume) << e1 << " " << e2;
  }
}

// A cup with square corners: the volume of revolution by Pappus, pi int r^2 dz round the
// closed outline, computed here segment by segment.
TEST(LibrarySurfaces, CupVolumeMatchesPappus) {
  VesselSurfaceParams p;
  p.corner_radius_m = 0.0;
  const auto cup = MakeCupSurface(p);
  const double slope = (p.top_radius_m - p.bottom_radius_m) / p.height_m;
  const std::vector<Eigen::Vector2d> outline{
      {0.0, 0.0},
      {p.bottom_radius_m, 0.0},
      {p.top_radius_m, p.height_m},
      {p.top_radius_m - p.wall_thickness_m, p.height_m},
      {p.bottom_radius_m + slope * p.base_thickness_m - p.wall_thickness_m, p.base_thickness_m},
      {0.0, p.base_thickness_m}};
  double volume = 0.0;
  for (std::size_t i = 0; i + 1 < outline.size(); ++i) {
    const double r0 = outline[i].x(), r1 = outline[i + 1].x();
    volume += kPi * (outline[i + 1].y() - outline[i].y()) * (r0 * r0 + r0 * r1 + r1 * r1) / 3.0;
  }
  const SurfaceIntegrals integrals = ComputeSurfaceIntegrals(*cup, {48, 6});
  EXPECT_NEAR(integrals.solid.measure, volume, kQuadrature * volume);
  EXPECT_GT(volume, 0.0);
}

// Each closed surface's tessellation welds into a closed manifold with no flipped or reversed
// triangle (so eq. 42 really is outward), and its volume approaches the quadrature's.
TEST(LibrarySurfaces, TessellationsAreClosedAndOutward) {
  for (const Named& item : ClosedSurfaces()) {
    SCOPED_TRACE(item.label);
    const SurfaceTessellation grid = TessellateSurface(*item.surface, 96, 96);
    MeshLimits limits;
    limits.min_extent_m = 0.0;
    limits.fill_holes = false;
    const ValidatedMesh mesh = ValidateAndRepairMesh(grid.mesh, limits, item.label);
    EXPECT_TRUE(mesh.report.closed);
    EXPECT_EQ(mesh.report.triangles_flipped, 0u);
    EXPECT_EQ(mesh.report.components_reversed, 0u);
    const double quadrature = ComputeSurfaceIntegrals(*item.surface).solid.measure;
    EXPECT_NEAR(MeshVolumeIntegrals(mesh.mesh).measure, quadrature, 5e-3 * quadrature);
  }
}

// Sizes out of range and contradictory sizes are refused, naming the parameter.
TEST(LibrarySurfaces, RejectBadSizes) {
  auto message = [](auto&& make) {
    try {
      make();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no throw");
  };
  EXPECT_NE(message([] { MakeSphereSurface({-0.01}); }).find("radius_m = -0.01"),
            std::string::npos);
  EXPECT_NE(message([] {
              MakeBoxSurface({{0.1, std::nan(""), 0.1}});
            }).find("size_m[1] = nan"),
            std::string::npos);
  EXPECT_NE(message([] {
              MakeCylinderSurface({0.03, 1000.0});
            }).find("height_m = 1000"),
            std::string::npos);
  EXPECT_NE(message([] {
              MakeTorusSurface({0.02, 0.03});
            }).find("minor_radius_m"),
            std::string::npos);
  EXPECT_NE(message([] {
              MakeSuperquadricSurface({{0.04, 0.04, 0.04}, 0.01, 1.0});
            }).find("epsilon1 = 0.01"),
            std::string::npos);
  VesselSurfaceParams thick;
  thick.wall_thickness_m = 0.05;
  EXPECT_NE(message([&] { MakeCupSurface(thick); }).find("leaves no cavity"), std::string::npos);
  EXPECT_NE(message([] {
              RevolutionProfile::FromPolyline({{0.0, 0.0}, {-0.01, 0.05}, {0.0, 0.1}}, 0.0);
            }).find("r < 0"),
            std::string::npos);
}

// A profile traversed clockwise gets orientation -1, and its normals still point out.
TEST(RevolutionProfile, ClockwiseProfileIsReoriented) {
  const auto cw =
      MakeRevolutionSurface(RevolutionProfile::FromPolyline(
                                {{0.0, 0.05}, {0.03, 0.05}, {0.03, -0.05}, {0.0, -0.05}}, 0.0),
                            "clockwise cylinder");
  EXPECT_EQ(cw->orientation(), -1);
  EXPECT_GT(cw->Normal(0.5, 0.2).dot(cw->Position(0.5, 0.2)), 0.0);
  EXPECT_GT(ComputeSurfaceIntegrals(*cw).solid.measure, 0.0);
}

// Fillets keep the profile's tangent continuous: no break between line and arc is a corner.
TEST(RevolutionProfile, FilletsAreTangent) {
  const RevolutionProfile profile =
      RevolutionProfile::FromPolyline({{0.0, 0.0}, {0.03, 0.0}, {0.03, 0.1}, {0.0, 0.1}}, 0.005);
  for (const double b : profile.breaks()) {
    const Eigen::Vector2d before = profile.Evaluate(b - 1e-9).d_rz.normalized();
    const Eigen::Vector2d after = profile.Evaluate(b + 1e-9).d_rz.normalized();
    EXPECT_GT(before.dot(after), 1.0 - 1e-6) << "break " << b;
  }
  EXPECT_EQ(profile.breaks().size(), 4u);  // line, arc, line, arc, line
}

}  // namespace
}  // namespace graspd::geometry
