// graspd/server/cga/entities.cpp: conversions and extractions of the typed entities.
// The hot operations are inline in the headers; these go through the general Multivector,
// which keeps them short and makes them correct by construction.
#include <cmath>
#include <stdexcept>
#include <string>

#include "server/cga/circle.h"
#include "server/cga/detail/null_basis.h"
#include "server/cga/line.h"
#include "server/cga/plane.h"
#include "server/cga/point.h"
#include "server/cga/point_pair.h"
#include "server/cga/sphere.h"
#include "server/common/check.h"

namespace graspd::cga {
namespace {

using detail::NullPart;

struct NullBlade {
  unsigned euclidean;
  NullPart part;
};

// Null-basis blade orders of the entities (documented in their headers).
constexpr NullBlade kVectorBlades[5] = {{1, NullPart::kNone},
                                        {2, NullPart::kNone},
                                        {4, NullPart::kNone},
                                        {0, NullPart::kInf},
                                        {0, NullPart::kOrigin}};
constexpr NullBlade kBivectorBlades[10] = {{3, NullPart::kNone},   {5, NullPart::kNone},
                                           {6, NullPart::kNone},   {1, NullPart::kInf},
                                           {2, NullPart::kInf},    {4, NullPart::kInf},
                                           {1, NullPart::kOrigin}, {2, NullPart::kOrigin},
                                           {4, NullPart::kOrigin}, {0, NullPart::kInfOrigin}};
constexpr NullBlade kTrivectorBlades[10] = {{7, NullPart::kNone},      {3, NullPart::kInf},
                                            {5, NullPart::kInf},       {6, NullPart::kInf},
                                            {3, NullPart::kOrigin},    {5, NullPart::kOrigin},
                                            {6, NullPart::kOrigin},    {1, NullPart::kInfOrigin},
                                            {2, NullPart::kInfOrigin}, {4, NullPart::kInfOrigin}};

template <std::size_t N>
Multivector Assemble(const NullBlade (&blades)[N], const double* c) {
  Multivector m;
  for (std::size_t i = 0; i < N; ++i)
    detail::AddNullBlade(m, blades[i].euclidean, blades[i].part, c[i]);
  return m;
}

// Reads the coefficients on `blades` and checks that nothing else is in m.
template <std::size_t N>
void Extract(const Multivector& m, const NullBlade (&blades)[N], double* c, double tolerance,
             const char* what) {
  for (std::size_t i = 0; i < N; ++i)
    c[i] = detail::NullCoefficient(m, blades[i].euclidean, blades[i].part);
  const Multivector rest = m - Assemble(blades, c);
  const double scale = std::fmax(1.0, m.MaxAbs());
  GRASPD_CHECK_ARG(
      rest.MaxAbs() <= tolerance * scale,
      std::string(what) + ": multivector has parts outside its blades: " + rest.ToString());
}

bool AllFinite(const Eigen::Vector3d& v) {
  return v.allFinite();
}

Multivector VectorMultivector(const detail::NullVector& v) {
  const double c[5] = {v.x, v.y, v.z, v.inf, v.o};
  return Assemble(kVectorBlades, c);
}

detail::NullVector ExtractVector(const Multivector& m, double tolerance, const char* what) {
  double c[5];
  Extract(m, kVectorBlades, c, tolerance, what);
  return {c[0], c[1], c[2], c[3], c[4]};
}

}  // namespace

// ---- Point ----------------------------------------------------------------------------------

Point Point::FromMultivector(const Multivector& m, double tolerance) {
  const detail::NullVector v = ExtractVector(m, tolerance, "Point");
  const double scale = std::fmax(1.0, m.MaxAbs());
  GRASPD_CHECK_ARG(std::fabs(v.o) > tolerance * scale,
                   "Point: weight (e_o coefficient) is zero: " + m.ToString());
  GRASPD_CHECK_ARG(std::fabs(detail::Inner(v, v)) <= tolerance * scale * scale,
                   "Point: not a null vector (X.X = " + std::to_string(detail::Inner(v, v)) + ")");
  return Point(v);
}

Multivector Point::ToMultivector() const {
  return VectorMultivector(v_);
}

// ---- Sphere ---------------------------------------------------------------------------------

Sphere Sphere::FromCenterRadius(const Eigen::Vector3d& center, double radius) {
  GRASPD_CHECK_ARG(AllFinite(center) && std::isfinite(radius) && radius >= 0.0,
                   "Sphere: centre must be finite and radius finite and >= 0 (radius " +
                       std::to_string(radius) + ")");
  const Point c = Point::FromEuclidean(center);
  return Sphere({c.x(), c.y(), c.z(), c.inf() - 0.5 * radius * radius, 1.0});
}

Sphere Sphere::Through(const Point& a, const Point& b, const Point& c, const Point& d) {
  const Multivector direct =
      a.ToMultivector() ^ b.ToMultivector() ^ c.ToMultivector() ^ d.ToMultivector();
  detail::NullVector v = ExtractVector(direct.Undual(), 1e-9, "Sphere::Through");
  const double scale = std::fmax(1e-300, direct.MaxAbs());
  GRASPD_CHECK_ARG(std::fabs(v.o) > 1e-12 * scale,
                   "Sphere::Through: the four points are coplanar (no finite sphere)");
  const double w = 1.0 / v.o;
  return Sphere({v.x * w, v.y * w, v.z * w, v.inf * w, 1.0});
}

Sphere Sphere::FromMultivector(const Multivector& m, double tolerance) {
  return Sphere(ExtractVector(m, tolerance, "Sphere"));
}

Eigen::Vector3d Sphere::Center() const {
  return Eigen::Vector3d(v_.x, v_.y, v_.z) / v_.o;
}

// s.s / (s.e_inf)^2 with s.e_inf = -o: for weight 1, |c|^2 - 2 inf = rho^2.
double Sphere::Radius2() const {
  return detail::Inner(v_, v_) / (v_.o * v_.o);
}

double Sphere::Radius() const {
  const double r2 = Radius2();
  if (r2 < 0.0) throw std::domain_error("Sphere::Radius: imaginary sphere (rho^2 < 0)");
  return std::sqrt(r2);
}

double Sphere::Inner(const Point& x) const {
  return detail::Inner(x.null_vector(), v_) / (x.weight() * v_.o);
}

Multivector Sphere::ToMultivector() const {
  return VectorMultivector(v_);
}

// ---- Plane ----------------------------------------------------------------------------------

Plane Plane::FromNormalDistance(const Eigen::Vector3d& normal, double distance) {
  const double n = normal.norm();
  GRASPD_CHECK_ARG(AllFinite(normal) && std::isfinite(distance) && n > 0.0,
                   "Plane: normal must be finite and non-zero, distance finite");
  return Plane(normal.x() / n, normal.y() / n, normal.z() / n, distance);
}

// pi = I_c pi* (eq. 9); I_c commutes with every element of G(4,1), so this is Dual().
Plane Plane::Through(const Point& a, const Point& b, const Point& c) {
  const Multivector direct =
      a.ToMultivector() ^ b.ToMultivector() ^ c.ToMultivector() ^ basis::kEInf;
  const detail::NullVector v = ExtractVector(direct.Dual(), 1e-9, "Plane::Through");
  const double n = std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z);
  GRASPD_CHECK_ARG(n > 1e-300 && n > 1e-12 * direct.MaxAbs(),
                   "Plane::Through: the three points are collinear");
  return Plane(v.x / n, v.y / n, v.z / n, v.inf / n);
}

