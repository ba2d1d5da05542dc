#include "server/geometry/parametric_object.h"

#include <Eigen/LU>  // inverse, FullPivLU
#include <algorithm>
#include <cmath>

#include "server/common/check.h"
#include "server/geometry/bounding_volumes.h"
#include "server/geometry/detail/text.h"
#include "server/geometry/mesh_validation.h"
#include "server/geometry/seeded_random.h"

namespace graspd::geometry {
namespace {

double Wrap(double x, bool periodic) {
  if (!periodic) return std::clamp(x, 0.0, 1.0);
  return x - std::floor(x);
}

// Step of the one-sided or central difference used for second derivatives.
constexpr double kSecondStep = 1e-5;

// d/ds dH/ds (if along_s) or d/dt dH/dt at (s, t), by differences of frames inside [0, 1].
Eigen::Vector3d FrameDifference(const ParametricSurface& h, double s, double t, bool along_s) {
  const double x = along_s ? s : t;
  const double lo = std::max(0.0, x - kSecondStep), hi = std::min(1.0, x + kSecondStep);
  const SurfaceFrame a = along_s ? h.Frame(lo, t) : h.Frame(s, lo);
  const SurfaceFrame b = along_s ? h.Frame(hi, t) : h.Frame(s, hi);
  return along_s ? Eigen::Vector3d((b.dH_ds - a.dH_ds) / (hi - lo))
                 : Eigen::Vector3d((b.dH_dt - a.dH_dt) / (hi - lo));
}

// d/ds dH/dt at (s, t).
Eigen::Vector3d CrossDifference(const ParametricSurface& h, double s, double t) {
  const double lo = std::max(0.0, s - kSecondStep), hi = std::min(1.0, s + kSecondStep);
  return (h.Frame(hi, t).dH_dt - h.Frame(lo, t).dH_dt) / (hi - lo);
}

TriangleMesh WeldTessellation(const ParametricSurface& surface, const TriangleMesh& grid) {
  if (surface.closure() == SurfaceClosure::kPoint) return {};
  const double extent = BoundingBox(grid).extent().maxCoeff();
  MeshLimits limits;
  limits.max_triangles = grid.triangles.size() + 1;
  limits.max_extent_m = std::max(1.0, 2.0 * extent);
  limits.min_extent_m = 0.0;
  limits.weld_tolerance_m = 1e-7 * extent;
  limits.fill_holes = false;
  limits.require_closed = surface.closure() == SurfaceClosure::kClosed;
  return ValidateAndRepairMesh(grid, limits, "tessellation of surface \"" + surface.name() + "\"")
      .mesh;
}

}  // namespace

struct ParametricObject::Parts {
  std::shared_ptr<const ParametricSurface> surface;
  ObjectSummary summary;
  SurfaceTessellation tessellation;
  std::unique_ptr<TriangleBvh> bvh;
  TriangleMesh surface_mesh;
  TriangleMesh planning_mesh;
  std::vector<double> area_cdf;
  int area_cells = 0;
};

TriangleMesh TessellateAndWeld(const ParametricSurface& surface, int n_s, int n_t) {
  return WeldTessellation(surface, TessellateSurface(surface, n_s, n_t).mesh);
}

std::shared_ptr<const ParametricObject> ParametricObject::Create(
    std::shared_ptr<const ParametricSurface> surface, const ParametricObjectOptions& options) {
  GRASPD_CHECK_ARG(surface != nullptr, "ParametricObject: the surface is null");
  GRASPD_CHECK_ARG(options.tessellation_cells >= 4 && options.tessellation_cells <= 1024,
                   "ParametricObjectOptions.tessellation_cells must be in [4, 1024]");
  GRASPD_CHECK_ARG(options.area_table_cells >= 1 && options.area_table_cells <= 1024,
                   "ParametricObjectOptions.area_table_cells must be in [1, 1024]");
  GRASPD_CHECK_ARG(options.planning_max_triangles >= 32,
                   "ParametricObjectOptions.planning_max_triangles must be at least 32");
  GRASPD_CHECK_ARG(options.max_extent_m > 0.0,
                   "ParametricObjectOptions.max_extent_m must be positive");
  const ParametricSurface& h = *surface;
  Parts parts;

  const SurfaceIntegrals integrals = ComputeSurfaceIntegrals(h, options.quadrature);
  parts.summary.paper_centre = integrals.paper_centre;
  parts.summary.surface = integrals.surface;
  if (h.closure() == SurfaceClosure::kClosed) {
    GRASPD_CHECK_ARG(integrals.solid.measure > 0.0,
                     "surface \"" + h.name() +
                         "\" is closed but its volume is not positive; its parametrisation "
                         "folds over itself or its orientation is wrong");
    parts.summary.solid = integrals.solid;
  }

  const int n = options.tessellation_cells;
  parts.tessellation = TessellateSurface(h, n, n);
  parts.summary.bounding_box = ComputeAabb(parts.tessellation.mesh.vertices);
  // The surface's own checks sample it more coarsely than this (an expression's, say): what the
  // tessellation finds is what planning and simulation will meet.
  const double extent = parts.summary.bounding_box.extent().maxCoeff();
  GRASPD_CHECK_ARG(extent <= options.max_extent_m,
                   "surface \"" + h.name() + "\" is " + detail::FormatNumber(extent) +
                       " m across where it is tessellated (largest bounding-box side), more "
                       "than max_extent_m = " +
                       detail::FormatNumber(options.max_extent_m) + " m");
  parts.summary.bounding_sphere = ComputeBoundingSphere(parts.tessellation.mesh.vertices);
  if (h.closure() != SurfaceClosure::kPoint) {
    parts.bvh = std::make_unique<TriangleBvh>(parts.tessellation.mesh);
    parts.surface_mesh = WeldTessellation(h, parts.tessellation.mesh);
    if (parts.surface_mesh.triangles.size() <= options.planning_max_triangles) {
      parts.planning_mesh = parts.surface_mesh;
    } else {
      int m =
          static_cast<int>(std::sqrt(0.5 * static_cast<double>(options.planning_max_triangles)));
      do {
        parts.planning_mesh = TessellateAndWeld(h, std::max(m, 2), std::max(m, 2));
        m = m * 7 / 8;
      } while (parts.planning_mesh.triangles.size() > options.planning_max_triangles && m >= 2);
    }
  }

  // Area table: a 2 x 2 Gauss rule per cell; cumulative for binary search.
  const int k = options.area_table_cells;
  parts.area_cells = k;
  parts.area_cdf.resize(static_cast<std::size_t>(k) * static_cast<std::size_t>(k));
  const double g0 = 0.5 - 0.5 / std::sqrt(3.0), g1 = 0.5 + 0.5 / std::sqrt(3.0);
  double total = 0.0;
  for (int i = 0; i < k; ++i) {
    for (int j = 0; j < k; ++j) {
      double cell = 0.0;
      for (const double a : {g0, g1}) {
        for (const double b : {g0, g1}) {
          const SurfaceFrame f = h.Frame((i + a) / k, (j + b) / k);
          cell += f.dH_dt.cross(f.dH_ds).norm();
        }
      }
      total += cell / (4.0 * k * k);
      parts.area_cdf[static_cast<std::size_t>(i * k + j)] = total;
    }
  }
  parts.surface = std::move(surface);
  return std::shared_ptr<const ParametricObject>(new ParametricObject(std::move(parts)));
}

ParametricObject::ParametricObject(Parts parts)
    : ObjectModel(ObjectKind::kParametric, parts.surface->name(), std::move(parts.summary)),
      surface_(std::move(parts.surface)),
      tessellation_(std::move(parts.tessellation)),
      bvh_(std::move(parts.bvh)),
      surface_mesh_(std::move(parts.surface_mesh)),
      planning_mesh_(std::move(parts.planning_mesh)),
      area_cdf_(std::move(parts.area_cdf)),
      area_cells_(parts.area_cells) {}

ParametricObject::~ParametricObject() = default;

std::vector<SurfaceSample> ParametricObject::SampleSurface(const SamplingOptions& options) const {
  CheckSamplingOptions(options);
  std::vector<SurfaceSample> out;
  auto push = [&](double s, double t) {
    SurfaceSample sample;
    sample.s = s;
    sample.t = t;
    sample.p_OS = surface_->Position(s, t);
    sample.n_O = surface_->Normal(s, t);
    out.push_back(sample);
  };
  if (options.method == SamplingMethod::kParameterGrid) {
    return SampleParameterGrid(*surface_, options.count);
  }
  out.reserve(static_cast<std::size_t>(options.count));
  SeededRandom random(options.seed);
  const double total = area_cdf_.back();
  for (int c = 0; c < options.count; ++c) {
    if (!(total > 0.0)) {  // no area (a particle): uniform in parameters
      push(random.Uniform(), random.Uniform());
      continue;
    }
    const double pick = random.Uniform(0.0, total);
    const auto it = std::upper_bound(area_cdf_.begin(), area_cdf_.end(), pick);
    const auto cell = static_cast<int>(std::min<std::ptrdiff_t>(
        it - area_cdf_.begin(), static_cast<std::ptrdiff_t>(area_cdf_.size()) - 1));
    const int i = cell / area_cells_, j = cell % area_cells_;
    push((i + random.Uniform()) / area_cells_, (j + random.Uniform()) / area_cells_);
  }
  return out;
}

SurfaceQuery ParametricObject::ClosestPoint(const Eigen::Vector3d& q) const {
  SurfaceQuery out;
  if (!bvh_) {  // a particle
    out.p_OS = surface_->Position(0.0, 0.0);
    out.n_O = Eigen::Vector3d::Zero();
    out.signed_distance_m = (q - out.p_OS).norm();
    out.s = out.t = 0.0;
    return out;
  }
  const BvhClosest guess = bvh_->ClosestPoint(q);
  const Triangle& tri = tessellation_.mesh.triangles[static_cast<std::size_t>(guess.triangle)];
  Eigen::Vector2d st = Eigen::Vector2d::Zero();
  for (int k = 0; k < 3; ++k) {
    st += guess.barycentric[k] *
          tessellation_.st[static_cast<std::size_t>(tri[static_cast<std::size_t>(k)])];
  }
  const bool ps = surface_->traits().periodic_s, pt = surface_->traits().periodic_t;
  double s = st.x(), t = st.y();
  SurfaceFrame f = surface_->Frame(s, t);
  double d2 = (f.p_OS - q).squaredNorm();
  for (int iteration = 0; iteration < 30; ++iteration) {
    const Eigen::Vector3d r = f.p_OS - q;
    const Eigen::Vector2d g(f.dH_ds.dot(r), f.dH_dt.dot(r));
    // Newton on the gradient of |H - q|^2 / 2; second derivatives by differences of frames.
    // Far from the surface the curvature terms matter (Gauss-Newton alone crawls there).
    const Eigen::Vector3d h_ss_ds = FrameDifference(*surface_, s, t, true);
    const Eigen::Vector3d h_tt_dt = FrameDifference(*surface_, s, t, false);
    Eigen::Matrix2d hessian;
    hessian(0, 0) = f.dH_ds.squaredNorm() + h_ss_ds.dot(r);
    hessian(1, 1) = f.dH_dt.squaredNorm() + h_tt_dt.dot(r);
    hessian(0, 1) = hessian(1, 0) = f.dH_ds.dot(f.dH_dt) + CrossDifference(*surface_, s, t).dot(r);
    const double trace = f.dH_ds.squaredNorm() + f.dH_dt.squaredNorm() + 1e-300;
    Eigen::Vector2d step;
    if (hessian(0, 0) > 0.0 && hessian.determinant() > 1e-12 * trace * trace) {
      step = -hessian.inverse() * g;
    } else {  // not convex here (a saddle, a kink): fall back to Gauss-Newton
      Eigen::Matrix2d gn;
      gn << f.dH_ds.squaredNorm(), f.dH_ds.dot(f.dH_dt), f.dH_ds.dot(f.dH_dt),
          f.dH_dt.squaredNorm();
      gn += 1e-12 * trace * Eigen::Matrix2d::Identity();
      step = -gn.inverse() * g;
    }
    if (!step.allFinite()) break;
    double scale = 1.0;
    bool improved = false;
    for (int halving = 0; halving < 12; ++halving, scale *= 0.5) {
      const double ns = Wrap(s + scale * step.x(), ps), nt = Wrap(t + scale * step.y(), pt);
      const SurfaceFrame nf = surface_->Frame(ns, nt);
      const double nd2 = (nf.p_OS - q).squaredNorm();
      if (nd2 < d2) {
        s = ns, t = nt, f = nf, d2 = nd2;
        improved = true;
        break;
      }
    }
    if (!improved || scale * step.norm() < 1e-14) break;
  }
  out.p_OS = f.p_OS;
  out.s = s;
  out.t = t;
  out.n_O = surface_->Normal(s, t);
  const Eigen::Vector3d d = q - f.p_OS;
  const double distance = d.norm();
  out.signed_distance_m = d.dot(out.n_O) < 0.0 ? -distance : distance;
  return out;
}

std::optional<RayHit> ParametricObject::CastRay(const Ray& ray) const {
  CheckRay(ray);
  if (!bvh_) return std::nullopt;
  const auto guess = bvh_->CastRay(ray.p_OR, ray.d_O, ray.max_distance_m);
  if (!guess) return std::nullopt;
  const Triangle& tri = tessellation_.mesh.triangles[static_cast<std::size_t>(guess->triangle)];
  Eigen::Vector2d st = Eigen::Vector2d::Zero();
  for (int k = 0; k < 3; ++k) {
    st += guess->barycentric[k] *
          tessellation_.st[static_cast<std::size_t>(tri[static_cast<std::size_t>(k)])];
  }
  const bool ps = surface_->traits().periodic_s, pt = surface_->traits().periodic_t;
  double s = st.x(), t = st.y(), lambda = guess->distance;
  const double scale = 1.0 + bounding_sphere().radius_m;
  bool converged = false;
  for (int iteration = 0; iteration < 16; ++iteration) {
    const SurfaceFrame f = surface_->Frame(s, t);
    const Eigen::Vector3d residual = f.p_OS - ray.p_OR - lambda * ray.d_O;
    if (residual.norm() <= 1e-12 * scale) {
      converged = true;
      break;
    }
    Eigen::Matrix3d jacobian;
    jacobian << f.dH_ds, f.dH_dt, -ray.d_O;
    const Eigen::FullPivLU<Eigen::Matrix3d> lu(jacobian);
    if (!lu.isInvertible()) break;
    const Eigen::Vector3d step = lu.solve(-residual);
    s = Wrap(s + step.x(), ps);
    t = Wrap(t + step.y(), pt);
    lambda += step.z();
  }
  if (!converged) {
    const SurfaceFrame f = surface_->Frame(s, t);
    converged = (f.p_OS - ray.p_OR - lambda * ray.d_O).norm() <= 1e-9 * scale;
  }
  RayHit hit;
  if (converged && lambda >= 0.0 && lambda <= ray.max_distance_m) {
    hit.distance_m = lambda;
    hit.p_OS = surface_->Position(s, t);
  } else {
    // Newton wandered off (a grazing ray, a kink): keep the tessellation's hit.
    s = st.x();
    t = st.y();
    hit.distance_m = guess->distance;
    hit.p_OS = ray.p_OR + guess->distance * ray.d_O;
  }
  hit.s = s;
  hit.t = t;
  hit.n_O = surface_->Normal(s, t);
  return hit;
}

}  // namespace graspd::geometry
