#include "server/geometry/parametric_surface.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <utility>

#include "server/common/check.h"
#include "server/geometry/detail/text.h"

namespace graspd::geometry {
namespace {

using detail::FormatNumber;

double Clamp01(double x) {
  return std::clamp(x, 0.0, 1.0);
}

// d/dx of f at x in [0, 1] with step h, never leaving [0, 1].
template <typename F>
Eigen::Vector3d Derivative(const F& f, double x, double h, const Eigen::Vector3d& fx) {
  if (x - h >= 0.0 && x + h <= 1.0) return (f(x + h) - f(x - h)) / (2.0 * h);
  if (x - h < 0.0) return (-3.0 * fx + 4.0 * f(x + h) - f(x + 2.0 * h)) / (2.0 * h);
  return (3.0 * fx - 4.0 * f(x - h) + f(x - 2.0 * h)) / (2.0 * h);
}

bool Degenerate(const Eigen::Vector3d& n, const SurfaceFrame& frame) {
  const double scale = frame.dH_ds.squaredNorm() + frame.dH_dt.squaredNorm();
  return !(n.norm() > 1e-12 * scale) || scale == 0.0;
}

// Interval edges in [0, 1]: each interval between breaks gets cells in proportion to its
// length (at least one).
std::vector<double> CellEdges(int cells, const std::vector<double>& breaks) {
  std::vector<double> knots{0.0};
  for (const double b : breaks) {
    if (b > 0.0 && b < 1.0) knots.push_back(b);
  }
  knots.push_back(1.0);
  std::sort(knots.begin(), knots.end());
  knots.erase(std::unique(knots.begin(), knots.end()), knots.end());
  std::vector<double> edges{0.0};
  for (std::size_t k = 0; k + 1 < knots.size(); ++k) {
    const double length = knots[k + 1] - knots[k];
    const int n = std::max(1, static_cast<int>(std::lround(cells * length)));
    for (int i = 1; i <= n; ++i)
      edges.push_back(knots[k] + length * i / n);
  }
  edges.back() = 1.0;
  return edges;
}

void CheckFinite(const ParametricSurface& surface, const SurfaceFrame& f, double s, double t) {
  if (f.p_OS.allFinite() && f.dH_ds.allFinite() && f.dH_dt.allFinite()) return;
  ThrowInvalidArgument("surface \"" + surface.name() + "\" is not finite at (s, t) = (" +
                       FormatNumber(s) + ", " + FormatNumber(t) +
                       "): H = " + detail::FormatPoint(f.p_OS));
}

}  // namespace

ParametricSurface::ParametricSurface(std::string name, SurfaceTraits traits)
    : name_(std::move(name)) {
  set_traits(std::move(traits));
}

void ParametricSurface::set_traits(SurfaceTraits traits) {
  GRASPD_INVARIANT(traits.orientation == 1 || traits.orientation == -1,
                   "surface orientation must be +1 or -1");
  for (auto* breaks : {&traits.s_breaks, &traits.t_breaks}) {
    std::sort(breaks->begin(), breaks->end());
    breaks->erase(std::unique(breaks->begin(), breaks->end()), breaks->end());
    for (const double b : *breaks) {
      GRASPD_INVARIANT(b > 0.0 && b < 1.0, "surface breaks must lie in (0, 1)");
    }
  }
  traits_ = std::move(traits);
}

SurfaceFrame ParametricSurface::Frame(double s, double t) const {
  return FiniteDifferenceFrame(*this, s, t);
}

Eigen::Vector3d ParametricSurface::PaperNormal(double s, double t) const {
  const SurfaceFrame f = Frame(s, t);
  return f.dH_dt.cross(f.dH_ds);
}

Eigen::Vector3d ParametricSurface::OutwardNormal(double s, double t) const {
  s = Clamp01(s);
  t = Clamp01(t);
  for (const double nudge : {0.0, 1e-6, 1e-4}) {
    const double ds = s < 0.5 ? nudge : -nudge;
    const double dt = t < 0.5 ? nudge : -nudge;
    const std::pair<double, double> tries[] = {{s + ds, t}, {s, t + dt}, {s + ds, t + dt}};
    for (const auto& [ss, tt] : tries) {
      const SurfaceFrame f = Frame(ss, tt);
      const Eigen::Vector3d n = f.dH_dt.cross(f.dH_ds);
      if (!Degenerate(n, f)) return traits_.orientation * n.normalized();
      if (nudge == 0.0) break;  // the un-nudged point needs trying once
    }
  }
  return Eigen::Vector3d::Zero();
}

SurfaceFrame FiniteDifferenceFrame(const ParametricSurface& surface, double s, double t,
                                   double step) {
  s = Clamp01(s);
  t = Clamp01(t);
  SurfaceFrame f;
  f.p_OS = surface.Position(s, t);
  f.dH_ds = Derivative([&](double x) { return surface.Position(x, t); }, s, step, f.p_OS);
  f.dH_dt = Derivative([&](double x) { return surface.Position(s, x); }, t, step, f.p_OS);
  return f;
}

void GaussLegendreRule(int order, std::vector<double>* nodes, std::vector<double>* weights) {
  GRASPD_CHECK_ARG(order >= 1 && order <= 12,
                   "Gauss-Legendre order " + std::to_string(order) + " must be in [1, 12]");
  // Golub-Welsch: the nodes are the eigenvalues of the Jacobi matrix of the Legendre
  // recurrence, the weights 2 v_0^2 from its eigenvectors (mapped here to [0, 1]).
  Eigen::MatrixXd jacobi = Eigen::MatrixXd::Zero(order, order);
  for (int k = 1; k < order; ++k) {
    const double beta = k / std::sqrt(4.0 * k * k - 1.0);
    jacobi(k, k - 1) = beta;
    jacobi(k - 1, k) = beta;
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(jacobi);
  nodes->resize(static_cast<std::size_t>(order));
  weights->resize(static_cast<std::size_t>(order));
  for (int i = 0; i < order; ++i) {
    (*nodes)[static_cast<std::size_t>(i)] = 0.5 * (solver.eigenvalues()(i) + 1.0);
    const double v0 = solver.eigenvectors()(0, i);
    (*weights)[static_cast<std::size_t>(i)] = v0 * v0;
  }
}

SurfaceIntegrals ComputeSurfaceIntegrals(const ParametricSurface& surface,
                                         const QuadratureOptions& options) {
  GRASPD_CHECK_ARG(
      options.cells >= 1 && options.cells <= 1024,
      "QuadratureOptions.cells = " + std::to_string(options.cells) + " must be in [1, 1024]");
  std::vector<double> x, w;
  GaussLegendreRule(options.order, &x, &w);
  const std::vector<double> s_edges = CellEdges(options.cells, surface.traits().s_breaks);
  const std::vector<double> t_edges = CellEdges(options.cells, surface.traits().t_breaks);

  // Integrate about a reference point near the surface's middle, so that the cubic moments do
  // not lose digits to a large offset of O.
  Eigen::Vector3d r = Eigen::Vector3d::Zero();
  for (int i = 0; i < 8; ++i) {
    for (int j = 0; j < 8; ++j)
      r += surface.Position((i + 0.5) / 8.0, (j + 0.5) / 8.0);
  }
  r /= 64.0;
  if (!r.allFinite()) r.setZero();

  const int sign = surface.orientation();
  SurfaceIntegrals out;
  MomentIntegrals area_r, solid_r;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (std::size_t a = 0; a + 1 < s_edges.size(); ++a) {
    const double s0 = s_edges[a], hs = s_edges[a + 1] - s_edges[a];
    for (std::size_t b = 0; b + 1 < t_edges.size(); ++b) {
      const double t0 = t_edges[b], ht = t_edges[b + 1] - t_edges[b];
      for (std::size_t i = 0; i < x.size(); ++i) {
        const double s = s0 + hs * x[i];
        for (std::size_t j = 0; j < x.size(); ++j) {
          const double t = t0 + ht * x[j];
          const double weight = hs * ht * w[i] * w[j];
          const SurfaceFrame f = surface.Frame(s, t);
          CheckFinite(surface, f, s, t);
          const Eigen::Vector3d n = sign * f.dH_dt.cross(f.dH_ds);  // outward, |n| = dA/dsdt
          const Eigen::Vector3d p = f.p_OS - r;
          const double da = n.norm();
          centre += weight * f.p_OS;
          area_r.measure += weight * da;
          area_r.first_O += weight * da * p;
          area_r.second_O += weight * da * p * p.transpose();
          solid_r.measure += weight * p.dot(n) / 3.0;
          for (int k = 0; k < 3; ++k) {
            solid_r.first_O[k] += weight * 0.5 * p[k] * p[k] * n[k];
            solid_r.second_O(k, k) += weight * p[k] * p[k] * p[k] * n[k] / 3.0;
            for (int l = k + 1; l < 3; ++l) {
              const double v =
                  weight * 0.25 * (p[k] * p[k] * p[l] * n[k] + p[l] * p[l] * p[k] * n[l]);
              solid_r.second_O(k, l) += v;
              solid_r.second_O(l, k) += v;
            }
          }
        }
      }
    }
  }
  out.paper_centre = centre;
  out.surface = area_r.Translated(r);
  if (surface.closure() == SurfaceClosure::kClosed) out.solid = solid_r.Translated(r);
  return out;
}

DetectedTopology DetectTopology(const ParametricSurface& surface, double tolerance_relative,
                                int samples_per_edge) {
  const int n = std::max(2, samples_per_edge);
  Aabb box;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      box.Extend(
          surface.Position(static_cast<double>(i) / (n - 1), static_cast<double>(j) / (n - 1)));
    }
  }
  DetectedTopology out;
  out.extent_m = box.extent().maxCoeff();
  if (!(out.extent_m > 0.0)) {
    out.closure = SurfaceClosure::kPoint;
    return out;
  }
  const double tol = tolerance_relative * out.extent_m;
  double glue_s = 0.0, glue_t = 0.0, s0 = 0.0, s1 = 0.0, t0 = 0.0, t1 = 0.0;
  const Eigen::Vector3d h00 = surface.Position(0, 0), h10 = surface.Position(1, 0);
  const Eigen::Vector3d h01 = surface.Position(0, 1);
  for (int i = 0; i < n; ++i) {
    const double u = static_cast<double>(i) / (n - 1);
    glue_t = std::max(glue_t, (surface.Position(u, 0) - surface.Position(u, 1)).norm());
    glue_s = std::max(glue_s, (surface.Position(0, u) - surface.Position(1, u)).norm());
    s0 = std::max(s0, (surface.Position(0, u) - h00).norm());
    s1 = std::max(s1, (surface.Position(1, u) - h10).norm());
    t0 = std::max(t0, (surface.Position(u, 0) - h00).norm());
    t1 = std::max(t1, (surface.Position(u, 1) - h01).norm());
  }
  out.periodic_s = glue_s <= tol;
  out.periodic_t = glue_t <= tol;
  const bool s_closed = out.periodic_s || (s0 <= tol && s1 <= tol);
  const bool t_closed = out.periodic_t || (t0 <= tol && t1 <= tol);
  out.closure = s_closed && t_closed ? SurfaceClosure::kClosed : SurfaceClosure::kOpen;
  return out;
}

