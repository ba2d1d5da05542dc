#include "server/geometry/revolution_surface.h"

#include <algorithm>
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
constexpr double kTwoPi = 2.0 * std::numbers::pi;
// Profile points closer than this to the axis are on it (and snapped to r = 0).
constexpr double kOnAxis_m = 1e-12;

std::string FormatRz(const Eigen::Vector2d& p) {
  return "(r " + FormatNumber(p.x()) + ", z " + FormatNumber(p.y()) + ")";
}

double Cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

class RevolutionSurface final : public ParametricSurface {
 public:
  RevolutionSurface(std::string name, RevolutionProfile profile, SurfaceTraits traits)
      : ParametricSurface(std::move(name), std::move(traits)), profile_(std::move(profile)) {}
  Eigen::Vector3d Position(double s, double t) const override { return Frame(s, t).p_OS; }
  SurfaceFrame Frame(double s, double t) const override {
    const RevolutionProfile::Point p = profile_.Evaluate(s);
    const double w = kTwoPi * std::clamp(t, 0.0, 1.0);
    const double cw = std::cos(w), sw = std::sin(w);
    SurfaceFrame f;
    f.p_OS = {p.rz.x() * cw, p.rz.x() * sw, p.rz.y()};
    f.dH_ds = {p.d_rz.x() * cw, p.d_rz.x() * sw, p.d_rz.y()};
    f.dH_dt = kTwoPi * p.rz.x() * Eigen::Vector3d(-sw, cw, 0.0);
    return f;
  }

 private:
  RevolutionProfile profile_;
};

// Outline of a vessel (cup or glass) in (r, z), counter-clockwise: outside up, rim, inside
// down, inner base to the axis.
std::vector<Eigen::Vector2d> VesselOutline(const VesselSurfaceParams& p, const std::string& what) {
  CheckSize(what, "height_m", p.height_m);
  CheckSize(what, "bottom_radius_m", p.bottom_radius_m);
  CheckSize(what, "top_radius_m", p.top_radius_m);
  CheckSize(what, "wall_thickness_m", p.wall_thickness_m);
  CheckSize(what, "base_thickness_m", p.base_thickness_m);
  GRASPD_CHECK_ARG(std::isfinite(p.corner_radius_m) && p.corner_radius_m >= 0.0,
                   what + ": corner_radius_m = " + FormatNumber(p.corner_radius_m) +
                       " must be finite and not negative");
  GRASPD_CHECK_ARG(p.base_thickness_m < p.height_m,
                   what + ": base_thickness_m = " + FormatNumber(p.base_thickness_m) +
                       " must be less than height_m = " + FormatNumber(p.height_m));
  // The inner wall is the outer one moved in by the wall thickness.
  const double slope = (p.top_radius_m - p.bottom_radius_m) / p.height_m;
  const double inner_base_r = p.bottom_radius_m + slope * p.base_thickness_m - p.wall_thickness_m;
  const double inner_top_r = p.top_radius_m - p.wall_thickness_m;
  GRASPD_CHECK_ARG(inner_base_r > 0.0 && inner_top_r > 0.0,
                   what + ": wall_thickness_m = " + FormatNumber(p.wall_thickness_m) +
                       " leaves no cavity for the given radii");
  return {{0.0, 0.0},
          {p.bottom_radius_m, 0.0},
          {p.top_radius_m, p.height_m},
          {inner_top_r, p.height_m},
          {inner_base_r, p.base_thickness_m},
          {0.0, p.base_thickness_m}};
}

}  // namespace

RevolutionProfile::Builder::Builder(const Eigen::Vector2d& start_rz) : start_(start_rz) {}

RevolutionProfile::Builder& RevolutionProfile::Builder::LineTo(const Eigen::Vector2d& end_rz) {
  pieces_.push_back({false, end_rz, Eigen::Vector2d::Zero(), true});
  return *this;
}

RevolutionProfile::Builder& RevolutionProfile::Builder::ArcTo(const Eigen::Vector2d& end_rz,
                                                              const Eigen::Vector2d& centre_rz,
                                                              bool ccw) {
  pieces_.push_back({true, end_rz, centre_rz, ccw});
  return *this;
}

