#include "server/geometry/surface_library.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <string>

#include "server/common/check.h"
#include "server/geometry/detail/size_checks.h"
#include "server/geometry/detail/text.h"

namespace graspd::geometry {
namespace {

using detail::CheckSize;
using detail::FormatNumber;
constexpr double kPi = std::numbers::pi;
constexpr double kTwoPi = 2.0 * std::numbers::pi;

double Clamp01(double x) {
  return std::clamp(x, 0.0, 1.0);
}

SurfaceTraits TraitsOf(SurfaceClosure closure) {
  SurfaceTraits traits;
  traits.closure = closure;
  return traits;
}

SurfaceTraits ClosedAboutZ(std::vector<double> s_breaks = {}, std::vector<double> t_breaks = {}) {
  SurfaceTraits traits;
  traits.closure = SurfaceClosure::kClosed;
  traits.periodic_t = true;
  traits.s_breaks = std::move(s_breaks);
  traits.t_breaks = std::move(t_breaks);
  return traits;
}

class TableOneParticle final : public ParametricSurface {
 public:
  TableOneParticle() : ParametricSurface("table1_particle", TraitsOf(SurfaceClosure::kPoint)) {}
  Eigen::Vector3d Position(double, double) const override { return {3.0, 4.0, 5.0}; }
  SurfaceFrame Frame(double, double) const override {
    return {Position(0, 0), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  }
};

class TableOneCylinder final : public ParametricSurface {
 public:
  explicit TableOneCylinder(TableOneMapping mapping)
      : ParametricSurface(mapping == TableOneMapping::kPaperTable1 ? "table1_cylinder_paper"
                                                                   : "table1_cylinder_full",
                          Traits(mapping)),
        angle_per_t_(mapping == TableOneMapping::kPaperTable1 ? 1.0 : kTwoPi) {}
  Eigen::Vector3d Position(double s, double t) const override {
    const double a = angle_per_t_ * Clamp01(t);
    return {std::cos(a), std::sin(a), Clamp01(s)};
  }
  SurfaceFrame Frame(double s, double t) const override {
    const double a = angle_per_t_ * Clamp01(t);
    return {Position(s, t), Eigen::Vector3d::UnitZ(),
            angle_per_t_ * Eigen::Vector3d(-std::sin(a), std::cos(a), 0.0)};
  }

 private:
  static SurfaceTraits Traits(TableOneMapping mapping) {
    SurfaceTraits traits;
    traits.closure = SurfaceClosure::kOpen;
    traits.periodic_t = mapping == TableOneMapping::kFullSurface;
    return traits;
  }
  double angle_per_t_;
};

class TableOnePlane final : public ParametricSurface {
 public:
  TableOnePlane() : ParametricSurface("table1_plane", TraitsOf(SurfaceClosure::kOpen)) {}
  Eigen::Vector3d Position(double s, double t) const override {
    s = Clamp01(s);
    t = Clamp01(t);
    return {t, s, 3.0 * s + 4.0 * t + 2.0};
  }
  SurfaceFrame Frame(double s, double t) const override {
    return {Position(s, t), {0.0, 1.0, 3.0}, {1.0, 0.0, 4.0}};
  }
};

// Sphere and ellipsoid: phi = pi (1 - s) from +z, w = 2 pi t.
class EllipsoidSurface final : public ParametricSurface {
 public:
  EllipsoidSurface(std::string name, const Eigen::Vector3d& semi_axes)
      : ParametricSurface(std::move(name), ClosedAboutZ()), axes_(semi_axes) {}
  Eigen::Vector3d Position(double s, double t) const override {
    const double phi = kPi * (1.0 - Clamp01(s)), w = kTwoPi * Clamp01(t);
    return axes_.cwiseProduct(
        Eigen::Vector3d(std::sin(phi) * std::cos(w), std::sin(phi) * std::sin(w), std::cos(phi)));
  }
  SurfaceFrame Frame(double s, double t) const override {
    const double phi = kPi * (1.0 - Clamp01(s)), w = kTwoPi * Clamp01(t);
    const double sp = std::sin(phi), cp = std::cos(phi), sw = std::sin(w), cw = std::cos(w);
    SurfaceFrame f;
    f.p_OS = axes_.cwiseProduct(Eigen::Vector3d(sp * cw, sp * sw, cp));
    f.dH_ds = -kPi * axes_.cwiseProduct(Eigen::Vector3d(cp * cw, cp * sw, -sp));
    f.dH_dt = kTwoPi * axes_.cwiseProduct(Eigen::Vector3d(-sp * sw, sp * cw, 0.0));
    return f;
  }