std::vector<SurfaceSample> SampleParameterGrid(const ParametricSurface& surface, int count) {
  const int n = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(std::max(1, count)))));
  std::vector<SurfaceSample> out;
  out.reserve(static_cast<std::size_t>(n) * static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      SurfaceSample sample;
      sample.s = (i + 0.5) / n;
      sample.t = (j + 0.5) / n;
      sample.p_OS = surface.Position(sample.s, sample.t);
      sample.n_O = surface.Normal(sample.s, sample.t);
      out.push_back(sample);
    }
  }
  return out;
}

std::vector<double> GridWithBreaks(int cells, const std::vector<double>& breaks) {
  std::vector<double> grid;
  for (int i = 0; i <= cells; ++i)
    grid.push_back(static_cast<double>(i) / cells);
  for (const double b : breaks) {
    if (b > 0.0 && b < 1.0) grid.push_back(b);
  }
  std::sort(grid.begin(), grid.end());
  // Merge values closer than a thousandth of a cell: they would make sliver rows.
  std::vector<double> out;
  for (const double g : grid) {
    if (out.empty() || g - out.back() > 1e-3 / cells) {
      out.push_back(g);
    } else if (g != out.back() && std::find(breaks.begin(), breaks.end(), g) != breaks.end()) {
      out.back() = g;  // a break wins over a uniform line next to it
    }
  }
  out.front() = 0.0;
  out.back() = 1.0;
  return out;
}

