// graspd/server/geometry/parametric_surface.h: an object surface given as a map H(s, t).
//
// What. The paper's eq. 41, H(s, t) = h_x e1 + h_y e2 + h_z e3 with (s, t) in [0, 1]^2, in
// the object frame O, metres. A ParametricSurface is an immutable function object; concrete
// surfaces live in surface_library.h, revolution_surface.h and expression_surface.h.
//
// Normals (eq. 42). The paper writes N = (dH/ds ^ dH/dt) I_e. For vectors a, b of G3,
// a ^ b = I_e (a x b), and I_e commutes with vectors and squares to -1, so
//     (a ^ b) I_e = (a x b) I_e^2 = -(a x b) = b x a.
// Eq. 42 is therefore N = dH/dt x dH/ds = -(dH/ds x dH/dt) (checked against the CGA core in
// tests/geometry/parametric_surface_test.cpp). PaperNormal() returns exactly that, unscaled.
// Normal() returns the unit outward normal orientation() * N / |N|. Every library surface is
// parametrised so that eq. 42 already points outward (orientation +1): s runs from the
// bottom (low z) to the top, t runs counter-clockwise about +z seen from above. Surfaces
// given as expressions find their orientation when built (expression_surface.h).
// Where N vanishes (a pole such as a sphere's s = 0, where a whole t-line maps to one point)
// Normal() uses the limit, evaluated 1e-6 (then 1e-4) further into the domain; a surface with
// no tangent plane at all (the paper's particle) has Normal() = 0.
//
// Centres (eq. 45). ComputeSurfaceIntegrals gives the paper's centre
//     Cm = int_0^1 int_0^1 H(s, t) ds dt,
// a mean over the parameter square: it depends on the parametrisation, not only on the shape
// (a cone's Cm moves when s is re-spaced). It also gives the true area and, for closed
// surfaces, the solid's volume integrals by the divergence theorem with n dA = N ds dt:
//     V = 1/3 int H.n dA,  int x_i dV = 1/2 int x_i^2 n_i dA,
//     int x_i^2 dV = 1/3 int x_i^3 n_i dA,  int x_i x_j dV = 1/4 int (x_i^2 x_j n_i + x_j^2 x_i
//     n_j) dA,
// evaluated by Gauss-Legendre quadrature on cells whose edges include every declared break
// (a parameter value where H has a kink, e.g. a box edge), so the integrands are smooth on
// each cell and the rule converges spectrally.
//
// Invariants. traits() never changes after the surface is handed out; breaks are sorted, in
// (0, 1). Position() is finite on [0, 1]^2 for library surfaces; expression surfaces are
// checked on a grid when built, and ComputeSurfaceIntegrals/TessellateSurface throw on any
// non-finite value they meet. All const methods are thread-safe.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "server/geometry/geometry_types.h"
#include "server/geometry/mass_properties.h"
#include "server/geometry/mesh.h"

namespace graspd::geometry {

enum class SurfaceClosure {
  kPoint,   // H is constant (the paper's particle): no area, no normal
  kOpen,    // has a boundary: no solid, no volume
  kClosed,  // bounds a solid: volume and inertia exist
};

struct SurfaceTraits {
  SurfaceClosure closure = SurfaceClosure::kOpen;
  bool periodic_s = false;       // H(0, t) = H(1, t)
  bool periodic_t = false;       // H(s, 0) = H(s, 1)
  std::vector<double> s_breaks;  // interior s values where H is not smooth
  std::vector<double> t_breaks;
  int orientation = +1;  // outward normal = orientation * eq. 42 (+1 or -1)
};

// H and its two tangents at one (s, t).
struct SurfaceFrame {
  Eigen::Vector3d p_OS;
  Eigen::Vector3d dH_ds;
  Eigen::Vector3d dH_dt;
};

class ParametricSurface {
 public:
  ParametricSurface(const ParametricSurface&) = delete;
  ParametricSurface& operator=(const ParametricSurface&) = delete;
  virtual ~ParametricSurface() = default;

  const std::string& name() const { return name_; }
  const SurfaceTraits& traits() const { return traits_; }
  int orientation() const { return traits_.orientation; }
  SurfaceClosure closure() const { return traits_.closure; }