 private:
  Eigen::Vector3d axes_;
};

class TorusSurface final : public ParametricSurface {
 public:
  TorusSurface(double major, double minor)
      : ParametricSurface("torus", Traits()), major_(major), minor_(minor) {}
  Eigen::Vector3d Position(double s, double t) const override { return Frame(s, t).p_OS; }
  SurfaceFrame Frame(double s, double t) const override {
    const double v = kTwoPi * Clamp01(s) - 0.5 * kPi, w = kTwoPi * Clamp01(t);
    const double rho = major_ + minor_ * std::cos(v);
    const double sw = std::sin(w), cw = std::cos(w);
    SurfaceFrame f;
    f.p_OS = {rho * cw, rho * sw, minor_ * std::sin(v)};
    f.dH_ds = kTwoPi * minor_ * Eigen::Vector3d(-std::sin(v) * cw, -std::sin(v) * sw, std::cos(v));
    f.dH_dt = kTwoPi * rho * Eigen::Vector3d(-sw, cw, 0.0);
    return f;
  }

 private:
  static SurfaceTraits Traits() {
    SurfaceTraits traits = ClosedAboutZ();
    traits.periodic_s = true;
    return traits;
  }
  double major_, minor_;
};

// sign(x) |x|^e and its derivative e |x|^(e-1). At x = 0 exactly the slope of an exponent
// below one is infinite; a large finite value keeps products with a zero rate at zero.
double SignedPower(double x, double e) {
  return std::copysign(std::pow(std::abs(x), e), x);
}
double SignedPowerSlope(double x, double e) {
  if (x == 0.0) return e < 1.0 ? 1e150 : (e == 1.0 ? 1.0 : 0.0);
  return e * std::pow(std::abs(x), e - 1.0);
}

// The angle within one quarter (t) or half (s) runs through m(u) = u^k / (u^k + (1-u)^k):
// near a crease the signed powers behave like |u|^(k e) instead of |u|^e, which removes the
// singular slopes (|u|^(e-1)) that would otherwise make quadrature converge slowly. k = 2 / e
// (at least 1), so k e >= 2: quadrature then converges spectrally (1e-8 at the default 32
// cells), while the parameter lines stay spread enough for a good tessellation (the larger k,
// the sparser the lines between creases).
struct AngleMap {
  double k;
  // m(u) and 1 - m(u), each computed without cancellation.
  void Value(double u, double* m, double* one_minus_m) const {
    const double a = std::pow(u, k), b = std::pow(1.0 - u, k);
    *m = a / (a + b);
    *one_minus_m = b / (a + b);
  }
  double Slope(double u) const {
    const double a = std::pow(u, k), b = std::pow(1.0 - u, k);
    const double den = a + b;
    return k * std::pow(u, k - 1.0) * std::pow(1.0 - u, k - 1.0) / (den * den);
  }
  // cos and sin of (pi / 2) m(u), accurate near both ends (where one of them is tiny).
  void CosSin(double u, double* c, double* s) const {
    double m, rest;
    Value(u, &m, &rest);
    if (m <= 0.5) {
      *c = std::cos(0.5 * kPi * m);
      *s = std::sin(0.5 * kPi * m);
    } else {
      *c = std::sin(0.5 * kPi * rest);
      *s = std::cos(0.5 * kPi * rest);
    }
  }
};

class SuperquadricSurface final : public ParametricSurface {
 public:
  SuperquadricSurface(const Eigen::Vector3d& axes, double e1, double e2)
      : ParametricSurface("superquadric", ClosedAboutZ({0.5}, {0.25, 0.5, 0.75})),
        axes_(axes),
        e1_(e1),
        e2_(e2),
        map_s_{std::max(1.0, 2.0 / e1)},
        map_t_{std::max(1.0, 2.0 / e2)} {}
  Eigen::Vector3d Position(double s, double t) const override { return Frame(s, t).p_OS; }
  SurfaceFrame Frame(double s, double t) const override {
    double ce, se, cw, sw, deta, dw;
    Angles(s, t, &ce, &se, &cw, &sw, &deta, &dw);
    const double pce = SignedPower(ce, e1_), pse = SignedPower(se, e1_);
    const double pcw = SignedPower(cw, e2_), psw = SignedPower(sw, e2_);
    // Chain rule: d/ds f(cos eta) = f'(cos eta) (-sin eta) deta/ds, and likewise in t.
    const double dpce = SignedPowerSlope(ce, e1_) * -se * deta;
    const double dpse = SignedPowerSlope(se, e1_) * ce * deta;
    const double dpcw = SignedPowerSlope(cw, e2_) * -sw * dw;
    const double dpsw = SignedPowerSlope(sw, e2_) * cw * dw;
    SurfaceFrame f;
    f.p_OS = axes_.cwiseProduct(Eigen::Vector3d(pce * pcw, pce * psw, pse));
    f.dH_ds = axes_.cwiseProduct(Eigen::Vector3d(dpce * pcw, dpce * psw, dpse));
    f.dH_dt = axes_.cwiseProduct(Eigen::Vector3d(pce * dpcw, pce * dpsw, 0.0));
    return f;
  }

