// graspd/server/geometry/revolution_surface.h: surfaces of revolution about the z axis of O.
//
// What. A profile curve (r(u), z(u)) in the half-plane r >= 0, made of line segments and
// circular arcs and parametrised by arc length (u in [0, 1]), swept about z:
//     H(s, t) = (r(s) cos 2 pi t, r(s) sin 2 pi t, z(s)),
//     dH/ds = (r' cos, r' sin, z'),  dH/dt = 2 pi r (-sin, cos, 0),
//     eq. 42: dH/dt x dH/ds = 2 pi r (z' cos, z' sin, -r').
// So eq. 42 points outward exactly when the profile keeps the solid on its left, i.e. runs
// counter-clockwise round the meridian region in the (r, z) plane: from the axis at the
// bottom, out and up the outside, back to the axis at the top. The surface's orientation is
// set from the profile's signed area, so a clockwise profile works too (orientation -1);
// every preset here is counter-clockwise. A profile that starts and ends on the axis bounds a
// solid (closed); otherwise the surface is open.
// Breaks sit at every segment join, so curvature jumps (line to arc) and corners are cell
// edges for quadrature.
//
// Presets (metres; defaults are hand-sized):
//   cylinder  axis z, centred on O, with flat caps
//   cone      base disc on z = 0, apex at z = height
//   capsule   axis z, centred; length is the distance between the hemisphere centres
//   cup/glass a vessel on z = 0 with walls and a base of given thickness (the inside is part
//             of the surface, so a grasp may reach into it); corners rounded; no handle
//   bottle    the closed outside of a bottle: body, rounded shoulder, neck (no cavity)
#pragma once

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "server/geometry/parametric_surface.h"

namespace graspd::geometry {

inline constexpr double kMinLibrarySize_m = 1e-4;
inline constexpr double kMaxLibrarySize_m = 5.0;

class RevolutionProfile {
 public:
  struct Point {
    Eigen::Vector2d rz;    // (r, z), metres
    Eigen::Vector2d d_rz;  // derivative with respect to u in [0, 1]
  };

  // Builds a profile from a start point with lines and arcs.
  class Builder {
   public:
    explicit Builder(const Eigen::Vector2d& start_rz);
    Builder& LineTo(const Eigen::Vector2d& end_rz);
    // An arc about centre_rz to end_rz, counter-clockwise in (r, z) if ccw.
    // @throws std::invalid_argument (at Build) if the end is not on the circle.
    Builder& ArcTo(const Eigen::Vector2d& end_rz, const Eigen::Vector2d& centre_rz, bool ccw);
    // @throws std::invalid_argument if a point is not finite, r < 0 anywhere, a segment has
    //         no length, or an arc's end is off its circle.
    RevolutionProfile Build() const;

   private:
    friend class RevolutionProfile;
    struct Piece {
      bool arc;
      Eigen::Vector2d end, centre;
      bool ccw;
    };
    Eigen::Vector2d start_;
    std::vector<Piece> pieces_;
  };

  // A polyline whose interior corners are rounded with arcs of corner_radius_m (reduced where
  // a segment is too short: each fillet uses at most half of either neighbouring segment).
  // @throws std::invalid_argument as Builder::Build, or for fewer than two points, a
  //         negative radius, or a corner that turns back on itself.
  static RevolutionProfile FromPolyline(const std::vector<Eigen::Vector2d>& points_rz,
                                        double corner_radius_m);

  Point Evaluate(double u) const;
  double length_m() const { return length_; }
  const std::vector<double>& breaks() const { return breaks_; }
  bool starts_on_axis() const;
  bool ends_on_axis() const;
  // Shoelace area of the profile closed along the axis: > 0 for counter-clockwise.
  double SignedArea() const;

 private:
  struct Segment {
    bool arc;
    Eigen::Vector2d a, b;  // line end points (arcs: start and end)
    Eigen::Vector2d centre;
    double radius, angle0, sweep;  // arc: signed sweep (radians)
    double length;
  };
  RevolutionProfile() = default;
  std::vector<Segment> segments_;
  std::vector<double> cumulative_;  // arc length at the start of each segment
  std::vector<double> breaks_;
  double length_ = 0.0;
};

// @throws std::invalid_argument if the profile's size is out of the library's range.
std::shared_ptr<const ParametricSurface> MakeRevolutionSurface(RevolutionProfile profile,
                                                               std::string name);

// Every preset: @throws std::invalid_argument naming the parameter when a size is not finite,
// is outside [kMinLibrarySize_m, kMaxLibrarySize_m], or the sizes contradict each other.
struct CylinderSurfaceParams {
  double radius_m = 0.03;
  double height_m = 0.1;
};
std::shared_ptr<const ParametricSurface> MakeCylinderSurface(const CylinderSurfaceParams& params);

struct ConeSurfaceParams {
  double base_radius_m = 0.04;
  double height_m = 0.08;
};
std::shared_ptr<const ParametricSurface> MakeConeSurface(const ConeSurfaceParams& params);

struct CapsuleSurfaceParams {
  double radius_m = 0.02;
  double length_m = 0.08;  // between the hemisphere centres
};
std::shared_ptr<const ParametricSurface> MakeCapsuleSurface(const CapsuleSurfaceParams& params);

struct VesselSurfaceParams {
  double height_m = 0.095;
  double bottom_radius_m = 0.032;  // outside, at z = 0
  double top_radius_m = 0.042;     // outside, at the rim
  double wall_thickness_m = 0.004;
  double base_thickness_m = 0.006;
  double corner_radius_m = 0.0015;
};
// A cup (the defaults above).
std::shared_ptr<const ParametricSurface> MakeCupSurface(const VesselSurfaceParams& params = {});
// A drinking glass: taller, thinner walls, a thick base.
VesselSurfaceParams DefaultGlassParams();
std::shared_ptr<const ParametricSurface> MakeGlassSurface(
    const VesselSurfaceParams& params = DefaultGlassParams());

struct BottleSurfaceParams {
  double body_radius_m = 0.035;
  double body_height_m = 0.15;
  double shoulder_height_m = 0.045;
  double neck_radius_m = 0.013;
  double neck_height_m = 0.05;
  double corner_radius_m = 0.012;
};
std::shared_ptr<const ParametricSurface> MakeBottleSurface(const BottleSurfaceParams& params = {});

}  // namespace graspd::geometry