  // H(s, t), metres in O. s and t are clamped to [0, 1].
  virtual Eigen::Vector3d Position(double s, double t) const = 0;
  // H, dH/ds, dH/dt. The default uses second-order finite differences inside [0, 1]
  // (FiniteDifferenceFrame); library surfaces override it with exact derivatives.
  virtual SurfaceFrame Frame(double s, double t) const;

  // Eq. 42 literally: dH/dt x dH/ds, not normalised, not oriented.
  Eigen::Vector3d PaperNormal(double s, double t) const;
  // The outward unit normal (see the header comment for poles and the particle).
  Eigen::Vector3d Normal(double s, double t) const { return OutwardNormal(s, t); }

 protected:
  // The default is eq. 42, oriented and normalised, with the pole rule above. Surfaces with a
  // closed-form normal that stays defined where their tangents vanish (the superquadric's
  // crease lines) override it; the result must be the unit outward normal.
  virtual Eigen::Vector3d OutwardNormal(double s, double t) const;

  ParametricSurface(std::string name, SurfaceTraits traits);
  // For surfaces that learn their traits after construction (before anyone else sees them).
  void set_traits(SurfaceTraits traits);

 private:
  std::string name_;
  SurfaceTraits traits_;
};

// Central differences with step h inside [0, 1], one-sided second-order ones at the edges;
// it never evaluates H outside the square.
SurfaceFrame FiniteDifferenceFrame(const ParametricSurface& surface, double s, double t,
                                   double step = 1e-5);

struct QuadratureOptions {
  int cells = 32;  // cells per parameter direction (at least one per interval between breaks)
  int order = 5;   // Gauss-Legendre points per cell and direction, 1..12
};

struct SurfaceIntegrals {
  Eigen::Vector3d paper_centre = Eigen::Vector3d::Zero();  // eq. 45
  MomentIntegrals surface;                                 // int dA, int p dA, int p p^T dA
  MomentIntegrals solid;  // int dV, ... (divergence theorem); zero unless closed
};

// @throws std::invalid_argument naming the surface and (s, t) if H or its frame is not finite
//         at a quadrature node, or if the options are out of range.
SurfaceIntegrals ComputeSurfaceIntegrals(const ParametricSurface& surface,
                                         const QuadratureOptions& options = {});

// Gauss-Legendre nodes in [0, 1] and weights summing to 1.
// @throws std::invalid_argument if order is not in [1, 12].
void GaussLegendreRule(int order, std::vector<double>* nodes, std::vector<double>* weights);

// What the edges of the parameter square do, found by sampling (for surfaces given as data).
struct DetectedTopology {
  SurfaceClosure closure = SurfaceClosure::kOpen;
  bool periodic_s = false;
  bool periodic_t = false;
  double extent_m = 0.0;  // largest bounding-box side of the samples
};
// Edges match when sampled points agree within tolerance_relative * extent.
DetectedTopology DetectTopology(const ParametricSurface& surface, double tolerance_relative = 1e-7,
                                int samples_per_edge = 33);

// A grid tessellation: n_s x n_t cells plus extra grid lines at every break, two triangles per
// cell wound so their right-hand normals point outward. Not welded: seams and poles repeat
// vertices (ValidateAndRepairMesh welds them). st[i] is the (s, t) of vertex i.
struct SurfaceTessellation {
  TriangleMesh mesh;
  std::vector<Eigen::Vector2d> st;
};
// @throws std::invalid_argument if n_s or n_t is not in [1, 4096] or H is not finite.
SurfaceTessellation TessellateSurface(const ParametricSurface& surface, int n_s, int n_t);

// kParameterGrid sampling: the cell centres of an n x n grid over (s, t), n = ceil(sqrt(count)),
// s-major, with outward normals.
std::vector<SurfaceSample> SampleParameterGrid(const ParametricSurface& surface, int count);

// Grid values in [0, 1]: `cells` uniform intervals merged with the breaks, sorted, unique.
std::vector<double> GridWithBreaks(int cells, const std::vector<double>& breaks);

}  // namespace graspd::geometry