RevolutionProfile RevolutionProfile::Builder::Build() const {
  GRASPD_CHECK_ARG(!pieces_.empty(), "revolution profile: it needs at least one segment");
  RevolutionProfile profile;
  Eigen::Vector2d at = start_;
  GRASPD_CHECK_ARG(at.allFinite(), "revolution profile: the start point is not finite");
  for (const Piece& piece : pieces_) {
    GRASPD_CHECK_ARG(piece.end.allFinite() && piece.centre.allFinite(),
                     "revolution profile: a point is not finite");
    Segment seg{};
    seg.a = at;
    seg.b = piece.end;
    if (!piece.arc) {
      seg.arc = false;
      seg.length = (seg.b - seg.a).norm();
    } else {
      seg.arc = true;
      seg.centre = piece.centre;
      seg.radius = (seg.a - seg.centre).norm();
      const double end_radius = (seg.b - seg.centre).norm();
      GRASPD_CHECK_ARG(
          seg.radius > 0.0 && std::abs(end_radius - seg.radius) <= 1e-9 * seg.radius + 1e-12,
          "revolution profile: the arc to " + FormatRz(seg.b) +
              " does not end on its circle (radius " + FormatNumber(seg.radius) + " vs " +
              FormatNumber(end_radius) + " m)");
      seg.angle0 = std::atan2(seg.a.y() - seg.centre.y(), seg.a.x() - seg.centre.x());
      const double angle1 = std::atan2(seg.b.y() - seg.centre.y(), seg.b.x() - seg.centre.x());
      double sweep = angle1 - seg.angle0;
      if (piece.ccw) {
        while (sweep <= 0.0)
          sweep += kTwoPi;
      } else {
        while (sweep >= 0.0)
          sweep -= kTwoPi;
      }
      seg.sweep = sweep;
      seg.length = seg.radius * std::abs(sweep);
    }
    GRASPD_CHECK_ARG(seg.length > 1e-12, "revolution profile: the segment from " + FormatRz(seg.a) +
                                             " to " + FormatRz(seg.b) + " has no length");
    profile.segments_.push_back(seg);
    at = piece.end;
  }
  double total = 0.0;
  for (const Segment& seg : profile.segments_) {
    profile.cumulative_.push_back(total);
    total += seg.length;
  }
  profile.length_ = total;
  for (std::size_t k = 1; k < profile.segments_.size(); ++k) {
    profile.breaks_.push_back(profile.cumulative_[k] / total);
  }
  // r >= 0 everywhere (arcs can bulge past their end points): check densely.
  for (int i = 0; i <= 2048; ++i) {
    const Eigen::Vector2d p = profile.Evaluate(i / 2048.0).rz;
    GRASPD_CHECK_ARG(p.x() >= -kOnAxis_m, "revolution profile: it crosses the axis (r < 0) at " +
                                              FormatRz(p) + "; profiles live in r >= 0");
  }
  return profile;
}

RevolutionProfile RevolutionProfile::FromPolyline(const std::vector<Eigen::Vector2d>& points,
                                                  double corner_radius_m) {
  GRASPD_CHECK_ARG(points.size() >= 2, "revolution profile: a polyline needs two points");
  GRASPD_CHECK_ARG(std::isfinite(corner_radius_m) && corner_radius_m >= 0.0,
                   "revolution profile: corner_radius_m = " + FormatNumber(corner_radius_m) +
                       " must be finite and not negative");
  for (const Eigen::Vector2d& p : points) {
    GRASPD_CHECK_ARG(p.allFinite(), "revolution profile: a polyline point is not finite");
  }
  Builder builder(points.front());
  for (std::size_t i = 1; i + 1 < points.size(); ++i) {
    const Eigen::Vector2d in = points[i] - points[i - 1], out = points[i + 1] - points[i];
    const double len_in = in.norm(), len_out = out.norm();
    GRASPD_CHECK_ARG(len_in > 0.0 && len_out > 0.0,
                     "revolution profile: repeated polyline point " + FormatRz(points[i]));
    const Eigen::Vector2d d_in = in / len_in, d_out = out / len_out;
    const double turn = std::acos(std::clamp(d_in.dot(d_out), -1.0, 1.0));
    GRASPD_CHECK_ARG(
        turn < std::numbers::pi - 1e-6,
        "revolution profile: the polyline turns back on itself at " + FormatRz(points[i]));
    if (corner_radius_m == 0.0 || turn < 1e-9) {
      builder.LineTo(points[i]);
      continue;
    }
    // Tangent length tau = rho tan(turn / 2), limited to half of either neighbouring segment.
    double tau = corner_radius_m * std::tan(0.5 * turn);
    tau = std::min({tau, 0.5 * len_in, 0.5 * len_out});
    const double rho = tau / std::tan(0.5 * turn);
    const Eigen::Vector2d t1 = points[i] - tau * d_in, t2 = points[i] + tau * d_out;
    const bool left = Cross2(d_in, d_out) > 0.0;
    const Eigen::Vector2d normal =
        left ? Eigen::Vector2d(-d_in.y(), d_in.x()) : Eigen::Vector2d(d_in.y(), -d_in.x());
    const Eigen::Vector2d centre = t1 + rho * normal;
    builder.LineTo(t1);
    // The end point is recomputed on the circle so round-off cannot fail the radius check.
    const double a1 = std::atan2(t2.y() - centre.y(), t2.x() - centre.x());
    builder.ArcTo(centre + rho * Eigen::Vector2d(std::cos(a1), std::sin(a1)), centre, left);
  }
  builder.LineTo(points.back());
  // Drop zero-length lines left where a fillet used a whole half segment on both sides.
  Builder cleaned(builder.start_);
  Eigen::Vector2d at = builder.start_;
  for (const Builder::Piece& piece : builder.pieces_) {
    if (!piece.arc && (piece.end - at).norm() <= 1e-12) continue;
    cleaned.pieces_.push_back(piece);
    at = piece.end;
  }
  return cleaned.Build();
}

