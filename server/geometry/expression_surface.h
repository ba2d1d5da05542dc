// graspd/server/geometry/expression_surface.h: a surface H(s, t) a user sends as three
// expressions.
//
// What. hx, hy, hz are formulas in s, t and named parameters (e.g. "r*cos(2*pi*t)" with
// r = 0.05), parsed by muparser: a calculator grammar of numbers, + - * / ^, comparisons,
// "c ? a : b", && ||, and its built-in functions (sin cos tan asin acos atan atan2 sinh cosh
// tanh asinh acosh atanh log2 log10 log ln exp sqrt sign rint abs min max sum avg). Nothing is
// ever executed: assignment and strings are rejected, and there is no file or system access.
// The constants pi and _pi are 3.14159..., _e is 2.71828...; parameters are constants too.
//
// Validation (Create throws std::invalid_argument whose message names the surface, the
// component and its text, and the problem):
//  * limits on text length and parameter count; parameter names must be identifiers and not
//    s, t, pi or a function name; values finite and |value| <= 1e6;
//  * parse errors (muparser's message with the position), unknown variables or functions
//    (named), more than one result ("s, t"), assignment ("s = 1");
//  * a value that is NaN or infinite, or beyond max_abs_coordinate_m, at any point of a
//    (grid_points x grid_points) grid over [0, 1]^2 or of scattered_points quasi-random points
//    between its rows (its (s, t) is named), e.g. "1/0" or "sqrt(-1)";
//  * a bounding box of those points larger than max_extent_m or, unless constant, smaller
//    than min_extent_m. ParametricObject checks its tessellation's size again.
// Later evaluations at other (s, t) may still meet NaN (e.g. sqrt(s - 0.51)); every consumer
// in graspd (integrals, tessellation, ParametricObject) checks what it computes and throws.
//
// Topology and orientation are learnt when built: DetectTopology (parametric_surface.h) finds
// poles and glued edges; a closed surface is oriented so its divergence-theorem volume is
// positive; an open one so that its normals point away from its paper centre Cm on average
// (area-weighted mean of (H - Cm) . N > 0); a flat open surface keeps eq. 42 as written.
// Derivatives are finite differences (parametric_surface.h), never outside [0, 1]^2.
//
// Thread-safety. muparser's evaluator keeps state, so each thread borrows a private parser
// set from a pool guarded by a mutex (created on demand, returned after the call).
// Units: metres (the expressions are read as metres), object frame O.
#pragma once

#include <map>
#include <memory>
#include <string>

#include "server/geometry/parametric_surface.h"

namespace graspd::geometry {

struct ExpressionSurfaceSpec {
  std::string name = "expression";
  std::string hx, hy, hz;
  std::map<std::string, double> parameters;  // name -> value (metres or unitless)
};

struct ExpressionLimits {
  std::size_t max_expression_chars = 1024;
  std::size_t max_parameters = 32;
  double max_extent_m = 10.0;  // Table 1's plane spans 7 m; a hand grasps 0.3 m at most
  double min_extent_m = 1e-4;  // constant surfaces (a particle) are allowed regardless
  double max_abs_coordinate_m = 100.0;
  int grid_points = 17;         // validation grid per direction, >= 2
  int scattered_points = 4096;  // and quasi-random points between the grid's rows
};

class ExpressionSurface final : public ParametricSurface {
 public:
  // @throws std::invalid_argument as described above.
  static std::shared_ptr<const ExpressionSurface> Create(const ExpressionSurfaceSpec& spec,
                                                         const ExpressionLimits& limits = {});
  ~ExpressionSurface() override;

  Eigen::Vector3d Position(double s, double t) const override;
  SurfaceFrame Frame(double s, double t) const override;
  const ExpressionSurfaceSpec& spec() const { return spec_; }

 private:
  class EvaluatorPool;
  explicit ExpressionSurface(ExpressionSurfaceSpec spec);

  ExpressionSurfaceSpec spec_;
  std::unique_ptr<EvaluatorPool> pool_;
};

}  // namespace graspd::geometry
