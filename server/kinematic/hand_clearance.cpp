// graspd/server/kinematic/hand_clearance.cpp: the hand's links against an object with FCL.
#include "server/kinematic/hand_clearance.h"

#include <algorithm>
#include <cmath>

#include "server/hand/kinematics.h"
#include "server/kinematic/detail/fcl_bridge.h"

namespace graspd::kinematic {
namespace {

detail::Placement ToPlacement(const Eigen::Isometry3d& X) {
  detail::Placement p;
  p.R = X.linear();
  p.p = X.translation();
  return p;
}

// Distance from p to the box, 0 inside: a lower bound of the distance from any point of a
// sphere about p to the object.
double DistanceToBox(const geometry::Aabb& box, const Eigen::Vector3d& p) {
  const Eigen::Vector3d below = (box.min_O - p).cwiseMax(0.0);
  const Eigen::Vector3d above = (p - box.max_O).cwiseMax(0.0);
  return (below + above).norm();
}

// Lower bound of the distance between the shape and the object (0 if they may touch).
double CullDistance(const CollisionObject& object, const LinkShape& shape,
                    const Eigen::Isometry3d& X_OS) {
  return std::max(0.0, DistanceToBox(object.object().bounding_box(), X_OS.translation()) -
                           shape.bounding_radius_m);
}

// The 27 sample points of a shape in S (header comment of hand_clearance.h).
std::array<Eigen::Vector3d, 27> SamplePoints(const LinkShape& shape) {
  std::array<Eigen::Vector3d, 27> points;
  std::size_t n = 0;
  if (shape.kind == ShapeKind::kBox) {
    for (int i = -1; i <= 1; ++i)
      for (int j = -1; j <= 1; ++j)
        for (int k = -1; k <= 1; ++k)
          points[n++] = Eigen::Vector3d(i, j, k).cwiseProduct(shape.half_extents);
  } else {
    for (int section = -1; section <= 1; ++section) {
      const double z = section * shape.half_height_m;
      points[n++] = Eigen::Vector3d(0.0, 0.0, z);
      for (int a = 0; a < 8; ++a) {
        const double angle = a * M_PI / 4.0;
        points[n++] =
            Eigen::Vector3d(shape.radius_m * std::cos(angle), shape.radius_m * std::sin(angle), z);
      }
    }
  }
  return points;
}

double DeepestPointBound(const CollisionObject& object, const LinkShape& shape,
                         const Eigen::Isometry3d& X_OS) {
  double depth = 0.0;
  for (const Eigen::Vector3d& p_S : SamplePoints(shape))
    depth = std::max(depth, -object.object().SignedDistance(X_OS * p_S));
  return depth;
}

}  // namespace

std::string_view PenetrationMethodName(PenetrationMethod method) {
  switch (method) {
    case PenetrationMethod::kNone:
      return "none";
    case PenetrationMethod::kFclSignedDistance:
      return "fcl_signed_distance";
    case PenetrationMethod::kDeepestPointBound:
      return "deepest_point_bound";
  }
  return "unknown";
}

Eigen::Isometry3d ShapePose(const KinematicHand& hand, HandLink link, std::size_t shape,
                            const Eigen::Isometry3d& X_OL) {
  return X_OL * hand.geometry().link(link).shapes[shape].X_LS;
}

bool LinkCollides(const KinematicHand& hand, const CollisionObject& object, HandLink link,
                  const Eigen::Isometry3d& X_OL, std::size_t level) {
  const detail::Placement identity;
  const double margin = KinematicHand::kMargins[level];
  const std::vector<LinkShape>& shapes = hand.geometry().link(link).shapes;
  for (std::size_t s = 0; s < shapes.size(); ++s) {
    const Eigen::Isometry3d X_OS = X_OL * shapes[s].X_LS;
    if (CullDistance(object, shapes[s], X_OS) > margin) continue;
    if (detail::Collide(hand.shape(link, s, level), ToPlacement(X_OS), object.fcl(), identity,
                        false)
            .colliding) {
      return true;
    }
  }
  return false;
}

std::optional<Eigen::Vector3d> LinkContactPoint(const KinematicHand& hand,
                                                const CollisionObject& object, HandLink link,
                                                const Eigen::Isometry3d& X_OL, std::size_t level) {
  const detail::Placement identity;
  const double margin = KinematicHand::kMargins[level];
  const std::vector<LinkShape>& shapes = hand.geometry().link(link).shapes;
  std::optional<Eigen::Vector3d> best;
  double deepest = -1.0;
  for (std::size_t s = 0; s < shapes.size(); ++s) {
    const Eigen::Isometry3d X_OS = X_OL * shapes[s].X_LS;
    if (CullDistance(object, shapes[s], X_OS) > margin) continue;
    const detail::PairCollision c = detail::Collide(hand.shape(link, s, level), ToPlacement(X_OS),
                                                    object.fcl(), identity, true);
    if (c.colliding && c.penetration_m > deepest) {
      deepest = c.penetration_m;
      best = c.p_W;
    }
  }
  return best;
}

namespace {

// Overlap and depth only, by FCL's collision test (see ClearanceOptions::compute_distance).
LinkClearance LinkOverlap(const KinematicHand& hand, const CollisionObject& object, HandLink link,
                          const Eigen::Isometry3d& X_OL, bool compute_penetration) {
  const detail::Placement identity;
  const std::vector<LinkShape>& shapes = hand.geometry().link(link).shapes;
  LinkClearance out;
  out.link = link;
  for (std::size_t s = 0; s < shapes.size(); ++s) {
    const Eigen::Isometry3d X_OS = X_OL * shapes[s].X_LS;
    if (CullDistance(object, shapes[s], X_OS) > 0.0) continue;
    if (!detail::Collide(hand.shape(link, s), ToPlacement(X_OS), object.fcl(), identity, false)
             .colliding) {
      continue;
    }
    out.colliding = true;
    if (!compute_penetration) continue;
    double depth = 0.0;
    if (object.has_exact_penetration()) {
      depth = std::max(0.0, -detail::Distance(hand.shape(link, s), ToPlacement(X_OS), object.fcl(),
                                              identity, true)
                                 .distance_m);
    } else {
      depth = DeepestPointBound(object, shapes[s], X_OS);
    }
    out.penetration_m = std::max(out.penetration_m, depth);
  }
  if (out.colliding) out.distance_m = -out.penetration_m;
  return out;
}

}  // namespace

LinkClearance ComputeLinkClearance(const KinematicHand& hand, const CollisionObject& object,
                                   HandLink link, const Eigen::Isometry3d& X_OL,
                                   bool compute_penetration, double abs_error_m) {
  const detail::Placement identity;
  const std::vector<LinkShape>& shapes = hand.geometry().link(link).shapes;
  LinkClearance out;
  out.link = link;
  for (std::size_t s = 0; s < shapes.size(); ++s) {
    const Eigen::Isometry3d X_OS = X_OL * shapes[s].X_LS;
    // A shape that cannot come closer than the best so far needs no FCL query (overlapping
    // shapes are all measured: the link's depth is the deepest of them).
    const double cull = CullDistance(object, shapes[s], X_OS);
    if (cull > 0.0 && cull >= out.distance_m) continue;
    const detail::PairDistance d = detail::Distance(hand.shape(link, s), ToPlacement(X_OS),
                                                    object.fcl(), identity, true, abs_error_m);
    const bool overlap = d.distance_m <= 0.0;
    double depth = 0.0;
    if (overlap) {
      depth = object.has_exact_penetration()
                  ? -d.distance_m
                  : (compute_penetration ? DeepestPointBound(object, shapes[s], X_OS) : 0.0);
    }
    if (d.distance_m < out.distance_m) {
      out.distance_m = d.distance_m;
      out.p_O_link = d.p_Wa;
      out.p_O_object = d.p_Wb;
    }
    out.colliding = out.colliding || overlap;
    out.penetration_m = std::max(out.penetration_m, depth);
  }
  // A mesh's distance stops at 0 on overlap: report minus the measured depth instead.
  if (out.colliding && !object.has_exact_penetration()) out.distance_m = -out.penetration_m;
  return out;
}

bool HandCollides(const KinematicHand& hand, const CollisionObject& object,
                  const hand::HandState& state, const Eigen::Isometry3d& X_OH,
                  const std::array<bool, kHandLinkCount>& links, HandLink* first_colliding) {
  hand::HandKinematics kinematics;
  hand::ComputeHandKinematics(hand.model(), state, kinematics);
  LinkPoses X_HL;
  ComputeLinkPoses(hand.geometry(), kinematics, X_HL);
  for (int i = 0; i < kHandLinkCount; ++i) {
    if (!links[static_cast<std::size_t>(i)]) continue;
    const auto link = static_cast<HandLink>(i);
    if (LinkCollides(hand, object, link, X_OH * X_HL[static_cast<std::size_t>(i)])) {
      if (first_colliding != nullptr) *first_colliding = link;
      return true;
    }
  }
  return false;
}

HandClearance ComputeHandClearance(const KinematicHand& hand, const CollisionObject& object,
                                   const hand::HandState& state, const Eigen::Isometry3d& X_OH,
                                   const ClearanceOptions& options) {
  const LinkPoses X_HL = ComputeLinkPoses(hand.geometry(), state);
  HandClearance out;
  for (int i = 0; i < kHandLinkCount; ++i) {
    const auto link = static_cast<HandLink>(i);
    LinkClearance& c = out.links[static_cast<std::size_t>(i)];
    c.link = link;
    if (!options.links[static_cast<std::size_t>(i)]) continue;
    const Eigen::Isometry3d X_OL = X_OH * X_HL[static_cast<std::size_t>(i)];
    c = options.compute_distance
            ? ComputeLinkClearance(hand, object, link, X_OL, options.compute_penetration,
                                   options.distance_abs_error_m)
            : LinkOverlap(hand, object, link, X_OL, options.compute_penetration);
    if (c.distance_m < out.clearance_m) {
      out.clearance_m = c.distance_m;
      out.closest_link = link;
      out.p_O_link = c.p_O_link;
      out.p_O_object = c.p_O_object;
    }
    if (c.colliding) {
      out.colliding = true;
      if (c.penetration_m >= out.penetration_m) {
        out.penetration_m = c.penetration_m;
        out.deepest_link = link;
      }
    }
  }
  if (out.colliding && options.compute_penetration) {
    out.penetration_method = object.has_exact_penetration() ? PenetrationMethod::kFclSignedDistance
                                                            : PenetrationMethod::kDeepestPointBound;
  }
  return out;
}

}  // namespace graspd::kinematic