RevolutionProfile::Point RevolutionProfile::Evaluate(double u) const {
  const double ell = std::clamp(u, 0.0, 1.0) * length_;
  const auto it = std::upper_bound(cumulative_.begin(), cumulative_.end(), ell);
  const std::size_t k =
      it == cumulative_.begin() ? 0 : static_cast<std::size_t>(it - cumulative_.begin()) - 1;
  const Segment& seg = segments_[k];
  const double local = std::clamp(ell - cumulative_[k], 0.0, seg.length);
  Point p;
  if (!seg.arc) {
    const Eigen::Vector2d dir = (seg.b - seg.a) / seg.length;
    p.rz = seg.a + local * dir;
    p.d_rz = length_ * dir;
  } else {
    const double sign = seg.sweep > 0.0 ? 1.0 : -1.0;
    const double angle = seg.angle0 + sign * local / seg.radius;
    p.rz = seg.centre + seg.radius * Eigen::Vector2d(std::cos(angle), std::sin(angle));
    p.d_rz = length_ * sign * Eigen::Vector2d(-std::sin(angle), std::cos(angle));
  }
  // Exact zero on the axis at the ends, so poles close up without a pinhole.
  if ((k == 0 && local == 0.0 && std::abs(seg.a.x()) <= kOnAxis_m) ||
      (k + 1 == segments_.size() && local == seg.length && std::abs(seg.b.x()) <= kOnAxis_m)) {
    p.rz.x() = 0.0;
  }
  return p;
}

bool RevolutionProfile::starts_on_axis() const {
  return std::abs(segments_.front().a.x()) <= kOnAxis_m;
}

bool RevolutionProfile::ends_on_axis() const {
  return std::abs(segments_.back().b.x()) <= kOnAxis_m;
}

double RevolutionProfile::SignedArea() const {
  // Shoelace over a dense sampling; the closing path along the axis adds nothing (r = 0).
  constexpr int kSamples = 4096;
  double twice = 0.0;
  Eigen::Vector2d prev = Evaluate(0.0).rz;
  for (int i = 1; i <= kSamples; ++i) {
    const Eigen::Vector2d p = Evaluate(static_cast<double>(i) / kSamples).rz;
    twice += Cross2(prev, p);
    prev = p;
  }
  const Eigen::Vector2d first = Evaluate(0.0).rz;
  twice += Cross2(prev, first);
  return 0.5 * twice;
}

std::shared_ptr<const ParametricSurface> MakeRevolutionSurface(RevolutionProfile profile,
                                                               std::string name) {
  Aabb box;
  for (int i = 0; i <= 256; ++i) {
    const Eigen::Vector2d p = profile.Evaluate(i / 256.0).rz;
    box.Extend({p.x(), -p.x(), p.y()});
  }
  const double extent = box.extent().maxCoeff();
  CheckSize("MakeRevolutionSurface(" + name + ")", "profile extent", extent);
  SurfaceTraits traits;
  traits.periodic_t = true;
  traits.closure = profile.starts_on_axis() && profile.ends_on_axis() ? SurfaceClosure::kClosed
                                                                      : SurfaceClosure::kOpen;
  traits.s_breaks = profile.breaks();
  // Shoelace area in (r, z): counter-clockwise keeps the solid on the left (see header).
  traits.orientation = profile.SignedArea() >= 0.0 ? 1 : -1;
  return std::make_shared<RevolutionSurface>(std::move(name), std::move(profile),
                                             std::move(traits));
}