Plane Plane::FromMultivector(const Multivector& m, double tolerance) {
  const detail::NullVector v = ExtractVector(m, tolerance, "Plane");
  GRASPD_CHECK_ARG(std::fabs(v.o) <= tolerance * std::fmax(1.0, m.MaxAbs()),
                   "Plane: e_o coefficient must be zero (that is a sphere): " + m.ToString());
  return Plane(v.x, v.y, v.z, v.inf);
}

Multivector Plane::ToMultivector() const {
  return VectorMultivector(null_vector());
}

Point Reflect(const Plane& plane, const Point& x) {
  return Point::FromMultivector(Reflect(plane, x.ToMultivector(), 1));
}

Multivector Reflect(const Plane& plane, const Multivector& q, int grade) {
  const Multivector pi = plane.ToMultivector();
  const Multivector mirrored = pi * q * pi.VersorInverse();
  return (grade & 1) ? -mirrored : mirrored;
}

// ---- Line -----------------------------------------------------------------------------------

Line Line::Through(const Eigen::Vector3d& x, const Eigen::Vector3d& direction) {
  const double n = direction.norm();
  GRASPD_CHECK_ARG(AllFinite(x) && AllFinite(direction) && n > 0.0,
                   "Line: point and direction must be finite and the direction non-zero");
  const Eigen::Vector3d d = direction / n;
  const Eigen::Vector3d m = x.cross(d);
  return FromCoefficients(d.z(), -d.y(), d.x(), m.x(), m.y(), m.z());
}

Line Line::FromPoints(const Point& a, const Point& b) {
  const Multivector direct = a.ToMultivector() ^ b.ToMultivector() ^ basis::kEInf;
  const Line l = FromMultivector(direct.Dual(), 1e-9);
  GRASPD_CHECK_ARG(l.Direction().norm() > 1e-12 * std::fmax(1e-300, direct.MaxAbs()),
                   "Line::FromPoints: the points coincide");
  return l.Normalized();
}