 protected:
  // Barr's normal, (c(eta)^(2-e1) c(w)^(2-e2) / a, c(eta)^(2-e1) s(w)^(2-e2) / b,
  // s(eta)^(2-e1) / c) with signed powers: finite for exponents up to 2, and defined on the
  // crease lines where the mapped tangents vanish. Beyond 2 it blows up; use eq. 42 there.
  Eigen::Vector3d OutwardNormal(double s, double t) const override {
    if (e1_ > 2.0 || e2_ > 2.0) return ParametricSurface::OutwardNormal(s, t);
    double ce, se, cw, sw, deta, dw;
    Angles(s, t, &ce, &se, &cw, &sw, &deta, &dw);
    const double pce = SignedPower(ce, 2.0 - e1_);
    const Eigen::Vector3d n(pce * SignedPower(cw, 2.0 - e2_) / axes_.x(),
                            pce * SignedPower(sw, 2.0 - e2_) / axes_.y(),
                            SignedPower(se, 2.0 - e1_) / axes_.z());
    return n.normalized();
  }

 private:
  // cos and sin of the latitude eta (in [-pi/2, pi/2], by halves of s) and of the longitude w
  // (by quarters of t), and the rates d eta / ds, dw / dt. Each quarter turn is applied as an
  // exact rotation, so values next to a crease keep their digits.
  void Angles(double s, double t, double* ce, double* se, double* cw, double* sw, double* deta,
              double* dw) const {
    s = Clamp01(s);
    t = Clamp01(t);
    const int half = std::min(static_cast<int>(std::floor(2.0 * s)), 1);
    const int quarter = std::min(static_cast<int>(std::floor(4.0 * t)), 3);
    const double us = 2.0 * s - half, ut = 4.0 * t - quarter;
    double c, sn;
    map_s_.CosSin(us, &c, &sn);
    // Upper half: eta = (pi/2) m. Lower half: eta = (pi/2) m - pi/2, a quarter turn back.
    *ce = half == 1 ? c : sn;
    *se = half == 1 ? sn : -c;
    map_t_.CosSin(ut, &c, &sn);
    switch (quarter) {
      case 0:
        *cw = c, *sw = sn;
        break;
      case 1:
        *cw = -sn, *sw = c;
        break;
      case 2:
        *cw = -c, *sw = -sn;
        break;
      default:
        *cw = sn, *sw = -c;
        break;
    }
    *deta = kPi * map_s_.Slope(us);
    *dw = kTwoPi * map_t_.Slope(ut);
  }

  Eigen::Vector3d axes_;
  double e1_, e2_;
  AngleMap map_s_, map_t_;
};

// H = (rho(s) C(t), z(s)) over a rectangle of half sizes (a, b, c).
class BoxSurface final : public ParametricSurface {
 public:
  explicit BoxSurface(const Eigen::Vector3d& half)
      : ParametricSurface("box", Traits(half)), half_(half) {
    const double cap = 0.5 * (half.x() + half.y());  // each face's share of the s length
    const double total = 2.0 * cap + 2.0 * half.z();
    s1_ = cap / total;
    s2_ = (cap + 2.0 * half.z()) / total;
    perimeter_ = 4.0 * (half.x() + half.y());
  }
  Eigen::Vector3d Position(double s, double t) const override { return Frame(s, t).p_OS; }
  SurfaceFrame Frame(double s, double t) const override {
    s = Clamp01(s);
    t = Clamp01(t);
    const double c = half_.z();
    double rho, drho, z, dz;
    if (s <= s1_) {
      rho = s / s1_, drho = 1.0 / s1_, z = -c, dz = 0.0;
    } else if (s <= s2_) {
      rho = 1.0, drho = 0.0, z = -c + 2.0 * c * (s - s1_) / (s2_ - s1_), dz = 2.0 * c / (s2_ - s1_);
    } else {
      rho = (1.0 - s) / (1.0 - s2_), drho = -1.0 / (1.0 - s2_), z = c, dz = 0.0;
    }
    Eigen::Vector2d loop, dloop;
    Loop(t, &loop, &dloop);
    SurfaceFrame f;
    f.p_OS = {rho * loop.x(), rho * loop.y(), z};
    f.dH_ds = {drho * loop.x(), drho * loop.y(), dz};
    f.dH_dt = {rho * dloop.x(), rho * dloop.y(), 0.0};
    return f;
  }

