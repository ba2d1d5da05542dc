#include "server/geometry/primitives.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "server/geometry/detail/size_checks.h"
#include "server/geometry/seeded_random.h"
#include "server/geometry/surface_library.h"

namespace graspd::geometry {
namespace {

constexpr double kPi = std::numbers::pi;

template <class... F>
struct Overloaded : F... {
  using F::operator()...;
};
template <class... F>
Overloaded(F...) -> Overloaded<F...>;

MomentIntegrals CentredDiagonal(double volume, const Eigen::Vector3d& second_diagonal) {
  MomentIntegrals m;
  m.measure = volume;
  m.second_O = second_diagonal.asDiagonal();
  return m;
}

// A unit vector perpendicular to z for points on the axis, where "radial" is undefined.
Eigen::Vector2d RadialDirection(const Eigen::Vector3d& q) {
  const Eigen::Vector2d xy = q.head<2>();
  const double d = xy.norm();
  return d > 0.0 ? Eigen::Vector2d(xy / d) : Eigen::Vector2d(1.0, 0.0);
}

SurfaceQuery FromOutside(const Eigen::Vector3d& q, const Eigen::Vector3d& p,
                         const Eigen::Vector3d& face_normal) {
  SurfaceQuery out;
  out.p_OS = p;
  const Eigen::Vector3d d = q - p;
  out.signed_distance_m = d.norm();
  out.n_O = out.signed_distance_m > 0.0 ? Eigen::Vector3d(d / out.signed_distance_m) : face_normal;
  return out;
}

SurfaceQuery SphereClosest(double r, const Eigen::Vector3d& centre, const Eigen::Vector3d& q) {
  const Eigen::Vector3d d = q - centre;
  const double len = d.norm();
  const Eigen::Vector3d n = len > 0.0 ? Eigen::Vector3d(d / len) : Eigen::Vector3d::UnitZ();
  SurfaceQuery out;
  out.p_OS = centre + r * n;
  out.n_O = n;
  out.signed_distance_m = len - r;
  return out;
}

SurfaceQuery BoxClosest(const Eigen::Vector3d& half, const Eigen::Vector3d& q) {
  const Eigen::Vector3d clamped = q.cwiseMax(-half).cwiseMin(half);
  if (clamped != q) {  // outside: the clamp is the closest point
    Eigen::Index axis = 0;
    (q.cwiseAbs() - half).maxCoeff(&axis);
    Eigen::Vector3d face = Eigen::Vector3d::Zero();
    face[axis] = q[axis] >= 0.0 ? 1.0 : -1.0;
    return FromOutside(q, clamped, face);
  }
  // Inside (or on): the nearest face.
  Eigen::Index axis = 0;
  (half - q.cwiseAbs()).minCoeff(&axis);
  SurfaceQuery out;
  out.p_OS = q;
  const double sign = q[axis] >= 0.0 ? 1.0 : -1.0;
  out.p_OS[axis] = sign * half[axis];
  out.n_O = Eigen::Vector3d::Zero();
  out.n_O[axis] = sign;
  out.signed_distance_m = -(half[axis] - std::abs(q[axis]));
  return out;
}

SurfaceQuery CylinderClosest(double r, double half_length, const Eigen::Vector3d& q) {
  const Eigen::Vector2d radial = RadialDirection(q);
  const double d = q.head<2>().norm();
  const double z = q.z();
  const double z_sign = z >= 0.0 ? 1.0 : -1.0;
  if (d > r || std::abs(z) > half_length) {
    Eigen::Vector3d p;
    p.head<2>() = d > r ? Eigen::Vector2d(r * radial) : Eigen::Vector2d(q.head<2>());
    p.z() = std::clamp(z, -half_length, half_length);
    const Eigen::Vector3d face = d - r > std::abs(z) - half_length
                                     ? Eigen::Vector3d(radial.x(), radial.y(), 0.0)
                                     : Eigen::Vector3d(0.0, 0.0, z_sign);
    return FromOutside(q, p, face);
  }
  SurfaceQuery out;
  const double to_side = r - d, to_cap = half_length - std::abs(z);
  if (to_side <= to_cap) {
    out.p_OS = {r * radial.x(), r * radial.y(), z};
    out.n_O = {radial.x(), radial.y(), 0.0};
    out.signed_distance_m = -to_side;
  } else {
    out.p_OS = {q.x(), q.y(), z_sign * half_length};
    out.n_O = {0.0, 0.0, z_sign};
    out.signed_distance_m = -to_cap;
  }
  return out;
}

SurfaceQuery CapsuleClosest(double r, double half_length, const Eigen::Vector3d& q) {
  const Eigen::Vector3d c(0.0, 0.0, std::clamp(q.z(), -half_length, half_length));
  SurfaceQuery out = SphereClosest(r, c, q);
  if (q.head<2>().norm() == 0.0 && std::abs(q.z()) <= half_length) {
    out.n_O = Eigen::Vector3d::UnitX();  // on the axis: any radial direction; pick +x
    out.p_OS = c + r * out.n_O;
  }
  return out;
}

// Both real roots of a lambda^2 + b lambda + c (a > 0), ascending; +inf when there are none.
void QuadraticRoots(double a, double b, double c, double* r0, double* r1) {
  *r0 = *r1 = kInfinity;
  const double disc = b * b - 4.0 * a * c;
  if (a <= 0.0 || disc < 0.0) return;
  const double sq = std::sqrt(disc);
  // Numerically stable pair.
  const double qv = -0.5 * (b + std::copysign(sq, b));
  double x0 = qv / a, x1 = qv != 0.0 ? c / qv : -b / (2.0 * a);
  if (x0 > x1) std::swap(x0, x1);
  *r0 = x0;
  *r1 = x1;
}

struct Candidate {
  double lambda = kInfinity;
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
};

void Consider(Candidate* best, double lambda, const Eigen::Vector3d& normal, const Ray& ray) {
  if (lambda >= 0.0 && lambda <= ray.max_distance_m && lambda < best->lambda) {
    *best = {lambda, normal};
  }
}

// Hits of the ray with the sphere (centre, r) whose z passes `keep`.
template <typename Keep>
void SphereHits(Candidate* best, const Ray& ray, const Eigen::Vector3d& centre, double r,
                Keep keep) {
  const Eigen::Vector3d oc = ray.p_OR - centre;
  double l0, l1;
  QuadraticRoots(ray.d_O.squaredNorm(), 2.0 * oc.dot(ray.d_O), oc.squaredNorm() - r * r, &l0, &l1);
  for (const double l : {l0, l1}) {
    if (l == kInfinity) continue;
    const Eigen::Vector3d p = ray.p_OR + l * ray.d_O;
    if (keep(p)) Consider(best, l, (p - centre) / r, ray);
  }
}

// Hits with the infinite cylinder x^2 + y^2 = r^2 for |z| <= half_length.
void SideHits(Candidate* best, const Ray& ray, double r, double half_length) {
  const Eigen::Vector2d o = ray.p_OR.head<2>(), d = ray.d_O.head<2>();
  double l0, l1;
  QuadraticRoots(d.squaredNorm(), 2.0 * o.dot(d), o.squaredNorm() - r * r, &l0, &l1);
  for (const double l : {l0, l1}) {
    if (l == kInfinity) continue;
    const Eigen::Vector3d p = ray.p_OR + l * ray.d_O;
    if (std::abs(p.z()) <= half_length) Consider(best, l, {p.x() / r, p.y() / r, 0.0}, ray);
  }
}

void CapHits(Candidate* best, const Ray& ray, double r, double half_length) {
  if (ray.d_O.z() == 0.0) return;
  for (const double side : {-1.0, 1.0}) {
    const double l = (side * half_length - ray.p_OR.z()) / ray.d_O.z();
    const Eigen::Vector3d p = ray.p_OR + l * ray.d_O;
    if (p.head<2>().squaredNorm() <= r * r) Consider(best, l, {0.0, 0.0, side}, ray);
  }
}

void BoxHits(Candidate* best, const Ray& ray, const Eigen::Vector3d& half) {
  for (int axis = 0; axis < 3; ++axis) {
    if (ray.d_O[axis] == 0.0) continue;
    for (const double side : {-1.0, 1.0}) {
      const double l = (side * half[axis] - ray.p_OR[axis]) / ray.d_O[axis];
      const Eigen::Vector3d p = ray.p_OR + l * ray.d_O;
      bool inside = true;
      for (int k = 0; k < 3; ++k) {
        if (k != axis && std::abs(p[k]) > half[k]) inside = false;
      }
      if (!inside) continue;
      Eigen::Vector3d n = Eigen::Vector3d::Zero();
      n[axis] = side;
      Consider(best, l, n, ray);
    }
  }
}

Eigen::Vector3d UniformOnSphere(SeededRandom& random) {
  const double z = random.Uniform(-1.0, 1.0), phi = random.Uniform(0.0, 2.0 * kPi);
  const double rho = std::sqrt(std::max(0.0, 1.0 - z * z));
  return {rho * std::cos(phi), rho * std::sin(phi), z};
}

}  // namespace

void ValidatePrimitive(const Primitive& primitive) {
  using detail::CheckSize;
  std::visit(Overloaded{
                 [](const Sphere& s) { CheckSize("sphere", "radius_m", s.radius_m); },
                 [](const Box& b) {
                   for (int k = 0; k < 3; ++k) {
                     CheckSize("box", "size_m[" + std::to_string(k) + "]", b.size_m[k]);
                   }
                 },
                 [](const Cylinder& c) {
                   CheckSize("cylinder", "radius_m", c.radius_m);
                   CheckSize("cylinder", "length_m", c.length_m);
                 },
                 [](const Capsule& c) {
                   CheckSize("capsule", "radius_m", c.radius_m);
                   CheckSize("capsule", "length_m", c.length_m);
                 },
             },
             primitive);
}

std::string PrimitiveName(const Primitive& primitive) {
  return std::visit(Overloaded{[](const Sphere&) { return std::string("sphere"); },
                               [](const Box&) { return std::string("box"); },
                               [](const Cylinder&) { return std::string("cylinder"); },
                               [](const Capsule&) { return std::string("capsule"); }},
                    primitive);
}

MomentIntegrals PrimitiveVolumeIntegrals(const Primitive& primitive) {
  return std::visit(
      Overloaded{
          [](const Sphere& s) {
            const double r = s.radius_m, v = 4.0 / 3.0 * kPi * r * r * r;
            return CentredDiagonal(v, Eigen::Vector3d::Constant(v * r * r / 5.0));
          },
          [](const Box& b) {
            const double v = b.size_m.prod();
            return CentredDiagonal(v, v / 12.0 * b.size_m.cwiseProduct(b.size_m));
          },
          [](const Cylinder& c) {
            const double r = c.radius_m, l = c.length_m, v = kPi * r * r * l;
            return CentredDiagonal(v, {v * r * r / 4.0, v * r * r / 4.0, v * l * l / 12.0});
          },
          [](const Capsule& c) {
            const double r = c.radius_m, l = c.length_m;
            const double v_cyl = kPi * r * r * l, v_hemi = 2.0 / 3.0 * kPi * r * r * r;
            // A hemisphere on z >= 0 has int z dV = pi r^4 / 4 and int z^2 dV = v_hemi r^2/5;
            // moved to z = L/2: int (z + L/2)^2 = v_hemi r^2/5 + L pi r^4/4 + v_hemi L^2/4.
            const double zz_hemi =
                v_hemi * r * r / 5.0 + l * kPi * r * r * r * r / 4.0 + v_hemi * l * l / 4.0;
            const double xx = v_cyl * r * r / 4.0 + 2.0 * v_hemi * r * r / 5.0;
            return CentredDiagonal(v_cyl + 2.0 * v_hemi,
                                   {xx, xx, v_cyl * l * l / 12.0 + 2.0 * zz_hemi});
          },
      },
      primitive);
}

double PrimitiveSurfaceArea(const Primitive& primitive) {
  return std::visit(
      Overloaded{
          [](const Sphere& s) { return 4.0 * kPi * s.radius_m * s.radius_m; },
          [](const Box& b) {
            const Eigen::Vector3d& e = b.size_m;
            return 2.0 * (e.x() * e.y() + e.y() * e.z() + e.z() * e.x());
          },
          [](const Cylinder& c) { return 2.0 * kPi * c.radius_m * (c.length_m + c.radius_m); },
          [](const Capsule& c) {
            return 2.0 * kPi * c.radius_m * c.length_m + 4.0 * kPi * c.radius_m * c.radius_m;
          }},
      primitive);
}

Aabb PrimitiveBoundingBox(const Primitive& primitive) {
  const Eigen::Vector3d half = std::visit(
      Overloaded{[](const Sphere& s) { return Eigen::Vector3d::Constant(s.radius_m).eval(); },
                 [](const Box& b) { return Eigen::Vector3d(0.5 * b.size_m); },
                 [](const Cylinder& c) {
                   return Eigen::Vector3d(c.radius_m, c.radius_m, 0.5 * c.length_m);
                 },
                 [](const Capsule& c) {
                   return Eigen::Vector3d(c.radius_m, c.radius_m, 0.5 * c.length_m + c.radius_m);
                 }},
      primitive);
  return {-half, half};
}

BoundingSphere PrimitiveBoundingSphere(const Primitive& primitive) {
  const double radius = std::visit(
      Overloaded{[](const Sphere& s) { return s.radius_m; },
                 [](const Box& b) { return 0.5 * b.size_m.norm(); },
                 [](const Cylinder& c) { return std::hypot(c.radius_m, 0.5 * c.length_m); },
                 [](const Capsule& c) { return 0.5 * c.length_m + c.radius_m; }},
      primitive);
  return {Eigen::Vector3d::Zero(), radius};
}

SurfaceQuery PrimitiveClosestPoint(const Primitive& primitive, const Eigen::Vector3d& q) {
  return std::visit(
      Overloaded{
          [&](const Sphere& s) { return SphereClosest(s.radius_m, Eigen::Vector3d::Zero(), q); },
          [&](const Box& b) { return BoxClosest(0.5 * b.size_m, q); },
          [&](const Cylinder& c) { return CylinderClosest(c.radius_m, 0.5 * c.length_m, q); },
          [&](const Capsule& c) { return CapsuleClosest(c.radius_m, 0.5 * c.length_m, q); },
      },
      primitive);
}

std::optional<RayHit> PrimitiveCastRay(const Primitive& primitive, const Ray& ray) {
  Candidate best;
  std::visit(Overloaded{
                 [&](const Sphere& s) {
                   SphereHits(&best, ray, Eigen::Vector3d::Zero(), s.radius_m,
                              [](const Eigen::Vector3d&) { return true; });
                 },
                 [&](const Box& b) { BoxHits(&best, ray, 0.5 * b.size_m); },
                 [&](const Cylinder& c) {
                   SideHits(&best, ray, c.radius_m, 0.5 * c.length_m);
                   CapHits(&best, ray, c.radius_m, 0.5 * c.length_m);
                 },
                 [&](const Capsule& c) {
                   const double h = 0.5 * c.length_m;
                   SideHits(&best, ray, c.radius_m, h);
                   SphereHits(&best, ray, {0.0, 0.0, h}, c.radius_m,
                              [h](const Eigen::Vector3d& p) { return p.z() >= h; });
                   SphereHits(&best, ray, {0.0, 0.0, -h}, c.radius_m,
                              [h](const Eigen::Vector3d& p) { return p.z() <= -h; });
                 },
             },
             primitive);
  if (best.lambda == kInfinity) return std::nullopt;
  RayHit hit;
  hit.distance_m = best.lambda;
  hit.p_OS = ray.p_OR + best.lambda * ray.d_O;
  hit.n_O = best.normal;
  return hit;
}

std::vector<SurfaceSample> SamplePrimitiveSurface(const Primitive& primitive, int count,
                                                  std::uint64_t seed) {
  SeededRandom random(seed);
  std::vector<SurfaceSample> out(static_cast<std::size_t>(std::max(0, count)));
  for (SurfaceSample& sample : out) {
    std::visit(Overloaded{
                   [&](const Sphere& s) {
                     sample.n_O = UniformOnSphere(random);
                     sample.p_OS = s.radius_m * sample.n_O;
                   },
                   [&](const Box& b) {
                     const Eigen::Vector3d& e = b.size_m;
                     const double areas[3] = {e.y() * e.z(), e.z() * e.x(), e.x() * e.y()};
                     double pick = random.Uniform(0.0, areas[0] + areas[1] + areas[2]);
                     int axis = 0;
                     while (axis < 2 && pick >= areas[axis])
                       pick -= areas[axis++];
                     const double side = random.Uniform() < 0.5 ? -1.0 : 1.0;
                     for (int k = 0; k < 3; ++k)
                       sample.p_OS[k] = e[k] * (random.Uniform() - 0.5);
                     sample.p_OS[axis] = side * 0.5 * e[axis];
                     sample.n_O = Eigen::Vector3d::Zero();
                     sample.n_O[axis] = side;
                   },
                   [&](const Cylinder& c) {
                     const double r = c.radius_m, h = 0.5 * c.length_m;
                     const double side_area = 2.0 * kPi * r * c.length_m, cap_area = kPi * r * r;
                     const double pick = random.Uniform(0.0, side_area + 2.0 * cap_area);
                     const double phi = random.Uniform(0.0, 2.0 * kPi);
                     const Eigen::Vector2d dir(std::cos(phi), std::sin(phi));
                     if (pick < side_area) {
                       sample.p_OS = {r * dir.x(), r * dir.y(), random.Uniform(-h, h)};
                       sample.n_O = {dir.x(), dir.y(), 0.0};
                     } else {
                       const double side = pick < side_area + cap_area ? -1.0 : 1.0;
                       const double rho = r * std::sqrt(random.Uniform());
                       sample.p_OS = {rho * dir.x(), rho * dir.y(), side * h};
                       sample.n_O = {0.0, 0.0, side};
                     }
                   },
                   [&](const Capsule& c) {
                     const double r = c.radius_m, h = 0.5 * c.length_m;
                     const double side_area = 2.0 * kPi * r * c.length_m,
                                  ball_area = 4.0 * kPi * r * r;
                     if (random.Uniform(0.0, side_area + ball_area) < side_area) {
                       const double phi = random.Uniform(0.0, 2.0 * kPi);
                       sample.n_O = {std::cos(phi), std::sin(phi), 0.0};
                       sample.p_OS = r * sample.n_O;
                       sample.p_OS.z() = random.Uniform(-h, h);
                     } else {
                       // Uniform on the whole sphere, then each half moved to its end.
                       sample.n_O = UniformOnSphere(random);
                       sample.p_OS = r * sample.n_O;
                       sample.p_OS.z() += sample.n_O.z() >= 0.0 ? h : -h;
                     }
                   },
               },
               primitive);
  }
  return out;
}

std::shared_ptr<const ParametricSurface> PrimitiveAsParametric(const Primitive& primitive) {
  return std::visit(Overloaded{[](const Sphere& s) { return MakeSphereSurface({s.radius_m}); },
                               [](const Box& b) { return MakeBoxSurface({b.size_m}); },
                               [](const Cylinder& c) {
                                 return MakeCylinderSurface({c.radius_m, c.length_m});
                               },
                               [](const Capsule& c) {
                                 return MakeCapsuleSurface({c.radius_m, c.length_m});
                               }},
                    primitive);
}

}  // namespace graspd::geometry