Line Line::FromMultivector(const Multivector& m, double tolerance) {
  double c[10];
  Extract(m, kBivectorBlades, c, tolerance, "Line");
  const double scale = std::fmax(1.0, m.MaxAbs());
  for (int i = 6; i < 10; ++i) {
    GRASPD_CHECK_ARG(
        std::fabs(c[i]) <= tolerance * scale,
        "Line: e_o parts must be zero (that is a point pair or circle): " + m.ToString());
  }
  return FromCoefficients(c[0], c[1], c[2], c[3], c[4], c[5]);
}

Eigen::Vector3d Line::PointNearestOrigin() const {
  const Eigen::Vector3d d = Direction();
  return d.cross(Moment()) / d.squaredNorm();
}

Line Line::Normalized() const {
  const double n = Direction().norm();
  if (!(n > 0.0)) throw std::domain_error("Line::Normalized: zero direction");
  return (1.0 / n) * *this;
}

bool Line::IsLine(double tolerance) const {
  const Eigen::Vector3d d = Direction(), m = Moment();
  return std::fabs(d.dot(m)) <= tolerance * std::fmax(1e-300, d.norm() * m.norm());
}

Multivector Line::ToMultivector() const {
  const double c[10] = {e12(), e13(), e23(), e1i_, e2i_, e3i_, 0, 0, 0, 0};
  return Assemble(kBivectorBlades, c);
}

// ---- PointPair ------------------------------------------------------------------------------

PointPair PointPair::Through(const Point& a, const Point& b) {
  return FromMultivector(a.ToMultivector() ^ b.ToMultivector());
}

PointPair PointPair::FromMultivector(const Multivector& m, double tolerance) {
  PointPair pp;
  Extract(m, kBivectorBlades, pp.c_.data(), tolerance, "PointPair");
  return pp;
}

Multivector PointPair::ToMultivector() const {
  return Assemble(kBivectorBlades, c_.data());
}

std::pair<Eigen::Vector3d, Eigen::Vector3d> PointPair::Points() const {
  const Multivector p = ToMultivector();
  const double square = (p * p)[0];
  if (!(square > 0.0)) throw std::domain_error("PointPair::Points: imaginary or degenerate pair");
  const Multivector contracted = LeftContraction(basis::kEInf, p);
  const double root = std::sqrt(square);
  auto point_of = [&](double sign) -> Eigen::Vector3d {
    const Multivector x = (p + Multivector::Scalar(sign * root)) * contracted;
    const double weight = detail::NullCoefficient(x, 0, detail::NullPart::kOrigin);
    if (std::fabs(weight) <= 1e-300)
      throw std::domain_error("PointPair::Points: point at infinity");
    return Eigen::Vector3d(x[1], x[2], x[4]) / weight;
  };
  return {point_of(-1.0), point_of(+1.0)};
}

// ---- Circle ---------------------------------------------------------------------------------

Circle Circle::FromSphereMeet(const Sphere& s1, const Sphere& s2) {
  return FromMultivector((s1.ToMultivector() ^ s2.ToMultivector()).Dual());
}

Circle Circle::FromMultivector(const Multivector& m, double tolerance) {
  Circle z;
  Extract(m, kTrivectorBlades, z.c_.data(), tolerance, "Circle");
  return z;
}

Multivector Circle::ToMultivector() const {
  return Assemble(kTrivectorBlades, c_.data());
}

Eigen::Vector3d Circle::Center() const {
  const Multivector z = ToMultivector();
  const Multivector c = z * basis::kEInf * z;
  const double weight = detail::NullCoefficient(c, 0, detail::NullPart::kOrigin);
  if (std::fabs(weight) <= 1e-300) throw std::domain_error("Circle::Center: circle is a line");
  return Eigen::Vector3d(c[1], c[2], c[4]) / weight;
}

double Circle::Radius2() const {
  const Multivector z = ToMultivector();
  const Multivector contracted = LeftContraction(basis::kEInf, z);
  const double denominator = (contracted * contracted)[0];
  if (std::fabs(denominator) <= 1e-300)
    throw std::domain_error("Circle::Radius2: circle is a line");
  return -(z * z)[0] / denominator;
}

double Circle::Radius() const {
  const double r2 = Radius2();
  if (r2 < 0.0) throw std::domain_error("Circle::Radius: imaginary circle");
  return std::sqrt(r2);
}

Plane Circle::CarrierPlane() const {
  const Plane unscaled = Plane::FromMultivector((ToMultivector() ^ basis::kEInf).Dual(), 1e-9);
  const double n = unscaled.Normal().norm();
  if (!(n > 0.0)) throw std::domain_error("Circle::CarrierPlane: degenerate circle");
  return Plane::FromNormalDistance(unscaled.Normal() / n, unscaled.Distance() / n);
}

Eigen::Vector3d Circle::Normal() const {
  return CarrierPlane().Normal().normalized();
}

}  // namespace graspd::cga