 private:
  static SurfaceTraits Traits(const Eigen::Vector3d& half) {
    const double a = half.x(), b = half.y(), p = 4.0 * (a + b);
    const double cap = 0.5 * (a + b), total = 2.0 * cap + 2.0 * half.z();
    return ClosedAboutZ({cap / total, (cap + 2.0 * half.z()) / total},
                        {b / p, (b + 2 * a) / p, (3 * b + 2 * a) / p, (3 * b + 4 * a) / p});
  }
  // The rectangle's perimeter from (a, 0), counter-clockwise, by arc length.
  void Loop(double t, Eigen::Vector2d* p, Eigen::Vector2d* dp) const {
    const double a = half_.x(), b = half_.y();
    const std::array<Eigen::Vector2d, 6> corners{Eigen::Vector2d(a, 0),  Eigen::Vector2d(a, b),
                                                 Eigen::Vector2d(-a, b), Eigen::Vector2d(-a, -b),
                                                 Eigen::Vector2d(a, -b), Eigen::Vector2d(a, 0)};
    double u = t * perimeter_;
    for (std::size_t k = 0; k + 1 < corners.size(); ++k) {
      const Eigen::Vector2d edge = corners[k + 1] - corners[k];
      const double length = edge.norm();
      if (u <= length || k + 2 == corners.size()) {
        const Eigen::Vector2d dir = edge / length;
        *p = corners[k] + std::min(u, length) * dir;
        *dp = perimeter_ * dir;
        return;
      }
      u -= length;
    }
  }
  Eigen::Vector3d half_;
  double s1_ = 0.0, s2_ = 0.0, perimeter_ = 0.0;
};

}  // namespace

std::shared_ptr<const ParametricSurface> MakeTableOneParticle() {
  return std::make_shared<TableOneParticle>();
}

std::shared_ptr<const ParametricSurface> MakeTableOneCylinder(TableOneMapping mapping) {
  return std::make_shared<TableOneCylinder>(mapping);
}

std::shared_ptr<const ParametricSurface> MakeTableOnePlane() {
  return std::make_shared<TableOnePlane>();
}

std::shared_ptr<const ParametricSurface> MakeSphereSurface(const SphereSurfaceParams& params) {
  CheckSize("MakeSphereSurface", "radius_m", params.radius_m);
  return std::make_shared<EllipsoidSurface>("sphere", Eigen::Vector3d::Constant(params.radius_m));
}

std::shared_ptr<const ParametricSurface> MakeEllipsoidSurface(
    const EllipsoidSurfaceParams& params) {
  for (int k = 0; k < 3; ++k) {
    CheckSize("MakeEllipsoidSurface", "semi_axes_m[" + std::to_string(k) + "]",
              params.semi_axes_m[k]);
  }
  return std::make_shared<EllipsoidSurface>("ellipsoid", params.semi_axes_m);
}

std::shared_ptr<const ParametricSurface> MakeBoxSurface(const BoxSurfaceParams& params) {
  for (int k = 0; k < 3; ++k) {
    CheckSize("MakeBoxSurface", "size_m[" + std::to_string(k) + "]", params.size_m[k]);
  }
  return std::make_shared<BoxSurface>(0.5 * params.size_m);
}

std::shared_ptr<const ParametricSurface> MakeTorusSurface(const TorusSurfaceParams& params) {
  CheckSize("MakeTorusSurface", "major_radius_m", params.major_radius_m);
  CheckSize("MakeTorusSurface", "minor_radius_m", params.minor_radius_m);
  GRASPD_CHECK_ARG(params.minor_radius_m < params.major_radius_m,
                   "MakeTorusSurface: minor_radius_m = " + FormatNumber(params.minor_radius_m) +
                       " must be less than major_radius_m = " +
                       FormatNumber(params.major_radius_m) + " (the tube would cross the axis)");
  return std::make_shared<TorusSurface>(params.major_radius_m, params.minor_radius_m);
}

std::shared_ptr<const ParametricSurface> MakeSuperquadricSurface(
    const SuperquadricSurfaceParams& params) {
  for (int k = 0; k < 3; ++k) {
    CheckSize("MakeSuperquadricSurface", "semi_axes_m[" + std::to_string(k) + "]",
              params.semi_axes_m[k]);
  }
  for (const auto& [field, value] :
       {std::pair{"epsilon1", params.epsilon1}, std::pair{"epsilon2", params.epsilon2}}) {
    GRASPD_CHECK_ARG(std::isfinite(value) && value >= 0.1 && value <= 4.0,
                     std::string("MakeSuperquadricSurface: ") + field + " = " +
                         FormatNumber(value) + " must be in [0.1, 4]");
  }
  return std::make_shared<SuperquadricSurface>(params.semi_axes_m, params.epsilon1,
                                               params.epsilon2);
}

}  // namespace graspd::geometry
