// graspd/plugins/base_plane/palm_placement.h: where style two puts the palm (paper sec. 7.2):
// palm sites with normals in pi_b (eq. 48) and the palm pose on three points 25 mm apart.
//
// SelectPalmSites: samples with |n . n_b| <= plane_tolerance, the first the one nearest the
// centre, the rest by farthest-point sampling (each the eligible sample farthest from those
// chosen), so that a few sites cover the object.
// PlacePalm: the 25 mm triangle about the site, its projection onto the surface, the palm pose
// from the plane through the three points, and the push-out (base_plane_style.h has the
// method). Fails (nullopt) when a projected point's normal is off by more than the tolerance
// or the triangle collapses.
//
// Frames and units: O object, H palm; metres, radians. Thread-safe.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <optional>
#include <vector>

#include "server/geometry/object_model.h"
#include "server/hand/barrett_hand_model.h"

namespace graspd::styles {

std::vector<geometry::SurfaceSample> SelectPalmSites(
    const std::vector<geometry::SurfaceSample>& samples, const Eigen::Vector3d& plane_normal_O,
    const Eigen::Vector3d& centre_O, double plane_tolerance, int max_sites);

struct PalmPlacementOptions {
  double spacing_m = 0.025;
  double normal_tolerance_rad = 0.35;
  int push_out_rounds = 3;
};

struct PalmPlacement {
  Eigen::Isometry3d X_OH = Eigen::Isometry3d::Identity();
  std::array<Eigen::Vector3d, 3> p_O{};  // the palm contacts on the surface
  std::array<Eigen::Vector3d, 3> n_O{};  // their outward normals
  double gap_m = 0.0;                    // largest distance of a palm contact from the palm
};

// `y_hint_O`: the direction the hand's +y (F3's side) should take, projected on the palm.
std::optional<PalmPlacement> PlacePalm(const geometry::ObjectModel& object,
                                       const hand::BarrettHandModel& model,
                                       const geometry::SurfaceSample& site,
                                       const Eigen::Vector3d& y_hint_O,
                                       const PalmPlacementOptions& options);

}  // namespace graspd::styles
