// Tests of expression_surface.h: user formulas reproduce library surfaces, learn their
// topology and orientation, and every kind of bad input is a clear std::invalid_argument.
#include "server/geometry/expression_surface.h"

#include <gtest/gtest.h>

#include <thread>

#include "server/geometry/parametric_object.h"
#include "server/geometry/surface_library.h"

namespace graspd::geometry {
namespace {

ExpressionSurfaceSpec Spec(std::string hx, std::string hy, std::string hz,
                           std::map<std::string, double> parameters = {}) {
  ExpressionSurfaceSpec spec;
  spec.name = "test";
  spec.hx = std::move(hx);
  spec.hy = std::move(hy);
  spec.hz = std::move(hz);
  spec.parameters = std::move(parameters);
  return spec;
}

// The sphere's own mapping, written as text.
ExpressionSurfaceSpec SphereSpec() {
  return Spec("r*sin(pi*(1-s))*cos(2*pi*t)", "r*sin(pi*(1-s))*sin(2*pi*t)", "r*cos(pi*(1-s))",
              {{"r", 0.04}});
}

std::string ErrorOf(const ExpressionSurfaceSpec& spec, const ExpressionLimits& limits = {}) {
  try {
    ExpressionSurface::Create(spec, limits);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no throw";
}

bool Contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// The expression sphere equals the library sphere point for point, is found closed, and
// keeps orientation +1.
TEST(ExpressionSurface, SphereMatchesTheLibrary) {
  const auto expr = ExpressionSurface::Create(SphereSpec());
  const auto lib = MakeSphereSurface({0.04});
  for (const auto& [s, t] : {std::pair{0.0, 0.0}, std::pair{0.3, 0.7}, std::pair{1.0, 0.5}}) {
    EXPECT_LT((expr->Position(s, t) - lib->Position(s, t)).norm(), 1e-15);
  }
  EXPECT_EQ(expr->closure(), SurfaceClosure::kClosed);
  EXPECT_TRUE(expr->traits().periodic_t);
  EXPECT_EQ(expr->orientation(), 1);
  EXPECT_LT((expr->Normal(0.3, 0.7) - lib->Normal(0.3, 0.7)).norm(), 1e-8);
  const double volume = ComputeSurfaceIntegrals(*expr, {16, 6}).solid.measure;
  EXPECT_NEAR(volume, 4.0 / 3.0 * 3.14159265358979 * 0.04 * 0.04 * 0.04, 1e-9);
}

// With s running top to bottom eq. 42 points inward; the surface learns orientation -1 and
// its normals still point out.
TEST(ExpressionSurface, InwardParametrisationIsReoriented) {
  const auto expr = ExpressionSurface::Create(
      Spec("r*sin(pi*s)*cos(2*pi*t)", "r*sin(pi*s)*sin(2*pi*t)", "r*cos(pi*s)", {{"r", 0.05}}));
  EXPECT_EQ(expr->orientation(), -1);
  EXPECT_GT(expr->Normal(0.4, 0.2).dot(expr->Position(0.4, 0.2)), 0.0);
  EXPECT_GT(ComputeSurfaceIntegrals(*expr, {16, 4}).solid.measure, 0.0);
}

// Table 1's plane as text: open, Cm = (1/2, 1/2, 11/2), eq. 42 kept (flat: no outward side).
TEST(ExpressionSurface, TableOnePlane) {
  const auto plane = ExpressionSurface::Create(Spec("t", "s", "3*s + 4*t + 2"));
  EXPECT_EQ(plane->closure(), SurfaceClosure::kOpen);
  EXPECT_EQ(plane->orientation(), 1);
  EXPECT_LT((ComputeSurfaceIntegrals(*plane).paper_centre - Eigen::Vector3d(0.5, 0.5, 5.5)).norm(),
            1e-12);
}

// A constant is the particle.
TEST(ExpressionSurface, ConstantIsAParticle) {
  const auto particle = ExpressionSurface::Create(Spec("3", "4", "5"));
  EXPECT_EQ(particle->closure(), SurfaceClosure::kPoint);
  EXPECT_EQ(particle->Normal(0.5, 0.5), Eigen::Vector3d::Zero());
}

// Parse errors name the component, its text and muparser's reason.
TEST(ExpressionSurface, SyntaxErrorIsNamed) {
  const std::string e = ErrorOf(Spec("sin(", "0", "s"));
  EXPECT_TRUE(Contains(e, "hx = \"sin(\"")) << e;
  EXPECT_TRUE(Contains(e, "syntax error")) << e;
  EXPECT_TRUE(Contains(e, "Unexpected end of expression")) << e;
}

// An unknown name is called out with the names that are known.
TEST(ExpressionSurface, UnknownVariableIsNamed) {
  const std::string e = ErrorOf(Spec("s", "foo*s", "t", {{"r", 1.0}}));
  EXPECT_TRUE(Contains(e, "hy = \"foo*s\"")) << e;
  EXPECT_TRUE(Contains(e, "unknown variable or function \"foo\" at position 0")) << e;
  EXPECT_TRUE(Contains(e, "known names: s, t, pi, r")) << e;
}

// Division by zero gives inf: refused with the point where it happened.
TEST(ExpressionSurface, InfinityIsRefused) {
  const std::string e = ErrorOf(Spec("1/0", "s", "t"));
  EXPECT_TRUE(Contains(e, "hx = \"1/0\": is not finite (inf) at (s, t) = (0, 0)")) << e;
}

// The square root of a negative number gives NaN: refused.
TEST(ExpressionSurface, NanIsRefused) {
  const std::string e = ErrorOf(Spec("s", "t", "sqrt(-1)"));
  EXPECT_TRUE(Contains(e, "hz = \"sqrt(-1)\": is not finite")) << e;
  EXPECT_TRUE(Contains(e, "nan")) << e;
}

// NaN only on part of the square is found on the validation grid.
TEST(ExpressionSurface, PartialNanIsFoundOnTheGrid) {
  const std::string e = ErrorOf(Spec("sqrt(s - 0.5)", "t", "s"));
  EXPECT_TRUE(Contains(e, "is not finite")) << e;
  EXPECT_TRUE(Contains(e, "(s, t) = (0, 0)")) << e;
}

// A surface a kilometre wide is refused; so is one of a micrometre.
TEST(ExpressionSurface, AbsurdSizesAreRefused) {
  const std::string big = ErrorOf(Spec("1000*s", "t", "0"), {.max_abs_coordinate_m = 1e4});
  EXPECT_TRUE(Contains(big, "1000 m across")) << big;
  EXPECT_TRUE(Contains(big, "max_extent_m = 10")) << big;
  const std::string far = ErrorOf(Spec("s + 500", "t", "0"));
  EXPECT_TRUE(Contains(far, "max_abs_coordinate_m")) << far;
  const std::string small = ErrorOf(Spec("1e-6*s", "1e-6*t", "0"));
  EXPECT_TRUE(Contains(small, "less than min_extent_m")) << small;
}

// A spike between the validation grid's rows is found by the scattered points: this one is 0 at
// every s = i/16 and 10 km out in between (the audit's case). With the scattered points off, the
// 17-point grid alone passes it, and the object built on it refuses its tessellation instead.
TEST(ExpressionSurface, SpikesBetweenTheGridRowsAreFound) {
  const ExpressionSurfaceSpec spiky =
      Spec("0.04*sin(pi*s)*cos(2*pi*t) + (abs(sin(16*pi*s)) > 0.5 ? 1e4*sin(pi*s) : 0)",
           "0.04*sin(pi*s)*sin(2*pi*t)", "0.04*cos(pi*s)");
  const std::string e = ErrorOf(spiky);
  EXPECT_TRUE(Contains(e, "beyond max_abs_coordinate_m = 100")) << e;

  ExpressionSurfaceSpec tall = spiky;  // 50 m: within the coordinate limit, not the extent's
  tall.hx = "0.04*sin(pi*s)*cos(2*pi*t) + (abs(sin(16*pi*s)) > 0.5 ? 50*sin(pi*s) : 0)";
  EXPECT_TRUE(Contains(ErrorOf(tall), "more than max_extent_m = 10")) << ErrorOf(tall);
  const ExpressionLimits grid_only{.scattered_points = 0};
  ASSERT_EQ(ErrorOf(tall, grid_only), "no throw");
  try {
    ParametricObject::Create(ExpressionSurface::Create(tall, grid_only));
    ADD_FAILURE() << "the tessellation of a 50 m spike was accepted";
  } catch (const std::invalid_argument& error) {
    EXPECT_TRUE(Contains(error.what(), "where it is tessellated")) << error.what();
    EXPECT_TRUE(Contains(error.what(), "max_extent_m = 10")) << error.what();
  }
}

// Assignment, several results, strings, empty text, bad and reserved parameter names.
TEST(ExpressionSurface, OtherBadInputIsRefused) {
  EXPECT_TRUE(Contains(ErrorOf(Spec("s=1", "t", "0")), "assignment is not allowed"));
  EXPECT_TRUE(Contains(ErrorOf(Spec("s, t", "t", "0")), "gives 2 values"));
  EXPECT_TRUE(Contains(ErrorOf(Spec("\"a\"", "t", "0")), "strings are not allowed"));
  EXPECT_TRUE(Contains(ErrorOf(Spec("  ", "t", "0")), "hx is empty"));
  EXPECT_TRUE(Contains(ErrorOf(Spec("s", "t", "r", {{"2r", 1.0}})), "parameter name \"2r\""));
  EXPECT_TRUE(Contains(ErrorOf(Spec("s", "t", "sin", {{"sin", 1.0}})), "is reserved"));
  EXPECT_TRUE(Contains(ErrorOf(Spec("s", "t", "r", {{"r", std::nan("")}})), "must be finite"));
  EXPECT_TRUE(Contains(ErrorOf(Spec(std::string(2000, 's'), "t", "0")), "more than 1024"));
  EXPECT_TRUE(Contains(ErrorOf(Spec("s<=1 ? s : t", "t", "s==t")), "no throw"));
}

// Two threads evaluating one surface get the same answers as one thread.
TEST(ExpressionSurface, ConcurrentEvaluationIsSafe) {
  const auto sphere = ExpressionSurface::Create(SphereSpec());
  std::vector<Eigen::Vector3d> expected;
  for (int i = 0; i < 2000; ++i)
    expected.push_back(sphere->Position(i / 2000.0, 0.37));
  auto work = [&](bool* ok) {
    for (int repeat = 0; repeat < 5; ++repeat) {
      for (int i = 0; i < 2000; ++i) {
        if (sphere->Position(i / 2000.0, 0.37) != expected[static_cast<std::size_t>(i)]) {
          *ok = false;
        }
      }
    }
  };
  bool ok1 = true, ok2 = true;
  std::thread a(work, &ok1), b(work, &ok2);
  a.join();
  b.join();
  EXPECT_TRUE(ok1 && ok2);
}

}  // namespace
}  // namespace graspd::geometry