SurfaceTessellation TessellateSurface(const ParametricSurface& surface, int n_s, int n_t) {
  GRASPD_CHECK_ARG(n_s >= 1 && n_s <= 4096 && n_t >= 1 && n_t <= 4096,
                   "TessellateSurface: resolution " + std::to_string(n_s) + " x " +
                       std::to_string(n_t) + " must be in [1, 4096] per direction");
  const std::vector<double> sg = GridWithBreaks(n_s, surface.traits().s_breaks);
  const std::vector<double> tg = GridWithBreaks(n_t, surface.traits().t_breaks);
  SurfaceTessellation out;
  const std::size_t rows = sg.size(), cols = tg.size();
  out.mesh.vertices.reserve(rows * cols);
  out.st.reserve(rows * cols);
  for (const double s : sg) {
    for (const double t : tg) {
      const Eigen::Vector3d p = surface.Position(s, t);
      GRASPD_CHECK_ARG(p.allFinite(), "surface \"" + surface.name() +
                                          "\" is not finite at (s, t) = (" + FormatNumber(s) +
                                          ", " + FormatNumber(t) + ")");
      out.mesh.vertices.push_back(p);
      out.st.emplace_back(s, t);
    }
  }
  const bool outward_is_ts = surface.orientation() > 0;
  auto id = [cols](std::size_t i, std::size_t j) {
    return static_cast<std::int32_t>(i * cols + j);
  };
  out.mesh.triangles.reserve(2 * (rows - 1) * (cols - 1));
  for (std::size_t i = 0; i + 1 < rows; ++i) {
    for (std::size_t j = 0; j + 1 < cols; ++j) {
      const std::int32_t v00 = id(i, j), v01 = id(i, j + 1), v10 = id(i + 1, j),
                         v11 = id(i + 1, j + 1);
      // (v00, v01, v11) has normal ~ dH/dt x dH/ds, eq. 42's direction.
      if (outward_is_ts) {
        out.mesh.triangles.push_back({v00, v01, v11});
        out.mesh.triangles.push_back({v00, v11, v10});
      } else {
        out.mesh.triangles.push_back({v00, v11, v01});
        out.mesh.triangles.push_back({v00, v10, v11});
      }
    }
  }
  return out;
}

}  // namespace graspd::geometry