std::shared_ptr<const ParametricSurface> MakeCylinderSurface(const CylinderSurfaceParams& p) {
  CheckSize("MakeCylinderSurface", "radius_m", p.radius_m);
  CheckSize("MakeCylinderSurface", "height_m", p.height_m);
  const double r = p.radius_m, h = 0.5 * p.height_m;
  return MakeRevolutionSurface(
      RevolutionProfile::FromPolyline({{0.0, -h}, {r, -h}, {r, h}, {0.0, h}}, 0.0), "cylinder");
}

std::shared_ptr<const ParametricSurface> MakeConeSurface(const ConeSurfaceParams& p) {
  CheckSize("MakeConeSurface", "base_radius_m", p.base_radius_m);
  CheckSize("MakeConeSurface", "height_m", p.height_m);
  return MakeRevolutionSurface(
      RevolutionProfile::FromPolyline({{0.0, 0.0}, {p.base_radius_m, 0.0}, {0.0, p.height_m}}, 0.0),
      "cone");
}

std::shared_ptr<const ParametricSurface> MakeCapsuleSurface(const CapsuleSurfaceParams& p) {
  CheckSize("MakeCapsuleSurface", "radius_m", p.radius_m);
  CheckSize("MakeCapsuleSurface", "length_m", p.length_m);
  const double r = p.radius_m, h = 0.5 * p.length_m;
  return MakeRevolutionSurface(RevolutionProfile::Builder({0.0, -h - r})
                                   .ArcTo({r, -h}, {0.0, -h}, true)
                                   .LineTo({r, h})
                                   .ArcTo({0.0, h + r}, {0.0, h}, true)
                                   .Build(),
                               "capsule");
}

std::shared_ptr<const ParametricSurface> MakeCupSurface(const VesselSurfaceParams& params) {
  return MakeRevolutionSurface(RevolutionProfile::FromPolyline(
                                   VesselOutline(params, "MakeCupSurface"), params.corner_radius_m),
                               "cup");
}

VesselSurfaceParams DefaultGlassParams() {
  VesselSurfaceParams p;
  p.height_m = 0.12;
  p.bottom_radius_m = 0.029;
  p.top_radius_m = 0.036;
  p.wall_thickness_m = 0.0025;
  p.base_thickness_m = 0.012;
  p.corner_radius_m = 0.001;
  return p;
}

std::shared_ptr<const ParametricSurface> MakeGlassSurface(const VesselSurfaceParams& params) {
  return MakeRevolutionSurface(
      RevolutionProfile::FromPolyline(VesselOutline(params, "MakeGlassSurface"),
                                      params.corner_radius_m),
      "glass");
}

std::shared_ptr<const ParametricSurface> MakeBottleSurface(const BottleSurfaceParams& p) {
  const std::string what = "MakeBottleSurface";
  CheckSize(what, "body_radius_m", p.body_radius_m);
  CheckSize(what, "body_height_m", p.body_height_m);
  CheckSize(what, "shoulder_height_m", p.shoulder_height_m);
  CheckSize(what, "neck_radius_m", p.neck_radius_m);
  CheckSize(what, "neck_height_m", p.neck_height_m);
  GRASPD_CHECK_ARG(std::isfinite(p.corner_radius_m) && p.corner_radius_m >= 0.0,
                   what + ": corner_radius_m = " + FormatNumber(p.corner_radius_m) +
                       " must be finite and not negative");
  GRASPD_CHECK_ARG(p.neck_radius_m < p.body_radius_m,
                   what + ": neck_radius_m = " + FormatNumber(p.neck_radius_m) +
                       " must be less than body_radius_m = " + FormatNumber(p.body_radius_m));
  const double z1 = p.body_height_m, z2 = z1 + p.shoulder_height_m, z3 = z2 + p.neck_height_m;
  return MakeRevolutionSurface(RevolutionProfile::FromPolyline({{0.0, 0.0},
                                                                {p.body_radius_m, 0.0},
                                                                {p.body_radius_m, z1},
                                                                {p.neck_radius_m, z2},
                                                                {p.neck_radius_m, z3},
                                                                {0.0, z3}},
                                                               p.corner_radius_m),
                               "bottle");
}

}  // namespace graspd::geometry
